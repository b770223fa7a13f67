/* GSL's closed forms as a surfbench solver (plugin:gsl-poly): gsl_poly_solve_quadratic and
   gsl_poly_solve_cubic, real roots only (GSL 2.7 has no gsl_poly_solve_quartic). */
#include "../surfbench_plugin.h"
#include <gsl/gsl_poly.h>

int32_t surfbench_abi_version(void) { return 1; }

int32_t surfbench_solve(const double *c, int32_t n, double *re, double *im) {
  double x[3];
  int k;
  if (n == 2) {
    k = gsl_poly_solve_quadratic(c[0], c[1], c[2], &x[0], &x[1]);
  } else if (n == 3) {
    if (c[0] == 0.0) return -1;
    /* GSL's cubic is monic: x^3 + a x^2 + b x + c. */
    k = gsl_poly_solve_cubic(c[1] / c[0], c[2] / c[0], c[3] / c[0], &x[0], &x[1], &x[2]);
  } else {
    return -1;
  }
  for (int i = 0; i < k; i++) { re[i] = x[i]; im[i] = 0.0; }
  return k;
}
