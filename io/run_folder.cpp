#include "run_folder.hpp"

#include "process/process_guard.hpp"

#include <atomic>
#include <cctype>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <toml++/toml.h>
#include <unistd.h>

#include "process/files.hpp"
#include "io/toml_fields.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

namespace {

toml::table parse_toml_file(const std::string& path, const char* what) { return parse_toml_or_refuse(read_file(path, what), path); }

std::string toml_file_text(const toml::table& t) {
  std::ostringstream o;
  o << t << "\n";
  return o.str();
}

void write_toml(const std::string& path, const toml::table& t) {
  const std::string text = toml_file_text(t);
  write_atomically(path, [&](std::ostream& o) { o << text; });
}

}  // namespace

namespace {

// The one field list of each file, walked by its writer and its reader (io/toml_fields.hpp).
using Pv = Provenance;
using Ri = RenderInfo;
const auto kStageFields = std::tuple{TomlField{"name", &StageTime::name}, TomlField{"seconds", &StageTime::seconds}};
const auto kProvenanceFields = std::tuple{
    TomlField{"version", &Pv::version}, TomlField{"git_commit", &Pv::git_commit},
    TomlField{"scenario_source", &Pv::scenario_source}, TomlField{"scenario_sha256", &Pv::scenario_sha256},
    TomlField{"date_utc", &Pv::date_utc}, TomlField{"command", &Pv::command}, TomlField{"run_seconds", &Pv::run_seconds},
    TomlField{"cpu_cores", &Pv::cpu_cores}, TomlField{"stages", &Pv::stages}};
const auto kRenderInfoFields = std::tuple{
    TomlField{"frames", &Ri::frames}, TomlField{"seconds", &Ri::seconds}, TomlField{"renderer", &Ri::renderer},
    TomlField{"video_written", &Ri::video_written}, TomlField{"every", &Ri::every}, TomlField{"mars_map", &Ri::mars_map},
    TomlField{"width", nested(&Ri::size, &FrameSize::width)}, TomlField{"height", nested(&Ri::size, &FrameSize::height)}};

}  // namespace

// Provenance's stages: an array of tables (the non-tables in it skipped). Beside StageTime in
// namespace marsadcs (not the anonymous one) for the field walk's argument-dependent lookup.
static toml::array to_toml_value(const std::vector<StageTime>& stages) {
  toml::array a;
  for (const StageTime& s : stages) a.push_back(fields_to_toml(s, kStageFields));
  return a;
}
static void from_toml_value(const toml::node& n, std::vector<StageTime>& stages) {
  if (const toml::array* a = n.as_array())
    for (const toml::node& e : *a)
      if (const toml::table* t = e.as_table()) fields_from_toml(*t, stages.emplace_back(), kStageFields);
}

void write_provenance(const std::string& path, const Provenance& p) { write_toml(path, fields_to_toml(p, kProvenanceFields)); }

Provenance read_provenance(const std::string& path) {
  Provenance p;
  fields_from_toml(parse_toml_file(path, "provenance"), p, kProvenanceFields);
  return p;
}

std::string render_info_text(const RenderInfo& r) { return toml_file_text(fields_to_toml(r, kRenderInfoFields)); }

RenderInfo render_info_from_text(const std::string& text, const std::string& source) {
  RenderInfo r;
  fields_from_toml(parse_toml_or_refuse(text, source), r, kRenderInfoFields);
  return r;
}

void write_render_info(const std::string& path, const RenderInfo& r) { write_toml(path, fields_to_toml(r, kRenderInfoFields)); }

