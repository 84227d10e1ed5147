#include "process/files.hpp"

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <fcntl.h>
#include <sys/stat.h>
#include <sstream>
#include <streambuf>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <semaphore.h>
#include <sys/wait.h>
#include <thread>

#include "process/process_guard.hpp"
#include "engine/types.hpp"
#include "process/launcher.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

namespace {

volatile std::sig_atomic_t g_stop = 0;
sem_t g_stop_sem;  // posted by the handler (sem_post is async-signal-safe), awaited by the watchdog

extern "C" void on_stop_signal(int sig) {
  g_stop = sig;
  supervisor_note_stop(sig);  // the supervisor knows the work took it
  ::sem_post(&g_stop_sem);
}

// What exit_now must undo: temporary outputs (owned strings) and child process groups.
std::array<std::atomic<std::string*>, 64> g_temporaries{};
std::array<std::atomic<int>, 64> g_child_groups{};

void kill_children_and_remove_temporaries() {
  for (auto& g : g_child_groups)
    if (const int pgid = g.exchange(0); pgid > 0) {
      ::kill(-pgid, SIGKILL);
      ::waitpid(pgid, nullptr, 0);
    }
  for (auto& t : g_temporaries)
    if (std::string* path = t.exchange(nullptr)) {
      std::error_code ec;
      fs::remove_all(*path, ec);
    }
}

// After a stop signal the work winds down by itself (it checks the flag between steps, blocks and
// frames, and cleans up on its way out). A call into a plug-in that has not returned 0.8 s after
// the signal will not: the process ends here then. Anything else gets 10 s (a last resort: the
// ordinary path also finishes ffmpeg and removes what only it knows of), or under an MPI
// launcher 0.5 s on rank 0, which owns the output (mpirun sends SIGKILL 1 s after the SIGTERM
// it forwards, or as soon as a rank exits: a rank 0 killed so would leave its temporary output),
// and 0.9 s on the others, which wait for rank 0 (mc's ranks hold back their exit 0.7 s).
void stop_watchdog() {
  while (::sem_wait(&g_stop_sem) != 0) {
  }
  const auto signalled = std::chrono::steady_clock::now();
  const double last_resort = launcher_world_size() > 0 ? (launcher_rank() == 0 ? 0.5 : 0.9) : 10.0;
  std::string call;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    call = plugin_call_in_progress();
    if ((!call.empty() && waited >= 0.8) || waited >= last_resort) break;
  }
  const int sig = g_stop;
  char within[64];
  std::snprintf(within, sizeof within, "the work did not stop within %g s", last_resort);
  exit_now(128 + sig, std::string("marsadcs: interrupted by ") + ::strsignal(sig) + "; " +
                          (call.empty() ? std::string(within) : call + ", which had not returned") +
                          ": stopped at once, temporary output removed");
}

// Forwards to a file buffer in 64 KiB blocks, checking the stop flag before each block and
// keeping the errno of a failed write (disk full, file too large).
class StoppableBuf : public std::streambuf {
 public:
  explicit StoppableBuf(std::filebuf& file) : file_(file) { setp(buf_, buf_ + sizeof buf_); }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override {
    if (!drain()) return -1;
    errno = 0;
    if (file_.pubsync() == 0) return 0;
    error_ = errno ? errno : EIO;
    return -1;
  }

 private:
  bool drain() {
    throw_if_stopped();
    const std::streamsize n = pptr() - pbase();
    errno = 0;
    if (n > 0 && file_.sputn(pbase(), n) != n) {
      error_ = errno ? errno : EIO;
      return false;
    }
    setp(buf_, buf_ + sizeof buf_);
    return true;
  }
  std::filebuf& file_;
  int error_ = 0;
  char buf_[1 << 16];
};

// The reason of a failed write, for the one-line message.
std::runtime_error write_failed(const std::string& path, int err) {
  return std::runtime_error(path + ": write failed (" + std::strerror(err ? err : EIO) +
                            "); free some disk space or choose another output folder");
}

// Writes one file to PATH.tmpPID; returns the temporary name. Removes it on any failure.
std::string write_temp(const std::string& path, const FileWriter& write) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  std::filebuf file;
  errno = 0;
  if (!file.open(tmp, std::ios::out | std::ios::binary | std::ios::trunc)) {
    const int err = errno;
    // No space for a new file is a runtime failure; a folder that is missing or not ours to
    // write is the user's path.
    if (err == ENOSPC || err == EDQUOT || err == EIO || err == EMFILE || err == ENFILE)
      throw write_failed(path, err);
    throw InputError(path + ": cannot write (" + std::strerror(err) +
                     "); check that the folder exists and is writable");
  }
  register_temporary(tmp);
  StoppableBuf buf(file);
  std::ostream out(&buf);
  out.exceptions(std::ios::badbit);  // a failed block throws at once instead of going on
  const auto discard = [&] {
    file.close();
    std::remove(tmp.c_str());
    forget_temporary(tmp);
  };
  try {
    write(out);
    out.flush();
  } catch (const std::ios_base::failure&) {
    discard();
    throw_if_stopped();
    throw write_failed(path, buf.error());
  } catch (...) {
    discard();
    throw;
  }
  errno = 0;
  if (!file.close()) {
    const int err = errno;
    std::remove(tmp.c_str());
    forget_temporary(tmp);
    throw write_failed(path, err);
  }
  return tmp;
}

}  // namespace

Interrupted::Interrupted(int sig)
    : std::runtime_error(std::string("interrupted by ") + ::strsignal(sig)), signal(sig) {}

