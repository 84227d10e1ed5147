#pragma once
/// Trajectory CSV (columns in the README's "Outputs" section): header
///   t,mode,sigma_BN_1..3,omega_BN_B_1..3,sigma_BR_1..3,omega_BR_B_1..3,u_B_1..3,r_LMO_N_1..3,r_GMO_N_1..3
/// units t [s], omega [rad/s], u [N m], r [km]; numbers in shortest round-trip form.
/// Switch events file (mission): header t_located_s,t_step_s,from,to; with [momentum] also the
/// unloading phases (see write_events_csv).
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/simulate.hpp"

namespace marsadcs {

/// The trajectory header line (no newline); with `,saturated` at the end when asked, and with
/// wheels > 0 also (after saturated) Omega_1..n [rpm], us_1..n [N m], h_B_1..3 [N m s], unloading.
/// With estimates the estimator's columns last: sigma_BN_hat_1..3, omega_meas_B_1..3 [rad/s],
/// bias_hat_1..3 and bias_1..3 [deg/h], att_3sigma_1..3 and knowledge_1..3 [deg], knowledge_deg,
/// nees, star_tracker (0/1).
std::string trajectory_csv_header(bool saturated_column = false, int wheels = 0, bool estimates = false);

/// The Mars environment's columns (last, after the estimator's), written only when the trajectory
/// carries environment rows (Trajectory::environment: a scenario with [environment] keys on):
/// `lit` (the lit fraction nu [-]) always, then `L_gg_B_1..3` with gravity_gradient,
/// `L_srp_B_1..3` with solar_pressure, `L_drag_B_1..3` and `rho` [kg/m^3] with drag (torques
/// [N m]), `Ls_deg` [deg] and `sun_N_1..3` (unit Mars -> Sun in N) with sun = "ephemeris".
/// The budgets' columns (after the environment's, written only when the trajectory carries budget
/// rows, Trajectory::budget): `P_in`, `P_load` [W] and `soc` [-] with [power], `link_up` (0/1)
/// with [link], `science` (0/1) with [science]; their flags ride in the same struct.
struct EnvironmentColumns {
  bool gravity_gradient = false, solar_pressure = false, drag = false, ephemeris = false;
  bool power = false, link = false, science = false;  // the budgets' groups
};
/// The environment and budget column groups a scenario's CSV carries (with its rows).
EnvironmentColumns csv_environment_columns(const Scenario& s);

/// saturated_column: add the `saturated` column (0/1: the actuator limit clipped u_B), written
/// only for a scenario with a torque limit so that other CSVs stay as they were. A trajectory
/// with wheel rows (Trajectory::wheels) adds `saturated` and the wheel columns.
void write_trajectory_csv(std::ostream& out, const Trajectory& tr, bool saturated_column = false,
                          const EnvironmentColumns& env = {});
/// The samples alone (no wheel columns).
void write_trajectory_csv(std::ostream& out, const std::vector<Sample>& samples, bool saturated_column = false);

/// One column of the trajectory CSV as the writer fills it: the one table behind its rows and
/// the Python module's columns (names as in trajectory_csv_header).
struct TrajectoryColumn {
  enum class Kind { number, mode, flag };  // a number; the mode's name; 0 or 1
  std::string name;
  Kind kind = Kind::number;
  /// Row k in the file's units (mode: the Mode as a number; flag: 0 or 1).
  std::function<double(std::size_t k)> value;
  /// A Sample member written unscaled: its address in sample 0 (row k lies k * sizeof(Sample)
  /// bytes further; a view needs no copy); else null.
  const double* sample_member = nullptr;
};

/// The columns write_trajectory_csv(out, tr, saturated_column) writes, in its order; they refer
/// to tr, which must outlive them. SimulationError when the wheel or estimate rows do not match
/// the samples (the writer's checks).
std::vector<TrajectoryColumn> trajectory_columns(const Trajectory& tr, bool saturated_column = false,
                                                const EnvironmentColumns& env = {});

/// Whether the writer adds the `saturated` column for a scenario.
inline bool csv_saturated_column(const Scenario& s) { return s.max_torque.has_value() || s.wheels.has_value(); }
void write_events_csv(std::ostream& out, const std::vector<SwitchEvent>& events);

/// The phase names of the events file's unloading rows: a start row goes from kWheelsPhase to
/// kUnloadingPhase, a stop row back.
inline constexpr const char* kWheelsPhase = "wheels";
inline constexpr const char* kUnloadingPhase = "unloading";

/// One row of the events file.
struct EventRow {
  double t_located, t_step;  // [s]
  const char* from;
  const char* to;
};
/// The rows write_events_csv(out, events, phases) writes after its header, in its order.
std::vector<EventRow> events_csv_rows(const std::vector<SwitchEvent>& events, const std::vector<UnloadingPhase>& phases);

/// The events file with unloading phases: the switch rows and, for each phase, a start row
/// `t,t,wheels,unloading` and a stop row `t,t,unloading,wheels` (t_located_s = t_step_s = the
/// sample time; no stop row for a phase still running at the end), all in time order (a switch
/// before an unloading row at the same time). Without phases, exactly write_events_csv's bytes.
void write_events_csv(std::ostream& out, const std::vector<SwitchEvent>& events,
                      const std::vector<UnloadingPhase>& phases);

/// Parses a trajectory CSV, with or without the `saturated` column (without: saturated = false)
/// and the wheel columns (into Trajectory::wheels, Omega read back in rad/s; read_trajectory),
/// the estimator's and the environment's (into Trajectory::environment; a group absent from the
/// file keeps EnvironmentSample's defaults; env, when given, gets the groups found).
/// InputError "FILE:LINE: ..." on a missing/unknown column, a short row, a non-numeric or
/// non-finite cell, a saturated cell other than 0 or 1, an unknown mode, times not increasing,
/// or no rows.
Trajectory read_trajectory(const std::string& path, EnvironmentColumns* env = nullptr);
Trajectory parse_trajectory(const std::string& text, const std::string& source, EnvironmentColumns* env = nullptr);
/// The samples alone of read_trajectory / parse_trajectory.
std::vector<Sample> read_trajectory_csv(const std::string& path);
std::vector<Sample> parse_trajectory_csv(const std::string& text, const std::string& source);

/// Largest trajectory CSV read: one row per step of the longest run a scenario may ask for
/// (kMaxSteps + 1 rows) at 2100 bytes a row (the writer's longest: 582 without wheels, 23 numbers
/// of at most 24 characters, a mode name and the commas; 8 wheels add 19 numbers and two flags,
/// the estimator 20 numbers and a flag, the environment 15 numbers: 77 numbers, about 1950; the
/// budgets 3 numbers and two flags more, about 2030).
inline constexpr std::uint64_t kMaxTrajectoryCsvBytes = (kMaxSteps + 2) * 2100;
/// Largest events CSV read: at most one switch and one unloading row per step, 72 bytes a row
/// (two times of at most 24 characters, "unloading,wheels" and the commas).
inline constexpr std::uint64_t kMaxEventsCsvBytes = (kMaxSteps + 2) * 2 * 72;

/// Parses a switch events CSV. InputError "FILE:LINE: ..." besides the trajectory's cases: a
/// switch from a mode to itself, t_step before t_located, switches out of time order or not
/// leaving the mode the previous switch entered. With the trajectory: a switch time outside its
/// span, or a mode column that disagrees with the switches (before the first switch its `from`,
/// from each t_step on its `to`).
/// The unloading rows are read into their phases (EventsFile); besides the checks above, an
/// unloading row must have t_step_s = t_located_s, start and stop rows must alternate (a start
/// first), in time order.
struct EventsFile {
  std::vector<SwitchEvent> switches;
  std::vector<UnloadingPhase> unloading;
};
EventsFile read_events_file(const std::string& path, const std::vector<Sample>* trajectory = nullptr);
EventsFile parse_events_file(const std::string& text, const std::string& source,
                             const std::vector<Sample>* trajectory = nullptr);
/// The switches alone of read_events_file / parse_events_file.
std::vector<SwitchEvent> read_events_csv(const std::string& path,
                                         const std::vector<Sample>* trajectory = nullptr);
std::vector<SwitchEvent> parse_events_csv(const std::string& text, const std::string& source,
                                          const std::vector<Sample>* trajectory = nullptr);

/// "dir/mission.csv" -> "dir/mission_events.csv".
std::string events_path_for(const std::string& csv_path);

/// Shortest round-trip decimal text of a double.
std::string format_double(double v);

}  // namespace marsadcs
