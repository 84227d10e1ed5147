#include "control.hpp"

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "process/process_guard.hpp"

namespace marsadcs {

PdGains design_gains(const Vec3& inertia, const ControlDesign& design) {
  PdGains g;
  g.P = design.P ? *design.P : 2.0 * inertia.maxCoeff() / design.decay_time;
  g.K = design.K ? *design.K
                 : g.P * g.P / (design.damping * design.damping * inertia.minCoeff());
  return g;
}

AxisResponse axis_response(const Vec3& inertia, const PdGains& g) {
  AxisResponse r;
  for (int i = 0; i < 3; ++i) {
    const double I = inertia[i];
    r.decay_time[i] = 2.0 * I / g.P;
    r.damping[i] = g.P / std::sqrt(g.K * I);
    r.natural_frequency[i] = std::sqrt(g.K * I) / (2.0 * I);
  }
  return r;
}

namespace {

[[noreturn]] void plugin_error(const std::string& path, const std::string& what) {
  throw InputError("control.plugin: " + path + ": " + what);
}

// Calls outside the steps have no simulated time.
constexpr double kNoTime = std::numeric_limits<double>::quiet_NaN();

// dlclose runs the library's destructors (and what its constructors registered with atexit):
// user code like any call.
void close_library(void* handle, const std::string& path, double timeout_s) {
  const PluginCall call(path, "its destructors (dlclose)", kNoTime, timeout_s);
  dlclose(handle);
}

}  // namespace

ControlLaw::ControlLaw(const PdGains& gains, const ControlPlugin& plugin)
    : gains_(gains), path_(plugin.path), step_timeout_(plugin.step_timeout) {
  if (plugin.function) {
    function_ = plugin.function;
    return;
  }
  if (path_.empty()) return;
  // dlopen searches the library path for a bare name: a name without '/' is a file here.
  const std::string file = path_.find('/') == std::string::npos ? "./" + path_ : path_;
  void* handle = nullptr;
  {
    const PluginCall call(path_, "its constructors (dlopen)", kNoTime, step_timeout_);
    handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  }
  if (!handle) {
    const char* why = dlerror();
    plugin_error(path_, std::string("cannot load the plug-in (") + (why ? why : "unknown reason") +
                            "); give a shared library built from include/marsadcs/controller.h");
  }
  // Releases the library when a check below fails; the destructor takes over at the end.
  struct Guard {
    void* h;
    const ControlLaw& law;
    ~Guard() { if (h) close_library(h, law.path_, law.step_timeout_); }
  } guard{handle, *this};
  auto symbol = [&](const char* name, bool required) {
    void* p = dlsym(handle, name);
    if (!p && required)
      plugin_error(path_, std::string("does not export ") + name +
                              " (define it with C linkage, as include/marsadcs/controller.h declares)");
    return p;
  };
  auto* abi = reinterpret_cast<int (*)()>(symbol("marsadcs_control_abi", true));
  auto* control = reinterpret_cast<ControlFn>(symbol("marsadcs_control", true));
  auto* init = reinterpret_cast<void* (*)(const char*)>(symbol("marsadcs_control_init", false));
  auto* free_fn = reinterpret_cast<FreeFn>(symbol("marsadcs_control_free", false));
  // Version 1's fields are the first of version 2's struct, unchanged: a version 1 plug-in reads
  // the prefix it knows.
  int v = 0;
  {
    const PluginCall call(path_, "marsadcs_control_abi", kNoTime, step_timeout_);
    v = abi();
  }
  if (v != 1 && v != MARSADCS_CONTROLLER_ABI)
    plugin_error(path_, "marsadcs_control_abi() returned " + std::to_string(v) + ", this marsadcs takes 1 or " +
                            std::to_string(MARSADCS_CONTROLLER_ABI) +
                            "; rebuild the plug-in against its include/marsadcs/controller.h");
  void* state = nullptr;
  if (init) {
    const PluginCall call(path_, "marsadcs_control_init", kNoTime, step_timeout_);
    state = init(plugin.params.c_str());
    if (!state)
      plugin_error(path_, "marsadcs_control_init returned NULL (the plug-in refused its [control.params]"
                          "; see its documentation for the parameters it takes)");
  }
  guard.h = nullptr;
  handle_ = handle;
  state_ = state;
  control_ = control;
  free_ = free_fn;
}

ControlLaw::~ControlLaw() {
  if (!handle_) return;
  if (free_) {
    const PluginCall call(path_, "marsadcs_control_free", kNoTime, step_timeout_);
    free_(state_);
  }
  close_library(handle_, path_, step_timeout_);
}

Vec3 ControlLaw::plugin_torque(const marsadcs_control_in& in) {
  double u[3] = {0.0, 0.0, 0.0};
  int rc = 0;
  if (function_) {
    rc = function_(in, u);  // in this process (Python): its own errors carry their traceback
  } else {
    const PluginCall call(path_, "marsadcs_control", in.t, step_timeout_);
    rc = control_(&in, u, state_);
  }
  char msg[512];
  if (rc != 0) {
    std::snprintf(msg, sizeof msg, "control plug-in %s: marsadcs_control returned %d at t = %.6g s; the run stops",
                  path_.c_str(), rc, in.t);
    throw SimulationError(msg);
  }
  const Vec3 u_B(u[0], u[1], u[2]);
  if (!u_B.allFinite()) {
    std::snprintf(msg, sizeof msg,
                  "control plug-in %s: non-finite torque u_B = [%g, %g, %g] N m at t = %.6g s; the run stops",
                  path_.c_str(), u[0], u[1], u[2], in.t);
    throw SimulationError(msg);
  }
  return u_B;
}

void check_control_plugin(const ControlPlugin& plugin) {
  if (!plugin.path.empty()) ControlLaw law(PdGains{}, plugin);
}

}  // namespace marsadcs
