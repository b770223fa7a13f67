/* Solvers with one bug each, for surfbench's own tests (tests/all/contract.rs). Without a -D
   it solves degrees 1 and 2 carefully (the stable quotient), every root written, a complex
   pair as both members, and returns -1 for other degrees.
     BUG_HALF     writes only one member of each complex pair
     BUG_SEGV4    also claims degree 4, and dereferences NULL there (the probe crashes)
     BUG_FPENV    leaves the rounding mode at +inf and FTZ set
     BUG_SILENT   every degree -1 (a plugin that checks nothing)
     BUG_TINY     a quadratic's root below 1e-30 of the other's scale comes out as 0 (the
                  families draw such roots only by luck; the hunt's root moves reach them) */
#include "../surfbench_plugin.h"
#include <math.h>
#include <stddef.h>
#ifdef BUG_FPENV
#include <xmmintrin.h>
#endif

int32_t surfbench_abi_version(void) { return 1; }

int32_t surfbench_solve(const double *c, int32_t n, double *re, double *im) {
#ifdef BUG_SILENT
  return -1;
#endif
#ifdef BUG_FPENV
  _MM_SET_ROUNDING_MODE(_MM_ROUND_UP);
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
#endif
#ifdef BUG_SEGV4
  if (n == 4) { volatile int *null = NULL; *null = 1; }
#endif
  if (n == 1) { re[0] = -c[1] / c[0]; im[0] = 0.0; return 1; }
  if (n != 2) return -1;
  double a = c[0], b = c[1], cc = c[2];
  double disc = b * b - 4.0 * a * cc;
  if (disc >= 0.0) {
    double q = -0.5 * (b + copysign(sqrt(disc), b));
    double x0 = q / a, x1 = q != 0.0 ? cc / q : 0.0;
#ifdef BUG_TINY
    if (fabs(x1) < 1e-30 * fabs(x0)) x1 = 0.0;
#endif
    re[0] = fmin(x0, x1); re[1] = fmax(x0, x1); im[0] = im[1] = 0.0;
    return 2;
  }
  double r = -b / (2.0 * a), s = sqrt(-disc) / (2.0 * fabs(a));
  re[0] = r; im[0] = s;
#ifdef BUG_HALF
  return 1;
#else
  re[1] = r; im[1] = -s;
  return 2;
#endif
}
