#pragma once
/// Parallel stages as child processes (each child owns its GL context, ImGui state and ffmpeg,
/// so nothing is shared between threads), with a stop flag raised by SIGINT / SIGTERM. Each
/// child runs in its own process group: stopping kills the child and whatever it started.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/files.hpp"  // Interrupted, install_stop_handlers, throw_if_stopped

namespace marsadcs {

struct Job {
  std::string name;                // for progress and timings, e.g. "render mission"
  std::vector<std::string> argv;   // argv[0] is the program path
  double weight = 1.0;             // expected cost: heavier jobs start first
};

struct JobResult {
  std::string name;
  double seconds = 0.0;            // wall time [s]
  long max_rss_kb = 0;             // peak resident memory of the child [kB]
};

/// Progress: jobs done, jobs total, names of the running jobs.
using JobProgress = std::function<void(int done, int total, const std::vector<std::string>& running)>;

/// Runs every job, at most parallel at a time. On a failed job, or when the stop flag rises,
/// stops the running children (SIGTERM to their group, SIGKILL after 0.5 s) and throws
/// (std::runtime_error naming the job, its exit status and the error line it printed, or
/// Interrupted). Each child's stderr goes to a temporary file: passed on to stderr when the
/// child succeeds, condensed into that one line when it fails.
std::vector<JobResult> run_jobs(std::vector<Job> jobs, int parallel, const JobProgress& progress);

/// Path of the running executable (/proc/self/exe resolved).
std::string self_exe();

}  // namespace marsadcs
