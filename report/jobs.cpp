#include "jobs.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace marsadcs {

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  pid_t pid;
  Job job;
  Clock::time_point start;
  std::shared_ptr<FILE> log;  // the child's stderr (an unlinked temporary file)
};

// What the child wrote on stderr.
std::string read_log(FILE* log) {
  std::string text;
  std::rewind(log);
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, log)) > 0;) text.append(buf, n);
  return text;
}

// The child's error line without its "marsadcs run-task: error: " prefix, or "".
std::string error_line(const std::string& log) {
  std::string last;
  std::size_t begin = 0;
  while (begin < log.size()) {
    std::size_t end = log.find('\n', begin);
    if (end == std::string::npos) end = log.size();
    if (end > begin) last = log.substr(begin, end - begin);
    begin = end + 1;
  }
  const std::string prefix = "error: ";
  const std::size_t at = last.find(prefix);
  return at == std::string::npos ? last : last.substr(at + prefix.size());
}

// SIGTERM to each child's group, then SIGKILL to those still there after 0.5 s; reaps all.
void stop_all(std::vector<Running>& running) {
  for (const Running& r : running) ::kill(-r.pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::milliseconds(500);
  while (!running.empty() && Clock::now() < deadline) {
    std::erase_if(running, [](const Running& r) { return ::waitpid(r.pid, nullptr, WNOHANG) == r.pid; });
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (const Running& r : running) {
    ::kill(-r.pid, SIGKILL);
    ::waitpid(r.pid, nullptr, 0);
  }
  running.clear();
}

pid_t spawn(const Job& job, FILE* log) {
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Own process group (pgid = child pid), default signal dispositions.
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, ::fileno(log), 2);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error(job.name + ": cannot start " + job.argv[0] + ": " + std::strerror(rc));
  return pid;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + ::strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

}  // namespace

std::vector<JobResult> run_jobs(std::vector<Job> jobs, int parallel, const JobProgress& progress) {
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.weight > b.weight; });
  const int total = static_cast<int>(jobs.size());
  std::vector<JobResult> results;
  std::vector<Running> running;
  std::size_t next = 0;
  auto report = [&] {
    std::vector<std::string> names;
    for (const Running& r : running) names.push_back(r.job.name);
    if (progress) progress(static_cast<int>(results.size()), total, names);
  };
  try {
    while (next < jobs.size() || !running.empty()) {
      throw_if_stopped();
      // Fill the free slots, heaviest job first.
      bool started = false;
      while (static_cast<int>(running.size()) < std::max(1, parallel) && next < jobs.size()) {
        std::shared_ptr<FILE> log(std::tmpfile(), [](FILE* f) { if (f) std::fclose(f); });
        if (!log) throw std::runtime_error(std::string("cannot create a temporary file for a job's messages: ") + std::strerror(errno));
        running.push_back({spawn(jobs[next], log.get()), jobs[next], Clock::now(), log});
        ++next;
        started = true;
      }
      if (started) report();
      // Reap whichever children finished.
      bool reaped = false;
      for (std::size_t i = 0; i < running.size();) {
        int status = 0;
        rusage ru{};
        const pid_t pid = ::wait4(running[i].pid, &status, WNOHANG, &ru);
        if (pid != running[i].pid) {
          ++i;
          continue;
        }
        const Running done = running[i];
        running.erase(running.begin() + static_cast<long>(i));
        const std::string log = read_log(done.log.get());
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
          stop_all(running);
          throw_if_stopped();  // a child killed by the same Ctrl-C
          // One line: the child's own reason when it gave one.
          const std::string why = error_line(log);
          throw std::runtime_error(done.job.name + " failed (" + describe(status) + ")" +
                                   (why.empty() ? "" : ": " + why));
        }
        std::fwrite(log.data(), 1, log.size(), stderr);  // warnings of a child that succeeded
        results.push_back({done.job.name,
                           std::chrono::duration<double>(Clock::now() - done.start).count(),
                           ru.ru_maxrss});
        reaped = true;
      }
      if (reaped) report();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (...) {
    stop_all(running);
    throw;
  }
  return results;
}

std::string self_exe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the running executable (/proc/self/exe): " + ec.message());
  return p.string();
}

}  // namespace marsadcs
