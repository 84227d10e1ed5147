// Bounds and consistency (issue 17): plots of extreme series and late time axes, the frame-count
// cap, readers that refuse non-regular and oversized files, switch events checked against the
// trajectory, render's orbit check, and the integrator's accuracy guard.
#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "tests/cli_run.hpp"
#include "engine/mrp.hpp"
#include "engine/simulate.hpp"
#include "process/files.hpp"
#include "io/trajectory_csv.hpp"
#include "render/frames/frames.hpp"
#include "render/plots/plot_scene.hpp"
#include "render/plots/plots.hpp"
#include "render/gl/png_io.hpp"

namespace fs = std::filesystem;
using namespace marsadcs;
using namespace marsadcs::test;

namespace {

// n + 1 samples at t0 + k dt (k = 0..n) of the paper's orbits, every other column `value`.
std::vector<Sample> samples_at(double t0, double dt, int n, double value = 0.0, Mode mode = Mode::sun) {
  const Scenario s = paper_scenario();
  const Orbit lmo(s.lmo, s.mu), gmo(s.gmo, s.mu);
  std::vector<Sample> out;
  for (int k = 0; k <= n; ++k) {
    Sample x{};
    x.t = t0 + k * dt;
    x.mode = mode;
    x.sigma_BN = x.omega_BN_B = x.sigma_BR = x.omega_BR_B = x.u_B = Vec3::Constant(value);
    x.r_LMO_N = lmo.r_N(x.t);
    x.r_GMO_N = gmo.r_N(x.t);
    out.push_back(x);
  }
  return out;
}

void write_csv(const fs::path& p, const std::vector<Sample>& samples) {
  std::ofstream out(p);
  write_trajectory_csv(out, samples);
}

// A refusal as the README promises: exit code, one line on stderr naming the problem, no output.
void check_refused(const marsadcs::test::CliResult& r, int exit_code, const std::string& fragment,
                   const fs::path& output) {
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == exit_code);
  CHECK(r.err.find(fragment) != std::string::npos);
  CHECK(count_lines(r.err) == 1);
  CHECK(!fs::exists(output));
}

}  // namespace

// ---- Plots: extreme series finish, late time axes stay readable ----

TEST_CASE("plot finishes on constant series of extreme magnitude", "[cli][plot]") {
  // The old axis code looped forever on a constant 3 x denorm_min and labelled 1e-310 "inf".
  const fs::path dir = fresh_dir("bounds_plot_extreme");
  for (double v : {1e-310, -3 * std::numeric_limits<double>::denorm_min(), 1e300,
                   -std::numeric_limits<double>::max()}) {
    INFO("value " << v);
    write_csv(dir / "x.csv", samples_at(0.0, 1.0, 20, v));
    const auto r = run_marsadcs({"plot", "--trajectory", (dir / "x.csv").string(), "--out",
                                 (dir / "plots").string(), "--size", "320x200"},
                                dir / "log");
    INFO("stderr: " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(fs::exists(dir / "plots" / "summary.png"));
    fs::remove_all(dir / "plots");
  }
}

TEST_CASE("a late time axis (t = 1e9 s) reads t - t0 with distinct, non-overlapping labels", "[plot]") {
  // 1e9 .. 1e9 + 600 s: absolute labels would need 10 significant digits (the old axis printed
  // 1.0000000, 1.0000001, ... with no x10^9, wider than their spacing).
  for (double t0 : {1e9, 1e12, -5e9}) {
    INFO("t0 = " << t0);
    const auto figs = case_figures(samples_at(t0, 1.0, 600), {}, PlotOptions{});
    const Figure& f = figs.front().figure;
    CHECK(f.panels.front().x.label.find("t_{0} = ") != std::string::npos);
    const PlotScene scene = build_scene(f);
    const PanelGeometry& geo = scene.panels.front();
    // Relative time 0 .. 600 s is the axis range.
    CHECK(geo.x.range.lo == 0.0);
    CHECK(geo.x.range.hi == 600.0);
    // The x tick labels: the text runs in the row just under the plot area.
    std::vector<const SceneText*> labels;
    for (const auto& item : scene.items)
      if (const auto* t = std::get_if<SceneText>(&item))
        if (t->pos.y > geo.plot.y1 && t->pos.y < geo.plot.y1 + 30) labels.push_back(t);
    REQUIRE(labels.size() >= 3);
    std::sort(labels.begin(), labels.end(), [](auto* a, auto* b) { return a->pos.x < b->pos.x; });
    std::set<std::string> distinct;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      distinct.insert(labels[i]->text);
      // The next label starts right of this one's end (widths by the same estimate the layout uses).
      if (i + 1 < labels.size())
        CHECK(labels[i]->pos.x + approx_text_width(labels[i]->text, labels[i]->px) < labels[i + 1]->pos.x);
    }
    CHECK(distinct.size() == labels.size());
    CHECK(labels.front()->text == "0");
  }
  // A run starting at t = 0 (every run simulate makes) keeps the absolute axis.
  const auto figs = case_figures(samples_at(0.0, 1.0, 600), {}, PlotOptions{});
  CHECK(figs.front().figure.panels.front().x.label == "t [s]");
}

