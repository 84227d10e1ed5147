// Output paths of every command: what may be written or replaced (data loss), failures that
// must not pass for success (ffmpeg, disk full, no ffmpeg), and leftovers of killed runs.
// Interruption by SIGINT / SIGTERM / SIGKILL: tests/app/test_interrupt.cpp.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tests/cli_run.hpp"
#include "engine/types.hpp"
#include "process/files.hpp"
#include "render/frames/video.hpp"
#include "io/run_folder.hpp"

using namespace marsadcs;
using namespace marsadcs::test;
namespace fs = std::filesystem;

namespace {

// Lines of stderr that report an error (progress lines do not count).
int error_lines(const std::string& err) {
  int n = 0;
  std::size_t begin = 0;
  while (begin < err.size()) {
    std::size_t end = err.find('\n', begin);
    if (end == std::string::npos) end = err.size();
    n += err.substr(begin, end - begin).find("error") != std::string::npos;
    begin = end + 1;
  }
  return n;
}

// Entries of dir whose name starts with prefix (temporary outputs beside a target).
std::vector<std::string> named_like(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path().filename().string());
  std::sort(found.begin(), found.end());
  return found;
}

// A short scenario so a whole run takes seconds.
fs::path short_scenario(const fs::path& dir) {
  const fs::path p = dir / "short.toml";
  write_text(p, "[simulation]\nmission_duration = 120.0\nmode_duration = 60.0\n");
  return p;
}

// A run under base that failed on cause: exit 1, one error line naming it (not a temporary
// file), and nothing left named like its output folder "out".
void check_failed_run(const CmdResult& r, const fs::path& base, const std::string& cause) {
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(error_lines(r.err) == 1);
  CHECK(has(r.err, cause));
  CHECK_FALSE(has(r.err, ".tmp"));
  CHECK(named_like(base, "out").empty());
}

// `PREFIX marsadcs run FLAGS` of the short scenario into out at 160x90.
CmdResult short_run(const std::string& prefix, const std::string& flags, const fs::path& scen, const fs::path& out,
                    const fs::path& base) {
  return run_marsadcs_with(prefix, "run " + flags + " --scenario " + shell_quote(scen.string()) + " --out " +
                                       shell_quote(out.string()) + " --size 160x90",
                           base.string());
}

// A sun-pointing trajectory of 60 s (61 samples) in dir.
fs::path short_trajectory(const fs::path& dir) {
  const fs::path csv = dir / "sun.csv";
  REQUIRE(run_marsadcs({"simulate", "--case", "sun", "--duration", "60", "--out", csv.string()}, dir).exit_code == 0);
  return csv;
}

// A folder ffmpeg_dir holding an executable `ffmpeg` shell script with body.
std::string fake_ffmpeg(const fs::path& ffmpeg_dir, const std::string& body) {
  const fs::path script = ffmpeg_dir / "ffmpeg";
  write_text(script, "#!/bin/sh\ncat >/dev/null\nfor a; do last=$a; done\n" + body);
  fs::permissions(script, fs::perms::owner_all);
  return "PATH=" + shell_quote(ffmpeg_dir.string()) + ":\"$PATH\"";
}

// A process id that certainly no longer runs: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

// The temporary folder a marsadcs process made beside target and left behind when it died
// (make_temp_dir_beside in a child that then exits without cleaning up); returns its path.
std::string temp_left_by_dead_process(const std::string& target) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      const std::string tmp = make_temp_dir_beside(target);
      std::ofstream(fs::path(tmp) / "partial.csv") << "partial";
      (void)!::write(fds[1], tmp.data(), tmp.size());
    } catch (...) {
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string tmp(4096, '\0');
  const ssize_t n = ::read(fds[0], tmp.data(), tmp.size());
  ::close(fds[0]);
  ::waitpid(pid, nullptr, 0);
  REQUIRE(n > 0);
  tmp.resize(std::size_t(n));
  return tmp;
}

