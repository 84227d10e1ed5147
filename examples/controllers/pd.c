/* The paper's PD law (Eq. 29) as a marsadcs plug-in: u_B = -K sigma_B/R - P omega_B/R, with the
 * gains of marsadcs' built-in law (the design rule from decay_time and damping, or explicit K
 * and P, all in [control.params]). It reproduces the built-in law's trajectory bit for bit. */
#include <marsadcs/controller.h>

#include <stdlib.h>

#include "params.h"

int marsadcs_control_abi(void) { return MARSADCS_CONTROLLER_ABI; }

void* marsadcs_control_init(const char* params_toml) {
  const double unit[3] = {1.0, 1.0, 1.0}; /* the inertia comes with each step: check the params only */
  double K, P;
  if (!pd_gains(params_toml, unit, &K, &P)) return NULL;
  return copy_text(params_toml); /* the state: the params, read again with each step's inertia */
}

int marsadcs_control(const marsadcs_control_in* in, double u_B[3], void* state) {
  double K, P;
  if (!pd_gains(state, in->inertia, &K, &P)) return 1;
  for (int i = 0; i < 3; ++i) u_B[i] = -K * in->sigma_BR[i] - P * in->omega_BR_B[i];
  return 0;
}

void marsadcs_control_free(void* state) { free(state); }
