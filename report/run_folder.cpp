#include "run_folder.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>
#include <unistd.h>

#include "io/files.hpp"
#include "report/metrics.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

std::vector<KeyFrame> key_frames(Case c, const std::vector<Sample>& samples,
                                 const std::vector<SwitchEvent>& events) {
  if (samples.empty()) return {};
  // The slew shown: the initial acquisition, or the mission's first switch.
  // The mission's window ends before the second switch's step (as in the report's slew table):
  // that step already has the next slew's large error.
  double t0 = samples.front().t;
  double t1 = samples.back().t;
  CaseMetrics m;
  const std::vector<SlewMetrics> slews =
      c.mission ? slew_metrics(samples, events) : std::vector<SlewMetrics>{};
  if (!slews.empty()) {
    t0 = slews[0].event.t_step;
    t1 = slews[0].metrics.t_end;
    m = slews[0].metrics;
  } else {
    m = window_metrics(samples, t0, t1);
  }
  const double settled = t0 + m.settling_time.value_or(t1 - t0);
  const double mid = 0.5 * (t0 + settled);
  const bool first = !c.mission || events.empty();
  return {{"start.png", "Start", samples.front().t},
          {"mid_slew.png", first ? "Mid-slew" : "Mid-slew after the first switch", mid},
          {"settled.png", first ? "Settled (95 %)" : "Settled after the first switch", settled}};
}

namespace {

toml::table parse_toml_file(const std::string& path, const char* what) {
  const std::string text = read_file(path, what);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(os.str());
  }
}

void write_toml(const std::string& path, const toml::table& t) {
  write_atomically(path, [&](std::ostream& o) { o << t << "\n"; });
}

}  // namespace

void write_provenance(const std::string& path, const Provenance& p) {
  toml::array stages;
  for (const StageTime& s : p.stages) stages.push_back(toml::table{{"name", s.name}, {"seconds", s.seconds}});
  write_toml(path, toml::table{{"version", p.version},
                               {"git_commit", p.git_commit},
                               {"scenario_source", p.scenario_source},
                               {"scenario_sha256", p.scenario_sha256},
                               {"date_utc", p.date_utc},
                               {"command", p.command},
                               {"run_seconds", p.run_seconds},
                               {"cpu_cores", p.cpu_cores},
                               {"stages", stages}});
}

Provenance read_provenance(const std::string& path) {
  const toml::table t = parse_toml_file(path, "provenance");
  Provenance p;
  p.version = t["version"].value_or(std::string());
  p.git_commit = t["git_commit"].value_or(std::string());
  p.scenario_source = t["scenario_source"].value_or(std::string());
  p.scenario_sha256 = t["scenario_sha256"].value_or(std::string());
  p.date_utc = t["date_utc"].value_or(std::string());
  p.command = t["command"].value_or(std::string());
  p.run_seconds = t["run_seconds"].value_or(0.0);
  p.cpu_cores = static_cast<int>(t["cpu_cores"].value_or(std::int64_t{0}));
  if (const toml::array* a = t["stages"].as_array())
    for (const toml::node& n : *a)
      if (const toml::table* s = n.as_table())
        p.stages.push_back({(*s)["name"].value_or(std::string()), (*s)["seconds"].value_or(0.0)});
  return p;
}

void write_render_info(const std::string& path, const RenderInfo& r) {
  write_toml(path, toml::table{{"frames", r.frames},
                               {"seconds", r.seconds},
                               {"renderer", r.renderer},
                               {"video_written", r.video_written},
                               {"every", r.every},
                               {"width", r.width},
                               {"height", r.height},
                               {"mars_map", r.mars_map}});
}

std::optional<RenderInfo> read_render_info(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  const toml::table t = parse_toml_file(path, "render info");
  RenderInfo r;
  r.frames = static_cast<int>(t["frames"].value_or(std::int64_t{0}));
  r.seconds = t["seconds"].value_or(0.0);
  r.renderer = t["renderer"].value_or(std::string());
  r.video_written = t["video_written"].value_or(false);
  r.every = t["every"].value_or(0.0);
  r.width = static_cast<int>(t["width"].value_or(std::int64_t{0}));
  r.height = static_cast<int>(t["height"].value_or(std::int64_t{0}));
  r.mars_map = t["mars_map"].value_or(std::string());
  return r;
}

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  write_atomically(path, [&](std::ostream& o) {
    for (const auto& l : lines) o << l << "\n";
  });
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

std::string utc_now_iso() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::string make_temp_dir_beside(const std::string& target) {
  static std::atomic<int> counter{0};
  fs::path t = fs::path(target);
  if (t.filename().empty()) t = t.parent_path();  // "out/" -> "out"
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string tmp = t.string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                            std::to_string(counter++);
    std::error_code ec;
    if (fs::create_directory(tmp, ec)) return tmp;
    if (ec && ec != std::errc::file_exists)
      throw InputError(tmp + ": cannot create the temporary output folder (" + ec.message() +
                       "); check that the parent folder exists and is writable");
  }
  throw InputError(target + ": cannot find a free temporary folder name beside it");
}

bool replaceable_run_dir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  if (fs::exists(fs::path(dir) / RunLayout::provenance(), ec)) return true;
  return fs::is_empty(dir, ec) && !ec;
}

void replace_dir(const std::string& tmp, const std::string& target) {
  std::error_code ec;
  const bool exists = fs::exists(target, ec);
  if (exists && !replaceable_run_dir(target))
    throw InputError(target + ": exists and is not a marsadcs run folder (no " +
                     RunLayout::provenance() + "); choose another --out or remove it");
  if (!exists) {
    fs::rename(tmp, target, ec);
    if (ec) throw InputError(target + ": cannot move the finished run into place: " + ec.message());
    return;
  }
  // Swap the two folders in one step, then delete the old run now sitting at tmp.
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    // File systems without RENAME_EXCHANGE: move the old run aside first.
    const std::string old = tmp + ".old";
    fs::rename(target, old, ec);
    if (ec) throw InputError(target + ": cannot move the previous run aside: " + ec.message());
    fs::rename(tmp, target, ec);
    if (ec) {
      fs::rename(old, target);
      throw InputError(target + ": cannot move the finished run into place: " + ec.message());
    }
    fs::remove_all(old, ec);
    return;
  }
  fs::remove_all(tmp, ec);
}

}  // namespace marsadcs
