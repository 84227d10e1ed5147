#pragma once
/// Guards of the process against the user's code (control-law plug-ins) and against work that
/// does not wind down after Ctrl-C / SIGTERM. Three pieces:
/// - exit_now(code, line): leaves the process at once from any thread: prints the line, runs the
///   clean-ups registered with add_exit_cleanup (temporary output removed, child processes
///   killed), then _exit(code). The one way out when the thread doing the work cannot be trusted
///   to come back.
/// - PluginCall: every call into a plug-in runs inside one (per thread: which plug-in function,
///   since when, at which simulated time, its bound). A watchdog thread, started by the first
///   bounded call, ends the process with exit 1 when a call outlasts its bound
///   ([control] step_timeout), naming the plug-in and the time. A plug-in that calls exit() during
///   a call ends the process with exit 1 and one line naming it (not the plug-in's status).
/// - plugin_call_in_progress(): the line describing a call still running (for the stop path).
#include <string>

namespace marsadcs {

using ExitCleanup = void (*)();
/// Registers a clean-up for exit_now (at most 8; each must be safe to run from any thread while
/// other threads are still working, and must not block).
void add_exit_cleanup(ExitCleanup cleanup);

/// Prints line (when not empty) to stderr, runs the registered clean-ups and _exit(code).
[[noreturn]] void exit_now(int code, const std::string& line);

/// One call into the user's code. timeout_s <= 0: unbounded (still named on exit() and on a stop).
class PluginCall {
 public:
  PluginCall(const std::string& path, const char* function, double t, double timeout_s);
  ~PluginCall();
  PluginCall(const PluginCall&) = delete;
  PluginCall& operator=(const PluginCall&) = delete;

 private:
  int slot_;
};

/// "control-law plug-in PATH in FUNCTION at t = T s for S s" for a call running now on some
/// thread, or "" when none is.
std::string plugin_call_in_progress();

}  // namespace marsadcs