// MP4 boxes: 4-byte big-endian size (header included), 4-byte type, payload.
std::string box(const std::string& type, std::size_t payload) {
  const std::size_t n = payload + 8;
  std::string b{char(n >> 24), char(n >> 16), char(n >> 8), char(n)};
  return b + type + std::string(payload, '\0');
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Data loss: folders

TEST_CASE("run replaces only a folder that is provably a marsadcs run", "[io]") {
  const fs::path base = scratch_dir("own_output");
  const fs::path run = base / "run";
  write_text(run / "index.html", "<html></html>");
  write_text(run / "scenario.toml", "");
  // A provenance that parses but was not written by `marsadcs run`, then one that was.
  write_text(run / "provenance.toml", "version = \"1\"\n");
  CHECK_FALSE(replaceable_output_dir(run.string(), OutputKind::run));
  write_text(run / "provenance.toml", "# a file of the same name\n[[[\n");
  CHECK_FALSE(replaceable_output_dir(run.string(), OutputKind::run));
  write_text(run / "provenance.toml", "version = \"1\"\ncommand = \"marsadcs run --out run\"\n");
  CHECK(replaceable_output_dir(run.string(), OutputKind::run));
  // The layout must match too.
  fs::remove(run / "index.html");
  CHECK_FALSE(replaceable_output_dir(run.string(), OutputKind::run));
  // Other kinds: their own marker only, and each its own.
  const fs::path plots = base / "plots";
  write_text(plots / "summary.png", "x");
  CHECK_FALSE(replaceable_output_dir(plots.string(), OutputKind::plot));
  OutputFolder folder(plots.string() + "_new", OutputKind::plot);
  write_text(fs::path(folder.path()) / "summary.png", "y");
  folder.commit();
  CHECK(replaceable_output_dir(plots.string() + "_new", OutputKind::plot));
  CHECK_FALSE(replaceable_output_dir(plots.string() + "_new", OutputKind::render));
  CHECK_FALSE(replaceable_output_dir(plots.string() + "_new", OutputKind::run));
  // Empty and absent folders.
  fs::create_directories(base / "empty");
  CHECK(replaceable_output_dir((base / "empty").string(), OutputKind::imgdiff));
  CHECK_FALSE(replaceable_output_dir((base / "absent").string(), OutputKind::plot));
}

TEST_CASE("same_or_inside compares whole path components", "[io]") {
  const fs::path base = scratch_dir("inside");
  fs::create_directories(base / "a" / "b");
  CHECK(same_or_inside((base / "a").string(), (base / "a").string()));
  CHECK(same_or_inside((base / "a" / "b" / "new.png").string(), (base / "a").string()));
  CHECK(same_or_inside((base / "a" / ".." / "a" / "b").string(), (base / "a").string()));
  CHECK_FALSE(same_or_inside((base / "ab").string(), (base / "a").string()));  // a prefix, not a parent
  CHECK_FALSE(same_or_inside((base / "a").string(), (base / "a" / "b").string()));
  fs::create_symlink(base / "a", base / "link");
  CHECK(same_or_inside((base / "link" / "b").string(), (base / "a").string()));
}

TEST_CASE("run refuses any folder it cannot prove is a run, before any work", "[cli]") {
  const fs::path base = scratch_dir("run_refuses");
  // Each case: a folder a user might point --out at. None may be touched.
  write_text(base / "fake" / "provenance.toml", "# previous run\n");       // the name only
  write_text(base / "fake" / "thesis.tex", "precious");
  write_text(base / "toml" / "provenance.toml", "version = \"1\"\n");      // parses, not a run
  write_text(base / "toml" / "index.html", "mine");
  write_text(base / "toml" / "scenario.toml", "");
  write_text(base / "notes" / "notes.txt", "precious");
  write_text(base / "file.txt", "precious");
  fs::create_directories(base / "empty_target");
  fs::create_directory_symlink(base / "empty_target", base / "link");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"fake", "not a marsadcs run folder"},
      {"toml", "not a marsadcs run folder"},
      {"notes", "not a marsadcs run folder"},
      {"file.txt", "is a file"},
      {"link", "symbolic link"}};
  for (const auto& [name, why] : cases) {
    INFO(name);
    const CmdResult r = run_marsadcs({"run", "--out", (base / name).string()}, base / "log");
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(has(r.err, why));
  }
  CHECK(slurp((base / "fake" / "thesis.tex").string()) == "precious");
  CHECK(slurp((base / "toml" / "index.html").string()) == "mine");
  CHECK(slurp((base / "notes" / "notes.txt").string()) == "precious");
  CHECK(slurp((base / "file.txt").string()) == "precious");
  CHECK(fs::is_empty(base / "empty_target"));
  CHECK(named_like(base, "fake.tmp").empty());
  // An empty --out, and the current folder (cd into a non-empty folder, --out .).
  CmdResult r = run_marsadcs({"run", "--out", ""}, base / "log");
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "--out: empty value"));  // refused by the shared empty-value check
  r = run_marsadcs_with("cd " + shell_quote((base / "notes").string()) + " &&", "run --out .", base.string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "current folder"));
  CHECK(entries_in(base / "notes") == std::vector<std::string>{"notes.txt"});
}

