#pragma once
/// Guards of the process against the user's code (control-law plug-ins) and against work that
/// does not wind down after Ctrl-C / SIGTERM. Four pieces:
/// - exit_now(code, line): leaves the process at once from any thread: prints the line, runs the
///   clean-ups registered with add_exit_cleanup (temporary output removed, child processes
///   killed), then _exit(code). The one way out when the thread doing the work cannot be trusted
///   to come back.
/// - PluginCall: every call into a plug-in runs inside one (per thread: which plug-in function,
///   since when, at which simulated time, its bound). A watchdog thread, started by the first
///   bounded call, ends the process with exit 1 when a call outlasts its bound
///   ([control] step_timeout), naming the plug-in and the time. A plug-in that calls exit() or
///   quick_exit() during a call ends the process with exit 1 and one line naming it (not the
///   plug-in's status). A call that leaves a signal disposition (SIGHUP, SIGINT, SIGQUIT,
///   SIGPIPE, SIGTERM, SIGCHLD) or the thread's signal mask changed: restored, then exit 1 with
///   the line.
/// - plugin_call_in_progress(): the line describing a call still running (for the stop path).
/// - supervise_process(): the rest of the program runs in a child process; the parent, which
///   never runs user code, knows the command finished only from its completion handshake
///   (finish_process, also sent by exit_now). A child that ends any other way (_exit, abort, a
///   crash, in a plug-in's constructor or anywhere) makes the parent remove the temporary
///   outputs, kill the child process groups and exit 1 with one line naming the plug-in call that
///   was running; a stop signal the child does not take (a plug-in ignores or blocks it) is
///   forwarded, then ends the child after 0.5 s.
#include <signal.h>

#include <array>
#include <string>

namespace marsadcs {

using ExitCleanup = void (*)();
/// Registers a clean-up for exit_now (at most 8; each must be safe to run from any thread while
/// other threads are still working, and must not block).
void add_exit_cleanup(ExitCleanup cleanup);

/// Prints line (when not empty) to stderr, runs the registered clean-ups and _exit(code).
[[noreturn]] void exit_now(int code, const std::string& line);

/// Forks: returns in the child, which does the work; the parent waits for it and ends with the
/// child's exit code when it sent the completion handshake, else as described above (never
/// returns). Call before any user code can run, on the main thread, before other threads exist.
/// Without fork (or shared memory) the program runs unsupervised.
void supervise_process();

/// The PID of the marsadcs process the user started: the supervisor's in the supervised child,
/// else this process's (names of temporary output folders, whose owner's end makes them stale).
int owner_pid();

/// The completion handshake: the command ends normally with exit code `code` (the supervised
/// child only; elsewhere a no-op).
void finish_process(int code);

/// What the supervisor undoes when the child ended without the handshake (the mirrors of
/// process/files' registries; each registration is matched by one forget).
void supervisor_note_temporary(const std::string& path, bool add);
void supervisor_note_child_group(int pgid, bool add);
/// From the stop signal handler (async-signal-safe): the child has taken the signal.
void supervisor_note_stop(int sig);

/// One call into the user's code. timeout_s <= 0: unbounded (still named on exit() and on a stop).
/// t: the simulated time, NaN for calls outside the steps (loading, init, free).
class PluginCall {
 public:
  PluginCall(const std::string& path, const char* function, double t, double timeout_s);
  ~PluginCall();
  PluginCall(const PluginCall&) = delete;
  PluginCall& operator=(const PluginCall&) = delete;

 private:
  int slot_;
  std::array<struct sigaction, 6> saved_actions_;  // the guarded signals, before the call
  sigset_t saved_mask_;
};

/// "control-law plug-in PATH in FUNCTION at t = T s for S s" for a call running now on some
/// thread, or "" when none is.
std::string plugin_call_in_progress();

}  // namespace marsadcs
