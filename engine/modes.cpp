#include "modes.hpp"

#include "engine/demand.hpp"
#include "orbit.hpp"
#include "scenario.hpp"

namespace marsadcs {
namespace {

Reference sun_row(const ReferenceContext&, const OrbitPoint&, double) { return sun_reference(); }

Reference nadir_row(const ReferenceContext& ctx, const OrbitPoint& lmo_t, double) {
  return nadir_reference(lmo_t, ctx.lmo.theta_dot());
}

Reference gmo_row(const ReferenceContext& ctx, const OrbitPoint& lmo_t, double t) {
  return gmo_reference(lmo_t, ctx.gmo.at(t), ctx.s.modes.gmo_secondary_axis, t);
}

}  // namespace

const std::vector<ModeInfo>& mode_table() {
  static const std::vector<ModeInfo> table{
      {Mode::sun, "sun", "Sun pointing", "Sun", "SUN POINTING", "sun", "R_s",
       "b3 (solar array normal) towards the Sun +n2, b1 along -n1", {240, 160, 32}, sun_row},
      {Mode::nadir, "nadir", "Nadir pointing", "Nadir", "NADIR POINTING", "nadir", "R_n",
       "b1 (sensors) towards nadir, b2 along the velocity", {32, 156, 196}, nadir_row},
      {Mode::gmo, "gmo", "GMO pointing", "GMO", "GMO COMM POINTING", "gmo (comm)", "R_c",
       "-b1 (antenna) towards the GMO craft", {196, 72, 200}, gmo_row},
      {Mode::none, "none", "Torque-free", "none", "NO CONTROL (torque-free)", "none", "N",
       "no reference (N itself) and no control torque", {140, 140, 140}, nullptr},
  };
  return table;
}

const ModeInfo& mode_info(Mode m) {
  // Indexed by the enum value (the per-step loop asks for the active mode's reference each step).
  // Sized by the table itself: a row per enum value, the values 0..N-1.
  static const std::vector<const ModeInfo*> by_mode = [] {
    std::vector<const ModeInfo*> index(mode_table().size(), nullptr);
    for (const ModeInfo& row : mode_table()) {
      const auto i = static_cast<std::size_t>(row.mode);
      MARSADCS_DEMAND(i < index.size() && !index[i], "the Mode values are 0..N-1, one row each in mode_table()");
      index[i] = &row;
    }
    return index;
  }();
  const auto i = static_cast<std::size_t>(m);
  MARSADCS_DEMAND(i < by_mode.size(), "every Mode has a row in mode_table()");
  return *by_mode[i];
}

const std::vector<Mode>& pointing_modes() {
  static const std::vector<Mode> modes = [] {
    std::vector<Mode> out;
    for (const ModeInfo& row : mode_table())
      if (row.reference) out.push_back(row.mode);
    return out;
  }();
  return modes;
}

const char* mode_name(Mode m) { return mode_info(m).name; }

Mode mode_from_name(const std::string& n) {
  std::string allowed;
  for (const ModeInfo& row : mode_table()) {
    if (n == row.name) return row.mode;
    if (!allowed.empty()) allowed += ", ";
    allowed += row.name;
  }
  throw InputError("unknown mode '" + n + "' (allowed: " + allowed + ")");
}

}  // namespace marsadcs