TEST_CASE("plot and render follow the same folder rule as run", "[cli]") {
  const fs::path base = scratch_dir("plot_render_refuse");
  const fs::path csv = short_trajectory(base);
  // A user's folder holding files with the very names the commands write.
  write_text(base / "mine" / "summary.png", "my summary");
  write_text(base / "mine" / "frame_00000.png", "my frame");
  const std::vector<std::vector<std::string>> commands{
      {"plot", "--trajectory", csv.string(), "--size", "160x90"},
      {"render", "--trajectory", csv.string(), "--size", "160x90", "--every", "30", "--procedural-mars", "--quiet"}};
  fs::create_directory_symlink(base / "mine", base / "link");
  for (const auto& cmd : commands) {
    INFO(cmd[0]);
    for (const std::string& out : {(base / "mine").string(), std::string(), (base / "link").string(),
                                   csv.string(), base.string()}) {
      INFO("--out " << out);
      std::vector<std::string> args = cmd;
      args.insert(args.end(), {"--out", out});
      const CmdResult r = run_marsadcs(args, base / "log");
      INFO(r.err);
      CHECK(r.exit_code == 2);
      CHECK(count_lines(r.err) == 1);
    }
  }
  CHECK(slurp((base / "mine" / "summary.png").string()) == "my summary");
  CHECK(slurp((base / "mine" / "frame_00000.png").string()) == "my frame");
  // A folder the command wrote itself is replaced by the next run of the same command.
  for (int i = 0; i < 2; ++i) {
    const CmdResult r =
        run_marsadcs({"plot", "--trajectory", csv.string(), "--size", "160x90", "--out", (base / "plots").string()},
                     base / "log");
    INFO(r.err);
    CHECK(r.exit_code == 0);
  }
  CHECK(fs::exists(base / "plots" / "summary.png"));
  CHECK(fs::exists(base / "plots" / ".marsadcs-plot"));
  // ... but not by another command.
  const CmdResult r = run_marsadcs({"render", "--trajectory", csv.string(), "--size", "160x90", "--procedural-mars",
                                    "--quiet", "--out", (base / "plots").string()},
                                   base / "log");
  CHECK(r.exit_code == 2);
  CHECK(fs::exists(base / "plots" / "summary.png"));
}

TEST_CASE("an existing output folder the user may not write is refused, never replaced", "[cli]") {
  const fs::path base = scratch_dir("locked_out");
  const fs::path csv = short_trajectory(base);
  // A folder of the user's (so a rename inside it would succeed) holding an empty folder that the
  // user may not write: replacing it would give it a new owner and mode.
  const fs::path parent = base / "user", locked = parent / "locked";
  fs::create_directories(locked);
  std::string prefix;
  if (::geteuid() == 0) {
    // Root may write any folder: the command runs as nobody, the parent is nobody's and the
    // locked folder stays root's.
    REQUIRE(::chown(parent.c_str(), 65534, 65534) == 0);
    prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups";
  }
  ::chmod(locked.c_str(), 0555);
  struct stat before {}, after {};
  REQUIRE(::stat(locked.c_str(), &before) == 0);
  const CmdResult r = run_marsadcs_with(
      prefix, "plot --trajectory '" + csv.string() + "' --size 160x90 --out '" + locked.string() + "'", base.string());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "is not writable by you"));
  REQUIRE(::stat(locked.c_str(), &after) == 0);
  CHECK(after.st_ino == before.st_ino);  // the same folder, not one moved onto its name
  CHECK(after.st_uid == before.st_uid);
  CHECK((after.st_mode & 07777) == 0555);
  CHECK(fs::is_empty(locked));
  ::chmod(locked.c_str(), 0755);  // so the scratch folder can be cleared
}

