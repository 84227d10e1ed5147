/* A PID attitude law as a marsadcs plug-in: the PD of Eq. 29 plus integral action on the MRP
 * error, u_B = -K sigma_B/R - P omega_B/R - Ki z, z = integral of sigma_B/R dt, which removes the
 * steady-state error a constant disturbance torque d leaves with the PD (sigma = d / K).
 * Anti-windup: each component of Ki z is held within +-integral_limit [N m].
 * [control.params]: Ki [N m / s] and integral_limit [N m] (both required, > 0), and the PD gains
 * as for pd.c (decay_time, damping, or explicit K and P). Linearised per axis,
 * 4 I sigma''' + 4 P sigma'' + K sigma' + Ki sigma = 0 is stable for Ki < K P / I_max. */
#include <marsadcs/controller.h>

#include <stdlib.h>

#include "params.h"

typedef struct {
  char* params;
  double Ki, integral_limit; /* N m / s, N m */
  double z[3];               /* integral of sigma_B/R [s] */
} pid_state;

int marsadcs_control_abi(void) { return MARSADCS_CONTROLLER_ABI; }

void* marsadcs_control_init(const char* params_toml) {
  const double unit[3] = {1.0, 1.0, 1.0};
  double K, P, Ki, limit;
  if (!pd_gains(params_toml, unit, &K, &P) || param_number(params_toml, "Ki", &Ki) != 1 ||
      param_number(params_toml, "integral_limit", &limit) != 1 || !(Ki > 0.0) || !(limit > 0.0))
    return NULL;
  pid_state* s = calloc(1, sizeof *s);
  if (s) s->params = copy_text(params_toml);
  if (!s || !s->params) {
    free(s);
    return NULL;
  }
  s->Ki = Ki;
  s->integral_limit = limit;
  return s;
}

int marsadcs_control(const marsadcs_control_in* in, double u_B[3], void* state) {
  pid_state* s = state;
  double K, P;
  if (!pd_gains(s->params, in->inertia, &K, &P)) return 1;
  const double z_max = s->integral_limit / s->Ki;
  for (int i = 0; i < 3; ++i) {
    u_B[i] = -K * in->sigma_BR[i] - P * in->omega_BR_B[i] - s->Ki * s->z[i];
    /* The integral over the step that follows, clamped (anti-windup). */
    double z = s->z[i] + in->sigma_BR[i] * in->dt;
    s->z[i] = z > z_max ? z_max : (z < -z_max ? -z_max : z);
  }
  return 0;
}

void marsadcs_control_free(void* state) {
  pid_state* s = state;
  free(s->params);
  free(s);
}
