#include "engine/process_guard.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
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
  char line[1024];
  std::snprintf(line, sizeof line, "control-law plug-in %s in %s at t = %.6g s", path ? path : "?",
                function ? function : "?", t);
  if (running_ns) *running_ns = now - start;
  if (limit_ns) *limit_ns = limit;
  return line;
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

// exit() while a plug-in call runs: the plug-in ended the process, not marsadcs.
extern "C" void exit_during_plugin_call() {
  if (g_exiting.load()) return;
  const long long now = now_ns();
  const int used = g_slots_used.load(std::memory_order_acquire);
  for (int i = 0; i < used && i < kSlots; ++i)
    if (const std::string call = describe(i, now); !call.empty())
      exit_now(1, "marsadcs: error: " + call + " called exit(); a plug-in must return an error code instead; the run stops");
}

void start_guards(bool bounded) {
  static std::once_flag at_exit_once, watchdog_once;
  std::call_once(at_exit_once, [] { std::atexit(exit_during_plugin_call); });
  if (bounded) std::call_once(watchdog_once, [] { std::thread(watch_bounded_calls).detach(); });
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
  ::_exit(code);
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
  s.start_ns.store(now_ns(), std::memory_order_release);
}

PluginCall::~PluginCall() { g_slots[std::size_t(slot_)].start_ns.store(0, std::memory_order_release); }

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
