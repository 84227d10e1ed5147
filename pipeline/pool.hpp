#pragma once
/// Parallel stages as forked child processes: each child owns its GL context, ImGui state and
/// ffmpeg, so nothing is shared between threads, and it inherits the parent's plan and data in
/// memory (no re-parsing, no argv). Each child runs in its own process group and dies with the
/// parent; stopping kills the child and whatever it started. The parent must not have started a
/// GL context or threads before run_tasks (the run pipeline simulates, then forks).
#include <concepts>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "process/files.hpp"  // Interrupted, install_stop_handlers, throw_if_stopped

namespace marsadcs {

/// What a task runs in its child: a callable returning nothing, or the bytes (std::string) it
/// hands back to the parent as TaskResult::output (sent over a pipe when the child ends).
class TaskBody {
 public:
  TaskBody() = default;
  template <class F>
    requires std::invocable<F&> && (!std::same_as<std::remove_cvref_t<F>, TaskBody>)
  TaskBody(F f) {  // NOLINT: implicit, so that a lambda is a Task's body
    if constexpr (std::is_void_v<std::invoke_result_t<F&>>)
      f_ = [f = std::move(f)]() mutable { f(); return std::string(); };
    else
      f_ = std::move(f);
  }
  std::string operator()() const { return f_(); }

 private:
  std::function<std::string()> f_;
};

struct Task {
  std::string name;           // for progress, timings and errors, e.g. "render mission"
  TaskBody run;               // runs in the child; an exception fails the task (its message on stderr)
  double weight = 1.0;        // expected cost: heavier tasks start first
};

struct TaskResult {
  std::string name;
  double seconds = 0.0;       // wall time [s]
  long max_rss_kb = 0;        // peak resident memory of the child [kB]
  std::string output;         // what the task's body returned (empty for a body returning nothing)
};

/// Progress: tasks done, tasks total, names of the running tasks.
using TaskProgress = std::function<void(int done, int total, const std::vector<std::string>& running)>;

/// A list of strings as one string (each as its length, a newline and its bytes), for a task's
/// output; unpack_strings reverses it (std::runtime_error on text pack_strings did not write).
std::string pack_strings(const std::vector<std::string>& parts);
std::vector<std::string> unpack_strings(std::string_view packed);

/// Runs every task in a child process, at most parallel at a time; results in completion order.
/// On a failed task, or when the stop flag rises, stops the running children (SIGTERM to their
/// group, SIGKILL after 0.5 s) and throws: std::runtime_error "NAME: MESSAGE" with the child's
/// own error message (InputError when the child's error was one), or Interrupted.
std::vector<TaskResult> run_tasks(std::vector<Task> tasks, int parallel, const TaskProgress& progress);

/// The next task to start, or nullopt when there are no more (it is not asked again).
using TaskSource = std::function<std::optional<Task>()>;

/// As run_tasks, with tasks taken from next as slots free up (in its order; total is only
/// passed on to progress), and tick called about every 20 ms while children run (the MPI
/// campaign answers its ranks from it; an exception from tick stops the children and passes).
std::vector<TaskResult> run_tasks(const TaskSource& next, int parallel, int total, const TaskProgress& progress,
                                  const std::function<void()>& tick);

}  // namespace marsadcs
