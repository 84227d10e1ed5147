// The marsadcs Python module: a thin layer over the C++ libraries (README "Python"). Scenarios
// go through the scenario reader (same checks, same messages), simulations through the engine,
// numbers through analysis/ and mc/, pixels through render/, output folders through the command
// line's checks (io/run_folder.hpp). An InputError becomes a ValueError with the same text, a
// missing input file a FileNotFoundError, an argument of the wrong type a TypeError (no bool,
// str or float silently taken for a number or a flag), Ctrl-C during a long call a
// KeyboardInterrupt, any other failure a RuntimeError; an exception raised by a Python control
// law passes through unchanged (with its traceback).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/metrics.hpp"
#include "engine/simulate.hpp"
#include "io/build_info.hpp"
#include "process/files.hpp"
#include "io/run_folder.hpp"
#include "io/requirements_toml.hpp"
#include "io/scenario_table.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"
#include "mc/campaign.hpp"
#include "mc/metrics.hpp"
#include "mc/outputs.hpp"
#include "mc/runner.hpp"
#include "pipeline/run.hpp"
#include "render/frames/frames.hpp"
#include "render/gl/png_io.hpp"
#include "render/plots/plots.hpp"

namespace py = pybind11;
using namespace marsadcs;

// ---------------------------------------------------------------------------------------------
// Strict arguments: Strict<double> takes a float or an int (NumPy's too), Strict<int> (any
// integer type) an int, Strict<std::string> a str, Path a str or os.PathLike; a bool (True is an
// int in Python), a str for a number, a float for a count or bytes for a str is a TypeError
// (pybind11's "incompatible function arguments") instead of a silent conversion. Flags use
// py::arg().noconvert() (True or False only).

template <class T>
struct Strict {
  T value{};
  operator const T&() const { return value; }
};
struct Path {
  std::string value;
  operator const std::string&() const { return value; }
};

namespace pybind11::detail {

inline bool is_bool_like(handle src) {
  if (PyBool_Check(src.ptr())) return true;
  const std::string type = str(handle(reinterpret_cast<PyObject*>(Py_TYPE(src.ptr()))).attr("__name__"));
  return type == "bool_" || type == "bool";  // numpy.bool_ (numpy.bool in NumPy 2)
}

template <class T>
struct type_caster<Strict<T>> {
  PYBIND11_TYPE_CASTER(Strict<T>, const_name<std::is_floating_point_v<T>>(
                                      const_name("float"), const_name<std::is_integral_v<T>>("int", "str")));
  bool load(handle src, bool) {
    if (!src) return false;
    if constexpr (std::is_same_v<T, std::string>) {
      if (!PyUnicode_Check(src.ptr())) return false;
    } else {
      if (is_bool_like(src) || PyUnicode_Check(src.ptr()) || PyBytes_Check(src.ptr())) return false;
    }
    // A float converts from an int (and NumPy's scalars); an integer loads without conversion
    // from an int or what __index__ makes an int (NumPy's integers), never from a float.
    object index;
    if constexpr (std::is_integral_v<T>) {
      if (!PyLong_Check(src.ptr())) {
        if (!PyIndex_Check(src.ptr())) return false;
        index = reinterpret_steal<object>(PyNumber_Index(src.ptr()));
        if (!index) {
          PyErr_Clear();
          return false;
        }
        src = index;
      }
    }
    make_caster<T> inner;
    if (!inner.load(src, std::is_floating_point_v<T>)) return false;
    value.value = cast_op<T>(std::move(inner));
    return true;
  }
  static handle cast(const Strict<T>& v, return_value_policy policy, handle parent) {
    return make_caster<T>::cast(v.value, policy, parent);
  }
};

template <>
struct type_caster<Path> {
  PYBIND11_TYPE_CASTER(Path, const_name("Union[str, os.PathLike]"));
  bool load(handle src, bool) {
    if (!src || PyBytes_Check(src.ptr())) return false;
    object fspath = reinterpret_steal<object>(PyOS_FSPath(src.ptr()));
    if (!fspath) {
      PyErr_Clear();
      return false;
    }
    if (!PyUnicode_Check(fspath.ptr())) return false;
    value.value = fspath.cast<std::string>();
    return true;
  }
  static handle cast(const Path& p, return_value_policy, handle) { return str(p.value).release(); }
};

}  // namespace pybind11::detail

namespace {

// ---------------------------------------------------------------------------------------------
// Input files and Ctrl-C

// FileNotFoundError (errno ENOENT, filename path) when nothing is at path; anything else wrong
// with it (a folder, unreadable, too big) is left to the reader's own message.
void require_input_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::status(path, ec).type() != std::filesystem::file_type::not_found) return;
  PyErr_SetObject(PyExc_FileNotFoundError,
                  py::make_tuple(ENOENT, std::string(what) + " not found", path).ptr());
  throw py::error_already_set();
}

// Thrown out of a long call when a Python signal handler raised (KeyboardInterrupt for Ctrl-C):
// the exception is set in this thread's Python state; the caller, holding the GIL again,
// throws py::error_already_set.
struct PythonSignalRaised {};

// Runs Python's signal handlers (Python's own C handler only notes a signal; its handler, which
// raises KeyboardInterrupt, runs here) at most every 50 ms, taking the GIL for it. Cheap enough
// to call once per simulation step.
class SignalPoll {
 public:
  // True when a handler raised (the error is then set).
  bool raised() {
    if (++calls_ % 256 != 0 || std::chrono::steady_clock::now() - last_ < std::chrono::milliseconds(50)) return false;
    return raised_now();
  }
  bool raised_now() {
    last_ = std::chrono::steady_clock::now();
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0;
  }

 private:
  unsigned calls_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// ---------------------------------------------------------------------------------------------
// Scenario: the engine's Scenario plus its TOML form (every key, the scenario file's units),
// from which attribute access is derived, so a new scenario key appears without code here.

struct PyScenario {
  Scenario s;
  toml::table table;     // scenario_to_toml(s), parsed
  toml::table campaign;  // [dispersions] / [requirements] of the file it came from (may be empty)
  std::string source;    // the file, or "scenario" for text and the built-in one

  PyScenario(Scenario sc, std::string src, toml::table camp = {})
      : s(std::move(sc)), campaign(std::move(camp)), source(std::move(src)) {
    table = parse_scenario_toml(scenario_to_toml(s), source);
  }
  std::string to_toml() const { return scenario_to_toml(s); }
};

// [dispersions] and the campaign's own [requirements] keys (the whole-run metric maxima): the
// [requirements.MODE] and [requirements.mission] tables are the scenario's (Scenario::requirements,
// written by to_toml), so they are left out here.
toml::table campaign_sections(const toml::table& root) {
  toml::table out;
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (!is_campaign_section(key)) continue;
    if (key != "requirements" || !v.is_table()) {
      out.insert(k, v);
      continue;
    }
    toml::table metrics;
    for (const auto& [kk, vv] : *v.as_table())
      if (!is_requirement_table(std::string(kk.str()))) metrics.insert(kk, vv);
    if (!metrics.empty()) out.insert(k, std::move(metrics));
  }
  return out;
}

PyScenario scenario_from_text(const std::string& text, const std::string& source, bool file) {
  const toml::table root = parse_scenario_toml(text, source);
  Scenario s = file ? load_scenario(source) : parse_scenario(text, source);
  return PyScenario(std::move(s), source, campaign_sections(root));
}

py::object to_python(const toml::node& n) {
  if (auto v = n.as_boolean()) return py::bool_(v->get());
  if (auto v = n.as_integer()) return py::int_(v->get());
  if (auto v = n.as_floating_point()) return py::float_(v->get());
  if (auto v = n.as_string()) return py::str(v->get());
  if (auto a = n.as_array()) {
    py::list out;
    for (const auto& e : *a) out.append(to_python(e));
    return out;
  }
  if (auto t = n.as_table()) {
    py::dict out;
    for (const auto& [k, v] : *t) out[py::str(std::string(k.str()))] = to_python(v);
    return out;
  }
  return py::none();
}