TEST_CASE("imgdiff never writes its diff onto or into an input", "[cli]") {
  const fs::path base = scratch_dir("imgdiff_paths");
  const fs::path a = base / "a", b = base / "b";
  // Two folders of identical plots (a real PNG from plot).
  const fs::path csv = short_trajectory(base);
  REQUIRE(run_marsadcs({"plot", "--trajectory", csv.string(), "--size", "160x90", "--out", a.string()}, base).exit_code == 0);
  fs::copy(a, b, fs::copy_options::recursive);
  const std::string png_bytes = slurp((a / "summary.png").string());
  const std::vector<std::vector<std::string>> refused{
      {(a / "summary.png").string(), (b / "summary.png").string(), "--diff", (a / "summary.png").string()},
      {(a / "summary.png").string(), (b / "summary.png").string(), "--diff", (b / "summary.png").string()},
      {a.string(), b.string(), "--diff", a.string()},
      {a.string(), b.string(), "--diff", b.string()},
      {a.string(), b.string(), "--diff", (b / "diffs").string()},
      {a.string(), b.string(), "--diff", base.string()},  // holds both inputs
      {a.string(), b.string(), "--diff", ""}};
  for (auto args : refused) {
    INFO("--diff " << args.back());
    args.insert(args.begin(), "imgdiff");
    const CmdResult r = run_marsadcs(args, base / "log");
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);
  }
  CHECK(slurp((a / "summary.png").string()) == png_bytes);
  CHECK(slurp((b / "summary.png").string()) == png_bytes);
  CHECK_FALSE(fs::exists(b / "diffs"));
  // A diff folder of its own is written, and rewritten the next time.
  for (int i = 0; i < 2; ++i)
    CHECK(run_marsadcs({"imgdiff", a.string(), b.string(), "--diff", (base / "d").string()}, base / "log").exit_code == 0);
  CHECK(fs::exists(base / "d" / "summary.png"));
  // A foreign non-empty folder is refused.
  write_text(base / "foreign" / "summary.png", "mine");
  CHECK(run_marsadcs({"imgdiff", a.string(), b.string(), "--diff", (base / "foreign").string()}, base / "log").exit_code == 2);
  CHECK(slurp((base / "foreign" / "summary.png").string()) == "mine");
}

// ---------------------------------------------------------------------------------------------
// Data loss: simulate's two files

TEST_CASE("simulate checks every output path before simulating and writes both files or neither", "[cli]") {
  const fs::path base = scratch_dir("simulate_paths");
  const std::string out = (base / "m.csv").string();
  // A FIFO stands for devices (never /dev/null itself: a broken build running as root would
  // rename its CSV over the machine's /dev/null).
  const fs::path fifo = fs::path(scratch_dir("simulate_paths_fifo")) / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const std::vector<std::vector<std::string>> refused{
      {"--out", out, "--events", out},
      {"--out", out, "--events", (base / "." / "m.csv").string()},   // the same file, spelt otherwise
      {"--out", out, "--events", (base / "missing" / "e.csv").string()},
      {"--out", (base / "missing" / "m.csv").string()},
      {"--out", ""},
      {"--out", base.string()},
      {"--out", fifo.string()},
      {"--out", out, "--events", ""}};
  for (auto args : refused) {
    INFO(args[1] << " " << (args.size() > 2 ? args[3] : ""));
    args.insert(args.begin(), {"simulate", "--case", "mission"});
    const CmdResult r = run_marsadcs(args, base / "log");
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);           // no switch lines: nothing was simulated
    CHECK_FALSE(has(r.err, "switch"));
    CHECK(entries_in(base) == std::vector<std::string>{"log"});
  }
  // The events file beside --out can fail only after the check, e.g. when it is a folder.
  fs::create_directories(base / "m_events.csv");
  const CmdResult r = run_marsadcs({"simulate", "--case", "mission", "--out", out}, base / "log");
  CHECK(r.exit_code == 2);
  CHECK_FALSE(fs::exists(out));
}