std::optional<RenderInfo> read_render_info(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  return render_info_from_text(read_file(path, "render info"), path);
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

std::string CampaignLayout::worst_run(long run, long runs) {
  std::string digits = std::to_string(run), width = std::to_string(runs);
  if (digits.size() < width.size()) digits.insert(0, width.size() - digits.size(), '0');
  return "run_" + digits;
}

std::string utc_now_iso() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

namespace {

// The marker marsadcs writes into each temporary folder it makes: only a folder that holds it,
// with this process's PID and the target's name, is ever removed by the stale-temporary sweep.
const char* const kTempMarker = ".marsadcs-temporary";

std::string temp_marker_text(long pid, const std::string& target_name) {
  return "temporary output folder of marsadcs process " + std::to_string(pid) + " for " + target_name +
         "; removed once that process has ended\n";
}

}  // namespace

std::string make_temp_dir_beside(const std::string& target) {
  static std::atomic<int> counter{0};
  fs::path t = fs::path(target);
  if (t.filename().empty()) t = t.parent_path();  // "out/" -> "out"
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string tmp = t.string() + ".tmp-" + std::to_string(owner_pid()) + "-" +
                            std::to_string(counter++);
    // Made as the hidden .TMP, marked, then renamed to TMP: a folder named TMP always holds its
    // marker, so a process killed at any moment never leaves an unmarked TMP the sweep must keep.
    const std::string staged = (t.parent_path() / ("." + fs::path(tmp).filename().string())).string();
    std::error_code ec;
    if (!fs::create_directory(staged, ec)) {
      if (ec && ec != std::errc::file_exists)
        throw InputError(tmp + ": cannot create the temporary output folder (" + ec.message() +
                         "); check that the parent folder exists and is writable");
      continue;
    }
    std::ofstream marker(fs::path(staged) / kTempMarker, std::ios::binary);
    marker << temp_marker_text(owner_pid(), t.filename().string());
    marker.close();
    if (!marker) {
      fs::remove_all(staged, ec);
      throw InputError(tmp + ": cannot write into the temporary output folder; check the free space");
    }
    int moved = ::renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, tmp.c_str(), RENAME_NOREPLACE);
    if (moved != 0 && errno == EINVAL && !fs::exists(fs::symlink_status(tmp, ec)))  // no RENAME_NOREPLACE here
      moved = ::rename(staged.c_str(), tmp.c_str());
    if (moved != 0) {
      fs::remove_all(staged, ec);  // TMP exists (a stale one of a reused PID): the next name
      continue;
    }
    register_temporary(tmp);
    return tmp;
  }
  throw InputError(target + ": cannot find a free temporary folder name beside it");
}

namespace {

const char* kind_name(OutputKind kind) {
  switch (kind) {
    case OutputKind::run: return "run";
    case OutputKind::plot: return "plot";
    case OutputKind::render: return "render";
    case OutputKind::imgdiff: return "imgdiff";
    case OutputKind::mc: return "mc";
    case OutputKind::compare: return "compare";
  }
  return "";
}

std::string marker_name(OutputKind kind) { return std::string(".marsadcs-") + kind_name(kind); }

std::string marker_text(OutputKind kind) {
  return std::string("written by marsadcs ") + kind_name(kind) +
         "; the next `marsadcs " + kind_name(kind) + "` into this folder replaces it\n";
}

bool regular_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(p, ec));
}

bool provable_run(const fs::path& dir) {
  if (!regular_file(dir / RunLayout::provenance()) || !regular_file(dir / RunLayout::index()) ||
      !regular_file(dir / RunLayout::scenario()))
    return false;
  try {
    return read_provenance((dir / RunLayout::provenance()).string()).command.rfind("marsadcs run", 0) == 0;
  } catch (const std::exception&) {
    return false;
  }
}

// PID of a temporary folder TARGET.tmp-PID-N... (0 when name is not one).
pid_t temp_pid(const std::string& name, const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0) return 0;
  std::size_t i = prefix.size(), digits = 0;
  long pid = 0;
  for (; i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])) && digits < 9; ++i, ++digits)
    pid = pid * 10 + (name[i] - '0');
  if (digits == 0 || i + 1 >= name.size() || name[i] != '-' || !std::isdigit(static_cast<unsigned char>(name[i + 1])))
    return 0;
  return static_cast<pid_t>(pid);
}

}  // namespace