// ---- Frames: no duplicated end frame, a frame-count cap checked before allocating ----

TEST_CASE("frame times at a large offset add no frame past the end", "[engine]") {
  // 601 samples at 1e9 + k s. Every 1 s: exactly the 601 samples once each. The old slack
  // (1e-9 of |t1| = 1 s) let t1 + 0.5 s in, a duplicate of the last sample, for --every 0.5.
  const auto samples = samples_at(1e9, 1.0, 600);
  std::vector<std::size_t> all(601);
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  CHECK(frame_sample_indices(samples, 1.0) == all);
  const auto half = frame_sample_indices(samples, 0.5);
  REQUIRE(half.size() == 1201);  // 600 / 0.5 + 1
  CHECK(half.back() == 600);
  CHECK(half[half.size() - 2] != 600);  // 1e9 + 599.5 s is nearest 599 or 600: ties go low
  const auto big = frame_sample_indices(samples, 250.0);
  CHECK(big == std::vector<std::size_t>{0, 250, 500});
}

TEST_CASE("more frames than kMaxFrames are refused with the count and the limit", "[engine][cli]") {
  const auto samples = samples_at(0.0, 1.0, 6500);
  // 6500 s / 1e-9 s: 6.5e12 + 1 frames, refused before any list is built (this returns at once).
  try {
    frame_sample_indices(samples, 1e-9);
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("6500000000001 frames") && Catch::Contains("at most 100000"));
  }
  // The limit itself passes: 6500 / 0.065 + 1 = 100001 > 100000, 6500 / 0.0650007 + 1 < 100001.
  CHECK_THROWS_AS(frame_sample_indices(samples, 0.065), InputError);
  CHECK(frame_sample_indices(samples, 0.06501).size() == 99985);
  for (double every : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    CHECK_THROWS_AS(frame_sample_indices(samples, every), InputError);

  const fs::path dir = fresh_dir("bounds_frames_cap");
  write_csv(dir / "x.csv", samples);
  const auto r = run_marsadcs({"render", "--trajectory", (dir / "x.csv").string(), "--out",
                               (dir / "frames").string(), "--every", "1e-9", "--size", "160x90"},
                              dir / "log");
  check_refused(r, 2, "at most 100000 frames", dir / "frames");
}

// ---- Readers: non-regular files refused before reading, sizes bounded ----

TEST_CASE("CSV and PNG readers refuse FIFOs, devices, folders and sockets without blocking", "[io]") {
  const fs::path dir = fresh_dir("bounds_nonregular");
  const fs::path fifo = dir / "fifo.csv";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // A listening Unix socket (bound, so the path exists as a socket).
  const fs::path sock = dir / "s.csv";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  REQUIRE(sock.string().size() < sizeof addr.sun_path);
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock.c_str());
  REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  const std::pair<std::string, const char*> cases[] = {{fifo.string(), "FIFO"},
                                                       {"/dev/zero", "character device"},
                                                       {dir.string(), "folder"},
                                                       {sock.string(), "socket"}};
  for (const auto& [path, kind] : cases) {
    INFO(path);
    CHECK_THROWS_WITH(read_trajectory_csv(path), Catch::Contains(path + ": is a") && Catch::Contains(kind));
    CHECK_THROWS_WITH(read_events_csv(path), Catch::Contains(kind));
    CHECK_THROWS_WITH(read_png(path), Catch::Contains(kind));
  }
  ::close(fd);
  // The CLI says it in one line, exit 2 (the old reader blocked forever on the FIFO).
  const auto r = run_marsadcs({"plot", "--trajectory", fifo.string(), "--out", (dir / "p").string()}, dir / "log");
  check_refused(r, 2, "FIFO", dir / "p");
}