// A Python value as a TOML node (bool before int: True is an int in Python).
std::unique_ptr<toml::node> to_toml_node(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return std::make_unique<toml::value<bool>>(v.cast<bool>());
  if (py::isinstance<py::int_>(v)) return std::make_unique<toml::value<std::int64_t>>(v.cast<std::int64_t>());
  if (py::hasattr(v, "tolist") && !py::isinstance<py::str>(v)) return to_toml_node(v.attr("tolist")(), key);  // NumPy
  if (py::isinstance<py::float_>(v)) return std::make_unique<toml::value<double>>(v.cast<double>());
  if (py::isinstance<py::str>(v)) return std::make_unique<toml::value<std::string>>(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    auto t = std::make_unique<toml::table>();
    for (auto [k, e] : v.cast<py::dict>()) t->insert(py::str(k).cast<std::string>(), std::move(*to_toml_node(e, key)));
    return t;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    auto a = std::make_unique<toml::array>();
    for (auto e : v) a->push_back(std::move(*to_toml_node(e, key)));
    return a;
  }
  throw py::type_error(key + ": cannot be set to a " + std::string(py::str(v.get_type().attr("__name__"))));
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

const std::vector<std::string>& key_paths() {
  static const std::vector<std::string> keys = scenario_key_paths();
  return keys;
}

bool is_key(const std::string& path) {
  for (const auto& k : key_paths())
    if (k == path) return true;
  return false;
}

bool is_section(const std::string& name) {
  for (const auto& k : key_paths())
    if (k.rfind(name + ".", 0) == 0) return true;
  return false;
}

// KeyError naming the allowed keys, as the reader's "unknown key" message does.
[[noreturn]] void unknown_key(const std::string& path) {
  const auto dot = path.find('.');
  if (dot == std::string::npos || !is_section(path.substr(0, dot))) {
    std::vector<std::string> sections;
    for (const auto& k : key_paths()) {
      const std::string sec = k.substr(0, k.find('.'));
      if (sections.empty() || sections.back() != sec) sections.push_back(sec);
    }
    std::string allowed;
    for (const auto& s : sections) allowed += (allowed.empty() ? "" : ", ") + s;
    throw py::attribute_error("unknown scenario section '" + path.substr(0, dot) + "'" +
                              did_you_mean(path.substr(0, dot), sections) + " (sections: " + allowed + ")");
  }
  const std::string section = path.substr(0, dot);
  std::vector<std::string> keys;
  for (const auto& k : key_paths())
    if (k.rfind(section + ".", 0) == 0) keys.push_back(k.substr(dot + 1));
  std::string allowed;
  for (const auto& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
  throw py::attribute_error("unknown key '" + path.substr(dot + 1) + "' in [" + section + "]" +
                            did_you_mean(path.substr(dot + 1), keys) + " (allowed: " + allowed + ")");
}

py::object get_key(const PyScenario& p, const std::string& path) {
  if (!is_key(path)) unknown_key(path);
  const toml::node* n = p.table.at_path(path).node();
  return n ? to_python(*n) : py::none();  // an optional key not set (K, max_torque, ...): None
}

// Sets one key (None removes it) through the scenario reader: the same checks and messages as a
// file; the scenario is unchanged when it refuses.
void set_key(PyScenario& p, const std::string& path, const py::handle& value) {
  if (!is_key(path)) unknown_key(path);
  const auto parts = split_path(path);
  toml::table root = p.table;
  // The key's table (a sub-table such as [sensors.gyro] inside its parent), made when missing.
  std::vector<toml::table*> tables{&root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::table* next = (*tables.back())[parts[i]].as_table();
    if (!next) next = tables.back()->insert_or_assign(parts[i], toml::table{}).first->second.as_table();
    tables.push_back(next);
  }
  toml::table* section = tables.back();
  const std::string& key = parts.back();
  // radius and altitude of an orbit are two spellings of one number: the new one replaces the other.
  if (key == "altitude") section->erase("radius");
  if (key == "radius" && parts[0] != "mars") section->erase("altitude");
  if (value.is_none())
    section->erase(key);
  else
    section->insert_or_assign(key, std::move(*to_toml_node(value, path)));
  for (std::size_t i = tables.size() - 1; i > 0 && tables[i]->empty(); --i) tables[i - 1]->erase(parts[i - 1]);
  for (const auto& [k, v] : p.campaign) root.insert(k, v);
  Scenario s = scenario_from_table(root, p.source, &p.s.plugin);
  p = PyScenario(std::move(s), p.source, p.campaign);
}

// s.control: the keys of one section as attributes.
struct SectionView {
  std::shared_ptr<PyScenario> owner;
  std::string name;
  /// The keys of this section (a sub-section's keys as "sub.key").
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& k : key_paths())
      if (k.rfind(name + ".", 0) == 0) out.push_back(k.substr(name.size() + 1));
    return out;
  }
};

// ---------------------------------------------------------------------------------------------
// Trajectory: the engine's samples, handed to NumPy as strided views (no copy).

struct PyTrajectory {
  std::shared_ptr<PyScenario> scenario;  // a snapshot of the scenario it was simulated with
  Case kase;
  Trajectory tr;
  std::vector<TrajectoryColumn> columns;  // the CSV writer's table for tr (refers to tr)
  std::vector<EventRow> events;           // the events CSV's rows: switches and unloading phases

  PyTrajectory(std::shared_ptr<PyScenario> sc, Case c, Trajectory t)
      : scenario(std::move(sc)), kase(c), tr(std::move(t)),
        columns(trajectory_columns(tr, csv_saturated_column(scenario->s), csv_environment_columns(scenario->s))),
        events(events_csv_rows(tr.events, unloading_phases(tr))) {}
  PyTrajectory(const PyTrajectory&) = delete;  // columns point into tr
  PyTrajectory& operator=(const PyTrajectory&) = delete;

  const TrajectoryColumn* column(const std::string& name) const {
    for (const auto& c : columns)
      if (c.name == name) return &c;
    return nullptr;
  }
};

py::array read_only(py::array a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// The mode column as NumPy unicode strings, filled in C++ (one pass, no Python object per sample).
py::array mode_column(const std::vector<Sample>& samples) {
  std::size_t width = 1;
  for (const ModeInfo& row : mode_table()) width = std::max(width, std::strlen(row.name));
  py::array a(py::dtype("<U" + std::to_string(width)), std::vector<py::ssize_t>{py::ssize_t(samples.size())});
  auto* out = static_cast<char32_t*>(a.mutable_data());
  std::memset(out, 0, samples.size() * width * sizeof(char32_t));
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const char* name = mode_name(samples[k].mode);
    for (std::size_t i = 0; name[i]; ++i) out[k * width + i] = char32_t(name[i]);
  }
  return a;
}

template <class T, class F>
py::array_t<T> gather(std::size_t n, F&& f) {
  py::array_t<T> a(static_cast<py::ssize_t>(n));
  T* out = a.mutable_data();
  for (std::size_t k = 0; k < n; ++k) out[k] = f(k);
  return a;
}

// One CSV column as NumPy: a read-only view of the samples for a Sample member written as it is
// (keeping the trajectory alive), else filled from the writer's cells (the file's units).
py::array column_array(const py::object& self, const TrajectoryColumn& c) {
  const auto& t = self.cast<const PyTrajectory&>();
  const std::size_t n = t.tr.samples.size();
  if (c.sample_member)
    return read_only(py::array(py::dtype::of<double>(), {py::ssize_t(n)}, {py::ssize_t(sizeof(Sample))},
                               c.sample_member, self));
  switch (c.kind) {
    case TrajectoryColumn::Kind::mode: return mode_column(t.tr.samples);
    case TrajectoryColumn::Kind::flag: return gather<bool>(n, [&](std::size_t k) { return c.value(k) != 0.0; });
    case TrajectoryColumn::Kind::number: break;
  }
  return gather<double>(n, c.value);
}

// The sample vectors as N x 3 views, and their names.
const std::vector<std::pair<const char*, Vec3 Sample::*>>& sample_vectors() {
  static const std::vector<std::pair<const char*, Vec3 Sample::*>> v = {
      {"sigma_BN", &Sample::sigma_BN}, {"omega_BN_B", &Sample::omega_BN_B}, {"sigma_BR", &Sample::sigma_BR},
      {"omega_BR_B", &Sample::omega_BR_B}, {"u_B", &Sample::u_B}, {"r_LMO_N", &Sample::r_LMO_N},
      {"r_GMO_N", &Sample::r_GMO_N}};
  return v;
}

py::array vector_view(const py::object& self, Vec3 Sample::*field) {
  const auto& tr = self.cast<const PyTrajectory&>().tr;
  const double* p = &(tr.samples.front().*field)[0];
  return read_only(py::array(py::dtype::of<double>(), {py::ssize_t(tr.samples.size()), py::ssize_t(3)},
                             {py::ssize_t(sizeof(Sample)), py::ssize_t(sizeof(double))}, p, self));
}

// The estimator's rows as a dict of read-only views (N x 3 over EstimateSample's vectors, engine
// units: rad, rad/s) and copies (nees, star_tracker, nees_att, nees_bias, star_tracker_blinding);
// None without an estimator.
py::object estimates_dict(const py::object& self) {
  const auto& rows = self.cast<const PyTrajectory&>().tr.estimates;
  if (rows.empty()) return py::none();
  py::dict d;
  const std::pair<const char*, Vec3 EstimateSample::*> vectors[] = {
      {"sigma_BN_hat", &EstimateSample::sigma_BN_hat}, {"omega_meas_B", &EstimateSample::omega_meas_B},
      {"bias_hat", &EstimateSample::bias_hat},         {"bias", &EstimateSample::bias},
      {"att_3sigma", &EstimateSample::sigma3},         {"knowledge_B", &EstimateSample::knowledge_B}};
  for (const auto& [name, field] : vectors)
    d[name] = read_only(py::array(py::dtype::of<double>(), {py::ssize_t(rows.size()), py::ssize_t(3)},
                                  {py::ssize_t(sizeof(EstimateSample)), py::ssize_t(sizeof(double))},
                                  &(rows.front().*field)[0], self));
  d["nees"] = gather<double>(rows.size(), [&](std::size_t k) { return rows[k].nees; });
  d["star_tracker"] = gather<bool>(rows.size(), [&](std::size_t k) { return rows[k].star_tracker; });
  d["nees_att"] = gather<double>(rows.size(), [&](std::size_t k) { return rows[k].nees_att; });
  d["nees_bias"] = gather<double>(rows.size(), [&](std::size_t k) { return rows[k].nees_bias; });
  d["star_tracker_blinding"] = gather<int>(rows.size(), [&](std::size_t k) { return int(rows[k].blinding); });
  return d;
}

