#pragma once
/// The run folder: what `marsadcs run` writes and `marsadcs report` reads back.
///   index.html, report.css, scenario.toml (the scenario as run), provenance.toml
///   CASE/CASE.csv                 trajectory (CASE in sun nadir gmo mission free)
///   mission/mission_events.csv    switch events
///   CASE/plots/*.png, CASE/plots/plots.txt (file names in display order)
///   CASE/stills/start.png, mid_slew.png, settled.png   key frames
///   CASE/frames/frame_NNNNN.png   animation frames, CASE/CASE.mp4 video
///   CASE/render.toml              frames, seconds, renderer, video written
/// Plus the safe replacement of a previous run folder by a finished temporary one.
#include <optional>
#include <string>
#include <vector>

#include "engine/simulate.hpp"
#include "render/frame_size.hpp"

namespace marsadcs {

/// Paths inside a run folder (dir has no trailing slash).
struct RunLayout {
  std::string dir;
  std::string path(const std::string& rel) const { return dir + "/" + rel; }
  static std::string case_dir(Case c) { return case_name(c); }
  static std::string csv(Case c) { return case_dir(c) + "/" + case_name(c) + ".csv"; }
  static std::string aem(Case c) { return case_dir(c) + "/" + case_name(c) + ".aem"; }
  static std::string oem(Case c) { return case_dir(c) + "/" + case_name(c) + ".oem"; }
  static std::string events() { return "mission/mission_events.csv"; }
  static std::string plots_dir(Case c) { return case_dir(c) + "/plots"; }
  static std::string plots_list(Case c) { return plots_dir(c) + "/plots.txt"; }
  static std::string stills_dir(Case c) { return case_dir(c) + "/stills"; }
  static std::string frames_dir(Case c) { return case_dir(c) + "/frames"; }
  static std::string video(Case c) { return case_dir(c) + "/" + case_name(c) + ".mp4"; }
  static std::string render_info(Case c) { return case_dir(c) + "/render.toml"; }
  static std::string scenario() { return "scenario.toml"; }
  static std::string provenance() { return "provenance.toml"; }
  static std::string css() { return "report.css"; }
  static std::string index() { return "index.html"; }
};

/// Paths inside a campaign folder (marsadcs mc), beside the run folder's RunLayout (its
/// scenario.toml, provenance.toml, report.css and index.html are named as a run's).
struct CampaignLayout {
  static std::string runs_csv() { return "runs.csv"; }
  static std::string summary_csv() { return "summary.csv"; }
  static std::string plots_dir() { return "plots"; }
  static std::string points_script() { return "campaign_points.js"; }
  /// "run_007": a worst run's folder name, zero-padded to the digits of the campaign's run count.
  static std::string worst_run(long run, long runs);
  /// "worst/run_007".
  static std::string worst_dir(long run, long runs) { return "worst/" + worst_run(run, runs); }
};

/// Where the time of one stage went.
struct StageTime {
  std::string name;
  double seconds = 0.0;  // wall time [s]
  bool operator==(const StageTime&) const = default;
};

/// Who made the run, from what, when.
struct Provenance {
  std::string version, git_commit;   // program version and commit
  std::string scenario_source;       // file given with --scenario, or "built-in (paper)"
  std::string scenario_sha256;       // of the source file bytes, or of scenario.toml when built-in
  std::string date_utc;              // ISO 8601, e.g. 2026-12-13T19:20:00Z
  std::string command;               // the command line
  double run_seconds = 0.0;          // wall time of the whole run [s]
  int cpu_cores = 0;
  std::vector<StageTime> stages;
  bool operator==(const Provenance&) const = default;
};
void write_provenance(const std::string& path, const Provenance& p);
Provenance read_provenance(const std::string& path);  // InputError when missing or malformed

/// What rendering a case produced (from RenderStats), stored as CASE/render.toml.
struct RenderInfo {
  int frames = 0;
  double seconds = 0.0;
  std::string renderer;  // GL_RENDERER / GL_VERSION
  bool video_written = false;
  double every = 0.0;     // simulated seconds per frame
  FrameSize size{0, 0};   // the frames' [px]
  std::string mars_map;   // "procedural" or the texture file used
  bool operator==(const RenderInfo&) const = default;
};
void write_render_info(const std::string& path, const RenderInfo& r);
std::optional<RenderInfo> read_render_info(const std::string& path);  // nullopt when absent
/// render.toml's text, and a RenderInfo from such text (InputError "SOURCE:LINE: ..." when it
/// is not TOML): the file's format, also for a render task handing its result to the pipeline.
std::string render_info_text(const RenderInfo& r);
RenderInfo render_info_from_text(const std::string& text, const std::string& source);

/// Plot file names in display order (plots.txt, one a line).
void write_lines(const std::string& path, const std::vector<std::string>& lines);
std::vector<std::string> read_lines(const std::string& path);  // empty when absent

/// Current UTC time as 2026-12-13T19:20:00Z.
std::string utc_now_iso();

/// A fresh temporary folder beside target (same file system): TARGET.tmp-PID-N, holding the
/// marker file .marsadcs-temporary (PID and target name), which replace_dir removes.
std::string make_temp_dir_beside(const std::string& target);

/// Removes the temporary folders TARGET.tmp-PID-N* beside target whose process PID no longer
/// exists (left by a run killed with SIGKILL), saying so on stderr; returns their paths. Only
/// marsadcs' own are touched: a folder (never a file or a link) owned by this user that holds the
/// marker make_temp_dir_beside wrote for that PID and target; one whose process still runs, and
/// anything else that merely has such a name (a user's dated backup), are never touched.
std::vector<std::string> remove_stale_temp_dirs(const std::string& target);

/// The commands that write a folder. Each recognises only its own earlier output.
enum class OutputKind { run, plot, render, imgdiff, mc, compare };

/// The one rule for every command that writes a folder: dir may be written when it does not
/// exist, is empty, or is provably an earlier output of the same kind. A run folder proves it
/// with its files: provenance.toml parses and its command is `marsadcs run ...`, and index.html
/// and scenario.toml are there. A plot, render, imgdiff, compare or mc (campaign) folder holds
/// the marker file `.marsadcs-KIND` that the command wrote into it.
bool replaceable_output_dir(const std::string& dir, OutputKind kind);

/// Which command wrote dir, by the same proof (a run's files, the others' marker), or none.
std::optional<OutputKind> output_kind_of(const std::string& dir);
std::string output_kind_name(OutputKind kind);  // "run", "plot", "render", "imgdiff", "mc", "compare"
std::string output_marker_name(OutputKind kind);  // ".marsadcs-plot", ... (run folders have none)

/// Applies that rule before any work, with the other refusals (InputError naming option, e.g.
/// "--out"): an empty path, a symbolic link, a file, the current folder or one that holds it, a
/// folder whose nearest existing parent is not writable, and a folder that is, lies inside or
/// holds one of inputs.
void check_output_folder(const std::string& dir, OutputKind kind, const std::vector<std::string>& inputs,
                         const std::string& option);

/// Moves the finished folder tmp to target: an atomic exchange when target exists (the old
/// output is then removed), else a rename. InputError when target exists and is not replaceable
/// by the rule above.
void replace_dir(const std::string& tmp, const std::string& target, OutputKind kind = OutputKind::run);

/// An output folder under construction: a temporary folder beside target (stale ones of dead
/// processes removed first, missing parents created), removed again unless commit() moves it
/// into place (with the kind's marker file).
class OutputFolder {
 public:
  OutputFolder(std::string target, OutputKind kind);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::string& path() const { return tmp_; }      // write here
  const std::string& target() const { return target_; }
  /// The path inside the temporary folder for a path inside target, or p itself when outside.
  std::string redirect(const std::string& p) const;
  void commit();

 private:
  std::string target_, tmp_;
  OutputKind kind_;
  bool committed_ = false;
};

}  // namespace marsadcs
