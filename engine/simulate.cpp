#include "simulate.hpp"

#include <cmath>
#include <cstdio>

#include "demand.hpp"
#include "diagnosis.hpp"
#include "environment/environment_log.hpp"
#include "estimation/navigation.hpp"
#include "flight/momentum_management.hpp"
#include "flight/wheel_allocation.hpp"
#include "guidance/guidance.hpp"
#include "mrp.hpp"
#include "step/body.hpp"
#include "step/torques.hpp"

namespace marsadcs {

std::string case_name(Case c) {
  if (c.mission) return "mission";
  return c.is_free() ? "free" : mode_name(c.mode);
}

std::string case_title(Case c) {
  if (c.mission) return "Full mission";
  return c.is_free() ? "Torque-free motion" : mode_info(c.mode).label;
}

const std::vector<Case>& all_cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> out;
    for (Mode m : pointing_modes()) out.push_back(Case::single(m));
    out.push_back(Case::full_mission());
    out.push_back(Case::free());
    return out;
  }();
  return cases;
}

Case case_from_name(const std::string& n) {
  std::string allowed;
  for (Case c : all_cases()) {
    if (n == case_name(c)) return c;
    if (!allowed.empty()) allowed += ", ";
    allowed += case_name(c);
  }
  throw InputError("unknown case '" + n + "' (allowed: " + allowed + ")");
}

double case_duration(const Scenario& s, Case c) {
  return c.mission ? s.mission_duration : s.mode_duration;
}

Mode mission_mode_at(const Scenario& s, double t) {
  const Orbit lmo = scenario_orbit(s, s.lmo), gmo = scenario_orbit(s, s.gmo);
  return select_mode_at(s, lmo.r_N(t), gmo.r_N(t), t);
}

std::vector<SwitchEvent> locate_switches(const Scenario& s, double t0, double t1, double dt) {
  const Orbit lmo = scenario_orbit(s, s.lmo), gmo = scenario_orbit(s, s.gmo);
  auto mode_at = [&](double t) { return select_mode_at(s, lmo.r_N(t), gmo.r_N(t), t); };
  std::vector<SwitchEvent> out;
  Mode prev = mode_at(t0);
  double t_prev = t0;
  for (long k = 1;; ++k) {
    const double t = std::min(t0 + k * dt, t1);
    const Mode m = mode_at(t);
    if (m != prev) {
      // Bisection on "mode still equals prev"; 1e-7 s is far below the 1 ms reported.
      double a = t_prev, b = t;
      while (b - a > 1e-7) {
        const double mid = 0.5 * (a + b);
        (mode_at(mid) == prev ? a : b) = mid;
      }
      out.push_back({0.5 * (a + b), t, prev, m});
      prev = m;
    }
    t_prev = t;
    if (t >= t1) break;
  }
  return out;
}

namespace {


// What the control law is given beyond the truth: with an estimator the state it acts on, and
// for a plug-in of ABI 2 the filter and the wheels (each null when the scenario has none).
struct LawInputs {
  const AttitudeState* known = nullptr;  // the estimate (sigma_BN_hat, gyro rate - bias_hat)
  const Navigation* navigation = nullptr;
  const WheelPlant* plant = nullptr;
  const WheelVec* Omega = nullptr;
};

AttitudeState attitude(const StepState& x) { return {x.sigma_BN, x.omega_BN_B}; }

// Everything evaluated at the start of a step.
class StepModel {
 public:
  StepModel(const Scenario& s, Case c)
      : s_(s),
        c_(c),
        lmo_(scenario_orbit(s, s.lmo)),
        gmo_(scenario_orbit(s, s.gmo)),
        law_(scenario_gains(s), s.plugin),
        cos_comm_angle_(std::cos(s.modes.comm_angle)) {
    if (s.guidance.slew != SlewGuidance::Slew::step) guide_.emplace(s);
  }

