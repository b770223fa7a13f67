/* GSL's general solver as a surfbench solver (plugin:gsl-complex): gsl_poly_complex_solve,
   the balanced companion matrix and its QR eigenvalues, every root, real and complex. */
#include "../surfbench_plugin.h"
#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>
#include <stdlib.h>

int32_t surfbench_abi_version(void) { return 1; }

int32_t surfbench_solve(const double *c, int32_t n, double *re, double *im) {
  if (n < 1 || n > 100 || c[0] == 0.0) return -1;
  double a[101], z[200];
  for (int i = 0; i <= n; i++) a[i] = c[n - i]; /* GSL wants the lowest power first */
  gsl_set_error_handler_off();
  gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc((size_t)n + 1);
  if (!w) return -1;
  int status = gsl_poly_complex_solve(a, (size_t)n + 1, w, z);
  gsl_poly_complex_workspace_free(w);
  if (status != GSL_SUCCESS) return -1;
  for (int i = 0; i < n; i++) { re[i] = z[2 * i]; im[i] = z[2 * i + 1]; }
  return n;
}
