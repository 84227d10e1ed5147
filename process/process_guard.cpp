#include "process/process_guard.hpp"

#include <pthread.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <new>
#include <thread>

namespace marsadcs {

namespace {

std::array<std::atomic<ExitCleanup>, 8> g_cleanups{};
std::atomic<bool> g_exiting{false};

// One slot per thread that has called a plug-in. start_ns != 0 while a call runs; the other
// fields are written before start_ns (release) and read after it (acquire), and a reader checks
// start_ns again afterwards, so it never reports a mix of two calls.
struct Slot {
  std::atomic<long long> start_ns{0};
  std::atomic<long long> limit_ns{0};  // 0: unbounded
  std::atomic<const char*> path{nullptr};
  std::atomic<const char*> function{nullptr};
  std::atomic<double> t{0.0};
};
constexpr int kSlots = 256;
std::array<Slot, kSlots> g_slots;
std::atomic<int> g_slots_used{0};
thread_local int t_slot = -1;

// What the supervised child shares with its supervisor (an anonymous shared mapping made before
// the fork). The child writes; the parent reads once the child is gone (stop_taken: while it
// runs). Every entry is written first and then marked valid (release), and unmarked before it is
// reused, so a child that dies at any instruction never leaves a half-written entry marked.
constexpr std::size_t kSharedPath = 1024;
constexpr int kSharedEntries = 64;
struct SharedCall {
  std::atomic<int> active{0};
  double t = 0.0;
  char function[64] = {};
  char path[kSharedPath] = {};
};
struct SharedTemporary {
  std::atomic<int> valid{0};
  char path[4096] = {};
};
struct Shared {
  std::atomic<int> finished{0};  // the completion handshake came ...
  std::atomic<int> code{0};      // ... with this exit code
  std::atomic<int> stop_taken{0};
  pid_t child = 0, parent = 0;
  SharedCall calls[kSlots];
  SharedTemporary temporaries[kSharedEntries];
  std::atomic<int> groups[kSharedEntries];
};
// Set in the supervised child only (a process it forks in turn clears it: pthread_atfork).
Shared* g_shared = nullptr;
std::mutex g_shared_mutex;  // adds and removes of temporaries and groups (child threads)

// "control-law plug-in PATH in FUNCTION[ at t = T s]".
std::string call_text(const char* path, const char* function, double t) {
  char line[kSharedPath + 160];
  if (std::isnan(t))
    std::snprintf(line, sizeof line, "control-law plug-in %s in %s", path ? path : "?", function ? function : "?");
  else
    std::snprintf(line, sizeof line, "control-law plug-in %s in %s at t = %.6g s", path ? path : "?",
                  function ? function : "?", t);
  return line;
}

// The dispositions a call into the user's code must leave as it found them: the stop signals,
// the terminal's, SIGPIPE (writers to ffmpeg) and SIGCHLD (the pool reaps its children).
constexpr std::array<int, 6> kGuardedSignals{SIGHUP, SIGINT, SIGQUIT, SIGPIPE, SIGTERM, SIGCHLD};

bool same_action(const struct sigaction& a, const struct sigaction& b) {
  if (reinterpret_cast<void*>(a.sa_handler) != reinterpret_cast<void*>(b.sa_handler) || a.sa_flags != b.sa_flags)
    return false;
  for (int sig = 1; sig < NSIG; ++sig)
    if (sigismember(&a.sa_mask, sig) != sigismember(&b.sa_mask, sig)) return false;
  return true;
}

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The description of the call in slot i if one is running (and its running time), else "".
std::string describe(int i, long long now, long long* running_ns = nullptr, long long* limit_ns = nullptr) {
  Slot& s = g_slots[std::size_t(i)];
  const long long start = s.start_ns.load(std::memory_order_acquire);
  if (start == 0) return "";
  const char* path = s.path.load(std::memory_order_relaxed);
  const char* function = s.function.load(std::memory_order_relaxed);
  const double t = s.t.load(std::memory_order_relaxed);
  const long long limit = s.limit_ns.load(std::memory_order_relaxed);
  if (s.start_ns.load(std::memory_order_acquire) != start) return "";
  if (running_ns) *running_ns = now - start;
  if (limit_ns) *limit_ns = limit;
  return call_text(path, function, t);
}

// Watches the bounded calls every 20 ms; ends the process when one outlasts its bound.
void watch_bounded_calls() {
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const long long now = now_ns();
    const int used = g_slots_used.load(std::memory_order_acquire);
    for (int i = 0; i < used && i < kSlots; ++i) {
      long long running = 0, limit = 0;
      const std::string call = describe(i, now, &running, &limit);
      if (call.empty() || limit <= 0 || running <= limit) continue;
      char tail[256];
      std::snprintf(tail, sizeof tail,
                    " did not return within [control] step_timeout = %.6g s; the run stops (fix the plug-in, "
                    "or raise step_timeout if a call may really take that long)",
                    double(limit) * 1e-9);
      exit_now(1, "marsadcs: error: " + call + tail);
    }
  }
}

// exit() or quick_exit() while a plug-in call runs: the plug-in ended the process, not marsadcs.
void exit_during_plugin_call(const char* how) {
  if (g_exiting.load()) return;
  const long long now = now_ns();
  const int used = g_slots_used.load(std::memory_order_acquire);
  for (int i = 0; i < used && i < kSlots; ++i)
    if (const std::string call = describe(i, now); !call.empty())
      exit_now(1, "marsadcs: error: " + call + " called " + how +
                      "; a plug-in must return an error code instead; the run stops");
}
extern "C" void on_exit_in_plugin_call() { exit_during_plugin_call("exit()"); }
extern "C" void on_quick_exit_in_plugin_call() { exit_during_plugin_call("quick_exit()"); }

// Registered before the first call into the user's code (the first is dlopen, which runs the
// library's constructors).
void start_guards(bool bounded) {
  static std::once_flag at_exit_once, watchdog_once;
  std::call_once(at_exit_once, [] {
    std::atexit(on_exit_in_plugin_call);
    std::at_quick_exit(on_quick_exit_in_plugin_call);
  });
  if (bounded) std::call_once(watchdog_once, [] { std::thread(watch_bounded_calls).detach(); });
}

// The call running in the supervised child when it ended, or "".
std::string shared_call_in_progress(const Shared& sh) {
  for (const SharedCall& c : sh.calls)
    if (c.active.load(std::memory_order_acquire)) {
      char path[kSharedPath], function[64];
      std::memcpy(path, c.path, sizeof path);
      std::memcpy(function, c.function, sizeof function);
      path[sizeof path - 1] = function[sizeof function - 1] = '\0';
      return call_text(path, function, c.t);
    }
  return "";
}

// What the child left: its child process groups killed, its temporary outputs removed (only
// names marsadcs gives its temporaries: PATH.tmpPID, TARGET.tmp-PID-N).
void undo_child(const Shared& sh) {
  for (const auto& g : sh.groups)
    if (const int pgid = g.load(); pgid > 0) ::kill(-pgid, SIGKILL);
  for (int attempt = 0; attempt < 3; ++attempt) {
    bool left = false;
    for (const SharedTemporary& t : sh.temporaries) {
      if (!t.valid.load(std::memory_order_acquire)) continue;
      std::string path(t.path, strnlen(t.path, sizeof t.path));
      if (path.find(".tmp") == std::string::npos) continue;
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
      left = left || std::filesystem::exists(std::filesystem::symlink_status(path, ec));
    }
    if (!left) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a killed writer still going
  }
}

std::string status_text(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + ::strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

[[noreturn]] void end_with_line(int code, const std::string& line) {
  const std::string l = line + "\n";
  (void)!::write(2, l.data(), l.size());
  ::_exit(code);
}

// The parent: waits for the child, forwards the stop signals to it, and judges its end.
[[noreturn]] void supervise_child(pid_t child, Shared& sh, const sigset_t& waited_for) {
  using Clock = std::chrono::steady_clock;
  int stop = 0, status = 0;
  Clock::time_point stopped_at;
  bool killed = false;
  for (;;) {
    if (::waitpid(child, &status, WNOHANG) == child) break;
    // 20 ms while a stop is pending; else a wake-up a second is all (SIGCHLD ends the wait).
    const timespec wait = stop ? timespec{0, 20'000'000} : timespec{1, 0};
    siginfo_t info;
    const int sig = ::sigtimedwait(&waited_for, &info, &wait);
    if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP) {
      ::kill(child, sig);
      if (!stop) {
        stop = sig;
        stopped_at = Clock::now();
      }
    }
    if (!stop) continue;
    // The child's handler takes the signal at once and then stops within 10 s by itself; a child
    // that has not taken it has had it ignored or blocked (by a plug-in): it is ended now.
    const double waited = std::chrono::duration<double>(Clock::now() - stopped_at).count();
    if ((!sh.stop_taken.load() && waited >= 0.5) || waited >= 12.0) {
      ::kill(child, SIGKILL);
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      killed = true;
      break;
    }
  }
  if (!killed && sh.finished.load() && WIFEXITED(status) && WEXITSTATUS(status) == sh.code.load())
    ::_exit(WEXITSTATUS(status));
  // The child ended without finishing its command.
  const std::string call = shared_call_in_progress(sh);
  undo_child(sh);
  if (killed) {
    const std::string why = sh.stop_taken.load() ? "the work did not stop within 12 s" : "the signal did not reach the work";
    end_with_line(128 + stop, std::string("marsadcs: interrupted by ") + ::strsignal(stop) + "; " +
                                  (call.empty() ? why : call + ", which had not returned, kept the signal from marsadcs") +
                                  ": stopped at once, temporary output removed");
  }
  if (stop && WIFSIGNALED(status) && WTERMSIG(status) == stop) {
    // The stop signal's default action ended the child (no handler yet): end the same way.
    ::signal(stop, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, stop);
    ::pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    ::raise(stop);
    ::_exit(128 + stop);
  }
  if (!call.empty())
    end_with_line(1, "marsadcs: error: " + call + " ended the process (" + status_text(status) +
                         "); a plug-in must return an error code instead; the run stops, temporary output removed");
  if (sh.finished.load())
    end_with_line(1, "marsadcs: error: the process ended with " + status_text(status) +
                         " after its command had finished with exit status " + std::to_string(sh.code.load()) +
                         " (code run at exit: a plug-in's destructors?)");
  end_with_line(1, "marsadcs: error: the process ended (" + status_text(status) +
                       ") before its command finished, outside any call into a control-law plug-in; "
                       "temporary output removed");
}

}  // namespace