  /// h: the length of the step that follows (the plug-in's dt).
  /// The logged errors are the truth's; the torque comes from what the law is given (law): with
  /// an estimator (law.known) the law acts on the estimate.
  void evaluate(double t, double h, const StepState& x, Sample& out, const LawInputs& law) {
    // The GMO's frame and velocity are needed in comm mode only; its position always (mode rule).
    const OrbitPoint p_lmo = lmo_.at(t);
    out.t = t;
    out.sigma_BN = x.sigma_BN;
    out.omega_BN_B = x.omega_BN_B;
    out.r_LMO_N = p_lmo.r_N;
    out.r_GMO_N = gmo_.r_N(t);
    out.mode = mode_for(p_lmo.r_N, out.r_GMO_N, t);
    if (out.mode == Mode::none) {
      out.sigma_BR = x.sigma_BN;
      out.omega_BR_B = x.omega_BN_B;
      out.u_B.setZero();
      out.saturated = false;
      return;
    }
    const Reference ref = reference(out.mode, p_lmo, t);
    // Attitude errors (Eq. 22-25).
    const Mat3 dcm_BN = mrp_to_dcm(x.sigma_BN);
    out.sigma_BR = dcm_to_mrp(dcm_BN * ref.dcm_RN.transpose());
    out.omega_BR_B = x.omega_BN_B - dcm_BN * ref.omega_RN_N;
    // [guidance] slew = "eigenaxis": the law tracks the plan P (from what the craft knows); the
    // logged errors stay the reference's.
    std::optional<PlannedReference> planned;
    if (guide_) {
      const Mat3 dcm_BN_known = law.known ? mrp_to_dcm(law.known->sigma_BN) : dcm_BN;
      planned = guide_->track(t, h, out.mode, dcm_BN_known, law.known ? law.known->omega_BN_B : x.omega_BN_B, ref,
                              omega_dot_RN_N(out.mode, t, ref));
      out.slew = guide_->slewing();
      out.sigma_PN = dcm_to_mrp(planned->ref.dcm_RN);
      out.omega_PN_N = planned->ref.omega_RN_N;
    }
    const Reference& track = planned ? planned->ref : ref;
    if (law.known) {
      // The same errors from what the craft knows: the law acts on these.
      const Mat3 dcm_BN_hat = mrp_to_dcm(law.known->sigma_BN);
      const Vec3 omega_RN_B_hat = dcm_BN_hat * track.omega_RN_N;
      out.u_B = law_torque(t, h, out.mode, track, dcm_BN_hat,
                           LawView{law.known->sigma_BN, law.known->omega_BN_B,
                                   dcm_to_mrp(dcm_BN_hat * track.dcm_RN.transpose()),
                                   law.known->omega_BN_B - omega_RN_B_hat, omega_RN_B_hat},
                           law, planned);
    } else if (planned) {
      // The errors to the plan (the reference's are logged above).
      const Vec3 omega_PN_B = dcm_BN * track.omega_RN_N;
      const Vec3 sigma_BP = dcm_to_mrp(dcm_BN * track.dcm_RN.transpose()), omega_BP_B = x.omega_BN_B - omega_PN_B;
      out.u_B = law_torque(t, h, out.mode, track, dcm_BN,
                           LawView{out.sigma_BN, out.omega_BN_B, sigma_BP, omega_BP_B, omega_PN_B}, law, planned);
    } else {
      out.u_B = law_.is_plugin() || s_.control.law != ControlDesign::Law::pd
                    ? law_torque(t, h, out.mode, ref, dcm_BN,
                                 LawView{out.sigma_BN, out.omega_BN_B, out.sigma_BR, out.omega_BR_B,
                                         dcm_BN * ref.omega_RN_N},
                                 law, planned)
                    : pd_control(law_.gains(), out.sigma_BR, out.omega_BR_B);
    }
    out.saturated = s_.max_torque && clip_torque(out.u_B, *s_.max_torque);
  }

  /// The LMO's position at t [km].
  Vec3 r_LMO_N(double t) const { return lmo_.r_N(t); }

 private:
  Mode mode_for(const Vec3& r_LMO_N, const Vec3& r_GMO_N, double t) const {
    if (!c_.mission) return c_.mode;
    return s_.modes.sun_rule == SunRule::half_space ? select_mode_cos(r_LMO_N, r_GMO_N, cos_comm_angle_)
                                                    : select_mode_at(s_, r_LMO_N, r_GMO_N, t);
  }

