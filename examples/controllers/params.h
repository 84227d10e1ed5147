/* Reading numbers from the [control.params] TOML text in the example plug-ins: enough TOML for
 * `key = number` lines at the top of the table (no sub-tables, no inline tables). */
#ifndef MARSADCS_EXAMPLE_PARAMS_H
#define MARSADCS_EXAMPLE_PARAMS_H

#include <stdlib.h>
#include <string.h>

/* 1 and *value set when `key = number` is in toml, 0 when the key is absent, -1 when its value is
 * not a number. Stops at the first [table] header. */
static int param_number(const char* toml, const char* key, double* value) {
  const size_t n = strlen(key);
  const char* line = toml;
  while (line && *line) {
    while (*line == ' ' || *line == '\t') ++line;
    if (*line == '[') return 0;
    if (strncmp(line, key, n) == 0) {
      const char* p = line + n;
      while (*p == ' ' || *p == '\t') ++p;
      if (*p == '=') {
        char* end = NULL;
        *value = strtod(p + 1, &end);
        while (end && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
        return end && end != p + 1 && (*end == '\n' || *end == '\0' || *end == '#') ? 1 : -1;
      }
    }
    line = strchr(line, '\n');
    if (line) ++line;
  }
  return 0;
}

/* The PD gains of marsadcs' built-in law from params: explicit K and P, or the paper's design rule
 * P = 2 I_max / decay_time, K = P^2 / (damping^2 I_min) (decay_time 120 s and damping 1 when
 * absent), written as marsadcs writes it so that the doubles are the same. 0 on bad params. */
static int pd_gains(const char* toml, const double inertia[3], double* K, double* P) {
  double decay_time = 120.0, damping = 1.0;
  const double i_max = inertia[0] > inertia[1] ? (inertia[0] > inertia[2] ? inertia[0] : inertia[2])
                                               : (inertia[1] > inertia[2] ? inertia[1] : inertia[2]);
  const double i_min = inertia[0] < inertia[1] ? (inertia[0] < inertia[2] ? inertia[0] : inertia[2])
                                               : (inertia[1] < inertia[2] ? inertia[1] : inertia[2]);
  if (param_number(toml, "decay_time", &decay_time) < 0 || param_number(toml, "damping", &damping) < 0) return 0;
  if (!(decay_time > 0.0) || !(damping > 0.0)) return 0;
  const int has_P = param_number(toml, "P", P), has_K = param_number(toml, "K", K);
  if (has_P < 0 || has_K < 0) return 0;
  if (!has_P) *P = 2.0 * i_max / decay_time;
  if (!has_K) *K = *P * *P / (damping * damping * i_min);
  return *K > 0.0 && *P > 0.0;
}

/* A malloc'd copy of text (NULL when out of memory): the state keeps the params it reads. */
static char* copy_text(const char* text) {
  char* copy = malloc(strlen(text) + 1);
  if (copy) strcpy(copy, text);
  return copy;
}

#endif