TEST_CASE("oversized CSV and PNG files are refused by size before being read", "[io]") {
  const fs::path dir = fresh_dir("bounds_oversize");
  // Sparse files one byte over each bound: no disk space used, and the refusal comes from the
  // size alone (reading 3 GB of zeros would take seconds and the memory).
  auto sparse = [&](const std::string& name, std::uint64_t size) {
    const fs::path p = dir / name;
    std::ofstream(p).close();
    fs::resize_file(p, size);
    return p.string();
  };
  CHECK_THROWS_WITH(read_trajectory_csv(sparse("big.csv", kMaxTrajectoryCsvBytes + 1)),
                    Catch::Contains("more than the") && Catch::Contains("allowed"));
  CHECK_THROWS_WITH(read_events_csv(sparse("big_events.csv", kMaxEventsCsvBytes + 1)),
                    Catch::Contains("more than the"));
  CHECK_THROWS_WITH(read_png(sparse("big.png", kMaxPngBytes + 1)), Catch::Contains("more than the"));
  // A PNG header announcing 9000 x 9000 pixels: refused from the IHDR, before libpng allocates.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (std::uint32_t v : {9000u, 9000u})
    for (int s = 24; s >= 0; s -= 8) png += static_cast<char>((v >> s) & 0xff);
  png += std::string("\x08\x06\0\0\0\0\0\0\0", 9);
  write_text(dir / "huge.png", png);
  CHECK_THROWS_WITH(read_png((dir / "huge.png").string()), Catch::Contains("9000x9000 pixels, more than the 8192x8192"));
  // The bounds hold what the pipeline makes: kMaxSteps + 1 rows of the longest row.
  CHECK(kMaxTrajectoryCsvBytes >= (kMaxSteps + 1) * 580);
}

// ---- Switch events: checked on their own and against the trajectory ----

TEST_CASE("switch events that cannot come from the simulator are refused with FILE:LINE", "[io]") {
  const std::string h = "t_located_s,t_step_s,from,to\n";
  struct Bad {
    std::string rows, expect;
  } bad[] = {
      {"1917.4,1918,sun,sun\n", "e.csv:2: switches from 'sun' to itself"},
      {"1917.4,1917,sun,nadir\n", "e.csv:2: t_step_s 1917 is before t_located_s 1917.4"},
      {"3056.1,3057,nadir,gmo\n1917.4,1918,sun,nadir\n", "e.csv:3: switches must be in time order"},
      {"1917.4,1918,sun,nadir\n1917.4,1918,nadir,gmo\n", "e.csv:3: switches must be in time order"},
      {"1917.4,1918,sun,nadir\n3056.1,3057,sun,gmo\n", "e.csv:3: switches from 'sun', but the switch before it went to 'nadir'"},
  };
  for (const auto& b : bad) {
    INFO(b.rows);
    CHECK_THROWS_WITH(parse_events_csv(h + b.rows, "e.csv"), Catch::Contains(b.expect));
  }
  // Two switches in one step (the same t_step) are possible and accepted.
  CHECK(parse_events_csv(h + "10.2,11,sun,nadir\n10.7,11,nadir,gmo\n", "e.csv").size() == 2);
}

TEST_CASE("switch events must agree with the trajectory's span and mode column", "[io]") {
  // Trajectory 0..30 s: sun until 10 s, nadir from 11 s.
  std::vector<Sample> tr = samples_at(0.0, 1.0, 30);
  for (auto& s : tr) s.mode = s.t >= 11 ? Mode::nadir : Mode::sun;
  const std::string h = "t_located_s,t_step_s,from,to\n";
  CHECK(parse_events_csv(h + "10.4,11,sun,nadir\n", "e.csv", &tr).size() == 1);
  CHECK_THROWS_WITH(parse_events_csv(h + "10.4,11,sun,nadir\n40.5,41,nadir,sun\n", "e.csv", &tr),
                    Catch::Contains("e.csv:3: switch time 40.5 s lies outside the trajectory's 0 .. 30 s"));
  // Switching at 12 s: the trajectory's sample at 11 s is nadir, the events still say sun.
  CHECK_THROWS_WITH(parse_events_csv(h + "11.4,12,sun,nadir\n", "e.csv", &tr),
                    Catch::Contains("e.csv:2: the trajectory's mode at t = 11 s is 'nadir', but the switch events say 'sun'"));
  // No events for a trajectory whose mode changes.
  CHECK_THROWS_WITH(parse_events_csv(h, "e.csv", &tr), Catch::Contains("e.csv:1: the trajectory's mode at t = 11 s"));
  // Events of the wrong modes.
  CHECK_THROWS_WITH(parse_events_csv(h + "10.4,11,gmo,nadir\n", "e.csv", &tr),
                    Catch::Contains("e.csv:2: the trajectory's mode at t = 0 s is 'sun', but the switch events say 'gmo'"));

  // The CLI reads the events beside the trajectory and refuses them in one line, exit 2.
  const fs::path dir = fresh_dir("bounds_events_cli");
  write_csv(dir / "m.csv", tr);
  write_text(dir / "m_events.csv", h + "20.4,21,sun,nadir\n");
  const auto r = run_marsadcs({"plot", "--trajectory", (dir / "m.csv").string(), "--out",
                               (dir / "plots").string(), "--size", "320x200"},
                              dir / "log");
  check_refused(r, 2, "m_events.csv:2: the trajectory's mode at t = 11 s", dir / "plots");
}

