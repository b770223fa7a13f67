/* Plugins that fail on purpose, for surfbench's own tests. Built once per -D:
   FAULT_SEGV dereferences NULL on the first ray, FAULT_HANG loops forever, FAULT_ABI2
   reports ABI version 2, FAULT_NOSYM exports neither solve nor intersect. A sphere
   intersector otherwise (kind 1, the textbook form). */
#include "../surfbench_plugin.h"
#include <math.h>
#include <stddef.h>

#ifdef FAULT_ABI2
int32_t surfbench_abi_version(void) { return 2; }
#else
int32_t surfbench_abi_version(void) { return 1; }
#endif

#ifndef FAULT_NOSYM
static volatile int probed = 0;
int32_t surfbench_intersect(int32_t kind, const double *p, const double o[3], const double d[3],
                            double t_min, double t_max, double *t, int32_t max_hits) {
  if (kind != 1) return -1;
  /* The probe's ray (origin (0, 0, 5)) is answered, so the library is accepted; the
     fault strikes on the rays of the run. */
  if (!(o[0] == 0.0 && o[1] == 0.0 && o[2] == 5.0)) {
#ifdef FAULT_SEGV
    volatile int *null = NULL;
    *null = 1;
#endif
#ifdef FAULT_HANG
    for (;;) probed++;
#endif
  }
  double f[3] = {o[0] - p[0], o[1] - p[1], o[2] - p[2]};
  double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  double b = 2.0 * (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
  double c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - p[3] * p[3];
  double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return 0;
  double s = sqrt(disc), x[2] = {(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)};
  int k = 0;
  for (int i = 0; i < 2; i++)
    if (x[i] >= t_min && x[i] <= t_max && k < max_hits) t[k++] = x[i];
  return k;
}
#endif
