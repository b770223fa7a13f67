/* Plugins that fail on purpose, for surfbench's own tests. Built once per -D:
   FAULT_SEGV dereferences NULL on the first ray, FAULT_HANG loops forever, FAULT_ABI2
   reports ABI version 2, FAULT_NOSYM exports neither solve nor intersect. A sphere
   intersector otherwise (kind 1, the textbook form). */
#include "../surfbench_plugin.h"
#include <stddef.h>

#ifdef FAULT_ABI2
int32_t surfbench_abi_version(void) { return 2; }
#else
int32_t surfbench_abi_version(void) { return 1; }
#endif

#ifndef FAULT_NOSYM
/* The textbook sphere of the examples, renamed: the faulty entry point wraps it. */
#define surfbench_abi_version naive_abi_version
#define surfbench_intersect naive_intersect
#include "../examples/naive.c"
#undef surfbench_abi_version
#undef surfbench_intersect

static volatile int spin = 0;
int32_t surfbench_intersect(int32_t kind, const double *p, const double o[3], const double d[3],
                            double t_min, double t_max, double *t, int32_t max_hits) {
  /* The probe's ray (origin (0, 0, 5)) is answered, so the library is accepted; the
     fault strikes on the rays of the run. */
  if (kind == 1 && !(o[0] == 0.0 && o[1] == 0.0 && o[2] == 5.0)) {
#ifdef FAULT_SEGV
    volatile int *null = NULL;
    *null = 1;
#endif
#ifdef FAULT_HANG
    for (;;) spin++;
#endif
  }
  return naive_intersect(kind, p, o, d, t_min, t_max, t, max_hits);
}
#endif
