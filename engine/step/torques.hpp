#pragma once
/// Environment torques as contributors to the step (README "Environment torques"): physics, so
/// each is evaluated at every RK4 stage from that stage's attitude and time, unlike the held
/// commands. A new torque is one contributor file (engine/environment/) and one row of the table
/// in engine/step/torques.cpp.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/scenario.hpp"

namespace marsadcs {

/// One source of torque on the body.
class TorqueContributor {
 public:
  virtual ~TorqueContributor() = default;
  /// Called once before the stages of the step [t, t + h]: whatever depends on time alone,
  /// tabulated at stage 0: t, 1: t + h/2, 2: t + h.
  virtual void begin_step(double t, double h) = 0;
  /// The torque in B [N m] at the stage (0, 1, 2 as above) for the stage's attitude [BN].
  virtual Vec3 torque(int stage, const Mat3& dcm_BN) const = 0;
  /// Whether torque() reads dcm_BN (a body-fixed torque does not).
  virtual bool needs_attitude() const { return true; }
};

/// A row of the contributor table: the name used in messages and logs, the key that fixes it,
/// and the factory (null when the scenario leaves the torque off).
/// Which logged column a source's torque goes to (EnvironmentSample; none: not logged apart).
enum class TorqueLog { none, gravity_gradient, solar_pressure, drag };

struct TorqueSource {
  std::string name;  // "the gravity-gradient torque"
  std::string fix;   // "check [mars] mu and radius, the orbits and the inertia"
  TorqueLog log = TorqueLog::none;
  std::unique_ptr<TorqueContributor> model;
};

/// Whether any environment torque acts on the scenario's craft (outside the torque-free case):
/// asked of the contributor table itself, the one home of which torques a scenario turns on.
bool any_environment_torque(const Scenario& s);

/// The environment torques of a scenario's case, summed in table order (never any in the
/// torque-free case).
class TorqueSet {
 public:
  TorqueSet(const Scenario& s, bool torque_free);
  bool empty() const { return sources_.empty(); }
  const std::vector<TorqueSource>& sources() const { return sources_; }
  /// Each contributor's begin_step; a second call for the same step (the log's, then the
  /// step's own) does nothing, since what begin_step tabulates depends on (t, h) alone.
  void begin_step(double t, double h) {
    if (t == begun_t_ && h == begun_h_) return;
    for (TorqueSource& src : sources_) src.model->begin_step(t, h);
    begun_t_ = t;
    begun_h_ = h;
  }
  /// The sum at the stage for the attitude sigma_BN [N m].
  Vec3 at(int stage, const Vec3& sigma_BN) const;

 private:
  std::vector<TorqueSource> sources_;
  bool needs_attitude_ = false;
  double begun_t_ = std::numeric_limits<double>::quiet_NaN(), begun_h_ = 0.0;  // the step begun last
};

}  // namespace marsadcs
