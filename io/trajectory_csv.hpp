#pragma once
/// Trajectory CSV (columns in the README's "Outputs" section): header
///   t,mode,sigma_BN_1..3,omega_BN_B_1..3,sigma_BR_1..3,omega_BR_B_1..3,u_B_1..3,r_LMO_N_1..3,r_GMO_N_1..3
/// units t [s], omega [rad/s], u [N m], r [km]; numbers in shortest round-trip form.
/// Switch events file (mission): header t_located_s,t_step_s,from,to.
#include <ostream>
#include <string>
#include <vector>

#include "engine/simulate.hpp"

namespace marsadcs {

/// The trajectory header line (no newline).
std::string trajectory_csv_header();

void write_trajectory_csv(std::ostream& out, const std::vector<Sample>& samples);
void write_events_csv(std::ostream& out, const std::vector<SwitchEvent>& events);

/// Parses a trajectory CSV. InputError "FILE:LINE: ..." on a missing/unknown column, a short
/// row, a non-numeric or non-finite cell, an unknown mode, times not increasing, or no rows.
std::vector<Sample> read_trajectory_csv(const std::string& path);
std::vector<Sample> parse_trajectory_csv(const std::string& text, const std::string& source);

std::vector<SwitchEvent> read_events_csv(const std::string& path);
std::vector<SwitchEvent> parse_events_csv(const std::string& text, const std::string& source);

/// "dir/mission.csv" -> "dir/mission_events.csv".
std::string events_path_for(const std::string& csv_path);

/// Shortest round-trip decimal text of a double.
std::string format_double(double v);

}  // namespace marsadcs