void add_exit_cleanup(ExitCleanup cleanup) {
  for (auto& c : g_cleanups) {
    ExitCleanup expected = nullptr;
    if (c.load() == cleanup || c.compare_exchange_strong(expected, cleanup)) return;
  }
}

void exit_now(int code, const std::string& line) {
  if (g_exiting.exchange(true)) {
    // Another thread is already on its way out: wait for it.
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  if (!line.empty()) {
    const std::string l = line + "\n";
    (void)!::write(2, l.data(), l.size());
  }
  for (auto& c : g_cleanups)
    if (ExitCleanup f = c.load()) f();
  finish_process(code);  // marsadcs itself decided this end (its line is out)
  ::_exit(code);
}

void supervise_process() {
  if (g_shared) return;
  void* mem = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED) return;
  auto* sh = new (mem) Shared;
  // Blocked before the fork: a signal sent to the parent at any time waits for sigtimedwait.
  sigset_t waited_for, old;
  sigemptyset(&waited_for);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) sigaddset(&waited_for, sig);
  ::pthread_sigmask(SIG_BLOCK, &waited_for, &old);
  const pid_t parent = ::getpid();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
    ::munmap(mem, sizeof(Shared));
    return;
  }
  if (pid > 0) supervise_child(pid, *sh, waited_for);
  // The child: dies with the parent (a SIGKILL to it leaves no orphan working on).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(128 + SIGKILL);
  sh->child = ::getpid();
  sh->parent = parent;
  g_shared = sh;
  ::pthread_atfork(nullptr, nullptr, [] { g_shared = nullptr; });
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

