#pragma once
/// Numbers of a run with an estimator ([sensors]): the knowledge error, the star tracker's
/// outages and the filter's consistency (NEES against its chi-square bounds), from the samples
/// and their estimates (Trajectory::estimates, one per sample). For the report and the plots.
#include <vector>

#include "engine/run_data.hpp"

namespace marsadcs {

/// The 95 % interval of a chi-square variable with 6 degrees of freedom (the MEKF's 3 attitude
/// and 3 bias error states): P(X < lo) = P(X > hi) = 2.5 %.
inline constexpr double kNeesLo = 1.237, kNeesHi = 14.449;
/// The filter is called consistent when at least this share of the samples has its NEES inside
/// [kNeesLo, kNeesHi] (a consistent filter has about 95 %).
inline constexpr double kConsistentShare = 0.90;

/// A star-tracker outage: from the first sample without a solution to the next sample with one
/// (or to the last sample, when the run ends blinded) [s]; its cause: what blinded the tracker
/// over its samples (EstimateSample::blinding), both when the Sun and the Mars disc did, at one
/// sample or at different ones.
struct Outage {
  double t0 = 0.0, t1 = 0.0;
  Blinding cause = Blinding::none;
  double duration() const { return t1 - t0; }
};

/// "Sun", "Mars", "Sun and Mars" ("none" for Blinding::none).
const char* blinding_name(Blinding b);

/// The outages of the star tracker (EstimateSample::star_tracker) in time order. samples and
/// estimates have the same length (one estimate per sample); empty when estimates is empty.
std::vector<Outage> tracker_outages(const std::vector<Sample>& samples, const std::vector<EstimateSample>& estimates);

/// The control error of one sample: the angle of the rotation from the reference R to the
/// estimated body frame B^, [B^R] = [B^N] [BN]^T [BR] (what the control law saw) [deg].
double control_error_deg(const Sample& x, const EstimateSample& e);

/// The pointing error split into its knowledge and control parts. The true error [BR] is the
/// composition of the two rotations, [BR] = [BB^] [B^R], so at each sample its angle is at most
/// the sum of theirs, |Phi| <= |dtheta| + |Phi^| (the triangle inequality of rotation angles),
/// and so is its mean; percentiles need not add up so.
struct EstimationMetrics {
  double knowledge_mean_deg = 0.0;  // mean over the samples of |dtheta| [deg]
  double knowledge_p99_deg = 0.0;   // 99th percentile (percentile_sorted, as mc) of |dtheta| [deg]
  double pointing_mean_deg = 0.0;   // the true pointing error, 4 atan |sigma_BR| (truth vs reference) [deg]
  double pointing_p99_deg = 0.0;
  double control_mean_deg = 0.0;    // the control error, control_error_deg (estimate vs reference) [deg]
  double control_p99_deg = 0.0;
  int outages = 0;                  // number of star-tracker outages
  double outage_longest_s = 0.0, outage_total_s = 0.0;  // [s]
  double nees_mean = 0.0;           // mean NEES over the samples [-]
  double nees_inside = 0.0;         // share of the samples with NEES in [kNeesLo, kNeesHi] [-]
  bool consistent() const { return nees_inside >= kConsistentShare; }
};

/// The metrics of one case; samples and estimates of the same length, estimates not empty.
EstimationMetrics estimation_metrics(const std::vector<Sample>& samples, const std::vector<EstimateSample>& estimates);

}  // namespace marsadcs
