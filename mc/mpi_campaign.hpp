#pragma once
/// `marsadcs mc` on the ranks of an MPI job (`mpirun -n P`, Slurm's `srun`). Rank 0 coordinates
/// and computes too; it hands out chunks of run indices on request (dynamic assignment: runs
/// differ in cost), every rank runs run_one on its chunks and sends back one message per chunk
/// of fixed-size rows (the byte layout is in mpi_campaign.cpp; a run that did not end ok adds
/// its error text), and at the end the envelopes are reduced (counts MPI_SUM as uint64, maxima
/// MPI_MAX). Rank 0 puts every row at its run index, so runs.csv and summary.csv are
/// byte-identical to `mc --jobs 1` for any P; it then writes the folder with run_mc. The worst
/// runs are handed out the same way, one per request: every rank draws, simulates and renders
/// its worst runs into the campaign's temporary folder (the output's parent must be on a file
/// system every rank sees), rank 0 does the campaign plots first and then takes worst runs too.
/// Every wait is bounded: a rank that sends nothing for kSilenceSeconds while it holds work (a
/// rendering rank says it is alive every kAliveSeconds) fails the campaign naming the rank and
/// its runs.
///
/// Built only when CMake finds MPI (MARSADCS_HAVE_MPI); launcher_world_size() always is, so a
/// build without MPI can tell it was started by mpirun and say so.
#include <cstdlib>
#include <exception>
#include <string>

#include "process/launcher.hpp"
#include "mc/campaign_run.hpp"

namespace marsadcs {

#if MARSADCS_HAVE_MPI

/// A fault injected into one rank, for the fault tests only: rank fails before its run after + 1
/// (exit: it _exit(3)s, as a rank that crashes or is killed; throw_run: that run throws, as a run
/// whose draw fails), or its first worst run throws (throw_render). Only the test executable
/// marsadcs_faultable (tests/faults/, built with the tests) sets a hook; the marsadcs binary
/// has none, so it injects nothing and reads no fault variables.
struct MpiFault {
  enum class How { exit, throw_run, throw_render };
  long after = -1;  // runs before the fault (-1: none)
  How how = How::exit;
};
/// Sets the hook asked once per rank (with its rank number) for its fault; null: none.
void set_mpi_fault_hook(MpiFault (*hook)(int rank));

/// One MPI job for one campaign: MPI_Init on construction (only on the mc path), MPI_Finalize on
/// destruction when no rank can still be busy; otherwise (a rank lost, or rank 0 failing while
/// runs are out) the process exits without it and mpirun ends the job: no wait on a dead or
/// hung rank.
class MpiCampaign {
 public:
  static constexpr double kSilenceSeconds = 10.0;  // longest silence of a rank holding runs
  static constexpr double kAliveSeconds = 2.0;     // a rendering rank's "still here" period
  MpiCampaign();
  ~MpiCampaign();
  MpiCampaign(const MpiCampaign&) = delete;
  MpiCampaign& operator=(const MpiCampaign&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Rank 0, after stats: how long the envelope reduction took [s] (the last rank's arrival included).
  double reduce_seconds() const { return reduce_seconds_; }

  /// Rank 0's text on every rank (a broadcast, bounded): rank 0 passes it, the others get it.
  std::string share(const std::string& text);

  /// Every rank, after its set-up (plan parsed; rank 0: the output folder checked): error is
  /// that rank's failure or null. Rank 0 rethrows its own error or throws one naming the first
  /// failed rank; the other ranks return false when any rank failed (they exit quietly: rank 0
  /// says why), true otherwise.
  bool agree(const std::exception_ptr& error);

  /// Rank 0: the statistics part over every rank (a CampaignStats for run_mc).
  BatchResult stats(const RunBatch& b, const RunsProgress& progress);
  /// Ranks > 0: takes chunks from rank 0 until there are none, then joins the reduction.
  void work(const RunBatch& b);

  /// Rank 0: CampaignRenders over every rank. Rank 0 runs the local tasks, then worst runs, one
  /// child at a time when there are other ranks (a rank is a core; plan.jobs when alone); the
  /// other ranks take worst runs as they ask. Stages are named "worst run N on rank R".
  CampaignRendersDone renders(const McPlan& plan, std::vector<Task> local, const std::vector<WorstJob>& jobs,
                                 const RunProgress& say);
  /// Ranks > 0, after work: writes worst runs handed out by rank 0 until there are none.
  void render_jobs(const McPlan& plan);

 private:
  int rank_ = 0, size_ = 1;
  double reduce_seconds_ = 0.0;
  bool finalize_ = true;  // false while runs are out, and after a rank was lost
};

#endif

}  // namespace marsadcs
