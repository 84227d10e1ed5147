#pragma once
// A marsadcs child process for the interruption tests: started with its stdout/stderr in files,
// waited on for an event it emits (a progress line, a file appearing) instead of for a time,
// with a hang guard that kills it and fails the test as a hang, never as a wrong result.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cli_util.hpp"

extern char** environ;

namespace marsadcs::test {

/// Starts MARSADCS_BIN args... with stdin /dev/null and stdout, stderr into log_dir/stdout and
/// log_dir/stderr (log_dir created).
inline pid_t spawn_marsadcs(std::vector<std::string> args, const std::filesystem::path& log_dir) {
  std::filesystem::create_directories(log_dir);
  std::string program = MARSADCS_BIN;
  std::vector<char*> argv{program.data()};
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (log_dir / "stdout").string(), err = (log_dir / "stderr").string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  REQUIRE(rc == 0);
  return pid;
}

/// Kills the child and fails the test as a hang.
[[noreturn]] inline void fail_as_hang(pid_t pid, const std::string& what, std::chrono::seconds guard) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  FAIL("hang: " << what << " (no progress within the " << guard.count() << " s hang guard; the child was killed)");
  throw std::logic_error("not reached: FAIL throws");
}

/// Polls until happened() is true (returns true) or the child exits first (returns false, its
/// status in *status); past guard the child is killed and the test fails as a hang.
inline bool wait_for_event(pid_t pid, const std::function<bool()>& happened, const std::string& what,
                           int* status, std::chrono::seconds guard = std::chrono::seconds(300)) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!happened()) {
    if (::waitpid(pid, status, WNOHANG) == pid) return false;
    if (std::chrono::steady_clock::now() - t0 > guard) fail_as_hang(pid, "waiting for " + what, guard);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

/// The child's exit status; past guard it is killed and the test fails as a hang.
inline int wait_for_exit(pid_t pid, const std::string& what, std::chrono::seconds guard = std::chrono::seconds(120)) {
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - t0 > guard) fail_as_hang(pid, what, guard);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return status;
}

/// True once the file at path holds text (e.g. a progress line on the child's stderr).
inline std::function<bool()> file_contains(const std::filesystem::path& path, const std::string& text) {
  return [path, text] { return slurp(path.string()).find(text) != std::string::npos; };
}

}  // namespace marsadcs::test
