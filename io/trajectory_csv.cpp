#include "trajectory_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "process/files.hpp"

namespace marsadcs {

namespace {

const char* const kVectors[] = {"sigma_BN", "omega_BN_B", "sigma_BR", "omega_BR_B",
                                "u_B",      "r_LMO_N",    "r_GMO_N"};
constexpr int kColumns = 2 + 7 * 3;
// The optional last column: 1 when the actuator limit clipped u_B at that step.
constexpr const char* kSaturated = "saturated";
// With wheels, the last column: 1 while the thrusters unload the wheels over the step that follows.
constexpr const char* kUnloading = "unloading";
constexpr const char* kDetumble = "detumble";

Vec3 Sample::*const kFields[] = {&Sample::sigma_BN, &Sample::omega_BN_B, &Sample::sigma_BR,
                                 &Sample::omega_BR_B, &Sample::u_B, &Sample::r_LMO_N,
                                 &Sample::r_GMO_N};

void append_double(std::string& line, double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  line.append(buf, res.ptr);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    // Tolerate spaces around cells and a CR from Windows line ends.
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
    size_t f = cell.find_first_not_of(' ');
    cells.push_back(f == std::string::npos ? "" : cell.substr(f));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

[[noreturn]] void fail(const std::string& source, size_t line, const std::string& msg) {
  throw InputError(source + ":" + std::to_string(line) + ": " + msg);
}

double parse_number(const std::string& cell, const std::string& source, size_t line,
                    const std::string& column) {
  double v = 0.0;
  const char* b = cell.data();
  const char* e = b + cell.size();
  auto res = std::from_chars(b, e, v);
  if (cell.empty() || res.ec != std::errc() || res.ptr != e)
    fail(source, line, "column '" + column + "': '" + cell.substr(0, 40) + "' is not a number");
  if (!std::isfinite(v)) fail(source, line, "column '" + column + "': value is not finite");
  return v;
}

// Splits text into lines, keeping 1-based line numbers; skips blank lines. Every row the
// writer makes ends in a newline, so a last line without one means the file was cut short.
template <class F>
void for_each_line(const std::string& text, const std::string& source, F&& f) {
  // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first column's name.
  size_t start = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0, number = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    const bool cut = nl == std::string::npos;
    if (cut) nl = text.size();
    ++number;
    std::string line = text.substr(start, nl - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (cut && !line.empty())
      fail(source, number, "last line has no line end: the file was cut short (truncated?)");
    if (!line.empty()) f(line, number);
    start = nl + 1;
  }
}

// The wheel columns (after `saturated`): Omega_1..n [rpm], us_1..n [N m], h_B_1..3 [N m s],
// unloading, L_thr_B_1..3 (the thrusters' couple over the step that follows) [N m], detumble.
std::vector<std::string> wheel_columns(int wheels) {
  std::vector<std::string> c;
  for (const char* name : {"Omega_", "us_"})
    for (int i = 1; i <= wheels; ++i) c.push_back(name + std::to_string(i));
  for (int i = 1; i <= 3; ++i) c.push_back("h_B_" + std::to_string(i));
  c.push_back(kUnloading);
  for (int i = 1; i <= 3; ++i) c.push_back("L_thr_B_" + std::to_string(i));
  c.push_back(kDetumble);
  return c;
}

// With an estimator, the last columns (after the wheels'): the estimate, the gyro, the bias
// [deg/h], the 3-sigma bound and the knowledge error [deg], NEES, tracker availability. Each
// with the factor from the engine's unit to the file's (0: a 0/1 flag).
struct EstimateColumn {
  const char* name;
  Vec3 EstimateSample::*field;  // null: a scalar
  double to_file;
};
const EstimateColumn kEstimateColumns[] = {
    {"sigma_BN_hat", &EstimateSample::sigma_BN_hat, 1.0},
    {"omega_meas_B", &EstimateSample::omega_meas_B, 1.0},
    {"bias_hat", &EstimateSample::bias_hat, 1.0 / kRadPerSecPerDegPerHour},
    {"bias", &EstimateSample::bias, 1.0 / kRadPerSecPerDegPerHour},
    {"att_3sigma", &EstimateSample::sigma3, 1.0 / kDeg},
    {"knowledge", &EstimateSample::knowledge_B, 1.0 / kDeg},
};
constexpr const char* kKnowledgeAngle = "knowledge_deg";
constexpr const char* kNees = "nees";
constexpr const char* kStarTracker = "star_tracker";
constexpr const char* kNeesAtt = "nees_att";
constexpr const char* kNeesBias = "nees_bias";
constexpr const char* kBlinding = "star_tracker_blinding";  // Blinding's code: 0 none, 1 Sun, 2 Mars, 3 both

// With [guidance] slew = "eigenaxis", the last columns: `slew` (0/1), then the frame the law
// tracks (the plan while a slew runs, else the reference): sigma_PN_1..3 [-], omega_PN_N_1..3 [rad/s].
constexpr const char* kSlew = "slew";
Vec3 Sample::*const kPlannedFields[] = {&Sample::sigma_PN, &Sample::omega_PN_N};
const char* const kPlannedVectors[] = {"sigma_PN", "omega_PN_N"};
std::vector<std::string> planned_columns() {
  std::vector<std::string> c{kSlew};
  for (const char* v : kPlannedVectors)
    for (int i = 1; i <= 3; ++i) c.push_back(std::string(v) + "_" + std::to_string(i));
  return c;
}

std::vector<std::string> estimate_columns() {
  std::vector<std::string> c;
  for (const EstimateColumn& e : kEstimateColumns)
    for (int i = 1; i <= 3; ++i) c.push_back(std::string(e.name) + "_" + std::to_string(i));
  for (const char* name : {kKnowledgeAngle, kNees, kStarTracker, kNeesAtt, kNeesBias, kBlinding}) c.push_back(name);
  return c;
}

// The Mars environment's columns (after the estimator's), in the file's order; group: the
// EnvironmentColumns flag that adds the column (null: `lit`, always with environment rows).
struct EnvironmentColumn {
  const char* name;
  double EnvironmentSample::*scalar;  // null: a vector (name_1..3)
  Vec3 EnvironmentSample::*vec;
  double to_file;  // the engine's unit -> the file's
  bool EnvironmentColumns::*group;
};
const EnvironmentColumn kEnvironmentColumns[] = {
    {"lit", &EnvironmentSample::lit, nullptr, 1.0, nullptr},
    {"L_gg_B", nullptr, &EnvironmentSample::L_gg_B, 1.0, &EnvironmentColumns::gravity_gradient},
    {"L_srp_B", nullptr, &EnvironmentSample::L_srp_B, 1.0, &EnvironmentColumns::solar_pressure},
    {"L_drag_B", nullptr, &EnvironmentSample::L_drag_B, 1.0, &EnvironmentColumns::drag},
    {"rho", &EnvironmentSample::rho, nullptr, 1.0, &EnvironmentColumns::drag},
    {"Ls_deg", &EnvironmentSample::Ls, nullptr, 1.0 / kDeg, &EnvironmentColumns::ephemeris},
    {"sun_N", nullptr, &EnvironmentSample::sun_N, 1.0, &EnvironmentColumns::ephemeris},
};

// One cell of the environment's columns: component i of a vector column (-1: a scalar).
struct EnvironmentCell {
  std::string name;
  const EnvironmentColumn* column;
  int i;
  double get(const EnvironmentSample& e) const {
    return (column->vec ? (e.*column->vec)[i] : e.*column->scalar) * column->to_file;
  }
  void set(EnvironmentSample& e, double v) const {
    (column->vec ? (e.*column->vec)[i] : e.*column->scalar) = v / column->to_file;
  }
};

std::vector<EnvironmentCell> environment_cells(const EnvironmentColumns& env) {
  std::vector<EnvironmentCell> cells;
  for (const EnvironmentColumn& c : kEnvironmentColumns) {
    if (c.group && !(env.*c.group)) continue;
    if (c.vec)
      for (int i = 0; i < 3; ++i) cells.push_back({std::string(c.name) + "_" + std::to_string(i + 1), &c, i});
    else
      cells.push_back({c.name, &c, -1});
  }
  return cells;
}

// The budgets' columns (after the environment's), in the file's order; group: the
// EnvironmentColumns flag that adds the column.
struct BudgetColumn {
  const char* name;
  double BudgetSample::*number;  // null: a flag
  bool BudgetSample::*flag;
  bool EnvironmentColumns::*group;
};
const BudgetColumn kBudgetColumns[] = {
    {"P_in", &BudgetSample::P_in, nullptr, &EnvironmentColumns::power},
    {"P_load", &BudgetSample::P_load, nullptr, &EnvironmentColumns::power},
    {"soc", &BudgetSample::soc, nullptr, &EnvironmentColumns::power},
    {"link_up", nullptr, &BudgetSample::link_up, &EnvironmentColumns::link},
    {"science", nullptr, &BudgetSample::science, &EnvironmentColumns::science},
};
std::vector<const BudgetColumn*> budget_cells(const EnvironmentColumns& env) {
  std::vector<const BudgetColumn*> cells;
  for (const BudgetColumn& c : kBudgetColumns)
    if (env.*c.group) cells.push_back(&c);
  return cells;
}

}  // namespace

EnvironmentColumns csv_environment_columns(const Scenario& s) {
  return {s.gravity_gradient, s.environment.solar_pressure, s.environment.drag, s.environment.sun == SunModel::ephemeris,
          s.power.has_value(), s.link.has_value(), s.science.has_value()};
}

std::string trajectory_csv_header(bool saturated_column, int wheels, bool estimates) {
  std::string h = "t,mode";
  for (const char* v : kVectors)
    for (int i = 1; i <= 3; ++i) h += std::string(",") + v + "_" + std::to_string(i);
  if (saturated_column || wheels > 0) h += std::string(",") + kSaturated;
  if (wheels > 0)
    for (const std::string& c : wheel_columns(wheels)) h += "," + c;
  if (estimates)
    for (const std::string& c : estimate_columns()) h += "," + c;
  return h;
}

namespace {

// Appends ",v"; the last line of defence: a CSV never carries NaN or inf (column() names it).
template <class Column>
void append_cell(std::string& line, double v, double t, Column&& column) {
  if (!std::isfinite(v))
    throw SimulationError("refusing to write a non-finite " + column() + " at t = " + format_double(t) + " s");
  line += ',';
  append_double(line, v);
}

}  // namespace

std::string format_double(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

namespace {

// The column table of a trajectory (samples, and wheel and estimate rows when not null and not
// empty), with the writer's checks of the rows.
std::vector<TrajectoryColumn> columns_of(const std::vector<Sample>& samples, const std::vector<WheelSample>* wheel_rows,
                                         const std::vector<EstimateSample>* estimate_rows, bool saturated_column,
                                         const std::vector<EnvironmentSample>* environment_rows = nullptr,
                                         const EnvironmentColumns& env = {},
                                         const std::vector<BudgetSample>* budget_rows = nullptr, bool planned = false) {
  using Kind = TrajectoryColumn::Kind;
  const int wheels = wheel_rows && !wheel_rows->empty() ? int(wheel_rows->front().Omega.size()) : 0;
  const bool estimates = estimate_rows && !estimate_rows->empty();
  const bool environment = environment_rows && !environment_rows->empty();
  const bool budget = budget_rows && !budget_rows->empty();
  for (size_t rows : {wheels > 0 ? wheel_rows->size() : samples.size(), estimates ? estimate_rows->size() : samples.size(),
                      environment ? environment_rows->size() : samples.size(), budget ? budget_rows->size() : samples.size()})
    if (rows != samples.size())
      throw SimulationError("the trajectory has " + std::to_string(rows) + " wheel, estimate, environment or budget rows for " +
                            std::to_string(samples.size()) + " samples");
  for (size_t k = 0; k < (wheels > 0 ? samples.size() : 0); ++k)
    if ((*wheel_rows)[k].Omega.size() != wheels || (*wheel_rows)[k].u_s.size() != wheels)
      throw SimulationError("the trajectory has no speeds of " + std::to_string(wheels) + " wheels at t = " +
                            format_double(samples[k].t) + " s");
  const Sample* first = samples.empty() ? nullptr : &samples.front();
  std::vector<TrajectoryColumn> cols;
  cols.push_back({"t", Kind::number, [&samples](size_t k) { return samples[k].t; }, first ? &first->t : nullptr});
  cols.push_back({"mode", Kind::mode, [&samples](size_t k) { return double(int(samples[k].mode)); }});
  for (int c = 0; c < 7; ++c)
    for (int i = 0; i < 3; ++i)
      cols.push_back({std::string(kVectors[c]) + "_" + std::to_string(i + 1), Kind::number,
                      [&samples, f = kFields[c], i](size_t k) { return (samples[k].*f)[i]; },
                      first ? &(first->*kFields[c])[i] : nullptr});
  if (saturated_column || wheels > 0)
    cols.push_back({kSaturated, Kind::flag, [&samples](size_t k) { return samples[k].saturated ? 1.0 : 0.0; }});
  if (wheels > 0) {
    const std::vector<std::string> names = wheel_columns(wheels);
    const auto& w = *wheel_rows;
    for (int i = 0; i < wheels; ++i)
      cols.push_back({names[size_t(i)], Kind::number, [&w, i](size_t k) { return w[k].Omega[i] / kRadPerSecPerRpm; }});
    for (int i = 0; i < wheels; ++i)
      cols.push_back({names[size_t(wheels + i)], Kind::number, [&w, i](size_t k) { return w[k].u_s[i]; }});
    for (int i = 0; i < 3; ++i)
      cols.push_back({names[size_t(2 * wheels + i)], Kind::number, [&w, i](size_t k) { return w[k].h_B[i]; }});
    cols.push_back({kUnloading, Kind::flag, [&w](size_t k) { return w[k].unloading ? 1.0 : 0.0; }});
    for (int i = 0; i < 3; ++i)
      cols.push_back({names[size_t(2 * wheels + 4 + i)], Kind::number, [&w, i](size_t k) { return w[k].thruster_B[i]; }});
    cols.push_back({kDetumble, Kind::flag, [&w](size_t k) { return w[k].detumbling ? 1.0 : 0.0; }});
  }
  if (estimates) {
    const std::vector<std::string> names = estimate_columns();
    const auto& e = *estimate_rows;
    size_t c = 0;
    for (const EstimateColumn& col : kEstimateColumns)
      for (int i = 0; i < 3; ++i, ++c)
        cols.push_back({names[c], Kind::number, [&e, f = col.field, to = col.to_file, i](size_t k) { return (e[k].*f)[i] * to; }});
    cols.push_back({kKnowledgeAngle, Kind::number, [&e](size_t k) { return e[k].knowledge_B.norm() / kDeg; }});
    cols.push_back({kNees, Kind::number, [&e](size_t k) { return e[k].nees; }});
    cols.push_back({kStarTracker, Kind::flag, [&e](size_t k) { return e[k].star_tracker ? 1.0 : 0.0; }});
    cols.push_back({kNeesAtt, Kind::number, [&e](size_t k) { return e[k].nees_att; }});
    cols.push_back({kNeesBias, Kind::number, [&e](size_t k) { return e[k].nees_bias; }});
    cols.push_back({kBlinding, Kind::number, [&e](size_t k) { return double(int(e[k].blinding)); }});
  }
  if (environment) {
    const auto& e = *environment_rows;
    for (EnvironmentCell& cell : environment_cells(env))
      cols.push_back({cell.name, Kind::number, [&e, cell](size_t k) { return cell.get(e[k]); }});
  }
  if (budget) {
    const auto& b = *budget_rows;
    for (const BudgetColumn* c : budget_cells(env))
      cols.push_back({c->name, c->number ? Kind::number : Kind::flag,
                      [&b, c](size_t k) { return c->number ? b[k].*c->number : b[k].*c->flag ? 1.0 : 0.0; }});
  }
  if (planned) {
    const std::vector<std::string> names = planned_columns();
    cols.push_back({kSlew, Kind::flag, [&samples](size_t k) { return samples[k].slew ? 1.0 : 0.0; }});
    for (int c = 0; c < 2; ++c)
      for (int i = 0; i < 3; ++i)
        cols.push_back({names[size_t(1 + 3 * c + i)], Kind::number,
                        [&samples, f = kPlannedFields[c], i](size_t k) { return (samples[k].*f)[i]; },
                        first ? &(first->*kPlannedFields[c])[i] : nullptr});
  }
  return cols;
}

void write_rows(std::ostream& out, const std::vector<Sample>& samples, const std::vector<TrajectoryColumn>& cols) {
  std::string line;
  for (const TrajectoryColumn& c : cols) line += (line.empty() ? "" : ",") + c.name;
  out << line << "\n";
  for (size_t k = 0; k < samples.size(); ++k) {
    line.clear();
    append_double(line, samples[k].t);
    for (size_t j = 1; j < cols.size(); ++j) {
      const TrajectoryColumn& c = cols[j];
      const double v = c.value(k);
      switch (c.kind) {
        case TrajectoryColumn::Kind::number: append_cell(line, v, samples[k].t, [&] { return c.name; }); break;
        case TrajectoryColumn::Kind::mode: line += ','; line += mode_name(Mode(int(v))); break;
        case TrajectoryColumn::Kind::flag: line += v != 0.0 ? ",1" : ",0"; break;
      }
    }
    line += '\n';
    out << line;
  }
}

}  // namespace

void write_trajectory_csv(std::ostream& out, const std::vector<Sample>& samples, bool saturated_column) {
  write_rows(out, samples, columns_of(samples, nullptr, nullptr, saturated_column));
}

void write_trajectory_csv(std::ostream& out, const Trajectory& tr, bool saturated_column, const EnvironmentColumns& env) {
  write_rows(out, tr.samples, trajectory_columns(tr, saturated_column, env));
}

std::vector<TrajectoryColumn> trajectory_columns(const Trajectory& tr, bool saturated_column, const EnvironmentColumns& env) {
  return columns_of(tr.samples, &tr.wheels, &tr.estimates, saturated_column, &tr.environment, env, &tr.budget, tr.planned);
}

void write_events_csv(std::ostream& out, const std::vector<SwitchEvent>& events) {
  write_events_csv(out, events, {});
}

std::vector<EventRow> events_csv_rows(const std::vector<SwitchEvent>& events, const std::vector<UnloadingPhase>& phases) {
  std::vector<EventRow> rows;
  // The unloading rows (time, start?) in time order, merged with the switches.
  std::vector<std::pair<double, bool>> marks;
  for (const UnloadingPhase& p : phases) {
    marks.emplace_back(p.t_start, true);
    if (p.t_stop) marks.emplace_back(*p.t_stop, false);
  }
  size_t m = 0;
  auto marks_until = [&](double t) {
    for (; m < marks.size() && marks[m].first < t; ++m)
      marks[m].second ? rows.push_back({marks[m].first, marks[m].first, kWheelsPhase, kUnloadingPhase})
                      : rows.push_back({marks[m].first, marks[m].first, kUnloadingPhase, kWheelsPhase});
  };
  for (const auto& e : events) {
    marks_until(e.t_located);
    rows.push_back({e.t_located, e.t_step, mode_name(e.from), mode_name(e.to)});
  }
  marks_until(HUGE_VAL);
  return rows;
}

void write_events_csv(std::ostream& out, const std::vector<SwitchEvent>& events,
                      const std::vector<UnloadingPhase>& phases) {
  out << "t_located_s,t_step_s,from,to\n";
  for (const EventRow& r : events_csv_rows(events, phases))
    out << format_double(r.t_located) << "," << format_double(r.t_step) << "," << r.from << "," << r.to << "\n";
}

Trajectory parse_trajectory(const std::string& text, const std::string& source, EnvironmentColumns* env_found) {
  if (text.find('\0') != std::string::npos)
    throw InputError(source + ": contains NUL bytes; not a trajectory CSV");
  Trajectory tr;
  std::vector<Sample>& samples = tr.samples;
  bool header_seen = false, saturated_column = false;
  size_t wheels = 0;
  std::vector<std::string> wheel_names;  // with wheels: their column names
  bool estimates = false;
  const std::vector<std::string> estimate_names = estimate_columns();
  const std::vector<std::string> planned_names = planned_columns();
  bool environment = false;
  EnvironmentColumns env;
  std::vector<EnvironmentCell> environment_names;
  std::vector<const BudgetColumn*> budget_names;
  std::vector<std::string> expected = split(trajectory_csv_header());
  for_each_line(text, source, [&](const std::string& line, size_t number) {
    const auto cells = split(line);
    if (!header_seen) {
      for (size_t i = 0; i < expected.size(); ++i) {
        if (i >= cells.size())
          fail(source, number, "header is missing column '" + expected[i] +
                                   "' (expected: " + trajectory_csv_header() + ")");
        if (cells[i] != expected[i])
          fail(source, number, "header column " + std::to_string(i + 1) + " is '" +
                                   excerpt(cells[i].substr(0, 40)) + "', expected '" + expected[i] + "'");
      }
      saturated_column = cells.size() > expected.size() && cells[expected.size()] == kSaturated;
      // Wheel columns follow `saturated`: as many Omega_i as wheels, then the rest in order.
      size_t next = expected.size() + saturated_column;
      // A group of optional columns, in order from `next` on.
      auto expect_columns = [&](const std::vector<std::string>& names) {
        for (const std::string& name : names) {
          if (next >= cells.size() || cells[next] != name)
            fail(source, number, "header column " + std::to_string(next + 1) + " is '" +
                                     (next < cells.size() ? excerpt(cells[next].substr(0, 40)) : std::string()) +
                                     "', expected '" + name + "'");
          ++next;
        }
      };
      for (size_t i = next; i < cells.size() && cells[i].rfind("Omega_", 0) == 0; ++i) ++wheels;
      if (wheels > 0) {
        if (!saturated_column) fail(source, number, "the wheel columns must follow the 'saturated' column");
        if (wheels > kMaxWheels)
          fail(source, number, std::to_string(wheels) + " Omega_ columns; at most " + std::to_string(kMaxWheels) + " wheels");
        wheel_names = wheel_columns(int(wheels));
        expect_columns(wheel_names);
      }
      if (next < cells.size() && cells[next] == estimate_names.front()) {
        estimates = true;
        expect_columns(estimate_names);
      }
      if (next < cells.size() && cells[next] == kEnvironmentColumns[0].name) {
        environment = true;
        // A group is there when its first column is; expect_columns checks the order.
        auto has = [&](const std::string& name) { return std::find(cells.begin() + long(next), cells.end(), name) != cells.end(); };
        env = {has("L_gg_B_1"), has("L_srp_B_1"), has("L_drag_B_1"), has("Ls_deg")};
        environment_names = environment_cells(env);
        std::vector<std::string> names;
        for (const EnvironmentCell& c : environment_names) names.push_back(c.name);
        expect_columns(names);
      }
      {
        // The budgets' groups, each there when its first column is (expect_columns checks the order).
        auto has = [&](const char* name) { return std::find(cells.begin() + long(next), cells.end(), name) != cells.end(); };
        env.power = has("P_in");
        env.link = has("link_up");
        env.science = has("science");
        budget_names = budget_cells(env);
        std::vector<std::string> names;
        for (const BudgetColumn* c : budget_names) names.push_back(c->name);
        expect_columns(names);
      }
      if (next < cells.size() && cells[next] == kSlew) {
        tr.planned = true;
        expect_columns(planned_names);
      }
      if (cells.size() > next)
        fail(source, number, "unknown extra column " + quoted_excerpt(cells[next], 40));
      header_seen = true;
      return;
    }
    const size_t first_estimate = kColumns + saturated_column + (wheels > 0 ? wheel_names.size() : 0);
    const size_t first_environment = first_estimate + (estimates ? estimate_names.size() : 0);
    const size_t first_budget = first_environment + environment_names.size();
    const size_t first_planned = first_budget + budget_names.size();
    const size_t columns = first_planned + (tr.planned ? planned_names.size() : 0);
    if (cells.size() != columns)
      fail(source, number, "row has " + std::to_string(cells.size()) + " cells, expected " +
                               std::to_string(columns) + " (truncated file?)");
    Sample s{};
    s.t = parse_number(cells[0], source, number, "t");
    try {
      s.mode = mode_from_name(cells[1]);
    } catch (const InputError& e) {
      fail(source, number, std::string("column 'mode': ") + e.what());
    }
    int c = 2;
    for (auto field : kFields)
      for (int i = 0; i < 3; ++i, ++c)
        (s.*field)[i] = parse_number(cells[c], source, number, expected[c]);
    if (saturated_column) {
      if (cells[kColumns] != "0" && cells[kColumns] != "1")
        fail(source, number, std::string("column '") + kSaturated + "': '" + cells[kColumns].substr(0, 40) +
                                 "' must be 0 or 1");
      s.saturated = cells[kColumns] == "1";
    }
    if (wheels > 0) {
      const int n = int(wheels);
      const size_t at = kColumns + 1;
      const std::vector<std::string>& names = wheel_names;
      WheelSample& w = tr.wheels.emplace_back();
      w.Omega.resize(n);
      w.u_s.resize(n);
      for (int i = 0; i < n; ++i) w.Omega[i] = parse_number(cells[at + i], source, number, names[i]) * kRadPerSecPerRpm;
      for (int i = 0; i < n; ++i) w.u_s[i] = parse_number(cells[at + n + i], source, number, names[n + i]);
      for (int i = 0; i < 3; ++i) w.h_B[i] = parse_number(cells[at + 2 * n + i], source, number, names[2 * n + i]);
      auto flag = [&](const std::string& u, const char* name) {
        if (u != "0" && u != "1") fail(source, number, std::string("column '") + name + "': '" + u.substr(0, 40) + "' must be 0 or 1");
        return u == "1";
      };
      w.unloading = flag(cells[at + 2 * n + 3], kUnloading);
      for (int i = 0; i < 3; ++i) w.thruster_B[i] = parse_number(cells[at + 2 * n + 4 + i], source, number, names[2 * n + 4 + i]);
      w.detumbling = flag(cells[at + 2 * n + 7], kDetumble);
    }
    if (estimates) {
      EstimateSample& e = tr.estimates.emplace_back();
      size_t at = first_estimate;
      for (const EstimateColumn& col : kEstimateColumns)
        for (int i = 0; i < 3; ++i, ++at)
          (e.*col.field)[i] = parse_number(cells[at], source, number, estimate_names[at - first_estimate]) / col.to_file;
      at += 1;  // knowledge_deg: the norm of knowledge_1..3, recomputed when needed
      e.nees = parse_number(cells[at], source, number, kNees);
      const std::string& flag = cells[at + 1];
      if (flag != "0" && flag != "1")
        fail(source, number, std::string("column '") + kStarTracker + "': '" + flag.substr(0, 40) + "' must be 0 or 1");
      e.star_tracker = flag == "1";
      e.nees_att = parse_number(cells[at + 2], source, number, kNeesAtt);
      e.nees_bias = parse_number(cells[at + 3], source, number, kNeesBias);
      const std::string& code = cells[at + 4];
      if (code != "0" && code != "1" && code != "2" && code != "3")
        fail(source, number, std::string("column '") + kBlinding + "': '" + code.substr(0, 40) +
                                 "' must be 0 (none), 1 (Sun), 2 (Mars) or 3 (both)");
      e.blinding = Blinding(code[0] - '0');
      if (e.star_tracker != (e.blinding == Blinding::none))
        fail(source, number, std::string("column '") + kBlinding + "': " + code + " contradicts " + kStarTracker + " = " + flag);
    }
    if (environment) {
      EnvironmentSample& e = tr.environment.emplace_back();
      for (size_t j = 0; j < environment_names.size(); ++j)
        environment_names[j].set(e, parse_number(cells[first_environment + j], source, number, environment_names[j].name));
    }
    if (!budget_names.empty()) {
      BudgetSample& b = tr.budget.emplace_back();
      for (size_t j = 0; j < budget_names.size(); ++j) {
        const BudgetColumn& col = *budget_names[j];
        const std::string& cell = cells[first_budget + j];
        if (col.number) {
          b.*col.number = parse_number(cell, source, number, col.name);
        } else {
          if (cell != "0" && cell != "1")
            fail(source, number, std::string("column '") + col.name + "': '" + cell.substr(0, 40) + "' must be 0 or 1");
          b.*col.flag = cell == "1";
        }
      }
    }
    if (tr.planned) {
      const std::string& flag = cells[first_planned];
      if (flag != "0" && flag != "1")
        fail(source, number, std::string("column '") + kSlew + "': '" + flag.substr(0, 40) + "' must be 0 or 1");
      s.slew = flag == "1";
      size_t at = first_planned + 1;
      for (auto field : kPlannedFields)
        for (int i = 0; i < 3; ++i, ++at) (s.*field)[i] = parse_number(cells[at], source, number, planned_names[at - first_planned]);
    }
    if (!samples.empty() && !(s.t > samples.back().t))
      fail(source, number, "column 't': times must increase (" + format_double(s.t) +
                               " after " + format_double(samples.back().t) + ")");
    samples.push_back(s);
  });
  if (!header_seen) throw InputError(source + ": empty file; expected a trajectory CSV with header " + trajectory_csv_header());
  if (samples.empty()) throw InputError(source + ": no data rows after the header");
  if (env_found) *env_found = env;
  return tr;
}

std::vector<Sample> parse_trajectory_csv(const std::string& text, const std::string& source) {
  return std::move(parse_trajectory(text, source).samples);
}

Trajectory read_trajectory(const std::string& path, EnvironmentColumns* env) {
  return parse_trajectory(read_file(path, "trajectory CSV", kMaxTrajectoryCsvBytes), path, env);
}

std::vector<Sample> read_trajectory_csv(const std::string& path) { return std::move(read_trajectory(path).samples); }

namespace {

// The trajectory's mode column must be what the events say: before the first switch the first
// event's `from`, from each switch's t_step on its `to`. Names the event line that disagrees.
void check_events_match_modes(const std::vector<SwitchEvent>& events, const std::vector<size_t>& lines,
                              const std::vector<Sample>& samples, const std::string& source) {
  const double t0 = samples.front().t, t1 = samples.back().t;
  for (size_t i = 0; i < events.size(); ++i)
    for (double t : {events[i].t_located, events[i].t_step})
      if (t < t0 || t > t1)
        fail(source, lines[i], "switch time " + format_double(t) + " s lies outside the trajectory's " +
                                   format_double(t0) + " .. " + format_double(t1) +
                                   " s: is this the events file of that trajectory?");
  size_t next = 0;  // events[next] is the first not yet in force
  for (const Sample& smp : samples) {
    while (next < events.size() && events[next].t_step <= smp.t) ++next;
    const Mode expected = next > 0 ? events[next - 1].to : events.empty() ? samples.front().mode : events[0].from;
    if (smp.mode == expected) continue;
    const size_t line = next > 0 ? lines[next - 1] : events.empty() ? 1 : lines[0];
    fail(source, line, std::string("the trajectory's mode at t = ") + format_double(smp.t) + " s is '" +
                           mode_name(smp.mode) + "', but the switch events say '" + mode_name(expected) +
                           "': is this the events file of that trajectory?");
  }
}

}  // namespace

EventsFile parse_events_file(const std::string& text, const std::string& source,
                             const std::vector<Sample>* trajectory) {
  EventsFile file;
  std::vector<SwitchEvent>& events = file.switches;
  std::vector<UnloadingPhase>& phases = file.unloading;
  std::vector<size_t> lines;
  bool header_seen = false;
  for_each_line(text, source, [&](const std::string& line, size_t number) {
    const auto cells = split(line);
    if (!header_seen) {
      if (line != "t_located_s,t_step_s,from,to")
        fail(source, number, "header must be t_located_s,t_step_s,from,to");
      header_seen = true;
      return;
    }
    if (cells.size() != 4) fail(source, number, "row must have 4 cells");
    const bool starts = cells[2] == kWheelsPhase && cells[3] == kUnloadingPhase;
    if (starts || (cells[2] == kUnloadingPhase && cells[3] == kWheelsPhase)) {
      const double t = parse_number(cells[0], source, number, "t_located_s");
      if (parse_number(cells[1], source, number, "t_step_s") != t)
        fail(source, number, "an unloading row has t_step_s = t_located_s (the sample at which it starts or stops)");
      const bool open = !phases.empty() && !phases.back().t_stop;
      if (starts == open)
        fail(source, number, starts ? "unloading starts again before it stopped" : "unloading stops before it started");
      const double last = phases.empty() ? -HUGE_VAL : phases.back().t_stop.value_or(phases.back().t_start);
      if (!(t > last))
        fail(source, number, "unloading rows must be in time order: " + format_double(t) + " s after " + format_double(last) + " s");
      if (starts) phases.push_back({t, std::nullopt});
      else phases.back().t_stop = t;
      return;
    }
    SwitchEvent e{};
    e.t_located = parse_number(cells[0], source, number, "t_located_s");
    e.t_step = parse_number(cells[1], source, number, "t_step_s");
    try {
      e.from = mode_from_name(cells[2]);
      e.to = mode_from_name(cells[3]);
    } catch (const InputError& err) {
      fail(source, number, err.what());
    }
    // The switch rules of the simulator: a real change, used at or after its crossing, in time
    // order, each leaving the mode the previous one entered.
    if (e.from == e.to) fail(source, number, std::string("switches from '") + mode_name(e.from) + "' to itself");
    if (e.t_step < e.t_located)
      fail(source, number, "t_step_s " + format_double(e.t_step) + " is before t_located_s " +
                               format_double(e.t_located) + ": the controller cannot switch before the crossing");
    if (!events.empty()) {
      const SwitchEvent& p = events.back();
      if (!(e.t_located > p.t_located) || e.t_step < p.t_step)
        fail(source, number, "switches must be in time order: t_located_s " + format_double(e.t_located) +
                                 " after " + format_double(p.t_located));
      if (e.from != p.to)
        fail(source, number, std::string("switches from '") + mode_name(e.from) +
                                 "', but the switch before it went to '" + mode_name(p.to) + "'");
    }
    events.push_back(e);
    lines.push_back(number);
  });
  if (!header_seen) throw InputError(source + ": empty events file");
  if (trajectory && !trajectory->empty()) check_events_match_modes(events, lines, *trajectory, source);
  return file;
}

std::vector<SwitchEvent> parse_events_csv(const std::string& text, const std::string& source,
                                          const std::vector<Sample>* trajectory) {
  return std::move(parse_events_file(text, source, trajectory).switches);
}

EventsFile read_events_file(const std::string& path, const std::vector<Sample>* trajectory) {
  return parse_events_file(read_file(path, "switch events CSV", kMaxEventsCsvBytes), path, trajectory);
}

std::vector<SwitchEvent> read_events_csv(const std::string& path, const std::vector<Sample>* trajectory) {
  return std::move(read_events_file(path, trajectory).switches);
}

std::string events_path_for(const std::string& csv_path) {
  const std::string ext = ".csv";
  if (csv_path.size() > ext.size() && csv_path.compare(csv_path.size() - ext.size(), ext.size(), ext) == 0)
    return csv_path.substr(0, csv_path.size() - ext.size()) + "_events.csv";
  return csv_path + "_events.csv";
}

}  // namespace marsadcs
