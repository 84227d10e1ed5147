// SIGINT (Ctrl-C) during `marsadcs run` stops it, removes its temporary folder and leaves the
// previous report in the output folder as it was (SIGTERM: tests/test_report_run.cpp).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli_util.hpp"

extern char** environ;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// Folders named TARGET.tmp-* beside target (run's temporary folders).
std::vector<fs::path> temp_folders_beside(const fs::path& target) {
  std::vector<fs::path> found;
  const std::string prefix = target.filename().string() + ".tmp";
  for (auto& e : fs::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path());
  return found;
}

// Starts MARSADCS_BIN args... with stdout/stderr into files; returns the pid.
pid_t spawn_marsadcs(std::vector<std::string> args, const fs::path& log_dir) {
  std::string program = MARSADCS_BIN;
  std::vector<char*> argv{program.data()};
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, (log_dir / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (log_dir / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  REQUIRE(rc == 0);
  return pid;
}

// waitpid with a hang guard: the exit status, or -1 after limit (then the child is killed).
int wait_for(pid_t pid, std::chrono::seconds limit) {
  const auto t0 = Clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (Clock::now() - t0 > limit) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status;
}

}  // namespace

TEST_CASE("Ctrl-C during run removes its temporary folder and keeps the previous report",
          "[cli]") {
  for (int sig : {SIGINT}) {
    INFO("signal " << strsignal(sig));
    const fs::path base = marsadcs::test::scratch_dir("interrupt_" + std::to_string(sig));
    const fs::path out = base / "out", log = base / "log";
    fs::create_directories(out);
    fs::create_directories(log);
    // A previous run: provenance.toml saying `marsadcs run`, index.html and scenario.toml.
    const std::string previous = "<html><body>previous report</body></html>\n";
    const std::string provenance = "command = \"marsadcs run --out out\"\n";
    std::ofstream(out / "index.html") << previous;
    std::ofstream(out / "provenance.toml") << provenance;
    std::ofstream(out / "scenario.toml") << "";

    const pid_t pid = spawn_marsadcs({"run", "--out", out.string()}, log);
    // Wait until the run is writing into its temporary folder (or has died early).
    const auto t_start = Clock::now();
    int status = 0;
    bool exited = false;
    while (temp_folders_beside(out).empty() && Clock::now() - t_start < std::chrono::seconds(120)) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    INFO("stderr: " << marsadcs::test::slurp((log / "stderr").string()));
    REQUIRE_FALSE(exited);
    REQUIRE_FALSE(temp_folders_beside(out).empty());
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // mid-work

    const auto t_signal = Clock::now();
    REQUIRE(kill(pid, sig) == 0);
    // Hang guard only (not a speed test): the run must stop by itself.
    status = wait_for(pid, std::chrono::seconds(30));
    const double stop_s = std::chrono::duration<double>(Clock::now() - t_signal).count();
    WARN("run stopped " << stop_s << " s after " << strsignal(sig));
    const std::string err = marsadcs::test::slurp((log / "stderr").string());
    INFO("stderr: " << err);
    REQUIRE(status != -1);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + sig);
    CHECK(err.find("interrupted") != std::string::npos);
    CHECK(temp_folders_beside(out).empty());
    CHECK(marsadcs::test::slurp((out / "index.html").string()) == previous);
    CHECK(marsadcs::test::slurp((out / "provenance.toml").string()) == provenance);
    std::vector<std::string> left;
    for (auto& e : fs::directory_iterator(out)) left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    CHECK(left == std::vector<std::string>{"index.html", "provenance.toml", "scenario.toml"});
  }
}