int owner_pid() {
  const Shared* sh = g_shared;
  return sh ? sh->parent : ::getpid();
}

void finish_process(int code) {
  if (Shared* sh = g_shared) {
    sh->code.store(code);
    sh->finished.store(1);
  }
}

void supervisor_note_temporary(const std::string& path, bool add) {
  Shared* sh = g_shared;
  if (!sh) return;
  const std::lock_guard<std::mutex> lock(g_shared_mutex);
  for (SharedTemporary& t : sh->temporaries) {
    const bool valid = t.valid.load(std::memory_order_relaxed);
    if (add && !valid && path.size() < sizeof t.path) {
      std::memcpy(t.path, path.c_str(), path.size() + 1);
      t.valid.store(1, std::memory_order_release);
      return;
    }
    if (!add && valid && path == t.path) {
      t.valid.store(0, std::memory_order_release);
      return;
    }
  }
}

void supervisor_note_child_group(int pgid, bool add) {
  Shared* sh = g_shared;
  if (!sh) return;
  const std::lock_guard<std::mutex> lock(g_shared_mutex);
  for (auto& g : sh->groups)
    if (g.load() == (add ? 0 : pgid)) {
      g.store(add ? pgid : 0);
      return;
    }
}

void supervisor_note_stop(int sig) {
  if (Shared* sh = g_shared) sh->stop_taken.store(sig);
}