  Reference reference(Mode m, const OrbitPoint& p_lmo, double t) const {
    return mode_info(m).reference(ReferenceContext{s_, lmo_, gmo_}, p_lmo, t);
  }

  // The attitude and errors a law is given (the truth's or the estimate's).
  struct LawView {
    Vec3 sigma_BN, omega_BN_B, sigma_BR, omega_BR_B, omega_RN_B;
  };

  // The law's torque from the errors it is given (v), the reference and the [BN] they were formed with;
  // planned: the plan the reference is (its acceleration for the feed-forward), else none.
  Vec3 law_torque(double t, double h, Mode mode, const Reference& ref, const Mat3& dcm_BN, const LawView& v,
                  const LawInputs& law, const std::optional<PlannedReference>& planned) {
    if (law_.is_plugin()) return plugin_torque(t, h, mode, v, law);
    switch (s_.control.law) {
      case ControlDesign::Law::pd:
        return pd_control(law_.gains(), v.sigma_BR, v.omega_BR_B);
      case ControlDesign::Law::pd_gyro: {
        const Vec3 H_B = law.plant ? Vec3(law.plant->I_RW() * v.omega_BN_B +
                                          law.plant->momentum_B(StepState{v.sigma_BN, v.omega_BN_B, *law.Omega}))
                                   : Vec3(s_.inertia.cwiseProduct(v.omega_BN_B));
        const Mat3 I_law = law.plant ? law.plant->I_RW() : Mat3(s_.inertia.asDiagonal());
        return pd_gyro_control(law_.gains(), v.sigma_BR, v.omega_BR_B,
                               GyroTerms{v.omega_BN_B, H_B, v.omega_RN_B,
                                         dcm_BN * (planned ? planned->omega_dot_RN_N : omega_dot_RN_N(mode, t, ref)),
                                         &I_law});
      }
    }
    MARSADCS_DEMAND(false, "a ControlDesign::Law without a torque");
  }

  // d/dt omega_RN_N: zero for the inertially fixed Sun frame and for the nadir frame of a circular
  // orbit (a constant rate about the fixed orbit normal); otherwise a central difference over
  // +-kReferenceRateStep: the reference turns on the orbits' time scale (1e3-1e5 s), so the
  // truncation (step^2 / 6 times the third derivative) is ~1e-8 of |omega_dot| and the round-off
  // ~1e-16 |omega| / step.
  Vec3 omega_dot_RN_N(Mode mode, double t, const Reference& ref) const {
    if (ref.omega_RN_N.squaredNorm() == 0.0 || mode == Mode::nadir) return Vec3::Zero();
    constexpr double kReferenceRateStep = 0.5;  // [s]
    const Reference a = reference(mode, lmo_.at(t - kReferenceRateStep), t - kReferenceRateStep);
    const Reference b = reference(mode, lmo_.at(t + kReferenceRateStep), t + kReferenceRateStep);
    return (b.omega_RN_N - a.omega_RN_N) / (2.0 * kReferenceRateStep);
  }

  Vec3 plugin_torque(double t, double h, Mode mode, const LawView& v, const LawInputs& law) {
    marsadcs_control_in in{};
    in.t = t;
    in.dt = h;
    in.mode = static_cast<int>(mode);
    auto put = [](double* dst, const Vec3& v) { for (int i = 0; i < 3; ++i) dst[i] = v[i]; };
    put(in.sigma_BN, v.sigma_BN);
    put(in.omega_BN_B, v.omega_BN_B);
    put(in.sigma_BR, v.sigma_BR);
    put(in.omega_BR_B, v.omega_BR_B);
    put(in.omega_RN_B, v.omega_RN_B);
    put(in.inertia, s_.inertia);
    // ABI 2's fields (a version 1 plug-in never reads them).
    put(in.omega_meas_B, v.omega_BN_B);
    if (law.navigation) {
      in.estimated = 1;
      put(in.omega_meas_B, law.navigation->omega_meas());
      put(in.bias_hat, law.navigation->filter().bias_hat());
      Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(in.P) = law.navigation->filter().P();
    }
    if (law.plant) {
      const Wheels& w = law.plant->wheels();
      in.n_wheels = w.count();
      for (int i = 0; i < w.count(); ++i) {
        in.Omega[i] = (*law.Omega)[i];
        put(in.G_s[i], w.G_s.col(i));
        in.J_s[i] = w.J_s[i];
      }
      in.wheel_max_torque = w.max_torque;
      in.wheel_max_speed = w.max_speed;
      put(in.h_B, law.plant->momentum_B(StepState{v.sigma_BN, v.omega_BN_B, *law.Omega}));
    }
    return law_.plugin_torque(in);
  }

