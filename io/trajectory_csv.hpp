#pragma once
/// Trajectory CSV (columns in the README's "Outputs" section): header
///   t,mode,sigma_BN_1..3,omega_BN_B_1..3,sigma_BR_1..3,omega_BR_B_1..3,u_B_1..3,r_LMO_N_1..3,r_GMO_N_1..3
/// units t [s], omega [rad/s], u [N m], r [km]; numbers in shortest round-trip form.
/// Switch events file (mission): header t_located_s,t_step_s,from,to.
#include <cstdint>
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

/// saturated_column: add the `saturated` column (0/1: the actuator limit clipped u_B), written
/// only for a scenario with a torque limit so that other CSVs stay as they were. A trajectory
/// with wheel rows (Trajectory::wheels) adds `saturated` and the wheel columns.
void write_trajectory_csv(std::ostream& out, const Trajectory& tr, bool saturated_column = false);
/// The samples alone (no wheel columns).
void write_trajectory_csv(std::ostream& out, const std::vector<Sample>& samples, bool saturated_column = false);

/// Whether the writer adds the `saturated` column for a scenario.
inline bool csv_saturated_column(const Scenario& s) { return s.max_torque.has_value() || s.wheels.has_value(); }
void write_events_csv(std::ostream& out, const std::vector<SwitchEvent>& events);

/// Parses a trajectory CSV, with or without the `saturated` column (without: saturated = false)
/// and the wheel columns (into Trajectory::wheels, Omega read back in rad/s; read_trajectory).
/// InputError "FILE:LINE: ..." on a missing/unknown column, a short row, a non-numeric or
/// non-finite cell, a saturated cell other than 0 or 1, an unknown mode, times not increasing,
/// or no rows.
Trajectory read_trajectory(const std::string& path);
Trajectory parse_trajectory(const std::string& text, const std::string& source);
/// The samples alone of read_trajectory / parse_trajectory.
std::vector<Sample> read_trajectory_csv(const std::string& path);
std::vector<Sample> parse_trajectory_csv(const std::string& text, const std::string& source);

/// Largest trajectory CSV read: one row per step of the longest run a scenario may ask for
/// (kMaxSteps + 1 rows) at 1100 bytes a row (the writer's longest, 582 without wheels: 23 numbers
/// of at most 24 characters, a mode name and the commas; with 8 wheels 19 more numbers and two
/// flags: 1061).
inline constexpr std::uint64_t kMaxTrajectoryCsvBytes = (kMaxSteps + 2) * 1100;
/// Largest events CSV read: at most one switch per step, 64 bytes a row.
inline constexpr std::uint64_t kMaxEventsCsvBytes = (kMaxSteps + 2) * 64;

/// Parses a switch events CSV. InputError "FILE:LINE: ..." besides the trajectory's cases: a
/// switch from a mode to itself, t_step before t_located, switches out of time order or not
/// leaving the mode the previous switch entered. With the trajectory: a switch time outside its
/// span, or a mode column that disagrees with the switches (before the first switch its `from`,
/// from each t_step on its `to`).
std::vector<SwitchEvent> read_events_csv(const std::string& path,
                                         const std::vector<Sample>* trajectory = nullptr);
std::vector<SwitchEvent> parse_events_csv(const std::string& text, const std::string& source,
                                          const std::vector<Sample>* trajectory = nullptr);

/// "dir/mission.csv" -> "dir/mission_events.csv".
std::string events_path_for(const std::string& csv_path);

/// Shortest round-trip decimal text of a double.
std::string format_double(double v);

}  // namespace marsadcs