PluginCall::PluginCall(const std::string& path, const char* function, double t, double timeout_s) {
  if (t_slot < 0) {
    t_slot = g_slots_used.fetch_add(1);
    if (t_slot >= kSlots) t_slot = kSlots - 1;  // more threads than slots: they share the last
  }
  start_guards(timeout_s > 0.0);
  Slot& s = g_slots[std::size_t(t_slot)];
  slot_ = t_slot;
  s.path.store(path.c_str(), std::memory_order_relaxed);
  s.function.store(function, std::memory_order_relaxed);
  s.t.store(t, std::memory_order_relaxed);
  s.limit_ns.store(timeout_s > 0.0 ? static_cast<long long>(timeout_s * 1e9) : 0, std::memory_order_relaxed);
  if (Shared* sh = g_shared) {
    SharedCall& c = sh->calls[std::size_t(slot_)];
    c.active.store(0, std::memory_order_release);  // a shared slot (more threads than slots)
    c.t = t;
    std::snprintf(c.function, sizeof c.function, "%s", function);
    std::snprintf(c.path, sizeof c.path, "%s", path.c_str());
    c.active.store(1, std::memory_order_release);
  }
  for (std::size_t i = 0; i < kGuardedSignals.size(); ++i) {
    std::memset(&saved_actions_[i], 0, sizeof saved_actions_[i]);
    ::sigaction(kGuardedSignals[i], nullptr, &saved_actions_[i]);
  }
  sigemptyset(&saved_mask_);
  ::pthread_sigmask(SIG_BLOCK, nullptr, &saved_mask_);
  s.start_ns.store(now_ns(), std::memory_order_release);
}

PluginCall::~PluginCall() {
  // The call has returned: every disposition and the thread's mask as before it, or the plug-in
  // changed them (restored at once; then the run stops). Another thread of marsadcs must not
  // change them while a call runs (none does: the handlers are installed before the work).
  std::string changed;
  for (std::size_t i = 0; i < kGuardedSignals.size(); ++i) {
    struct sigaction now;
    std::memset(&now, 0, sizeof now);
    ::sigaction(kGuardedSignals[i], nullptr, &now);
    if (same_action(now, saved_actions_[i])) continue;
    ::sigaction(kGuardedSignals[i], &saved_actions_[i], nullptr);
    changed += std::string(changed.empty() ? "" : ", ") + "SIG" + sigabbrev_np(kGuardedSignals[i]);
  }
  sigset_t mask;
  sigemptyset(&mask);
  ::pthread_sigmask(SIG_BLOCK, nullptr, &mask);
  bool mask_changed = false;
  for (int sig = 1; sig < NSIG; ++sig) mask_changed = mask_changed || sigismember(&mask, sig) != sigismember(&saved_mask_, sig);
  if (mask_changed) ::pthread_sigmask(SIG_SETMASK, &saved_mask_, nullptr);
  if (!changed.empty() || mask_changed) {
    const std::string what = changed.empty() ? "the signal mask"
                             : "the disposition of " + changed + (mask_changed ? " and the signal mask" : "");
    exit_now(1, "marsadcs: error: " + describe(slot_, now_ns()) + " changed " + what +
                    " (restored: signals belong to marsadcs, which stops on Ctrl-C and SIGTERM); the run stops");
  }
  g_slots[std::size_t(slot_)].start_ns.store(0, std::memory_order_release);
  if (Shared* sh = g_shared) sh->calls[std::size_t(slot_)].active.store(0, std::memory_order_release);
}

std::string plugin_call_in_progress() {
  const long long now = now_ns();
  const int used = g_slots_used.load(std::memory_order_acquire);
  for (int i = 0; i < used && i < kSlots; ++i) {
    long long running = 0;
    const std::string call = describe(i, now, &running);
    if (call.empty()) continue;
    char tail[64];
    std::snprintf(tail, sizeof tail, " for %.1f s", double(running) * 1e-9);
    return call + tail;
  }
  return "";
}

}  // namespace marsadcs