py::dict trajectory_dict(const py::object& self) {
  py::dict d;
  for (const TrajectoryColumn& c : self.cast<const PyTrajectory&>().columns) d[py::str(c.name)] = column_array(self, c);
  return d;
}

// An events CSV row (or a switch) with the events CSV's column names.
py::dict event_dict(double t_located, double t_step, const char* from, const char* to) {
  return py::dict(py::arg("t_located_s") = t_located, py::arg("t_step_s") = t_step, py::arg("from") = from,
                  py::arg("to") = to);
}
py::dict event_dict(const SwitchEvent& e) { return event_dict(e.t_located, e.t_step, mode_name(e.from), mode_name(e.to)); }

// ---------------------------------------------------------------------------------------------
// The control-law input: the plug-in ABI's marsadcs_control_in, field by field (a new ABI field
// is one more line in control_input_fields).

struct ControlInput {
  marsadcs_control_in in;
};

// A copy of n doubles (rows x 3 when rows > 0).
py::array_t<double> doubles(const double* v, py::ssize_t n, py::ssize_t rows = 0) {
  py::array_t<double> a = rows > 0 ? py::array_t<double>({rows, py::ssize_t(3)}) : py::array_t<double>(n);
  std::memcpy(a.mutable_data(), v, std::size_t(n) * sizeof(double));
  return a;
}

py::array_t<double> vec3_array(const double* v) { return doubles(v, 3); }

struct ControlField {
  const char* name;
  const char* doc;
  py::object (*get)(const marsadcs_control_in&);
};

