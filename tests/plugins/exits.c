/* Test plug-ins that end the process or take the stop signals away, one per way, from one file:
 * HOW selects the variant at build time (tests/CMakeLists.txt). Otherwise a law of zero torque.
 * The variants that hang first log "hang" to the file named by `log = '...'` in
 * [control.params], so a test knows when the call is stuck. */
#include <marsadcs/controller.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define HOW_CTOR_EXIT 1      /* _exit(0) in a constructor (run by dlopen) */
#define HOW_ABI_QUICK_EXIT 2 /* quick_exit(0) in marsadcs_control_abi */
#define HOW_INIT_EXIT 3      /* exit(0) in marsadcs_control_init */
#define HOW_CONTROL_EXIT 4   /* _exit(0) in marsadcs_control at t = 5 s */
#define HOW_FREE_ABORT 5     /* abort() in marsadcs_control_free */
#define HOW_INIT_SIGIGN 6    /* ignores SIGINT and SIGTERM in init; then 20 ms per control call */
#define HOW_CONTROL_SIGIGN 7 /* at t = 5 s ignores SIGINT and SIGTERM in marsadcs_control, never returns */

#if HOW == HOW_CTOR_EXIT
__attribute__((constructor)) static void on_load(void) { _exit(0); }
#endif

typedef struct {
  char log[512];
} exits_state;

int marsadcs_control_abi(void) {
  if (HOW == HOW_ABI_QUICK_EXIT) quick_exit(0);
  return MARSADCS_CONTROLLER_ABI;
}

void* marsadcs_control_init(const char* params_toml) {
  if (HOW == HOW_INIT_EXIT) exit(0);
  if (HOW == HOW_INIT_SIGIGN) {
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
  }
  exits_state* s = calloc(1, sizeof *s);
  const char* p = strstr(params_toml, "log = '");
  if (s && p) {
    p += strlen("log = '");
    const char* end = strchr(p, '\'');
    const size_t n = end ? (size_t)(end - p) : 0;
    if (n < sizeof s->log) memcpy(s->log, p, n);
  }
  return s;
}

int marsadcs_control(const marsadcs_control_in* in, double u_B[3], void* state) {
  const exits_state* s = state;
  u_B[0] = u_B[1] = u_B[2] = 0.0;
  if (HOW == HOW_CONTROL_EXIT && in->t >= 5.0) _exit(0);
  if (HOW == HOW_INIT_SIGIGN) usleep(20000);
  if (HOW == HOW_CONTROL_SIGIGN && in->t >= 5.0) {
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
    FILE* f = s->log[0] ? fopen(s->log, "a") : NULL;
    if (f) {
      fputs("hang\n", f);
      fclose(f);
    }
    for (;;) sleep(1);
  }
  return 0;
}

void marsadcs_control_free(void* state) {
  free(state);
  if (HOW == HOW_FREE_ABORT) abort();
}