// ---------------------------------------------------------------------------------------------
// Silent success: ffmpeg, missing ffmpeg, disk full

TEST_CASE("mp4_problem finds an MP4 that is cut short or has no index", "[io]") {
  const fs::path base = scratch_dir("mp4_check");
  const fs::path f = base / "v.mp4";
  const std::string good = box("ftyp", 16) + box("moov", 100) + box("mdat", 1000);
  write_text(f, good);
  CHECK(mp4_problem(f.string()).empty());
  write_text(f, good.substr(0, good.size() - 1));  // one byte short: mdat runs past the end
  CHECK(has(mp4_problem(f.string()), "cut short"));
  write_text(f, box("ftyp", 16) + box("mdat", 1000));  // ffmpeg died before the trailer
  CHECK(has(mp4_problem(f.string()), "moov"));
  write_text(f, box("ftyp", 16) + box("moov", 100) + box("mdat", 1000).substr(0, 5));
  CHECK(has(mp4_problem(f.string()), "cut short"));
  write_text(f, "");
  CHECK(has(mp4_problem(f.string()), "empty"));
  write_text(f, box("moov", 100));
  CHECK(has(mp4_problem(f.string()), "ftyp"));
}

TEST_CASE("render --video fails when ffmpeg exits 0 without a complete video", "[cli][gl]") {
  const fs::path base = scratch_dir("ffmpeg_silent");
  const fs::path csv = short_trajectory(base);
  const std::vector<std::pair<std::string, std::string>> fakes{
      // ffmpeg 5.1 on a full disk: a message, exit 0, a file without its index.
      {"printf 'xxxx' > \"$last\"\necho \"[out#0/mp4] Error writing trailer of $last: No space left on device\" >&2\nexit 0\n",
       "No space left on device"},
      // No message at all, an MP4 cut short.
      {"printf '\\000\\000\\000\\030ftypisom\\000\\000\\000\\000\\000\\000\\000\\000\\000\\000\\100\\000mdat' > \"$last\"\nexit 0\n",
       "cut short"}};
  for (const auto& [body, why] : fakes) {
    INFO(why);
    const std::string path = fake_ffmpeg(base / "fake", body);
    const CmdResult r = run_marsadcs_with(
        path, "render --trajectory " + shell_quote(csv.string()) + " --out " + shell_quote((base / "frames").string()) +
                  " --video " + shell_quote((base / "v.mp4").string()) + " --size 160x90 --every 30 --procedural-mars --quiet",
        base.string());
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(error_lines(r.err) == 1);
    CHECK(has(r.err, why));
    CHECK_FALSE(has(r.err, ".tmp"));  // names the video, not its temporary file
    // Nothing left: no video, no temporary video, no frames folder or its temporary.
    CHECK(named_like(base, "v.mp4").empty());
    CHECK(named_like(base, "frames").empty());
  }
}

TEST_CASE("a video the real ffmpeg writes passes the completeness check", "[cli][gl]") {
  // scripts/setup.sh installs ffmpeg: without it this is a failure, not a skip.
  REQUIRE(ffmpeg_available());
  const fs::path base = scratch_dir("ffmpeg_real");
  const fs::path csv = short_trajectory(base);
  const CmdResult r = run_marsadcs({"render", "--trajectory", csv.string(), "--out", (base / "frames").string(),
                                    "--video", (base / "v.mp4").string(), "--size", "160x90", "--every", "30",
                                    "--procedural-mars", "--quiet"},
                                   base / "log");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(mp4_problem((base / "v.mp4").string()).empty());
  // The same file cut short fails: the check is not vacuous on real output.
  const std::string bytes = slurp((base / "v.mp4").string());
  write_text(base / "cut.mp4", bytes.substr(0, bytes.size() / 2));
  CHECK_FALSE(mp4_problem((base / "cut.mp4").string()).empty());
}