std::string excerpt(std::string_view text, std::size_t max_bytes) {
  std::string out;
  for (unsigned char c : text.substr(0, max_bytes)) {
    if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    }
  }
  if (text.size() > max_bytes) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string quoted_excerpt(std::string_view text, std::size_t max_bytes) {
  return "'" + excerpt(text, max_bytes) + "'";
}

std::string sh_quote(std::string_view word) {
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string shell_word(std::string_view word) {
  auto plain = [](unsigned char c) { return std::isalnum(c) || std::strchr("_./:=,+@%-", c); };
  auto control = [](unsigned char c) { return c < 0x20 || c == 0x7f; };
  if (!word.empty() && std::all_of(word.begin(), word.end(), [&](char c) { return c && plain((unsigned char)c); }))
    return std::string(word);
  if (std::none_of(word.begin(), word.end(), [&](char c) { return control((unsigned char)c); })) return sh_quote(word);
  std::string out = "$'";
  for (unsigned char c : word) {
    if (c == '\\' || c == '\'') {
      out += '\\';
      out += char(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    }
  }
  return out + "'";
}

void register_temporary(const std::string& path) {
  supervisor_note_temporary(path, true);
  auto* owned = new std::string(path);
  for (auto& t : g_temporaries) {
    std::string* expected = nullptr;
    if (t.compare_exchange_strong(expected, owned)) return;
  }
  delete owned;  // more than 64 at once: this one is only cleaned up on the ordinary paths
}

void forget_temporary(const std::string& path) {
  for (auto& t : g_temporaries) {
    std::string* p = t.load();
    if (p && *p == path && t.compare_exchange_strong(p, nullptr)) {
      delete p;
      break;
    }
  }
  supervisor_note_temporary(path, false);
}

void register_child_group(int pgid) {
  supervisor_note_child_group(pgid, true);
  for (auto& g : g_child_groups) {
    int expected = 0;
    if (g.compare_exchange_strong(expected, pgid)) return;
  }
}

void forget_child_group(int pgid) {
  for (auto& g : g_child_groups) {
    int expected = pgid;
    if (g.compare_exchange_strong(expected, 0)) break;
  }
  supervisor_note_child_group(pgid, false);
}

void install_stop_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    ::sem_init(&g_stop_sem, 0, 0);
    add_exit_cleanup(kill_children_and_remove_temporaries);
    std::thread(stop_watchdog).detach();
  });
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

void throw_if_stopped() {
  if (g_stop) throw Interrupted(g_stop);
}

void raise_stop_flag(int sig) { g_stop = sig; }
void lower_stop_flag() { g_stop = 0; }

void write_all_atomically(const std::vector<std::pair<std::string, FileWriter>>& files) {
  std::vector<std::string> temps;
  // Every temporary is renamed or removed on the way out of here: none stays registered.
  struct Forget {
    std::vector<std::string>& temps;
    ~Forget() {
      for (const auto& t : temps) forget_temporary(t);
    }
  } forget{temps};
  try {
    for (const auto& [path, write] : files) temps.push_back(write_temp(path, write));
  } catch (...) {
    for (const auto& t : temps) std::remove(t.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    fs::rename(temps[i], files[i].first, ec);
    if (ec) {
      for (std::size_t j = i; j < temps.size(); ++j) std::remove(temps[j].c_str());
      throw std::runtime_error(files[i].first + ": cannot move the finished file into place: " + ec.message());
    }
  }
}

void write_atomically(const std::string& path, const FileWriter& write) {
  write_all_atomically({{path, write}});
}

bool same_or_inside(const std::string& path, const std::string& other) {
  if (path.empty() || other.empty()) return false;
  std::error_code ec;
  if (fs::exists(path, ec) && fs::exists(other, ec) && fs::equivalent(path, other, ec)) return true;  // hard links
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) return false;
  const fs::path o = fs::weakly_canonical(fs::absolute(other), ec);
  if (ec) return false;
  // Component-wise prefix: /a/bc does not lie inside /a/b.
  auto pi = p.begin();
  for (auto oi = o.begin(); oi != o.end(); ++oi, ++pi) {
    if (oi->empty()) continue;  // trailing separator
    if (pi == p.end() || *pi != *oi) return false;
  }
  return true;
}

void check_output_file(const std::string& path, const std::vector<std::string>& inputs,
                       const std::string& option) {
  if (path.empty()) throw InputError(option + " is empty: give a file name");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st))
    throw InputError(option + " " + path + ": is a folder; give a file name");
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw InputError(option + " " + path + ": is not a regular file (a device, FIFO or socket); give a file name");
  const fs::path parent = fs::absolute(path, ec).parent_path();
  if (fs::exists(parent, ec) && !fs::is_directory(parent, ec))
    throw InputError(option + " " + path + ": cannot write: " + parent.string() + " is a file, not a folder");
  if (!fs::is_directory(parent, ec))
    throw InputError(option + " " + path + ": cannot write: the folder " + parent.string() + " does not exist; create it first");
  if (::access(parent.c_str(), W_OK) != 0)
    throw InputError(option + " " + path + ": cannot write: the folder " + parent.string() + " is not writable");
  for (const std::string& in : inputs)
    if (same_or_inside(path, in))
      throw InputError(option + " " + path + (fs::is_directory(in, ec) ? ": lies inside " : ": is the same file as ") +
                       in + ", which this command reads or also writes; choose another name");
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; !from.empty() && (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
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
