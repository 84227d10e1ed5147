#include "app/own_stdout.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <ext/stdio_sync_filebuf.h>
#include <iostream>

namespace marsadcs::app {

namespace {

std::FILE* g_own = nullptr;

}  // namespace

void separate_stdout() {
  if (g_own || ::fcntl(1, F_GETFD) == -1 || ::fcntl(2, F_GETFD) == -1) return;
  std::fflush(stdout);
  const int fd = ::fcntl(1, F_DUPFD_CLOEXEC, 3);
  if (fd < 0) return;
  std::FILE* own = ::fdopen(fd, "w");
  if (!own) {
    ::close(fd);
    return;
  }
  if (::dup2(2, 1) < 0) {
    std::fclose(own);
    return;
  }
  g_own = own;  // flushed by exit() like every open stream
  // std::cout passes every byte straight to the FILE (its buffer, its error state). The buffer is
  // never destroyed: std::ios_base::Init's destructor flushes std::cout after every static is
  // gone, so a static buffer would be flushed after its destruction (ASan: SEGV at exit).
  static auto* const buf = new __gnu_cxx::stdio_sync_filebuf<char>(own);
  std::cout.rdbuf(buf);
}

std::FILE* own_stdout() { return g_own ? g_own : stdout; }

}  // namespace marsadcs::app
