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

namespace {

// Entries of dir whose name starts with prefix.
std::vector<std::string> entries_named(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> found;
  for (auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path().filename().string());
  std::sort(found.begin(), found.end());
  return found;
}

// Starts marsadcs args, waits until an entry named prefix* appears in dir (the command's
// temporary output), then sends sig and returns the exit status (-1: hung).
int signal_once_writing(std::vector<std::string> args, const fs::path& dir, const std::string& prefix, int sig,
                        const fs::path& log) {
  const pid_t pid = spawn_marsadcs(std::move(args), log);
  const auto t0 = Clock::now();
  int status = 0;
  while (entries_named(dir, prefix).empty() && Clock::now() - t0 < std::chrono::seconds(120)) {
    if (waitpid(pid, &status, WNOHANG) == pid) return status;  // finished first: the caller sees it
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(kill(pid, sig) == 0);
  return wait_for(pid, std::chrono::seconds(60));
}

}  // namespace

TEST_CASE("SIGTERM / SIGINT during render or simulate removes every temporary output", "[cli][gl]") {
  const fs::path base = marsadcs::test::scratch_dir("interrupt_commands");
  const fs::path log = base / "log";
  fs::create_directories(log);
  const fs::path work = base / "work";
  fs::create_directories(work);
  const std::string csv = (base / "mission.csv").string();
  REQUIRE(marsadcs::test::run_marsadcs("simulate --case mission --out '" + csv + "'", base.string()).exit_code == 0);

  SECTION("render: frames and video in progress") {
    // 6501 frames at 1 s: minutes of work, so the signal lands midway.
    const int status = signal_once_writing({"render", "--trajectory", csv, "--out", (work / "frames").string(),
                                            "--video", (work / "v.mp4").string(), "--every", "1", "--size",
                                            "160x90", "--procedural-mars", "--quiet"},
                                           work, "frames.tmp", SIGTERM, log);
    INFO("stderr: " << marsadcs::test::slurp((log / "stderr").string()));
    REQUIRE(status != -1);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
    CHECK(marsadcs::test::slurp((log / "stderr").string()).find("interrupted") != std::string::npos);
    CHECK(entries_named(work, "").empty());  // no frames folder, temporary folder or video
  }
  SECTION("simulate: a large CSV being written") {
    // dt = 0.005 s over 3000 s: 600001 rows (about 240 MB), written in about a second.
    const std::string out = (work / "big.csv").string();
    const int status = signal_once_writing({"simulate", "--case", "sun", "--dt", "0.005", "--duration", "3000",
                                            "--out", out},
                                           work, "big.csv.tmp", SIGINT, log);
    INFO("stderr: " << marsadcs::test::slurp((log / "stderr").string()));
    REQUIRE(status != -1);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + SIGINT);
    CHECK(entries_named(work, "").empty());
  }
}

TEST_CASE("a run killed with SIGKILL leaves a temporary folder that the next run removes", "[cli][gl]") {
  const fs::path base = marsadcs::test::scratch_dir("interrupt_sigkill");
  const fs::path log = base / "log";
  fs::create_directories(log);
  const fs::path scen = base / "short.toml";
  std::ofstream(scen) << "[simulation]\nmission_duration = 120.0\nmode_duration = 60.0\n";
  const fs::path out = base / "out";
  const std::vector<std::string> args{"run", "--scenario", scen.string(), "--out", out.string(), "--size", "160x90",
                                      "--no-frames", "--no-video"};
  const int status = signal_once_writing(args, base, "out.tmp-", SIGKILL, log);
  REQUIRE(status != -1);
  CHECK(WIFSIGNALED(status));
  // SIGKILL cannot be handled: the folder stays (its tasks die with it, PR_SET_PDEATHSIG).
  const auto left = temp_folders_beside(out);
  REQUIRE(left.size() == 1);
  const marsadcs::test::CmdResult r = marsadcs::test::run_marsadcs(
      "run --scenario '" + scen.string() + "' --out '" + out.string() + "' --size 160x90 --no-frames --no-video",
      base.string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("removed " + left[0].string()) != std::string::npos);
  CHECK(temp_folders_beside(out).empty());
  CHECK(fs::exists(out / "index.html"));
}