  const Scenario& s_;
  Case c_;
  Orbit lmo_, gmo_;
  ControlLaw law_;
  double cos_comm_angle_;
  std::optional<SlewGuide> guide_;  // with [guidance] slew = "eigenaxis"
};

// The wheels' flight software and plant at the start of a step: from the law's torque (out.u_B
// on entry) the motor torques held over the step that follows, the torque they apply to the body,
// their momentum, and the unloading hysteresis. While the thrusters detumble the craft (detumble:
// the body rate they null), the wheels idle and nothing unloads. The thrusters' couple over the
// step is wheels.thruster_B.
void fly_wheels(const WheelAllocation& allocation, const WheelPlant& plant, const MomentumUnloading* momentum,
                const StepState& x, const Vec3* detumble, const Vec3& inertia, double h, bool& unloading, Sample& out,
                WheelSample& wheels) {
  wheels.Omega = x.Omega;
  wheels.h_B = plant.momentum_B(x);
  if (momentum && !detumble) unloading = unloading_active(*momentum, plant.wheels(), x.Omega, wheels.h_B, unloading);
  wheels.unloading = unloading && !detumble;
  wheels.detumbling = detumble != nullptr;
  const bool idle = out.mode == Mode::none || detumble;
  bool saturated = false;
  wheels.u_s = idle ? WheelVec(WheelVec::Zero(x.Omega.size())) : allocation.motor_torques(out.u_B, x.Omega, saturated);
  if (!idle) out.saturated = saturated;
  out.u_B = plant.body_torque(wheels.u_s, x.Omega);
  wheels.thruster_B = detumble ? detumble_couple(*momentum, inertia, *detumble, h)
                      : wheels.unloading ? unloading_couple(*momentum, wheels.h_B)
                                         : Vec3::Zero();
}

std::string format_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

[[noreturn]] void non_finite(double t, const char* quantity, double dt, const std::string& advice = "") {
  char msg[256];
  std::snprintf(msg, sizeof msg,
                "integration diverged: %s became non-finite in the step ending at t = %.6g s "
                "(dt = %g s); ",
                quantity, t, dt);
  throw SimulationError(msg + (advice.empty() ? std::string("use a smaller simulation.dt") : advice));
}

}  // namespace

std::string coarse_step_text(const char* rate, double omega, double dt, const char* dt_name) {
  char msg[320];
  std::snprintf(msg, sizeof msg,
                "|%s| dt = %.3g rad (|%s| = %.3g deg/s, dt = %g s) exceeds %g rad per step, where "
                "RK4 no longer follows the attitude; use %s <= %.3g s",
                rate, omega * dt, rate, omega / kDeg, dt, kMaxRotationPerStep, dt_name,
                kMaxRotationPerStep / omega);
  return msg;
}

void check_step_for_rate(double omega, double dt) {
  if (omega * dt > kMaxRotationPerStep) throw InputError(coarse_step_text("omega0", omega, dt, "dt"));
}