std::vector<std::string> remove_stale_temp_dirs(const std::string& target) {
  fs::path t = fs::path(target).lexically_normal();
  if (t.filename().empty()) t = t.parent_path();
  const fs::path parent = t.parent_path().empty() ? fs::path(".") : t.parent_path();
  const std::string prefix = t.filename().string() + ".tmp-";
  std::vector<std::string> removed;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    // TARGET.tmp-PID-N, or its hidden stage .TARGET.tmp-PID-N (made, then marked, then renamed).
    const std::string name = e.path().filename().string();
    const pid_t pid = temp_pid(name.starts_with('.') ? name.substr(1) : name, prefix);
    if (pid <= 0 || pid == owner_pid()) continue;
    // Only marsadcs' own: a real folder (not a link, never a file) of this user, holding the
    // marker written when it was made, for this PID and this target.
    struct stat st {};
    if (::lstat(e.path().c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::getuid()) continue;
    const fs::path marker = e.path() / kTempMarker;
    if (!regular_file(marker) || fs::file_size(marker, ec) > 4096 || ec) continue;
    std::ifstream in(marker, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text != temp_marker_text(pid, t.filename().string())) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask): keep
    std::error_code rm;
    fs::remove_all(e.path(), rm);
    if (rm) continue;
    removed.push_back(e.path().string());
    std::fprintf(stderr, "marsadcs: removed %s, left by process %d, which no longer exists\n",
                 e.path().c_str(), int(pid));
  }
  return removed;
}

bool replaceable_output_dir(const std::string& dir, OutputKind kind) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return false;
  if (fs::is_empty(dir, ec) && !ec) return true;
  if (kind == OutputKind::run) return provable_run(dir);
  const fs::path marker = fs::path(dir) / marker_name(kind);
  if (!regular_file(marker)) return false;
  std::ifstream in(marker);
  std::string first;
  std::getline(in, first);
  return first + "\n" == marker_text(kind);
}

std::optional<OutputKind> output_kind_of(const std::string& dir) {
  for (OutputKind k : {OutputKind::run, OutputKind::plot, OutputKind::render, OutputKind::imgdiff, OutputKind::mc,
                       OutputKind::compare}) {
    std::error_code ec;
    if (k == OutputKind::run ? provable_run(dir) : regular_file(fs::path(dir) / marker_name(k)) &&
                                                       replaceable_output_dir(dir, k) && !fs::is_empty(dir, ec))
      return k;
  }
  return std::nullopt;
}

std::string output_kind_name(OutputKind kind) { return kind_name(kind); }
std::string output_marker_name(OutputKind kind) { return marker_name(kind); }

