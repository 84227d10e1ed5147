#pragma once
/// Whether an MPI launcher (mpirun, Slurm's srun) started this process, read from the
/// environment only (no MPI call): `mc` spreads its runs over the job's ranks then, main lets
/// only rank 0 print usage errors, and the stop path hurries (mpirun sends SIGKILL 1 s after
/// the SIGTERM it forwards).
#include <cstdlib>

namespace marsadcs {

/// Size of the MPI job this process was started in, from the launcher's environment (mpirun:
/// OMPI_COMM_WORLD_SIZE; srun / PMI: PMI_SIZE, PMIX_SIZE or SLURM_STEP_NUM_TASKS with
/// SLURM_PROCID); 0 when no launcher started it.
inline int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  if (std::getenv("SLURM_PROCID"))
    if (const char* v = std::getenv("SLURM_STEP_NUM_TASKS")) return std::atoi(v);
  return 0;
}

/// This process's rank in the launcher's job (OMPI_COMM_WORLD_RANK, PMI_RANK, PMIX_RANK,
/// SLURM_PROCID under srun); 0 when no launcher started it.
inline int launcher_rank() {
  if (launcher_world_size() <= 0) return 0;
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "SLURM_PROCID"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 0;
}

/// Inside a Slurm allocation (salloc, sbatch: SLURM_JOB_ID set) but not started by srun (no
/// SLURM_PROCID) nor mpirun: the allocation's ranks are not used.
inline bool slurm_without_launcher() {
  return launcher_world_size() == 0 && std::getenv("SLURM_JOB_ID") && !std::getenv("SLURM_PROCID");
}

}  // namespace marsadcs