TEST_CASE("run without ffmpeg stops before any work unless --no-video asks for a report without videos",
          "[cli][gl]") {
  const fs::path base = scratch_dir("run_no_ffmpeg");
  const fs::path scen = short_scenario(base);
  const std::string out = (base / "out").string();
  // /bin/sh and the program by absolute path need nothing from PATH.
  const std::string no_ffmpeg = "PATH=/nonexistent";
  CmdResult r = short_run(no_ffmpeg, "", scen, out, base);
  check_failed_run(r, base, "ffmpeg not found");
  CHECK(count_lines(r.err) == 1);
  CHECK(has(r.err, "--no-video"));
  // A stale temporary folder of a process that no longer exists is removed by the next run,
  // one of a live process (this test) is not.
  const std::string stale = fs::path(temp_left_by_dead_process(out)).filename().string();
  const std::string live = fs::path(make_temp_dir_beside(out)).filename().string();
  write_text(base / live / "x", "in use");
  r = short_run(no_ffmpeg, "--no-video --no-frames", scen, out, base);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(has(r.err, "removed " + (base / stale).string()));
  CHECK(has(r.err, "no longer exists"));
  CHECK_FALSE(fs::exists(base / stale));
  CHECK(fs::exists(base / live / "x"));
  CHECK(named_like(base, "out.tmp") == std::vector<std::string>{live});
  CHECK_FALSE(fs::exists(fs::path(out) / "sun" / "sun.mp4"));
  CHECK(has(slurp(out + "/index.html"), "No video"));
  // What run wrote is provably a run: the next run replaces it.
  r = short_run(no_ffmpeg, "--no-video --no-frames", scen, out, base);
  INFO(r.err);
  CHECK(r.exit_code == 0);
}

TEST_CASE("a failed render inside run is one error line naming the cause and the output folder", "[cli][gl]") {
  const fs::path base = scratch_dir("run_ffmpeg_fails");
  const fs::path scen = short_scenario(base);
  const std::string path = fake_ffmpeg(
      base / "fake", "printf 'xxxx' > \"$last\"\necho \"Error writing trailer of $last: No space left on device\" >&2\n");
  check_failed_run(short_run(path, "--no-frames", scen, base / "out", base), base, "No space left on device");
}