TEST_CASE("render refuses a scenario whose orbits do not match the trajectory", "[cli]") {
  const fs::path dir = fresh_dir("bounds_render_orbits");
  // The paper's orbits in the CSV, an LMO 1 km higher in the scenario: at 3797 km the
  // positions differ by ~1 km, 250 times the 1e-6 x radius tolerance.
  write_csv(dir / "x.csv", samples_at(0.0, 10.0, 6));
  write_text(dir / "higher.toml", "[lmo]\naltitude = 401.0\n");
  const auto r = run_marsadcs({"render", "--trajectory", (dir / "x.csv").string(), "--scenario",
                               (dir / "higher.toml").string(), "--out", (dir / "frames").string(),
                               "--size", "160x90", "--procedural-mars", "--quiet"},
                              dir / "log");
  check_refused(r, 2, "r_LMO_N at t = 0 s is", dir / "frames");
  CHECK(r.err.find("higher.toml") != std::string::npos);
  // The matching (paper) scenario renders.
  const auto ok = run_marsadcs({"render", "--trajectory", (dir / "x.csv").string(), "--out",
                                (dir / "frames").string(), "--every", "30", "--size", "160x90",
                                "--procedural-mars", "--quiet"},
                               dir / "log");
  INFO("stderr: " << ok.err);
  CHECK(ok.exit_code == 0);
  std::size_t frames = 0;  // beside them the folder's marker file (.marsadcs-render)
  for (const auto& name : entries_in(dir / "frames")) frames += name.rfind("frame_", 0) == 0;
  CHECK(frames == 3);  // t = 0, 30, 60 s
}

// ---- The integrator's accuracy guard ----

TEST_CASE("the accuracy guard fires exactly when |omega| dt exceeds 0.5 rad", "[engine]") {
  // Torque-free spin about the principal axis b3 from sigma = 0: omega stays (0, 0, w) and the
  // attitude is a rotation w t about b3, sigma_BN = tan(w t / 4) b3 (shadow set past 180 deg).
  Scenario s = paper_scenario();
  s.sigma0_BN = Vec3::Zero();
  const double w = 0.2;  // [rad/s]
  s.omega0_BN_B = Vec3(0, 0, w);
  // Just inside the rule (w dt = 0.499 rad): runs, and follows the analytic attitude. RK4's
  // error at 0.5 rad per step, measured on this spin, is ~1.1e-5 rad per revolution; over the
  // ~2 revolutions of 60 s, 1e-4 rad bounds it with margin and still fails a wrong rotation.
  s.dt = 0.499 / w;
  validate(s);
  const Trajectory tr = simulate(s, Case::free(), 60.0);
  for (const Sample& x : tr.samples) {
    const Mat3 truth = mrp_to_dcm(std::tan(w * x.t / 4) * Vec3(0, 0, 1));
    const Mat3 err = mrp_to_dcm(x.sigma_BN) * truth.transpose();
    REQUIRE(std::acos(std::clamp((err.trace() - 1) / 2, -1.0, 1.0)) < 1e-4);
  }
  // Just outside (0.501 rad): refused up front, naming the key and the largest allowed dt.
  s.dt = 0.501 / w;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("simulation.dt: |omega0| dt = 0.501 rad") &&
                                     Catch::Contains("use dt <= 2.5 s"));
  // The run itself checks every step: unvalidated, it stops at t = 0 with the rule.
  CHECK_THROWS_WITH(simulate(s, Case::free(), 60.0),
                    Catch::Contains("integration step too coarse at t = 0 s: |omega_BN_B| dt = 0.501 rad"));
}

TEST_CASE("rates that grow during a run past the guard stop it with exit 1", "[cli]") {
  // From rest (omega0 = 0 passes the up-front check at any dt), dt = 100 s: the held PD torque
  // multiplies the rate by |1 - P dt / I| = 2.33 per step (P = 1/6 N m s, I_min = 5 kg m^2), so
  // |omega| dt passes 0.5 rad within a few steps, long before anything is non-finite.
  const fs::path dir = fresh_dir("bounds_guard_cli");
  write_text(dir / "rest.toml", "[spacecraft]\nomega0 = [0.0, 0.0, 0.0]\n");
  const auto r = run_marsadcs({"simulate", "--scenario", (dir / "rest.toml").string(), "--case",
                               "sun", "--dt", "100", "--out", (dir / "x.csv").string()},
                              dir / "log");
  check_refused(r, 1, "integration step too coarse", dir / "x.csv");
  CHECK(r.err.find("exceeds 0.5 rad per step") != std::string::npos);
  // The paper mission at its dt = 1 s meets at most ~3 deg/s: 0.05 rad per step, 10x inside.
  double max_rate = 0;
  for (const Sample& x : simulate(paper_scenario(), Case::full_mission()).samples)
    max_rate = std::max(max_rate, x.omega_BN_B.norm());
  CHECK(max_rate * 1.0 < kMaxRotationPerStep / 5);
}