namespace {

std::string faulty_plugin(const std::string& fault) {
  return std::string(MARSADCS_TEST_PLUGINS_DIR) + "/faulty_" + fault + ".so";
}

// A scenario naming a plug-in that logs to log_file; extra goes into [control].
fs::path plugin_scenario(const fs::path& dir, const std::string& fault, const fs::path& log_file,
                         const std::string& extra = "") {
  const fs::path p = dir / "law.toml";
  std::ofstream(p) << "[control]\nplugin = '" << faulty_plugin(fault) << "'\n" << extra << "\n[control.params]\nlog = '"
                   << log_file.string() << "'\n\n[simulation]\nmission_duration = 60.0\nmode_duration = 60.0\n";
  return p;
}

// Waits until file holds word (an event the program's plug-in writes); fails loudly as a hang.
void wait_for_word(const fs::path& file, const std::string& word, std::chrono::seconds limit) {
  const auto t0 = Clock::now();
  for (;;) {
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find(word) != std::string::npos) return;
    if (Clock::now() - t0 > limit) FAIL("HANG: '" << word << "' never appeared in " << file.string());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// Runs marsadcs args to its end (stdout/stderr into dir) and returns its exit code; a hang or a
// death by signal fails the test.
int exit_code_of(const std::vector<std::string>& args, const fs::path& dir) {
  const int status = wait_for(spawn_marsadcs(args, dir), std::chrono::seconds(120));
  REQUIRE(status != -1);
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

std::string slurp_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("Ctrl-C and SIGTERM stop run, simulate and mc while a plug-in never returns", "[cli]") {
  struct Try {
    std::vector<std::string> args;  // after --scenario FILE
    int sig;
    bool folder;  // the output is a folder (its temporary is TARGET.tmp-*)
  };
  const fs::path base = marsadcs::test::scratch_dir("interrupt_hung_plugin");
  const std::vector<Try> tries = {
      {{"run", "--no-frames", "--no-video", "--out"}, SIGTERM, true},
      {{"simulate", "--case", "sun", "--out"}, SIGINT, false},
      {{"mc", "--runs", "3", "--no-frames", "--out"}, SIGTERM, true},
  };
  for (const Try& t : tries) {
    const fs::path dir = base / t.args[0];
    fs::create_directories(dir);
    const fs::path log = dir / "plugin.log";
    const fs::path scen = plugin_scenario(dir, "hang", log);
    const fs::path out = dir / (t.folder ? "out" : "out.csv");
    std::vector<std::string> args{t.args[0], "--scenario", scen.string()};
    args.insert(args.end(), t.args.begin() + 1, t.args.end());
    args.push_back(out.string());
    INFO(args[0] << " with signal " << t.sig);
    const pid_t pid = spawn_marsadcs(args, dir);
    wait_for_word(log, "hang", std::chrono::seconds(120));  // the plug-in is stuck in its call now
    const auto t0 = Clock::now();
    kill(pid, t.sig);
    // The contract is "about a second"; a wait of 60 s only tells a stop from a hang.
    const int status = wait_for(pid, std::chrono::seconds(60));
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    WARN(args[0] << " stopped " << seconds << " s after the signal");
    REQUIRE(status != -1);
    const std::string err = slurp_file(dir / "stderr");
    INFO(err);
    if (WIFSIGNALED(status)) {
      // simulate installs its handlers only once it has outputs to remove: before, the signal's
      // default action ends it (the shell's status is 128 + signal too) and nothing was written.
      CHECK(args[0] == "simulate");
      CHECK(WTERMSIG(status) == t.sig);
    } else {
      REQUIRE(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 128 + t.sig);
      CHECK(err.find("interrupted by") != std::string::npos);
      CHECK(err.find("faulty_hang.so in marsadcs_control") != std::string::npos);
    }
    CHECK_FALSE(fs::exists(out));
    CHECK(temp_folders_beside(out).empty());
  }
}

TEST_CASE("a plug-in call longer than control.step_timeout ends the run, naming plug-in and bound", "[cli]") {
  const fs::path dir = marsadcs::test::scratch_dir("plugin_step_timeout");
  const fs::path log = dir / "plugin.log";
  const fs::path scen = plugin_scenario(dir, "hang", log, "step_timeout = 0.5");
  const fs::path out = dir / "out";
  // A previous run folder stays as it was.
  fs::create_directories(out);
  CHECK(exit_code_of({"run", "--scenario", scen.string(), "--no-frames", "--no-video", "--out", out.string()}, dir) ==
        1);
  const std::string err = slurp_file(dir / "stderr");
  INFO(err);
  CHECK(err.find("faulty_hang.so in marsadcs_control at t = 5") != std::string::npos);
  CHECK(err.find("step_timeout = 0.5 s") != std::string::npos);
  CHECK(fs::is_empty(out));
  CHECK(temp_folders_beside(out).empty());
  // Without a plug-in the bound means nothing: refused, with the line.
  std::ofstream(dir / "no_plugin.toml") << "[control]\nstep_timeout = 2\n";
  CHECK(exit_code_of({"simulate", "--scenario", (dir / "no_plugin.toml").string(), "--out", (dir / "x.csv").string()},
                     dir) == 2);
  CHECK(slurp_file(dir / "stderr").find("no_plugin.toml:2: control.step_timeout") != std::string::npos);
}

TEST_CASE("a plug-in that calls exit() ends marsadcs with exit 1 and one line naming it", "[cli]") {
  const fs::path dir = marsadcs::test::scratch_dir("plugin_calls_exit");
  const fs::path scen = plugin_scenario(dir, "exit", dir / "plugin.log");
  for (const std::string cmd : {"simulate", "run"}) {
    INFO(cmd);
    const fs::path out = dir / (cmd == "run" ? "out" : "out.csv");
    std::vector<std::string> args{cmd, "--scenario", scen.string(), "--out", out.string()};
    if (cmd == "run") args.insert(args.begin() + 1, {"--no-frames", "--no-video"});
    CHECK(exit_code_of(args, dir) == 1);
    const std::string err = slurp_file(dir / "stderr");
    INFO(err);
    CHECK(err.find("faulty_exit.so in marsadcs_control at t = 5 s called exit()") != std::string::npos);
    CHECK(std::count(err.begin(), err.end(), '\n') == (cmd == "run" ? 2 : 1));  // run: + its progress line
    CHECK_FALSE(fs::exists(out));
    CHECK(temp_folders_beside(out).empty());
  }
}
