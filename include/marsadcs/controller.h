/* marsadcs control-law plug-in interface, ABI version 2 (C, no C++ types).
 *
 * A plug-in is a shared library that exports the functions below with C linkage. marsadcs loads
 * it for `[control] plugin = "path/to/law.so"` in a scenario file and calls marsadcs_control
 * once at the start of every integration step, in place of the built-in PD law; the torque it
 * returns is held over the step (zero-order hold), exactly like the PD's.
 *
 *   marsadcs_control_abi   required: returns the version the plug-in was built for: 2 (this
 *                          header) or 1 (the older header: its plug-ins still load and read
 *                          only the fields marked "ABI 1" below, which come first and have not
 *                          moved).
 *   marsadcs_control_init  optional: called once per simulated case (and once when the scenario
 *                          is checked) with the [control.params] table as TOML text ("" when the
 *                          scenario has none); returns the law's state. Returning NULL refuses
 *                          the scenario (exit 2).
 *   marsadcs_control       required: writes the torque u_B [N m, body axes] for the input and
 *                          returns 0; any other value stops the run (exit 1). With [wheels] u_B
 *                          is the torque asked of the wheels (mapped and limited by marsadcs).
 *   marsadcs_control_free  optional: releases what init returned, once per init, also when the
 *                          run stops early.
 *
 * Campaigns simulate several cases at once on worker threads, each with its own init state:
 * marsadcs_control must keep everything it changes in that state, never in mutable globals.
 * The plug-in is the user's own code, run with the user's rights: a crash in it ends marsadcs.
 */
#ifndef MARSADCS_CONTROLLER_H
#define MARSADCS_CONTROLLER_H

#ifdef __cplusplus
extern "C" {
#endif

#define MARSADCS_CONTROLLER_ABI 2
#define MARSADCS_MAX_WHEELS 8

/* The pointing modes, as numbered in ControlInput.mode: one constant per row of marsadcs/modes.def
 * (MARSADCS_MODE_none, MARSADCS_MODE_sun, ...). */
#define MARSADCS_MODE_ROW(id, number, ...) MARSADCS_MODE_##id = number,
enum marsadcs_mode {
#include "modes.def"
};
#undef MARSADCS_MODE_ROW

typedef struct {
  /* ABI 1. With [sensors] (an estimator) the attitude and rates here are what the craft knows:
   * sigma_BN the MEKF's estimate, omega_BN_B the gyro reading minus the estimated bias, and the
   * errors computed from those; without, the truth (the paper's controller). */
  double t, dt;                      /* s: time of this step, step length */
  int mode;                          /* enum marsadcs_mode (MARSADCS_MODE_sun, ...) */
  double sigma_BN[3], omega_BN_B[3]; /* MRP; rad/s in B */
  double sigma_BR[3], omega_BR_B[3]; /* errors to the active reference */
  double omega_RN_B[3];              /* reference rate, in B */
  double inertia[3];                 /* kg m^2, principal */
  /* ABI 2 (read these only when marsadcs_control_abi returns 2). */
  int estimated;                     /* 1: the ABI 1 attitude is the estimator's; 0: the truth */
  double omega_meas_B[3];            /* gyro reading, rad/s in B (= omega_BN_B when estimated = 0) */
  double bias_hat[3];                /* estimated gyro bias, rad/s (0 when estimated = 0) */
  double P[36];                      /* MEKF covariance, row-major, error state (dtheta [rad], bias
                                        [rad/s]) with [BN] = exp(-[dtheta x]) [B^N]; 0 when estimated = 0 */
  int n_wheels;                      /* reaction wheels ([wheels]); 0: the torque is ideal */
  double Omega[MARSADCS_MAX_WHEELS];           /* wheel speeds relative to the body, rad/s */
  double G_s[MARSADCS_MAX_WHEELS][3];          /* unit spin axes in B */
  double J_s[MARSADCS_MAX_WHEELS];             /* spin inertias, kg m^2 */
  double wheel_max_torque, wheel_max_speed;    /* motor limits: N m, rad/s */
  double h_B[3];                     /* the wheels' momentum in B, N m s */
} marsadcs_control_in;

int marsadcs_control_abi(void);                                               /* MARSADCS_CONTROLLER_ABI (2) or 1 */
void* marsadcs_control_init(const char* params_toml);                         /* optional; params = the [control.params] table as TOML text */
int marsadcs_control(const marsadcs_control_in* in, double u_B[3], void* state); /* 0 = ok; N m */
void marsadcs_control_free(void* state);                                      /* optional */

#ifdef __cplusplus
}
#endif

#endif /* MARSADCS_CONTROLLER_H */
