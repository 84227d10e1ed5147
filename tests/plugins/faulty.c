/* Test plug-ins, one per failure, from one file: FAULT selects the failure at build time
 * (tests/CMakeLists.txt). Every variant logs "init" and "free" to the file named by
 * `log = '...'` in [control.params] when given, so a test can count them. */
#include <marsadcs/controller.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FAULT_NONE 0
#define FAULT_NO_CONTROL 1 /* marsadcs_control missing */
#define FAULT_ABI 2        /* marsadcs_control_abi returns 3 (no such version) */
#define FAULT_INIT_NULL 3  /* marsadcs_control_init returns NULL */
#define FAULT_RETURN 4     /* marsadcs_control returns 7 from t = 5 s */
#define FAULT_NAN 5        /* a NaN torque from t = 5 s */
#define FAULT_HANG 6       /* from t = 5 s never returns (logs "hang" first), whatever signals come */
#define FAULT_EXIT 7       /* calls exit(0) at t = 5 s */
#define FAULT_PRINT 8      /* prints on stdout (printf, puts, write(1)) in init, in calls before t = 3 s and in free */
#define FAULT_HUGE 9       /* a torque of 1e30 N m (finite) from t = 5 s */

typedef struct {
  char log[512];
} faulty_state;

static void note(const faulty_state* s, const char* what) {
  if (!s->log[0]) return;
  FILE* f = fopen(s->log, "a");
  if (f) {
    fprintf(f, "%s\n", what);
    fclose(f);
  }
}

int marsadcs_control_abi(void) { return FAULT == FAULT_ABI ? 3 : MARSADCS_CONTROLLER_ABI; }

void* marsadcs_control_init(const char* params_toml) {
  if (FAULT == FAULT_INIT_NULL) return NULL;
  faulty_state* s = calloc(1, sizeof *s);
  const char* p = strstr(params_toml, "log = '");
  if (s && p) {
    p += strlen("log = '");
    const char* end = strchr(p, '\'');
    const size_t n = end ? (size_t)(end - p) : 0;
    if (n < sizeof s->log) memcpy(s->log, p, n);
  }
  if (s) note(s, "init");
  if (FAULT == FAULT_PRINT) {
    printf("PLUGIN-STDOUT init\n");
    fflush(stdout);
    if (write(1, "PLUGIN-STDOUT write\n", 20) < 0) return NULL;
  }
  return s;
}

#if FAULT != FAULT_NO_CONTROL
int marsadcs_control(const marsadcs_control_in* in, double u_B[3], void* state) {
  (void)state;
  u_B[0] = u_B[1] = u_B[2] = 0.0;
  if (in->t >= 5.0 && FAULT == FAULT_RETURN) return 7;
  if (in->t >= 5.0 && FAULT == FAULT_NAN) u_B[1] = NAN;
  if (in->t >= 5.0 && FAULT == FAULT_HANG) {
    note(state, "hang");
    for (;;) sleep(1); /* a signal handler's return lands back here */
  }
  if (in->t >= 5.0 && FAULT == FAULT_EXIT) exit(0);
  if (in->t < 3.0 && FAULT == FAULT_PRINT) printf("PLUGIN-STDOUT t = %g\n", in->t);
  if (in->t >= 5.0 && FAULT == FAULT_HUGE) u_B[2] = 1e30;
  return 0;
}
#endif

void marsadcs_control_free(void* state) {
  note(state, "free");
  if (FAULT == FAULT_PRINT) puts("PLUGIN-STDOUT free");
  free(state);
}