namespace {

// When a torque alone turns the craft by more than RK4 can follow within one step (half its
// angular acceleration times h^2 above kMaxRotationPerStep), no sensible dt helps; nor when an
// environment torque alone spins the craft up to half the rate it reached by then (acceleration
// times t): a smaller dt only delays the failure. The advice then names the largest such torque
// (the control law's u_B, environment.torque, the gravity gradient at the step's start) instead
// of "use a smaller simulation.dt". "" otherwise. Only on the way to an error.
std::string torque_advice(const Scenario& s, TorqueSet& torques, const Sample& at, double h) {
  struct Source {
    std::string name, fix;
    Vec3 L;
    bool environment = true;
  };
  std::vector<Source> sources{{s.plugin.path.empty() ? "the control torque u_B" : "the control torque u_B of the plug-in " + s.plugin.path,
                               s.plugin.path.empty() ? "check the [control] gains and max_torque" : "check the plug-in",
                               at.u_B, false}};
  if (!torques.empty()) {
    torques.begin_step(at.t, h);
    const Mat3 dcm_BN = mrp_to_dcm(at.sigma_BN);
    for (const TorqueSource& src : torques.sources()) sources.push_back({src.name, src.fix, src.model->torque(0, dcm_BN)});
  }
  const Source* worst = nullptr;
  double worst_turn = kMaxRotationPerStep, worst_alpha = 0.0;
  const double omega = at.omega_BN_B.norm();
  for (const Source& src : sources) {
    const double alpha = src.L.cwiseAbs().cwiseQuotient(s.inertia).maxCoeff();
    const double turn = 0.5 * alpha * h * h;
    const bool spins_up = src.environment && at.t > 0 && alpha * at.t >= 0.5 * omega && !(alpha <= worst_alpha);
    if (!(turn <= worst_turn) || (spins_up && !worst)) {  // NaN or inf counts too
      worst = &src;
      worst_turn = std::max(worst_turn, turn);
      worst_alpha = alpha;
    }
  }
  if (!worst) return "";
  if (!(0.5 * worst_alpha * h * h > kMaxRotationPerStep)) {
    char msg[200];
    std::snprintf(msg, sizeof msg, " (|L| = %.3g N m) alone spins the craft up to %.3g deg/s by t = %.6g s",
                  worst->L.norm(), worst_alpha * at.t / kDeg, at.t);
    return "the cause is " + worst->name + msg + ": a smaller dt only delays the failure; " + worst->fix;
  }
  char msg[200];
  std::snprintf(msg, sizeof msg, " (|L| = %.3g N m at t = %.6g s), which alone turns the craft by %.3g rad in one step (limit %g rad)",
                worst->L.norm(), at.t, worst_turn, kMaxRotationPerStep);
  return "the cause is " + worst->name + msg + ": a torque, not the step size; " + worst->fix;
}

// The step loop: at the start of each step the law (on the truth, or on the estimate with an
// estimator), the wheels' flight software and the thrusters make the commands held over the step;
// then one RK4 step of the StepState (engine/step/body.hpp) with the environment's torques at
// every stage, or, with sensors, one per gyro period with the filter's propagation and updates
// between them. Each model is null when the scenario has none of it.
template <class Sink>
void step_loop(const Scenario& s, Case c, double T, const Sink& sink, std::vector<SwitchEvent>* events) {
  static_assert(kMaxWheels == MARSADCS_MAX_WHEELS);
  StepModel model(s, c);  // loads the plug-in (its own init state) for this run only
  TorqueSet torques(s, c.is_free());
  const BodyDynamics body(s.inertia, s.wheels ? &*s.wheels : nullptr);
  StepState x{s.sigma0_BN, s.omega0_BN_B, s.wheels ? s.wheels->speed0 : WheelVec()};
  Sample sample;
  WheelSample wheel_sample;
  EstimateSample estimate_sample;
  EnvironmentSample env_sample;
  // With the Mars environment's keys: the lit fraction, each torque and the Sun logged per step.
  const bool log_environment = s.environment.any();
  // With [power], [link] or [science]: the budgets at the start of each step, held over it.
  std::optional<BudgetModel> budget;
  BudgetSample budget_sample;
  if (s.has_budgets()) budget.emplace(s);
  HeldCommand held;
  // With [wheels]: their speeds are states of the same RK4 step; unloading never in the
  // torque-free case (its couple is external).
  std::optional<WheelPlant> plant;
  std::optional<WheelAllocation> allocation;
  bool unloading = false;
  const MomentumUnloading* momentum = s.momentum && !c.is_free() ? &*s.momentum : nullptr;
  // [control] detumble_rate: the thrusters null the initial rate first (never in the torque-free case).
  bool detumbling = momentum && s.control.detumble_rate.has_value();
  if (s.wheels) {
    plant.emplace(*s.wheels, s.inertia);
    allocation.emplace(*s.wheels);
  }
  // With an estimator: one gyro sample (and filter propagation) per sub-step of a step.
  // The sensors see the truth and measure; the filter takes only their measurements; the log
  // judges the filter against the truth.
  std::optional<SensorSuite> sensor_suite;
  std::optional<Navigation> navigation;
  long ticks_per_step = 1;
  AttitudeState known;
  if (s.has_estimator()) {
    sensor_suite.emplace(*s.sensors, s.mars_radius);
    navigation.emplace(s.estimation, s.sensors->gyro, sensor_suite->tracker_covariance_B());
    navigation->start(drawn_prior_dcm_BN(*s.sensors, s.estimation, x.sigma_BN),
                      sensor_suite->start(attitude(x), model.r_LMO_N(0.0)));
    ticks_per_step = gyro_ticks_per_step(*s.sensors, s.dt);
  }
  // Why a step of length h failed: the model beyond the rigid body to blame (engine/diagnosis.hpp),
  // else the largest torque, else "" (the message then advises a smaller simulation.dt).
  auto advice = [&](FailedQuantity what, double h) {
    const StepLog at{sample, plant ? &wheel_sample : nullptr, navigation ? &estimate_sample : nullptr};
    if (const std::optional<Diagnosis> d = diagnose_step(s, at, h, what)) return d->text;
    return torque_advice(s, torques, sample, h);
  };
  // One RK4 step of the truth over [t0, t0 + h] with the commands held.
  auto advance = [&](double t0, double h) {
    if (!torques.empty()) torques.begin_step(t0, h);
    x = body.step(x, held, &torques, h);
    if (plant && !x.Omega.allFinite()) non_finite(t0 + h, "Omega (wheel speeds)", s.dt, advice(FailedQuantity::Omega, h));
  };
  // Steps at t_k = k dt; the last one is shortened to end exactly at T.
  const long n = static_cast<long>(std::ceil(T / s.dt - 1e-9));
  double t = 0.0, t_prev = 0.0;
  Mode prev_mode = Mode::none;
  for (long k = 0;; ++k) {
    // The step that follows; the last row (no step follows) tells the plug-in dt.
    LawInputs law;
    if (navigation) {
      known = navigation->control_state();
      law.known = &known;
      law.navigation = &*navigation;
    }
    if (plant) {
      law.plant = &*plant;
      law.Omega = &x.Omega;
    }
    const double h_next = k < n ? std::min((k + 1) * s.dt, T) - t : s.dt;
    model.evaluate(t, h_next, x, sample, law);
    if (plant) {
      // Detumbling on thrusters until the rate the craft knows first falls below detumble_rate.
      const Vec3& omega_known = navigation ? known.omega_BN_B : x.omega_BN_B;
      detumbling = detumbling && !(omega_known.norm() < *s.control.detumble_rate);
      fly_wheels(*allocation, *plant, momentum, x, detumbling ? &omega_known : nullptr, s.inertia, h_next, unloading,
                 sample, wheel_sample);
      held = {wheel_sample.thruster_B, wheel_sample.u_s};
    } else {
      held.L_B = sample.u_B;
    }
    if (navigation) log_estimate(*navigation, sensor_suite->last(), attitude(x), estimate_sample);
    if (log_environment) env_sample = environment_sample(s, torques, sample.r_LMO_N, t, h_next, x.sigma_BN);
    if (budget) budget_sample = budget->step(sample, plant ? &wheel_sample : nullptr, h_next);
    if (!sample.u_B.allFinite()) non_finite(t, "u_B", s.dt, advice(FailedQuantity::u_B, h_next));
    if (events && k > 0 && sample.mode != prev_mode) {
      // Locate the crossing inside the step just taken.
      auto found = locate_switches(s, t_prev, t, t - t_prev);
      for (auto& e : found) {
        e.t_step = t;
        events->push_back(e);
      }
    }
    prev_mode = sample.mode;
    sink(StepLog{sample, plant ? &wheel_sample : nullptr, navigation ? &estimate_sample : nullptr,
                 log_environment ? &env_sample : nullptr, budget ? &budget_sample : nullptr});
    if (k >= n) break;
    const double t_next = std::min((k + 1) * s.dt, T);
    // |omega| h > limit, compared squared: no sqrt per step.
    const double h = t_next - t;
    if (x.omega_BN_B.squaredNorm() * h * h > kMaxRotationPerStep * kMaxRotationPerStep) {
      const std::string cause = advice(FailedQuantity::coarse_step, h);
      const std::string text = coarse_step_text("omega_BN_B", x.omega_BN_B.norm(), h, "simulation.dt");
      // A named cause replaces the text's closing "; use simulation.dt <= ..." advice.
      throw SimulationError("integration step too coarse at t = " + format_time(t) + " s: " +
                            (cause.empty() ? text : text.substr(0, text.rfind("; use ")) + "; " + cause));
    }
    if (navigation) {
      // Whole gyro periods (the last, shortened step in as many equal parts).
      const long ticks = k + 1 < n ? ticks_per_step
                                   : std::max(1L, static_cast<long>(std::ceil(h * s.sensors->gyro.rate - 1e-9)));
      const double hs = h / double(ticks);
      for (long j = 0; j < ticks; ++j) {
        const double t0 = t + double(j) * hs;
        advance(t0, hs);
        navigation->tick(sensor_suite->tick(attitude(x), model.r_LMO_N(t0 + hs)), hs);
      }
    } else {
      advance(t, h);
    }
    t_prev = t;
    if (!x.sigma_BN.allFinite()) non_finite(t_next, "sigma_BN", s.dt, advice(FailedQuantity::sigma_BN, h));
    if (!x.omega_BN_B.allFinite() || x.omega_BN_B.squaredNorm() > 1e12)  // |omega| > 1e6 rad/s
      non_finite(t_next, "omega_BN_B", s.dt, advice(FailedQuantity::omega_BN_B, h));
    t = t_next;
  }
}

template <class Sink>
void run_step_loop(const Scenario& s, Case c, std::optional<double> duration, const Sink& sink,
                   std::vector<SwitchEvent>* events) {
  const double T = duration ? *duration : case_duration(s, c);
  if (!std::isfinite(T) || T < 0.0) throw InputError("duration must be a finite number >= 0 s");
  if (!std::isfinite(s.dt) || !(s.dt > 0.0)) throw InputError("dt must be a finite number > 0 s");
  step_loop(s, c, T, sink, events);
}

}  // namespace

