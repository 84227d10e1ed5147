// marsadcs bench-plot: time to write every plot of the mission case (target < 1 s).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sys/resource.h>

#include "app/command.hpp"
#include "app/own_stdout.hpp"
#include "render/plots/plot_draw.hpp"
#include "render/plots/plots.hpp"

namespace marsadcs::app::cmd_bench_plot {
namespace {

struct BenchPlotOptions {
  std::string out, size = default_plot_size();
  int repeats = 3;
};

// CPU time of the whole process (all threads, llvmpipe's and the PNG encoder's) [ms].
double cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

int run_bench_plot(const BenchPlotOptions& opt) {
  namespace fs = std::filesystem;
  using clock = std::chrono::steady_clock;
  auto ms_since = [](clock::time_point t) {
    return std::chrono::duration<double, std::milli>(clock::now() - t).count();
  };
  const FrameSize size = parse_size(opt.size);
  const Scenario s = paper_scenario();
  const Trajectory tr = simulate(s, Case::full_mission());
  const std::string dir = opt.out.empty() ? (fs::temp_directory_path() / "marsadcs-bench-plot").string() : opt.out;
  PlotOptions po;
  po.size = size;
  po.title_prefix = "Mission";
  std::fprintf(own_stdout(), "plot benchmark: mission case, %zu samples per series, %zu switch events, %dx%d\n",
              tr.samples.size(), tr.events.size(), size.width, size.height);
  // The machine is shared: wall times include waiting for a core; CPU time is the work done.
  double load[1] = {0};
  if (getloadavg(load, 1) == 1) std::fprintf(own_stdout(), "  load average before: %.2f\n", load[0]);

  // Whole write_plots (GL context, fonts, layout, drawing, read-back, PNG encoding).
  double best = 1e300;
  std::size_t files = 0;
  for (int r = 0; r < std::max(1, opt.repeats); ++r) {
    const auto t0 = clock::now();
    const double cpu0 = cpu_ms();
    files = write_plots(tr.samples, tr.events, dir, po).size();
    const double ms = ms_since(t0);
    best = std::min(best, ms);
    std::fprintf(own_stdout(), "  run %d: %zu PNGs in %.1f ms wall, %.1f ms CPU (all threads)\n", r + 1, files, ms,
                cpu_ms() - cpu0);
  }
  std::fprintf(own_stdout(), "  best of %d: %.1f ms for all %zu plots (target < 1000 ms) -> %s\n", opt.repeats, best, files, dir.c_str());

  // Where the time goes, with one renderer kept alive.
  auto t0 = clock::now();
  PlotRenderer renderer;
  const double setup_ms = ms_since(t0);
  const auto figs = case_figures(tr.samples, tr.events, po);
  double layout_ms = 0, draw_ms = 0;
  std::string per_figure;
  for (const auto& f : figs) {
    t0 = clock::now();
    const PlotScene scene = renderer.layout(f.figure);
    layout_ms += ms_since(t0);
    t0 = clock::now();
    renderer.draw(scene);
    const double ms = ms_since(t0);
    draw_ms += ms;
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.0f", f.file.c_str(), ms);
    per_figure += buf;
  }
  std::fprintf(own_stdout(), "  parts: GL context + font atlas %.1f ms, layout/decimation %.1f ms, draw + read-back %.1f ms "
              "(PNG encoding overlaps on a second thread)\n",
              setup_ms, layout_ms, draw_ms);
  std::fprintf(own_stdout(), "  draw + read-back per figure [ms]:%s\n", per_figure.c_str());
  std::fprintf(own_stdout(), "  renderer: %s\n", renderer.renderer().c_str());
  return 0;
}

void bind(CLI::App* sub, BenchPlotOptions& o) {
  sub->add_option("--out", o.out, "Folder for the PNGs (default: a temp folder)");
  add_size_option(sub, o.size, "WIDTHxHEIGHT of each plot [px]");
  add_defaulted(sub, "--repeats", o.repeats, "Repetitions");
}

const RegisterCommand reg{92, "bench-plot", "Print the time to write all plots of the mission case.", "", bind, run_bench_plot};

}  // namespace
}  // namespace marsadcs::app::cmd_bench_plot