const std::vector<ControlField>& control_input_fields() {
  static const std::vector<ControlField> fields = {
      {"t", "time of this step [s]", [](const marsadcs_control_in& i) -> py::object { return py::float_(i.t); }},
      {"dt", "length of the step that follows [s]",
       [](const marsadcs_control_in& i) -> py::object { return py::float_(i.dt); }},
      {"mode", "pointing mode: 0 none, 1 sun, 2 nadir, 3 gmo",
       [](const marsadcs_control_in& i) -> py::object { return py::int_(i.mode); }},
      {"sigma_BN", "MRP of B relative to N [-]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.sigma_BN); }},
      {"omega_BN_B", "rate of B relative to N, in B [rad/s]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.omega_BN_B); }},
      {"sigma_BR", "MRP attitude error to the active reference [-]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.sigma_BR); }},
      {"omega_BR_B", "rate error to the active reference, in B [rad/s]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.omega_BR_B); }},
      {"omega_RN_B", "reference rate, in B [rad/s]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.omega_RN_B); }},
      {"inertia", "principal inertia [kg m^2]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.inertia); }},
      // ABI 2: the estimator and the wheels (zeros without them).
      {"estimated", "1 when the attitude fields are the estimator's ([sensors]), 0: the truth",
       [](const marsadcs_control_in& i) -> py::object { return py::int_(i.estimated); }},
      {"omega_meas_B", "gyro reading, in B [rad/s]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.omega_meas_B); }},
      {"bias_hat", "estimated gyro bias [rad/s]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.bias_hat); }},
      {"P", "MEKF covariance, 6 x 6 (dtheta [rad], bias [rad/s])",
       [](const marsadcs_control_in& i) -> py::object {
         py::array_t<double> a({6, 6});
         std::memcpy(a.mutable_data(), i.P, sizeof i.P);
         return a;
       }},
      {"n_wheels", "number of reaction wheels (0: ideal torque)",
       [](const marsadcs_control_in& i) -> py::object { return py::int_(i.n_wheels); }},
      {"Omega", "wheel speeds relative to the body [rad/s], n_wheels values",
       [](const marsadcs_control_in& i) -> py::object { return doubles(i.Omega, i.n_wheels); }},
      {"G_s", "unit spin axes in B, n_wheels x 3",
       [](const marsadcs_control_in& i) -> py::object { return doubles(&i.G_s[0][0], 3 * i.n_wheels, i.n_wheels); }},
      {"J_s", "wheel spin inertias [kg m^2], n_wheels values",
       [](const marsadcs_control_in& i) -> py::object { return doubles(i.J_s, i.n_wheels); }},
      {"wheel_max_torque", "motor torque limit [N m]",
       [](const marsadcs_control_in& i) -> py::object { return py::float_(i.wheel_max_torque); }},
      {"wheel_max_speed", "wheel speed limit [rad/s]",
       [](const marsadcs_control_in& i) -> py::object { return py::float_(i.wheel_max_speed); }},
      {"h_B", "the wheels' momentum in B [N m s]",
       [](const marsadcs_control_in& i) -> py::object { return vec3_array(i.h_B); }},
  };
  return fields;
}

// The engine's in-process law calling a Python callable once per step.
std::function<int(const marsadcs_control_in&, double*)> python_law(py::object f) {
  return [f = std::move(f)](const marsadcs_control_in& in, double* u) {
    const py::object r = f(ControlInput{in});
    // A list or tuple of 3 numbers read directly (NumPy's conversion of a list costs microseconds).
    if ((PyList_Check(r.ptr()) || PyTuple_Check(r.ptr())) && PySequence_Fast_GET_SIZE(r.ptr()) == 3) {
      PyObject** items = PySequence_Fast_ITEMS(r.ptr());
      for (int i = 0; i < 3; ++i) {
        u[i] = PyFloat_AsDouble(items[i]);
        if (u[i] == -1.0 && PyErr_Occurred()) throw py::error_already_set();
      }
      return 0;
    }
    // Any other array-like of 3 numbers (a float64 NumPy array passes without a copy).
    const auto u_B = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
    if (!u_B)
      throw py::type_error("control: the callable must return the torque u_B as 3 numbers [N m], got " +
                           std::string(py::str(py::type::handle_of(r).attr("__name__"))));
    if (u_B.size() != 3)
      throw py::value_error("control: the callable returned " + std::to_string(u_B.size()) + " numbers at t = " +
                            format_double(in.t) + " s; it must return u_B as 3 numbers [N m]");
    std::memcpy(u, u_B.data(), 3 * sizeof(double));
    return 0;
  };
}

Case case_arg(const std::string& name) { return case_from_name(name); }

template <class T>
std::optional<T> strict_opt(const std::optional<Strict<T>>& v) {
  return v ? std::optional<T>(v->value) : std::nullopt;
}

// simulate's dt and duration: the CLI's --dt and --duration.
Scenario with_overrides(Scenario s, Case c, std::optional<double> dt, std::optional<double> duration) {
  if (dt) {
    if (!std::isfinite(*dt) || *dt <= 0.0) throw InputError("dt must be a finite number > 0 s");
    s.dt = *dt;
  }
  if (duration) {
    if (!std::isfinite(*duration) || *duration <= 0.0) throw InputError("duration must be a finite number > 0 s");
    (c.mission ? s.mission_duration : s.mode_duration) = *duration;
  }
  if (dt || duration) validate_values(s);
  return s;
}

// The engine's simulate() (its collector over simulate_each_log: the engine has no per-step
// hook) with Python's signal handlers polled between steps: Ctrl-C stops a long run (with the
// GIL released unless control, a Python law, needs it) within ~50 ms.
Trajectory simulate_polling_signals(const Scenario& s, Case c) {
  Trajectory tr;
  tr.gains = scenario_gains(s);
  if (const double T = case_duration(s, c); std::isfinite(T) && s.dt > 0.0) {
    tr.samples.reserve(static_cast<std::size_t>(T / s.dt) + 2);
    if (s.wheels) tr.wheels.reserve(tr.samples.capacity());
    if (s.has_estimator()) tr.estimates.reserve(tr.samples.capacity());
  }
  SignalPoll poll;
  simulate_each_log(s, c, std::nullopt,
                    [&](const StepLog& log) {
                      tr.samples.push_back(log.sample);
                      if (log.wheels) tr.wheels.push_back(*log.wheels);
                      if (log.estimate) tr.estimates.push_back(*log.estimate);
                      if (log.environment) tr.environment.push_back(*log.environment);
                      if (log.budget) tr.budget.push_back(*log.budget);
                      if (poll.raised()) throw PythonSignalRaised{};
                    },
                    c.mission ? &tr.events : nullptr);
  return tr;
}

std::shared_ptr<PyTrajectory> simulate_py(const PyScenario& sc, const Strict<std::string>& case_name_,
                                          std::optional<Strict<double>> dt, std::optional<Strict<double>> duration,
                                          py::object control) {
  const Case c = case_arg(case_name_);
  Scenario s = with_overrides(sc.s, c, strict_opt(dt), strict_opt(duration));
  auto snapshot = std::make_shared<PyScenario>(s, sc.source, sc.campaign);
  Trajectory tr;
  try {
    if (!control.is_none()) {
      if (!PyCallable_Check(control.ptr())) throw py::type_error("control: must be a callable taking the step's input");
      Scenario with_law = s;
      with_law.plugin.path = "(Python control law)";
      with_law.plugin.function = python_law(control);
      tr = simulate_polling_signals(with_law, c);  // the callable needs the GIL: kept
    } else {
      py::gil_scoped_release release;
      tr = simulate_polling_signals(s, c);
    }
  } catch (const PythonSignalRaised&) {
    throw py::error_already_set();
  }
  return std::make_shared<PyTrajectory>(std::move(snapshot), c, std::move(tr));
}

// ---------------------------------------------------------------------------------------------
// Metrics

py::object opt(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::none(); }
py::list vec(const Vec3& v) { return py::cast(std::vector<double>{v[0], v[1], v[2]}); }

py::dict metrics_dict(const CaseMetrics& m) {
  py::dict d;
  d["t_begin"] = m.t_begin;
  d["t_end"] = m.t_end;
  d["settling_time"] = opt(m.settling_time);
  d["initial_error_deg"] = m.initial_error_deg;
  d["peak_error_deg"] = m.peak_error_deg;
  d["overshoot"] = vec(m.overshoot);
  d["peak_overshoot"] = m.peak_overshoot;
  d["peak_torque"] = vec(m.peak_torque);
  d["final_error_deg"] = m.final_error_deg;
  d["final_rate_error_deg_s"] = m.final_rate_error_deg_s;
  d["samples"] = m.samples;
  d["saturated_share"] = m.saturated_share;
  d["peak_disturbance"] = vec(m.peak_disturbance);
  d["steady_error_deg"] = opt(m.steady_error_deg);
  return d;
}

// The report's verification checks: name, requirement, measured, status ("pass", "FAIL", "n/a").
py::list checks_list(const std::vector<Check>& checks) {
  py::list out;
  for (const auto& c : checks)
    out.append(py::dict(py::arg("name") = c.name, py::arg("requirement") = c.requirement,
                        py::arg("measured") = c.measured, py::arg("status") = check_status_name(c.status)));
  return out;
}

py::object nees_dict(const std::optional<NeesVerdict>& v) {
  if (!v) return py::none();
  py::dict d;
  d["mean"] = v->mean;
  d["lo"] = v->lo;
  d["hi"] = v->hi;
  d["n_independent"] = v->n_independent;
  d["samples"] = v->samples;
  d["verdict"] = consistency_name(v->verdict);
  return d;
}

// One stretch of the estimation verdicts (the case or a mode window): knowledge in arcsec.
py::dict stretch_dict(const EstimationStretch& s) {
  constexpr double arcsec = 3600.0 / kDeg;
  py::dict d;
  d["mode"] = s.mode == Mode::none ? py::object(py::none()) : py::object(py::str(mode_name(s.mode)));
  d["t0"] = s.t0;
  d["t1"] = s.t1;
  d["nees_att"] = nees_dict(s.attitude);
  d["nees_bias"] = nees_dict(s.bias);
  d["steady_samples"] = s.steady.samples;
  d["knowledge_rms_arcsec"] = s.steady.samples ? py::object(py::float_(s.steady.rms_angle * arcsec)) : py::none();
  d["knowledge_rms_B_arcsec"] = vec(s.steady.rms_B * arcsec);
  d["filter_sigma_B_arcsec"] = vec(s.steady.filter_sigma_B * arcsec);
  return d;
}

// The run page's estimation verdicts: the case, its mode windows, Farrenkopf's expectation and
// the outage table (cause "Sun", "Mars" or "Sun and Mars").
py::dict estimation_dict(const EstimationVerdicts& v) {
  constexpr double arcsec = 3600.0 / kDeg;
  py::dict d = stretch_dict(v.whole);
  py::list windows;
  for (const EstimationStretch& s : v.windows) windows.append(stretch_dict(s));
  d["windows"] = windows;
  d["farrenkopf_sigma_B_arcsec"] = vec(v.expected.sigma_B * arcsec);
  d["farrenkopf_rms_arcsec"] = v.expected.rms_angle * arcsec;
  py::list outages;
  for (const Outage& o : v.outages)
    outages.append(py::dict(py::arg("start") = o.t0, py::arg("end") = o.t1, py::arg("duration") = o.duration(),
                            py::arg("cause") = blinding_name(o.cause)));
  d["outages"] = outages;
  return d;
}

// The run page's momentum budget: per source its secular rates and cyclic amplitudes, the first
// unload, the unload cycle, the envelope, and the rows (quantity, value, unit, requirement, pass).
py::dict momentum_budget_dict(const MomentumBudget& b, const Requirements& r) {
  auto v3 = [](const Vec3& v) { return py::make_tuple(v[0], v[1], v[2]); };
  auto opt_s = [](const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); };
  py::dict d;
  py::list sources;
  for (const SourceBudget& src : b.sources) {
    py::dict e;
    e["source"] = src.label;
    e["secular_B"] = v3(src.secular_B);
    e["secular_N"] = v3(src.secular_N);
    e["cyclic_B"] = v3(src.cyclic_B);
    e["cyclic_N"] = v3(src.cyclic_N);
    sources.append(e);
  }
  d["sources"] = sources;
  d["window_s"] = b.window_s;
  d["whole_orbits"] = b.whole_orbits;
  d["secular_B"] = v3(b.secular_B);
  d["secular_N"] = v3(b.secular_N);
  d["predicted_first_unload_s"] = opt_s(b.predicted_first_unload_s);
  d["simulated_first_unload_s"] = opt_s(b.simulated_first_unload_s);
  d["cycle_s"] = opt_s(b.cycle_s);
  d["propellant_per_unload_g"] = b.propellant_per_unload_g;
  d["unloads_per_sol"] = b.unloads_per_sol;
  d["unloads_per_year"] = b.unloads_per_year;
  d["propellant_g_per_sol"] = b.propellant_g_per_sol;
  d["propellant_g_per_year"] = b.propellant_g_per_year;
  d["envelope_axes"] = py::make_tuple(b.envelope_axes[0], b.envelope_axes[1], b.envelope_axes[2]);
  d["peak_h_Nms"] = b.peak_h_Nms;
  d["envelope_at_peak"] = b.envelope_at_peak;
  d["margin"] = b.margin;
  py::list rows;
  for (const BudgetRow& row : momentum_budget_rows(b, r))
    rows.append(py::make_tuple(row.quantity, row.value, row.unit, opt_s(row.requirement), row.pass()));
  d["rows"] = rows;
  return d;
}

py::dict analyse_py(const PyTrajectory& t) {
  std::map<Case, std::vector<EstimateSample>> estimates;
  std::map<Case, std::vector<WheelSample>> wheels;
  if (!t.tr.estimates.empty()) estimates[t.kase] = t.tr.estimates;
  std::map<Case, std::vector<BudgetSample>> budget;
  if (!t.tr.wheels.empty()) wheels[t.kase] = t.tr.wheels;
  if (!t.tr.budget.empty()) budget[t.kase] = t.tr.budget;
  std::map<Case, std::vector<EnvironmentSample>> environment;
  if (!t.tr.environment.empty()) environment[t.kase] = t.tr.environment;
  const RunAnalysis a = analyse(t.scenario->s, {{t.kase, t.tr.samples}}, t.tr.events, std::move(estimates), std::move(wheels),
                                std::move(environment), std::move(budget));
  const CaseAnalysis& ca = a.cases.at(t.kase);
  py::dict d = metrics_dict(ca.metrics);
  d["case"] = case_name(t.kase);
  d["K"] = a.gains.K;
  d["P"] = a.gains.P;
  d["decay_time"] = vec(a.axes.decay_time);
  d["damping"] = vec(a.axes.damping);
  d["natural_frequency"] = vec(a.axes.natural_frequency);
  d["T_max"] = a.T_max;
  d["lmo_period"] = a.lmo_period;
  d["gmo_period"] = a.gmo_period;
  py::list slews;
  for (const auto& s : a.slews) {
    py::dict e = event_dict(s.event);
    e["metrics"] = metrics_dict(s.metrics);
    slews.append(e);
  }
  d["slews"] = slews;
  py::list switches;
  for (const auto& s : a.switches) {
    py::dict e = event_dict(s.event);
    e["paper_time_s"] = s.has_paper ? py::object(py::float_(s.paper_time)) : py::none();
    e["difference_s"] = s.has_paper ? py::object(py::float_(s.difference)) : py::none();
    switches.append(e);
  }
  d["switches"] = switches;
  d["checks"] = checks_list(a.checks);
  // The run page's requirements: per mode its verdict and numbers (the names of runs.csv's
  // per-mode metrics), then the mission's share in spec.
  py::dict requirements;
  for (const ModeVerdict& v : a.verdicts.modes) {
    py::dict r;
    r["verdict"] = verdict_name(v.verdict);
    r["reason"] = v.reason;
    r["settle_allowance_s"] = v.bounds.settle_allowance_s;
    r["accuracy_deg"] = v.bounds.accuracy_deg;
    r["accuracy_fraction_required"] = v.bounds.accuracy_fraction;
    r["stability_deg_s"] = v.bounds.stability_deg_s;
    r["counted_s"] = v.mission.counted_s;
    r["accuracy_fraction"] = opt(v.mission.accuracy_fraction);
    r["stability_fraction"] = opt(v.mission.stability_fraction);
    r["accuracy_p99_deg"] = opt(v.mission.accuracy_p99_deg);
    r["stability_p99_deg_s"] = opt(v.mission.stability_p99_deg_s);
    r["worst_settle_s"] = opt(v.worst_settle_s);
    r["windows"] = v.windows;
    r["not_settled"] = v.not_settled;
    requirements[py::str(mode_name(v.mode))] = r;
  }
  py::dict mission;
  mission["verdict"] = verdict_name(a.verdicts.mission.verdict);
  mission["in_spec_fraction"] = opt(a.verdicts.mission.in_spec_fraction);
  mission["in_spec_fraction_required"] = a.verdicts.mission.bound;
  requirements["mission"] = mission;
  d["requirements"] = requirements;
  // The wheel and estimation metrics under runs.csv's names (units as there), None where the
  // scenario has no wheels, no unloading or no estimator; then the estimation verdicts.
  d["peak_wheel_speed_pct"] = ca.wheel ? py::object(py::float_(ca.wheel->peak_speed_pct)) : py::none();
  const bool unloads = ca.wheel && t.scenario->s.momentum && !t.kase.is_free();
  d["unloads"] = unloads ? py::object(py::int_(ca.wheel->unloads)) : py::none();
  d["propellant_g"] = unloads ? py::object(py::float_(ca.wheel->propellant_g)) : py::none();
  d["knowledge_p99_deg"] = ca.estimation ? py::object(py::float_(ca.estimation->knowledge_p99_deg)) : py::none();
  d["nees_mean"] = ca.estimation ? py::object(py::float_(ca.estimation->nees_mean)) : py::none();
  d["estimation"] = ca.verdicts ? py::object(estimation_dict(*ca.verdicts)) : py::object(py::none());
  // The budgets (None without [power], [link], [science]): runs.csv's names for what mc
  // measures, and the run page's "Does the mission close" rows.
  py::object budget_out = py::none();
  if (const std::optional<BudgetMetrics>& b = ca.budget_metrics) {
    py::dict bd;
    bd["energy_in_per_orbit_Wh"] = b->power ? py::object(py::float_(b->energy_in_per_orbit_Wh)) : py::none();
    bd["energy_out_per_orbit_Wh"] = b->power ? py::object(py::float_(b->energy_out_per_orbit_Wh)) : py::none();
    bd["energy_margin"] = b->power ? py::object(py::float_(b->energy_margin)) : py::none();
    bd["min_soc"] = b->power ? py::object(py::float_(b->min_soc)) : py::none();
    bd["spilled_Wh"] = b->power ? py::object(py::float_(b->spilled_Wh)) : py::none();
    bd["missing_Wh"] = b->power ? py::object(py::float_(b->missing_Wh)) : py::none();
    bd["link_minutes_per_orbit"] = b->link ? py::object(py::float_(b->link_minutes_per_orbit)) : py::none();
    bd["link_minutes_per_sol"] = b->link ? py::object(py::float_(b->link_minutes_per_sol)) : py::none();
    bd["data_mbit_per_orbit"] = b->link ? py::object(py::float_(b->data_mbit_per_orbit)) : py::none();
    bd["data_mbit_per_sol"] = b->link ? py::object(py::float_(b->data_mbit_per_sol)) : py::none();
    bd["science_minutes_per_orbit"] = b->science ? py::object(py::float_(b->science_minutes_per_orbit)) : py::none();
    py::list rows;
    for (const MissionRow& r : a.mission_close)
      rows.append(py::dict(py::arg("quantity") = r.quantity, py::arg("value") = r.value, py::arg("unit") = r.unit,
                           py::arg("key") = r.key, py::arg("requirement") = opt(r.requirement),
                           py::arg("pass") = r.pass ? py::object(py::bool_(*r.pass)) : py::none()));
    bd["mission_close"] = rows;
    budget_out = bd;
  }
  d["budget"] = budget_out;
  // The momentum budget (None without [wheels] and the environment's rows): runs.csv's
  // momentum_margin and propellant_g_per_year, then the rest of the run page's section.
  d["momentum_margin"] = ca.momentum_budget ? py::object(py::float_(ca.momentum_budget->margin)) : py::none();
  d["propellant_g_per_year"] =
      ca.momentum_budget && t.scenario->s.momentum ? py::object(py::float_(ca.momentum_budget->propellant_g_per_year)) : py::none();
  d["momentum_budget"] = ca.momentum_budget ? py::object(momentum_budget_dict(*ca.momentum_budget, t.scenario->s.requirements))
                                            : py::object(py::none());
  return d;
}

// ---------------------------------------------------------------------------------------------
// Monte Carlo

struct PyCampaignResult {
  std::shared_ptr<Campaign> campaign;
  Case kase;
  std::uint64_t seed;
  std::vector<RunRow> rows;
};

// The runs of a batch, interruptible: Python's signal handlers are polled from run_batch's
// progress (twice a second); when one raised, the stop flag the command line's Ctrl-C raises
// stops the threads between runs, and the Python exception (KeyboardInterrupt) propagates.
std::vector<RunRow> run_batch_polling_signals(const RunBatch& batch) {
  SignalPoll poll;
  bool raised = false;
  std::vector<RunRow> rows;
  {
    py::gil_scoped_release release;
    try {
      rows = run_batch(batch, [&](long, long) {
               if (!raised && poll.raised_now()) raised = true, raise_stop_flag(SIGINT);
             }).rows;
    } catch (const Interrupted&) {
      if (!raised) throw;
    }
    if (raised) lower_stop_flag();
  }
  if (raised) throw py::error_already_set();
  return rows;
}

std::shared_ptr<PyCampaignResult> mc_py(const py::object& what, const Strict<std::string>& case_name_,
                                        std::optional<Strict<long>> runs, std::optional<Strict<std::uint64_t>> seed,
                                        const Strict<int>& jobs) {
  const Case c = case_arg(case_name_);
  auto campaign = std::make_shared<Campaign>();
  if (py::isinstance<PyScenario>(what)) {
    const auto& sc = what.cast<const PyScenario&>();
    std::ostringstream text;
    text << sc.to_toml();
    if (!sc.campaign.empty()) text << "\n" << sc.campaign << "\n";
    *campaign = parse_campaign(text.str(), sc.source, c.mission);
  } else {
    py::detail::make_caster<Path> path_arg;
    if (!path_arg.load(what, false))
      throw py::type_error("mc: campaign must be a campaign file's path (str or os.PathLike) or a Scenario, got " +
                           std::string(py::str(py::type::handle_of(what).attr("__name__"))));
    const std::string path = py::detail::cast_op<Path>(path_arg);
    require_input_file(path, "campaign file");
    *campaign = load_campaign(path, c.mission);
  }
  auto out = std::make_shared<PyCampaignResult>();
  out->campaign = campaign;
  out->kase = c;
  out->seed = seed ? seed->value : campaign->has_seed ? campaign->seed : 1;
  check_campaign_seed(*campaign, out->seed);
  const long n = runs ? runs->value : campaign->has_runs ? campaign->runs : 100;
  if (n < 1 || n > kMaxRuns) throw InputError("runs must be a whole number from 1 to " + std::to_string(kMaxRuns) + ", got " + std::to_string(n));
  if (jobs < 1) throw InputError("jobs must be >= 1");
  out->rows = run_batch_polling_signals(RunBatch{campaign.get(), c, out->seed, 1, n, jobs});
  return out;
}

py::dict runs_dict(const PyCampaignResult& r) {
  const auto& rows = r.rows;
  const py::ssize_t n = py::ssize_t(rows.size());
  py::dict d;
  for (const RunsColumn& col : runs_columns(*r.campaign, r.kase)) {  // the columns of runs.csv, in its order
    auto fill = [&](auto array, auto get) {
      for (std::size_t i = 0; i < rows.size(); ++i) array.mutable_data()[i] = get(rows[i]);
      d[py::str(col.name)] = array;
    };
    switch (col.kind) {
      case RunsColumn::Kind::run: fill(py::array_t<long>(n), [](const RunRow& x) { return x.run; }); break;
      case RunsColumn::Kind::seed: fill(py::array_t<std::uint64_t>(n), [](const RunRow& x) { return x.key; }); break;
      case RunsColumn::Kind::value: fill(py::array_t<double>(n), [&](const RunRow& x) { return x.values[col.index]; }); break;
      case RunsColumn::Kind::metric:
        fill(py::array_t<double>(n), [&](const RunRow& x) { return x.metrics.get(col.metric).value_or(NAN); });
        break;
      // As runs.csv: 1 met, 0 not met, empty (NaN) when the run did not exercise it.
      case RunsColumn::Kind::requirement:
        fill(py::array_t<double>(n), [&](const RunRow& x) {
          return requirement_exercised(*r.campaign, x, col.index) ? double(x.req[col.index]) : NAN;
        });
        break;
      case RunsColumn::Kind::pass:
        fill(py::array_t<double>(n), [&](const RunRow& x) { return run_exercised(*r.campaign, x) ? double(x.pass) : NAN; });
        break;
      case RunsColumn::Kind::status: {
        py::list status;
        for (const auto& row : rows) status.append(status_name(row.metrics.status));
        d[py::str(col.name)] = py::module_::import("numpy").attr("array")(status);
        break;
      }
    }
  }
  return d;
}

py::dict summary_dict(const PyCampaignResult& r) {
  const CampaignSummary s = summarize_campaign(*r.campaign, r.kase, r.rows);
  py::dict metrics;
  for (const auto& [m, st] : s.metrics)
    metrics[py::str(metric_info(m).name)] =
        py::dict(py::arg("n") = st.n, py::arg("mean") = st.mean, py::arg("std") = st.std, py::arg("min") = st.min,
                 py::arg("p01") = st.p01, py::arg("p05") = st.p05, py::arg("p50") = st.p50, py::arg("p95") = st.p95,
                 py::arg("p99") = st.p99, py::arg("max") = st.max);
  py::dict reqs;
  for (const auto& p : s.requirements)
    reqs[py::str(p.name)] = py::dict(py::arg("metric") = p.metric, py::arg("bound") = p.bound,
                                     py::arg("at_least") = p.at_least, py::arg("passed") = p.passed,
                                     py::arg("not_exercised") = p.not_exercised, py::arg("n") = p.n, py::arg("fraction") = p.fraction, py::arg("lower95") = p.lower95);
  py::dict d;
  d["metrics"] = metrics;
  d["requirements"] = reqs;
  d["runs"] = s.runs;
  d["ok"] = s.ok;
  return d;
}

// ---------------------------------------------------------------------------------------------
// Pictures and the main job

using SizeArg = std::pair<Strict<int>, Strict<int>>;

FrameSize size_arg(const SizeArg& size) {
  if (size.first < 1 || size.second < 1) throw InputError("size: width and height must be >= 1 px");
  return {size.first, size.second};
}

// The default size argument: the default frame size as (width, height).
std::pair<int, int> default_size_arg() { return {FrameSize{}.width, FrameSize{}.height}; }

// An RGBA image as H x W x 3 uint8 (alpha dropped), one copy in C++.
py::array_t<std::uint8_t> rgb_array(const Image& img) {
  py::array_t<std::uint8_t> a({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(3)});
  std::uint8_t* out = a.mutable_data();
  const std::size_t n = std::size_t(img.width) * std::size_t(img.height);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = img.rgba[4 * i + c];
  return a;
}

py::array_t<std::uint8_t> render_frame_py(const PyScenario& sc, const PyTrajectory& t, const Strict<double>& time,
                                          const SizeArg& size, bool procedural_mars) {
  RenderOptions ro;
  ro.size = size_arg(size);
  ro.progress = false;
  ro.procedural_mars = procedural_mars;
  Image img;
  {
    py::gil_scoped_release release;
    img = render_image(sc.s, t.tr.samples, t.tr.events, time, ro, frame_rows(t.tr));
  }
  return rgb_array(img);
}

// The output folder rules of the command line (check_output_folder: not an existing folder with
// someone else's files in it, not the working folder or one holding it, ...), the messages
// naming the argument.
void check_out_dir(const std::string& out_dir, OutputKind kind) { check_output_folder(out_dir, kind, {}, "out_dir"); }

std::vector<std::string> plot_py(const PyTrajectory& t, const Path& out_dir) {
  check_out_dir(out_dir, OutputKind::plot);
  PlotOptions po;
  po.title_prefix = case_title(t.kase);
  po.torque_limit = t.scenario->s.max_torque;
  py::gil_scoped_release release;
  // As `marsadcs plot`: written into a temporary folder beside out_dir, moved into place at the end.
  OutputFolder folder(out_dir, OutputKind::plot);
  auto files = write_plots(t.tr.samples, t.tr.events, folder.path(), po, t.tr.estimates, t.tr.wheels, t.tr.environment);
  folder.commit();
  for (auto& f : files) f = folder.target() + "/" + f;
  return files;
}

py::dict run_py(const PyScenario& sc, const Path& out_dir, const Strict<int>& jobs, bool frames, bool videos,
                const SizeArg& size) {
  check_out_dir(out_dir, OutputKind::run);
  RunPlan plan;
  plan.scenario = sc.s;
  plan.scenario_source = sc.source == "scenario" ? "" : sc.source + " (from Python)";
  plan.scenario_source_text = sc.to_toml();
  plan.frame = size_arg(size);
  plan.frames = frames;
  plan.videos = videos;
  plan.out = out_dir;
  if (jobs < 1) throw InputError("jobs must be >= 1");
  plan.jobs = jobs;
  plan.command = "python: marsadcs.run";
  RunResult r;
  {
    py::gil_scoped_release release;
    r = run_pipeline(plan, {});
  }
  py::dict d;
  d["out"] = r.out;
  d["total_seconds"] = r.total_seconds;
  d["switches"] = r.switches;
  d["checks"] = checks_list(r.checks);
  return d;
}

// The engine's own time for simulate() of a case (no Python in the loop), for python/bench.py.
double engine_seconds(const PyScenario& sc, const Strict<std::string>& case_name_, std::optional<Strict<double>> dt) {
  const Case c = case_arg(case_name_);
  const Scenario s = with_overrides(sc.s, c, strict_opt(dt), std::nullopt);
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  const Trajectory tr = simulate(s, c);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

py::array_t<std::uint8_t> read_png_py(const Path& path) {
  require_input_file(path, "PNG file");
  return rgb_array(read_png(path));
}

// inspect.signature() of a builtin function reads a text signature, "NAME(ARGS)\n--\n\n" at the
// start of its docstring. pybind11's first line, "NAME(ARG: TYPE = DEFAULT, ...) -> TYPE", gives
// it (names and defaults; a text signature has no types) and stays the docstring's first line.
std::string text_signature(const std::string& doc) {
  const std::size_t open = doc.find('(');
  if (open == std::string::npos || doc.find('\n') < open) return "";
  std::vector<std::string> args;
  std::string arg;
  int depth = 0;
  char quote = 0;
  for (std::size_t i = open + 1; i < doc.size(); ++i) {
    const char ch = doc[i];
    if (quote) {
      if (ch == '\\') arg += doc[i++];
      else if (ch == quote) quote = 0;
    } else if (ch == '\'' || ch == '"') {
      quote = ch;
    } else if (ch == '(' || ch == '[' || ch == '{') {
      ++depth;
    } else if ((ch == ')' || ch == ']' || ch == '}') && depth > 0) {
      --depth;
    } else if ((ch == ',' || ch == ')') && depth == 0) {
      // "name: type = default" -> "name=default"
      const std::size_t colon = arg.find(':'), eq = arg.find(" = ");
      std::string name = arg.substr(0, std::min(colon, eq));
      name.erase(0, name.find_first_not_of(' '));
      if (!name.empty()) args.push_back(eq == std::string::npos ? name : name + "=" + arg.substr(eq + 3));
      arg.clear();
      if (ch == ')') {
        std::string out = doc.substr(0, open) + "(";
        for (std::size_t k = 0; k < args.size(); ++k) out += (k ? ", " : "") + args[k];
        return out + ")\n--\n\n";
      }
      continue;
    }
    arg += ch;
  }
  return "";
}

// Gives every function of the module its text signature.
void add_text_signatures(py::module_& m) {
  for (auto [name, f] : m.attr("__dict__").cast<py::dict>()) {
    if (!PyCFunction_Check(f.ptr())) continue;
    PyMethodDef* def = reinterpret_cast<PyCFunctionObject*>(f.ptr())->m_ml;
    if (!def->ml_doc) continue;
    const std::string doc = def->ml_doc, sig = text_signature(doc);
    if (sig.empty() || doc.rfind(sig, 0) == 0) continue;
    char* text = static_cast<char*>(std::malloc(sig.size() + doc.size() + 1));  // pybind11 frees it with free()
    std::memcpy(text, sig.data(), sig.size());
    std::memcpy(text + sig.size(), doc.c_str(), doc.size() + 1);
    std::free(const_cast<char*>(def->ml_doc));
    def->ml_doc = text;
  }
}

}  // namespace

PYBIND11_MODULE(marsadcs, m) {
  m.doc() = R"(marsadcs: attitude dynamics and control of a nanosatellite in low Mars orbit.

A thin layer over the C++ engine: the same scenario checks and messages (an input error is a
ValueError with the command line's text, a failure during a run a RuntimeError), the same
numbers bit for bit as `marsadcs simulate`, and NumPy arrays in and out.

    import marsadcs
    s = marsadcs.Scenario.paper()
    s.control.decay_time = 90.0          # validated like a scenario file
    tr = marsadcs.simulate(s, case="mission")
    tr.t, tr.sigma_BR_1, tr.events       # NumPy views of the trajectory, switch events
    marsadcs.analyse(tr)["settling_time"]

See the README's "Python" section for every call.)";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<SectionView>(m, "Section", "One section of a scenario ([control], [lmo], ...): its keys as attributes.")
      .def("__getattr__",
           [](const SectionView& v, const std::string& key) -> py::object {
             if (is_section(v.name + "." + key)) return py::cast(SectionView{v.owner, v.name + "." + key});
             return get_key(*v.owner, v.name + "." + key);
           })
      .def("__setattr__", [](SectionView& v, const std::string& key,
                             py::object value) { set_key(*v.owner, v.name + "." + key, value); })
      .def("__dir__", &SectionView::keys)
      .def("keys", &SectionView::keys, "The keys of this section (set or not).")
      .def("__repr__", [](const SectionView& v) {
        std::string out = "<[" + v.name + "]";
        for (const auto& k : v.keys()) out += " " + k + "=" + std::string(py::repr(get_key(*v.owner, v.name + "." + k)));
        return out + ">";
      });

  py::class_<PyScenario, std::shared_ptr<PyScenario>>(m, "Scenario", R"(A scenario: everything constant about one run.

Every key of a scenario file is an attribute of its section, in the file's units (degrees,
km, s, kg m^2): s.control.decay_time, s.lmo.inclination, s.spacecraft.inertia, or by path
s["control.decay_time"]. An optional key that is not set (control.K, actuators.max_torque,
...) reads as None; assigning None removes it. Assignment is checked by the scenario reader:
a bad value raises ValueError with the reader's message and leaves the scenario unchanged.
The attribute list comes from the scenario key table, so new keys appear without changes here.)")
      .def_static("paper", [] { return std::make_shared<PyScenario>(paper_scenario(), "scenario"); },
                  "The paper's scenario (Table 1, Eq. 2-3, gains by Eq. 32-33).")
      .def_static("load", [](const Path& path) {
                    require_input_file(path, "scenario file");
                    return std::make_shared<PyScenario>(scenario_from_text(read_scenario_text(path), path, true));
                  }, py::arg("path"),
                  "Reads a scenario (or campaign) TOML file. FileNotFoundError when there is none; "
                  "ValueError 'FILE:LINE: key: ...' when it is not valid; "
                  "a campaign's [dispersions] and [requirements] are kept for mc(scenario).")
      .def_static("from_toml", [](const Strict<std::string>& text, const Strict<std::string>& source) {
                    return std::make_shared<PyScenario>(scenario_from_text(text, source, false));
                  }, py::arg("text"), py::arg("source") = "scenario",
                  "Parses scenario TOML text (every key optional: a missing key keeps the paper's value); "
                  "source names it in messages.")
      .def("to_toml", &PyScenario::to_toml, "The scenario as TOML with every key (the scenario file's units).")
      .def("copy", [](const PyScenario& p) { return std::make_shared<PyScenario>(p); }, "An independent copy.")
      .def("keys", [](const PyScenario&) { return key_paths(); }, "Every scenario key as 'section.key'.")
      .def_property_readonly("source", [](const PyScenario& p) { return p.source; }, "The file it was read from, or 'scenario'.")
      .def_property_readonly("gains", [](const PyScenario& p) {
            const PdGains g = scenario_gains(p.s);
            return py::dict(py::arg("K") = g.K, py::arg("P") = g.P);
          }, "The PD gains the scenario gives: {'K': [N m], 'P': [N m s]} (explicit or by the design rule).")
      .def("__getitem__", [](const PyScenario& p, const std::string& path) { return get_key(p, path); })
      .def("__setitem__", [](PyScenario& p, const std::string& path, py::object v) { set_key(p, path, v); })
      .def("__getattr__", [](std::shared_ptr<PyScenario> p, const std::string& name) {
        if (!is_section(name)) unknown_key(name);
        return SectionView{std::move(p), name};
      })
      .def("__dir__", [](const PyScenario&) {
        std::vector<std::string> out{"paper", "load", "from_toml", "to_toml", "copy", "keys", "source", "gains"};
        for (const auto& k : key_paths()) {
          const std::string sec = k.substr(0, k.find('.'));
          if (out.back() != sec) out.push_back(sec);
        }
        return out;
      })
      .def("__repr__", [](const PyScenario& p) { return "<marsadcs.Scenario from " + p.source + ">"; });

  auto traj = py::class_<PyTrajectory, std::shared_ptr<PyTrajectory>>(m, "Trajectory", R"(A simulated case.

Every column of the trajectory CSV `marsadcs simulate` writes for it is an attribute with the
CSV's name and values (the writer's own column table): t, mode, sigma_BN_1 .. r_GMO_N_3;
saturated with a torque limit or wheels; with [wheels] Omega_1..n [rpm], us_1..n [N m],
h_B_1..3 [N m s], unloading; with an estimator its columns in the CSV's units (bias in deg/h,
att_3sigma and knowledge in deg), knowledge_deg, nees, star_tracker, nees_att, nees_bias,
star_tracker_blinding (0 none, 1 Sun, 2 Mars, 3 both). columns lists them in
order, as_dict() gives them all. The sample columns are read-only NumPy views of the engine's
samples (no copy; a column keeps the trajectory alive), the others read-only copies; flags are
bool arrays, mode strings. sigma_BN, omega_BN_B, sigma_BR, omega_BR_B, u_B, r_LMO_N and r_GMO_N
are N x 3 views. Units: t [s], omega [rad/s], u [N m], r [km].)");
  for (const auto& [name, field] : sample_vectors())
    traj.def_property_readonly(name, [field = field](py::object self) { return vector_view(self, field); },
                               (std::string(name) + " as an N x 3 read-only view").c_str());
  traj.def("__getattr__", [](py::object self, const std::string& name) -> py::object {
        const auto& t = self.cast<const PyTrajectory&>();
        if (const TrajectoryColumn* c = t.column(name)) return column_array(self, *c);
        std::vector<std::string> names;
        for (const auto& c : t.columns) names.push_back(c.name);
        throw py::attribute_error("no column '" + name + "' in this trajectory" + did_you_mean(name, names) +
                                  " (columns: see .columns)");
      })
      .def("__dir__", [](py::object self) {
        py::list out = py::module_::import("builtins").attr("object").attr("__dir__")(self);
        for (const auto& c : self.cast<const PyTrajectory&>().columns) out.append(c.name);
        return out;
      })
      .def_property_readonly("mode_code", [](const PyTrajectory& t) {
            return gather<int>(t.tr.samples.size(), [&](std::size_t k) { return int(t.tr.samples[k].mode); });
          }, "The mode as the plug-in ABI's numbers: 0 none, 1 sun, 2 nadir, 3 gmo.")
      .def_property_readonly("saturated", [](const PyTrajectory& t) {
            return gather<bool>(t.tr.samples.size(), [&](std::size_t k) { return t.tr.samples[k].saturated; });
          }, "True where the actuator limit clipped u_B (the CSV's column; all False, and no column, without a "
             "torque limit or wheels).")
      .def_property_readonly("events", [](const PyTrajectory& t) {
            py::list out;
            for (const EventRow& e : t.events) out.append(event_dict(e.t_located, e.t_step, e.from, e.to));
            return out;
          }, "The rows of the events CSV `marsadcs simulate` writes: dicts with its columns t_located_s, "
             "t_step_s, from, to; the mode switches (mission) and, with [wheels], the unloading phases "
             "(from 'wheels' to 'unloading' where one starts, back where it stops), in time order.")
      .def_property_readonly("switches", [](const PyTrajectory& t) {
            py::list out;
            for (const SwitchEvent& e : t.tr.events) out.append(event_dict(e));
            return out;
          }, "The mode switches alone (mission), as the rows of events.")
      .def_property_readonly("case", [](const PyTrajectory& t) { return case_name(t.kase); }, "The case simulated.")
      .def_property_readonly("scenario", [](const PyTrajectory& t) { return std::make_shared<PyScenario>(*t.scenario); },
                             "The scenario it was simulated with (dt and duration overrides included).")
      .def_property_readonly("estimates", &estimates_dict,
                             "With [sensors] and the MEKF: dict of sigma_BN_hat, omega_meas_B [rad/s], bias_hat and "
                             "bias [rad/s], att_3sigma and knowledge_B [rad] (N x 3 read-only views, engine units), "
                             "nees, star_tracker, nees_att, nees_bias and star_tracker_blinding (arrays); None without an "
                             "estimator.")
      .def_property_readonly("columns", [](const PyTrajectory& t) {
            std::vector<std::string> out;
            for (const auto& c : t.columns) out.push_back(c.name);
            return out;
          }, "The CSV's column names, in order.")
      .def("as_dict", &trajectory_dict, "Every CSV column by name, in CSV order: {name: numpy array}.")
      .def("to_pandas", [](py::object self) {
            py::module_ pd;
            try {
              pd = py::module_::import("pandas");
            } catch (py::error_already_set&) {
              throw py::import_error("to_pandas needs pandas (apt-get install python3-pandas); as_dict() gives the arrays");
            }
            return pd.attr("DataFrame")(trajectory_dict(self));
          }, "The columns as a pandas DataFrame (needs pandas).")
      .def("__len__", [](const PyTrajectory& t) { return t.tr.samples.size(); })
      .def("__repr__", [](const PyTrajectory& t) {
        return "<marsadcs.Trajectory " + case_name(t.kase) + ": " + std::to_string(t.tr.samples.size()) +
               " samples, t = 0 .. " + format_double(t.tr.samples.back().t) + " s>";
      });

  auto ci = py::class_<ControlInput>(m, "ControlInput", R"(What a control law sees at the start of a step.

The fields of the C plug-in ABI's marsadcs_control_in (include/marsadcs/controller.h): t, dt,
mode (0 none, 1 sun, 2 nadir, 3 gmo), sigma_BN, omega_BN_B, sigma_BR, omega_BR_B, omega_RN_B,
inertia (3-vectors as NumPy arrays). fields lists them; as_dict() gives them all.)");
  for (const ControlField& f : control_input_fields())
    ci.def_property_readonly(f.name, [get = f.get](const ControlInput& c) { return get(c.in); }, f.doc);
  ci.def_property_readonly_static("fields", [](py::object) {
      std::vector<std::string> out;
      for (const auto& f : control_input_fields()) out.push_back(f.name);
      return out;
    }, "The field names.")
      .def("as_dict", [](const ControlInput& c) {
        py::dict d;
        for (const auto& f : control_input_fields()) d[f.name] = f.get(c.in);
        return d;
      }, "Every field by name.");

  m.def("simulate", &simulate_py, py::arg("scenario"), py::arg("case") = "mission", py::arg("dt") = py::none(),
        py::arg("duration") = py::none(), py::arg("control") = py::none(),
        R"(Simulates one case, as `marsadcs simulate --case CASE [--dt DT] [--duration T]`: the arrays
equal that command's CSV bit for bit. case: mission, sun, nadir, gmo or free. dt [s]
overrides simulation.dt; duration [s] overrides mission_duration (mission) or mode_duration.

control: a Python control law used instead of the built-in PD (or the scenario's plug-in).
It is called once at the start of every step with a ControlInput (the C plug-in ABI's inputs)
and returns the torque u_B [N m] as 3 numbers, held over the step. An exception raised in it
stops the run and propagates with its traceback; a non-finite torque is a RuntimeError.

ValueError for a bad case, dt or duration (the command line's messages); TypeError for an
argument of the wrong type (dt="600", duration=True); RuntimeError when the integration
diverges. Ctrl-C stops a long run: KeyboardInterrupt.)");
  m.def("analyse", &analyse_py, py::arg("trajectory"),
        R"(The report's numbers for one trajectory: settling_time [s] (95 %, None when not settled),
initial/peak/final_error_deg, overshoot (per axis), peak_overshoot, peak_torque [N m],
final_rate_error_deg_s, samples, saturated_share, peak_disturbance, steady_error_deg over the
first acquisition (mission: until the first switch); the gains K, P and the per-axis
decay_time, damping, natural_frequency, T_max; orbit periods; for the mission the slews (each
switch with the metrics of the slew after it) and switches (against the paper's times); and
the report's checks (name, requirement, measured, status); requirements, the run page's
verdicts: per mode (sun, nadir, gmo) verdict ("met", "not met", "not exercised"), reason, its
bounds, counted_s, accuracy_fraction, stability_fraction, accuracy_p99_deg, stability_p99_deg_s,
worst_settle_s, windows, not_settled, judged over the mode windows of a mission trajectory (a
single-mode trajectory judges nothing); and mission (verdict, in_spec_fraction). With runs.csv's
names and units: peak_wheel_speed_pct [%] (None without [wheels]), unloads and propellant_g [g]
(None without [momentum] or in the torque-free case), knowledge_p99_deg [deg] and nees_mean (None
without an estimator); estimation (None without one): the run page's estimation verdicts,
nees_att and nees_bias (mean, lo, hi, n_independent, samples, verdict "consistent",
"pessimistic" or "optimistic"), steady_samples, knowledge_rms_arcsec, knowledge_rms_B_arcsec,
filter_sigma_B_arcsec over the case, the same per mode window in windows (with mode, t0, t1),
farrenkopf_sigma_B_arcsec and farrenkopf_rms_arcsec, and outages (start, end, duration [s],
cause "Sun", "Mars" or "Sun and Mars").)");
  m.def("mc", &mc_py, py::arg("campaign"), py::arg("case") = "mission", py::arg("runs") = py::none(),
        py::arg("seed") = py::none(), py::arg("jobs") = 1,
        R"(Runs a Monte Carlo campaign, as `marsadcs mc` does for its statistics (no folder written).
campaign: a campaign file's path, or a Scenario read from one (its [dispersions] and
[requirements] kept, its keys as changed in Python). runs and seed default to the file's
[dispersions] runs and seed (else 100 and 1); jobs: threads. The result has runs (a dict of
NumPy arrays with the columns of runs.csv: NaN where a metric is undefined; the req_* and pass
columns 1.0 met, 0.0 not met, NaN not exercised), summary (the
statistics of summary.csv as dicts) and draw(i), run i's scenario. FileNotFoundError for a
missing campaign file; TypeError for runs, seed or jobs that are not ints; Ctrl-C stops the
campaign between runs: KeyboardInterrupt.)");
  py::class_<PyCampaignResult, std::shared_ptr<PyCampaignResult>>(m, "Campaign", "The result of mc().")
      .def_property_readonly("runs", &runs_dict, "runs.csv as {column: numpy array}, one entry per run 1..N.")
      .def_property_readonly("summary", &summary_dict,
                             "summary.csv as dicts: metrics {name: {n, mean, std, min, p01 .. p99, max}}, "
                             "requirements {name: {metric, bound, at_least, passed, not_exercised, n, fraction, lower95}}, runs, ok.")
      .def_property_readonly("seed", [](const PyCampaignResult& r) { return r.seed; }, "The campaign seed used.")
      .def_property_readonly("columns", [](const PyCampaignResult& r) { return r.campaign->columns(); },
                             "The dispersed columns.")
      .def("draw", [](const PyCampaignResult& r, const Strict<long>& i) {
            if (i < 0) throw InputError("draw: the run number must be >= 0 (0 is the nominal)");
            return std::make_shared<PyScenario>(draw_run(*r.campaign, r.seed, std::uint64_t(i)).scenario,
                                                r.campaign->source);
          }, py::arg("i"), "Run i's scenario (0: the nominal), as `marsadcs mc --draw i`.");
  m.def("render_frame", &render_frame_py, py::arg("scenario"), py::arg("trajectory"), py::arg("t"),
        py::arg("size") = default_size_arg(), py::arg("procedural_mars").noconvert() = false,
        R"(The frame `marsadcs render` draws for the sample nearest time t [s] (overview, close-up and
HUD), as RGB pixels: the same pixels as its PNG. procedural_mars: the built-in Mars map
instead of the texture.)");
  m.def("plot", &plot_py, py::arg("trajectory"), py::arg("out_dir"),
        R"(Writes the case's plots (sigma_BN, omega_BN, sigma_BR, omega_BR, u, pointing_error,
mode_timeline when the mode varies, summary, and with an estimator its plots) into out_dir,
as `marsadcs plot` does and by its rules: out_dir must not exist, be empty or hold an earlier
plot output (ValueError otherwise, nothing touched); the plots are written beside it and moved
into place when complete. Returns the files' paths.)");
  m.def("run", &run_py, py::arg("scenario"), py::arg("out_dir"), py::arg("jobs") = 2,
        py::arg("frames").noconvert() = true, py::arg("videos").noconvert() = true, py::arg("size") = default_size_arg(),
        R"(The main job, as `marsadcs run`: every case simulated, CSVs, plots, renders, videos and the
HTML report in out_dir (written beside and moved into place when complete), by its rules:
out_dir must not exist, be empty or hold an earlier run (ValueError otherwise, nothing
touched). Returns out, total_seconds, switches and the report's checks.)");
  m.def("read_png", &read_png_py, py::arg("path"),
        "A PNG's RGB pixels as a numpy uint8 array H x W x 3, through marsadcs's own reader "
        "(FileNotFoundError when there is no such file).");
  m.def("_engine_seconds", &engine_seconds, py::arg("scenario"), py::arg("case") = "mission",
        py::arg("dt") = py::none(),
        "Wall time [s] of the engine's simulate() "
        "alone, as simulate() would run it (for python/bench.py).");
  m.attr("__version__") = program_version();
  add_text_signatures(m);
}
