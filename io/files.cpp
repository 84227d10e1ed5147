#include "files.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>

#include "engine/types.hpp"

namespace marsadcs {

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw InputError(path + ": cannot write (" + std::strerror(errno) +
                       "); check that the folder exists and is writable");
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot move the finished file into place: " + ec.message());
  }
}

namespace {

// What a non-regular file is, for the message.
const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string size_text(std::uint64_t bytes) {
  char buf[64];
  if (bytes >= (1ull << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", bytes / 1048576.0);
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
  return buf;
}

// Closes the descriptor on every path out of read_file.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_file(const std::string& path, const char* what, std::uint64_t max_bytes) {
  // stat first: a FIFO or device is refused before open() could block on it or read forever.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path + ": cannot open " + what + " file (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    throw InputError(path + ": is " + file_kind(st.st_mode) + ", expected a " + what + " file");
  // O_NONBLOCK: should the path be swapped for a FIFO after the stat, open() still returns.
  const Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) throw InputError(path + ": cannot open " + what + " file (" + std::strerror(errno) + ")");
  if (::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(path + ": is " + file_kind(st.st_mode) + ", expected a " + what + " file");
  const auto too_large = [&](std::uint64_t size) {
    return InputError(path + ": " + what + " file is " + size_text(size) + ", more than the " +
                      size_text(max_bytes) + " allowed; not a " + what + " this tool made");
  };
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) throw too_large(st.st_size);
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  for (;;) {
    // A file that grows while it is read is read up to max_bytes + 1 and then refused.
    if (got == bytes.size()) {
      if (got > max_bytes) throw too_large(got);
      bytes.resize(std::min<std::uint64_t>(max_bytes + 1, got + (1u << 16) + got / 2));
    }
    const ssize_t n = ::read(f.fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path + ": cannot read " + what + " file (" + std::strerror(errno) + ")");
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  bytes.resize(got);
  return bytes;
}

}  // namespace marsadcs
