/* The empty plugin (plugin:empty): answers "no hit" at once. Running it beside a built-in
   method on the same rays measures the call overhead of the plugin ABI. */
#include "../surfbench_plugin.h"

int32_t surfbench_abi_version(void) { return 1; }

int32_t surfbench_intersect(int32_t kind, const double *p, const double o[3], const double d[3],
                            double t_min, double t_max, double *t, int32_t max_hits) {
  (void)p; (void)o; (void)d; (void)t_min; (void)t_max; (void)t; (void)max_hits;
  return kind == 1 ? 0 : -1;
}

int32_t surfbench_solve(const double *c, int32_t n, double *re, double *im) {
  (void)c; (void)re; (void)im;
  return n >= 1 && n <= 10 ? 0 : -1;
}