void simulate_each(const Scenario& s, Case c, std::optional<double> duration,
                   const std::function<void(const Sample&)>& sink,
                   std::vector<SwitchEvent>* events) {
  run_step_loop(s, c, duration, [&](const StepLog& log) { sink(log.sample); }, events);
}

void simulate_each_log(const Scenario& s, Case c, std::optional<double> duration,
                       const std::function<void(const StepLog&)>& sink,
                       std::vector<SwitchEvent>* events) {
  run_step_loop(s, c, duration, sink, events);
}

Trajectory simulate(const Scenario& s, Case c, std::optional<double> duration) {
  Trajectory tr;
  tr.gains = scenario_gains(s);
  tr.planned = s.guidance.slew != SlewGuidance::Slew::step;
  const double T = duration ? *duration : case_duration(s, c);
  if (std::isfinite(T) && s.dt > 0.0) {
    tr.samples.reserve(static_cast<size_t>(T / s.dt) + 2);
    if (s.wheels) tr.wheels.reserve(tr.samples.capacity());
    if (s.has_estimator()) tr.estimates.reserve(tr.samples.capacity());
    if (s.environment.any()) tr.environment.reserve(tr.samples.capacity());
    if (s.has_budgets()) tr.budget.reserve(tr.samples.capacity());
  }
  run_step_loop(s, c, duration,
                [&](const StepLog& log) {
                  tr.samples.push_back(log.sample);
                  if (log.wheels) tr.wheels.push_back(*log.wheels);
                  if (log.estimate) tr.estimates.push_back(*log.estimate);
                  if (log.environment) tr.environment.push_back(*log.environment);
                  if (log.budget) tr.budget.push_back(*log.budget);
                },
                c.mission ? &tr.events : nullptr);
  return tr;
}

}  // namespace marsadcs
