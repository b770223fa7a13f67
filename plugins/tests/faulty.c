/* Plugins that fail on purpose, for surfbench's own tests. Built once per -D:
   FAULT_SEGV dereferences NULL on the first ray, FAULT_HANG loops forever, FAULT_ABI2
   reports ABI version 2, FAULT_NOSYM exports neither solve nor intersect, FAULT_DECLINE
   (with FAULT_NOSYM) exports a surfbench_solve that answers -1 to everything,
   FAULT_CTOR_HANG never returns from its constructor, FAULT_CTOR_HELPER starts a helper
   process (`sleep 987651`) from its constructor, FAULT_CTOR_PRINT prints (JSON among it)
   to stdout from its constructor. A sphere intersector otherwise (kind 1,
   the textbook form). */
#include "../surfbench_plugin.h"
#include <stddef.h>
#include <stdlib.h>

#ifdef FAULT_CTOR_HANG
static volatile int ctor_spin = 0;
__attribute__((constructor)) static void hang_at_load(void) { for (;;) ctor_spin++; }
#endif

#ifdef FAULT_CTOR_HELPER
__attribute__((constructor)) static void helper_at_load(void) { (void)!system("sleep 987651 >/dev/null 2>&1 &"); }
#endif

#ifdef FAULT_CTOR_PRINT
#include <stdio.h>
__attribute__((constructor)) static void print_at_load(void) { printf("{\"abi\": 99}\nhello from the constructor\n"); fflush(stdout); }
#endif

#ifdef FAULT_DECLINE
int32_t surfbench_solve(const double *c, int32_t n, double *re, double *im) {
  (void)c; (void)n; (void)re; (void)im;
  return -1;
}
#endif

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
