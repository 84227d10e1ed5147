/* The paper's PD law with fixed gains (K = 1/180 N m, P = 1/6 N m s: the design rule's for the
 * paper's craft) built twice (tests/CMakeLists.txt): PROBE_ABI = 1 says it was built for ABI 1
 * and reads only those fields; PROBE_ABI = 2 also checks ABI 2's fields and returns 9 from
 * marsadcs_control when they disagree with what the scenario gives (the estimator's rate is the
 * gyro reading minus the bias estimate, P symmetric with a positive diagonal, unit wheel axes). */
#include <marsadcs/controller.h>

#include <math.h>
#include <stdlib.h>

int marsadcs_control_abi(void) { return PROBE_ABI; }

int marsadcs_control(const marsadcs_control_in* in, double u_B[3], void* state) {
  (void)state;
  const double K = 1.0 / 180.0, P = 1.0 / 6.0;
  for (int i = 0; i < 3; ++i) u_B[i] = -K * in->sigma_BR[i] - P * in->omega_BR_B[i];
#if PROBE_ABI == 2
  if (in->estimated) {
    for (int i = 0; i < 3; ++i) {
      if (fabs(in->omega_meas_B[i] - in->bias_hat[i] - in->omega_BN_B[i]) > 1e-15) return 9;
      if (!(in->P[7 * i] > 0.0) || !(in->P[7 * (i + 3)] > 0.0)) return 9;
    }
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c)
        if (in->P[6 * r + c] != in->P[6 * c + r]) return 9;
  } else {
    for (int i = 0; i < 36; ++i)
      if (in->P[i] != 0.0) return 9;
  }
  for (int w = 0; w < in->n_wheels; ++w) {
    const double* g = in->G_s[w];
    if (fabs(g[0] * g[0] + g[1] * g[1] + g[2] * g[2] - 1.0) > 1e-15 || !(in->J_s[w] > 0.0)) return 9;
  }
  if (in->n_wheels > 0 && !(in->wheel_max_speed > 0.0)) return 9;
#endif
  return 0;
}