void check_output_folder(const std::string& dir, OutputKind kind, const std::vector<std::string>& inputs,
                         const std::string& option) {
  const std::string what = option + " " + dir;
  if (dir.empty()) throw InputError(option + " is empty: give a folder name");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::is_symlink(st))
    throw InputError(what + ": is a symbolic link; give the folder itself (" +
                     fs::read_symlink(dir, ec).string() + ") or a new name");
  if (same_or_inside(fs::current_path(ec).string(), dir))
    throw InputError(what + ": is the current folder or holds it; give a new or empty folder name");
  if (fs::exists(st) && !fs::is_directory(st)) throw InputError(what + ": is a file, not a folder");
  for (const std::string& in : inputs)
    if (same_or_inside(dir, in) || same_or_inside(in, dir))
      throw InputError(what + ": is, holds or lies inside the input " + in + "; choose another folder");
  if (fs::exists(st) && !replaceable_output_dir(dir, kind))
    throw InputError(what + ": exists, is not empty and is not a marsadcs " + kind_name(kind) + " folder (" +
                     (kind == OutputKind::run ? "no valid provenance.toml, index.html and scenario.toml"
                                              : "no " + marker_name(kind) + " file") +
                     "); choose another folder or empty it");
  // An existing folder the user may not write (someone else's, or read-only) is not theirs to
  // replace: moving the result onto it would swap in a folder of another owner and mode.
  if (fs::exists(st) && ::access(dir.c_str(), W_OK) != 0)
    throw InputError(what + ": exists and is not writable by you (its owner or mode); give a folder you may "
                            "write or a new name");
  // The nearest existing parent must take the temporary folder beside dir.
  fs::path parent = fs::absolute(dir, ec).lexically_normal();
  if (parent.filename().empty()) parent = parent.parent_path();
  parent = parent.parent_path();
  while (!fs::exists(parent, ec) && parent.has_relative_path()) parent = parent.parent_path();
  if (!fs::is_directory(parent, ec)) throw InputError(what + ": " + parent.string() + " is not a folder");
  if (::access(parent.c_str(), W_OK) != 0)
    throw InputError(what + ": the folder " + parent.string() + " is not writable");
}

void replace_dir(const std::string& tmp, const std::string& target, OutputKind kind) {
  std::error_code ec;
  fs::remove(fs::path(tmp) / kTempMarker, ec);  // the finished output is no temporary any more
  const bool exists = fs::exists(fs::symlink_status(target, ec));
  if (exists && !replaceable_output_dir(target, kind))
    throw InputError(target + ": exists and is not a marsadcs " + std::string(kind_name(kind)) +
                     " folder; choose another --out or remove it");
  if (!exists) {
    fs::rename(tmp, target, ec);
    if (ec) throw std::runtime_error(target + ": cannot move the finished output into place: " + ec.message());
    forget_temporary(tmp);
    return;
  }
  // Swap the two folders in one step, then delete the old output now sitting at tmp.
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    // File systems without RENAME_EXCHANGE: move the old output aside first.
    const std::string old = tmp + ".old";
    fs::rename(target, old, ec);
    if (ec) throw std::runtime_error(target + ": cannot move the previous output aside: " + ec.message());
    fs::rename(tmp, target, ec);
    if (ec) {
      fs::rename(old, target);
      throw std::runtime_error(target + ": cannot move the finished output into place: " + ec.message());
    }
    forget_temporary(tmp);
    fs::remove_all(old, ec);
    return;
  }
  fs::remove_all(tmp, ec);  // the previous output, swapped to tmp's name
  forget_temporary(tmp);
}

OutputFolder::OutputFolder(std::string target, OutputKind kind) : kind_(kind) {
  fs::path t = fs::path(target).lexically_normal();
  if (t.filename().empty()) t = t.parent_path();
  target_ = t.string();
  remove_stale_temp_dirs(target_);
  std::error_code ec;
  if (t.has_parent_path()) fs::create_directories(t.parent_path(), ec);
  if (ec) throw InputError(target_ + ": cannot create its parent folder (" + ec.message() + ")");
  tmp_ = make_temp_dir_beside(target_);
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_) {
    fs::remove_all(tmp_, ec);
    forget_temporary(tmp_);
  }
}

std::string OutputFolder::redirect(const std::string& p) const {
  if (p.empty() || !same_or_inside(p, target_)) return p;
  std::error_code ec;
  const fs::path rel = fs::weakly_canonical(fs::absolute(p), ec)
                           .lexically_relative(fs::weakly_canonical(fs::absolute(target_), ec));
  return (fs::path(tmp_) / rel).string();
}

void OutputFolder::commit() {
  if (kind_ != OutputKind::run)
    write_atomically((fs::path(tmp_) / marker_name(kind_)).string(), [&](std::ostream& o) { o << marker_text(kind_); });
  replace_dir(tmp_, target_, kind_);
  committed_ = true;
}

}  // namespace marsadcs