TEST_CASE("write_atomically: a failed write is a runtime failure and leaves no file", "[io]") {
  const fs::path base = scratch_dir("write_fails");
  const std::string path = (base / "big.csv").string();
  // The file size limit fails writes past 4 KiB with EFBIG, like a full disk (root included).
  ::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 4096;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
  bool runtime = false, input = false;
  std::string what;
  try {
    write_atomically(path, [](std::ostream& o) { o << std::string(1 << 20, 'x'); });
  } catch (const InputError& e) {
    input = true;
  } catch (const std::runtime_error& e) {
    runtime = true;
    what = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  CHECK(runtime);
  CHECK_FALSE(input);
  CHECK(has(what, "write failed"));
  CHECK(entries_in(base).empty());
  // Two files as one: the second failing leaves the first as it was.
  write_text(base / "a.csv", "old");
  CHECK_THROWS(write_all_atomically({{(base / "a.csv").string(), [](std::ostream& o) { o << "new"; }},
                                     {(base / "b.csv").string(), [](std::ostream&) { throw std::runtime_error("x"); }}}));
  CHECK(slurp((base / "a.csv").string()) == "old");
  CHECK(entries_in(base) == std::vector<std::string>{"a.csv"});
}

TEST_CASE("a full disk is exit 1 with one line, for simulate and run", "[cli]") {
  const fs::path base = scratch_dir("disk_full");
  // ulimit -f (512-byte blocks in dash) makes every write past 20 KiB fail with EFBIG; SIGXFSZ
  // ignored so the write returns the error as on a full disk.
  const std::string full = "trap '' XFSZ; ulimit -f 40;";
  CmdResult r = run_marsadcs_with(full, "simulate --case mission --out " + shell_quote((base / "m.csv").string()),
                                  base.string());
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(error_lines(r.err) == 1);
  CHECK(has(r.err, "write failed"));
  CHECK(named_like(base, "m").empty());
  // stdout on a full device.
  r = run_marsadcs_with("", "simulate --case sun 2>" + shell_quote((base / "err").string()) + " >/dev/full; echo $? >" +
                                shell_quote((base / "rc").string()) + "; true",
                        base.string());
  CHECK(slurp((base / "rc").string()) == "1\n");
  CHECK(count_lines(slurp((base / "err").string())) == 1);
  CHECK(has(slurp((base / "err").string()), "stdout"));
  fs::remove(base / "err");
  fs::remove(base / "rc");
  // run: the trajectory CSVs do not fit; one line, naming the output folder, nothing left.
  r = run_marsadcs_with(full, "run --no-video --out " + shell_quote((base / "out").string()) + " --size 160x90",
                        base.string());
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(error_lines(r.err) == 1);
  CHECK(has(r.err, "write failed"));
  CHECK_FALSE(has(r.err, ".tmp"));
  CHECK(entries_in(base).empty());
}

TEST_CASE("the stale-temporary sweep removes only marsadcs' own temporaries, whatever else is named like one",
          "[io]") {
  const fs::path base = scratch_dir("sweep_only_own");
  const std::string out = (base / "camp").string();
  // marsadcs' own, left by a process that died: removed.
  const std::string own = temp_left_by_dead_process(out);
  // A user's files and folders that merely look like temporaries of a dead process ("PID" 2024,
  // 19990101 and 1 are not running): a dated backup, a plain file, a folder without the marker,
  // a folder whose marker names another process or another target, a link to a marked folder.
  write_text(base / "camp.tmp-2024-01-15" / "notes.txt", "backup");
  write_text(base / "camp.tmp-19990101-2.tex", "thesis");
  const std::string dead = std::to_string(dead_pid());
  write_text(base / ("camp.tmp-" + dead + "-0") / "data.csv", "mine");
  const std::string marker = slurp((fs::path(own) / ".marsadcs-temporary").string());
  REQUIRE(has(marker, "marsadcs process"));
  // The PID in a temporary's name NAME.tmp-PID-N.
  auto pid_of = [](const std::string& path) {
    const std::string name = fs::path(path).filename().string();
    const std::size_t at = name.find(".tmp-") + 5;
    return name.substr(at, name.find('-', at) - at);
  };
  const std::string forged = "camp.tmp-" + dead + "-1";  // the dead child's marker, under another PID
  write_text(base / forged / ".marsadcs-temporary", marker);
  const std::string other_target = fs::path(temp_left_by_dead_process((base / "campaign").string())).filename().string();
  const std::string renamed = "camp.tmp-" + pid_of(other_target) + "-9";
  fs::rename(base / other_target, base / renamed);  // its marker names "campaign", not "camp"
  fs::create_directories(base / "elsewhere");
  const std::string marked_elsewhere = temp_left_by_dead_process((base / "elsewhere" / "camp").string());
  const std::string link = "camp.tmp-" + pid_of(marked_elsewhere) + "-8";  // marker right, but a link
  fs::create_directory_symlink(marked_elsewhere, base / link);

  const std::vector<std::string> removed = remove_stale_temp_dirs(out);
  CHECK(removed == std::vector<std::string>{own});
  CHECK_FALSE(fs::exists(own));
  CHECK(slurp((base / "camp.tmp-2024-01-15" / "notes.txt").string()) == "backup");
  CHECK(slurp((base / "camp.tmp-19990101-2.tex").string()) == "thesis");
  CHECK(slurp((base / ("camp.tmp-" + dead + "-0") / "data.csv").string()) == "mine");
  CHECK(fs::exists(base / forged / ".marsadcs-temporary"));
  CHECK(fs::exists(base / renamed / ".marsadcs-temporary"));
  CHECK(fs::is_symlink(base / link));
  CHECK(fs::exists(fs::path(marked_elsewhere) / "partial.csv"));
  // A finished output keeps no marker: it is no temporary any more.
  const std::string tmp = make_temp_dir_beside(out);
  write_text(fs::path(tmp) / RunLayout::provenance(), "command = \"marsadcs run\"\n");
  replace_dir(tmp, out);
  CHECK_FALSE(fs::exists(fs::path(out) / ".marsadcs-temporary"));
}
