/* marsadcs control-law plug-in interface, ABI version 1 (C, no C++ types).
 *
 * A plug-in is a shared library that exports the functions below with C linkage. marsadcs loads
 * it for `[control] plugin = "path/to/law.so"` in a scenario file and calls marsadcs_control
 * once at the start of every integration step, in place of the built-in PD law; the torque it
 * returns is held over the step (zero-order hold), exactly like the PD's.
 *
 *   marsadcs_control_abi   required: must return MARSADCS_CONTROLLER_ABI.
 *   marsadcs_control_init  optional: called once per simulated case (and once when the scenario
 *                          is checked) with the [control.params] table as TOML text ("" when the
 *                          scenario has none); returns the law's state. Returning NULL refuses
 *                          the scenario (exit 2).
 *   marsadcs_control       required: writes the torque u_B [N m, body axes] for the input and
 *                          returns 0; any other value stops the run (exit 1).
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

#define MARSADCS_CONTROLLER_ABI 1

typedef struct {
  double t, dt;                      /* s: time of this step, step length */
  int mode;                          /* 0 none, 1 sun, 2 nadir, 3 gmo */
  double sigma_BN[3], omega_BN_B[3]; /* MRP; rad/s in B */
  double sigma_BR[3], omega_BR_B[3]; /* errors to the active reference */
  double omega_RN_B[3];              /* reference rate, in B */
  double inertia[3];                 /* kg m^2, principal */
} marsadcs_control_in;

int marsadcs_control_abi(void);                                               /* must return MARSADCS_CONTROLLER_ABI */
void* marsadcs_control_init(const char* params_toml);                         /* optional; params = the [control.params] table as TOML text */
int marsadcs_control(const marsadcs_control_in* in, double u_B[3], void* state); /* 0 = ok; N m */
void marsadcs_control_free(void* state);                                      /* optional */

#ifdef __cplusplus
}
#endif

#endif /* MARSADCS_CONTROLLER_H */
