#include "report/timeline.hpp"

#include <algorithm>

#include "process/files.hpp"
#include "io/trajectory_csv.hpp"
#include "report/html.hpp"

namespace marsadcs {

namespace {

std::size_t mode_index(Mode m) {
  const auto& table = mode_table();
  for (std::size_t i = 0; i < table.size(); ++i)
    if (table[i].mode == m) return i;
  return 0;
}

void vec(std::string& o, const Vec3& v) {
  for (int i = 0; i < 3; ++i) o += "," + format_double(v[i]);
}

// Everything but the rows: modes, switches, video or frames, key frames, plot geometry.
std::string frame_fields(const ReportModel& m, Case c, const CaseAnalysis& k) {
  std::string o = "\"case\":" + json_string(case_name(c)) + ",\"title\":" + json_string(case_title(c)) + ",\"modes\":[";
  for (std::size_t i = 0; i < mode_table().size(); ++i)
    o += std::string(i ? "," : "") + "[" + json_string(mode_table()[i].name) + "," + json_string(mode_table()[i].short_label) + "]";
  o += "],\"switches\":[";
  if (c.mission)
    for (std::size_t i = 0; i < m.analysis.events.size(); ++i) {
      const SwitchEvent& e = m.analysis.events[i];
      o += std::string(i ? "," : "") + "{\"t_located\":" + format_double(e.t_located) + ",\"t_step\":" +
           format_double(e.t_step) + ",\"from\":" + std::to_string(mode_index(e.from)) +
           ",\"to\":" + std::to_string(mode_index(e.to)) + "}";
    }
  o += "]";
  const auto info = m.render.find(c);
  const double every = info == m.render.end() ? 0.0 : info->second.every;
  const int frames = info == m.render.end() ? 0 : info->second.frames;
  o += ",\"video\":";
  if (m.has(RunLayout::video(c)) && every > 0 && frames > 0)
    o += "{\"src\":" + json_string(RunLayout::video(c)) + ",\"every\":" + format_double(every) + ",\"frames\":" +
         std::to_string(frames) + "}";
  else
    o += "null";
  // PNG frames frame_00000.png ... at t0 + k every, used when there is no video.
  o += ",\"frames\":";
  const std::string first = RunLayout::frames_dir(c) + "/frame_00000.png";
  if (m.has(first) && every > 0 && frames > 0)
    o += "{\"dir\":" + json_string(RunLayout::frames_dir(c)) + ",\"every\":" + format_double(every) + ",\"count\":" +
         std::to_string(frames) + "}";
  else
    o += "null";
  o += ",\"key_frames\":[";
  bool any = false;
  for (const KeyFrame& f : k.key_frames) {
    const std::string rel = RunLayout::stills_dir(c) + "/" + f.file;
    if (!m.has(rel)) continue;
    o += std::string(any ? "," : "") + "{\"src\":" + json_string(rel) + ",\"t\":" + format_double(f.t) + "}";
    any = true;
  }
  o += "],\"plots\":{";
  any = false;
  const std::string prefix = RunLayout::plots_dir(c) + "/";
  for (const auto& [png, json] : m.plot_geometry)
    if (png.starts_with(prefix)) {
      o += std::string(any ? "," : "") + json_string(png) + ":" + json;
      any = true;
    }
  return o + "}";
}

}  // namespace

std::string timeline_script_path(Case c) { return RunLayout::case_dir(c) + "/" + case_name(c) + "_timeline.js"; }

std::string timeline_script(const ReportModel& m, Case c, std::size_t budget) {
  const auto it = m.analysis.cases.find(c);
  if (it == m.analysis.cases.end() || it->second.samples.empty())
    throw InputError(std::string("no trajectory for the ") + case_name(c) + " case: no timeline");
  const CaseAnalysis& k = it->second;
  const std::vector<Sample>& s = k.samples;
  // With an estimator the rows go on with knowledge_deg and star_tracker (0/1), at the index
  // "knowledge_col" names; with wheels (one row per sample) with their speeds Omega_1..n [rpm], at
  // "wheels_col"; both as in the CSV.
  const bool estimated = k.estimates.size() == s.size() && !s.empty();
  const int wheels = k.wheels.size() == s.size() && !s.empty() ? int(k.wheels.front().Omega.size()) : 0;
  constexpr int kKnowledgeCol = 14;
  const int wheels_col = kKnowledgeCol + (estimated ? 2 : 0);
  const std::string head = "// The time control's data of the " + case_name(c) +
                           " case (marsadcs report): rows t, mode (index into modes), sigma_BR_1..3, "
                           "omega_BN_B_1..3, omega_BR_B_1..3, u_B_1..3" +
                           (estimated ? ", knowledge_deg, star_tracker" : "") +
                           std::string(wheels ? ", Omega_1..n [rpm] (n = wheels)" : "") +
                           ", every stride-th CSV sample.\n"
                           "window.marsadcsTimeline = window.marsadcsTimeline || {};\n"
                           "window.marsadcsTimeline[" + json_string(case_name(c)) + "] = {" + frame_fields(m, c, k) +
                           (estimated ? ",\"knowledge_col\":" + std::to_string(kKnowledgeCol) : "") +
                           (wheels ? ",\"wheels\":" + std::to_string(wheels) + ",\"wheels_col\":" + std::to_string(wheels_col) : "");
  // One row's text; the rows at stride k, estimated from the full set, then confirmed.
  auto row = [&](std::size_t i) {
    const Sample& x = s[i];
    std::string o = "[" + format_double(x.t) + "," + std::to_string(mode_index(x.mode));
    vec(o, x.sigma_BR);
    vec(o, x.omega_BN_B);
    vec(o, x.omega_BR_B);
    vec(o, x.u_B);
    if (estimated) {
      o += ',';
      o += format_double(k.estimates[i].knowledge_B.norm() / kDeg);
      o += k.estimates[i].star_tracker ? ",1" : ",0";
    }
    for (int w = 0; w < wheels; ++w) o += "," + format_double(k.wheels[i].Omega[w] / kRadPerSecPerRpm);
    return o + "]";
  };
  auto script = [&](std::size_t stride) {
    std::string o = head + ",\"stride\":" + std::to_string(stride) + ",\"rows\":[";
    for (std::size_t i = 0; i < s.size(); i += stride) o += (i ? "," : "") + row(i);
    return o + "]};\n";
  };
  const std::string one = script(s.size());  // the frame and a single row
  if (one.size() > budget)
    throw InputError(case_name(c) + " timeline: " + std::to_string(one.size()) + " bytes without the rows, over the " +
                     std::to_string(budget) + "-byte budget");
  for (std::size_t stride = 1;; ++stride) {
    std::string text = script(stride);
    if (text.size() <= budget) return text;
    // Jump close to the stride that fits (rows are of similar length), then step.
    const double ratio = double(text.size() - one.size()) / double(budget - one.size());
    stride = std::max(stride, std::size_t(double(stride) * ratio) - 1);
  }
}

}  // namespace marsadcs
