/* Intersectors with one bug each that renderers really ship, for surfbench's own tests
   (tests/all/contract.rs). Built once per -D; without one it is the careful sphere and
   ellipsoid of plugins/examples/careful.c, which surfbench must flag nowhere.
     BUG_INSIDE    returns nothing when the origin is inside (no refraction rays)
     BUG_TMAX      ignores t_max (shadow rays report hits beyond the light)
     BUG_UNIT      assumes |d| = 1 (a = 1 in the quadratic)
     BUG_EPS       drops hits with t < 1e-6 (a fixed self-intersection epsilon)
     BUG_FLOAT     stores t as a float
     BUG_TMIN      returns every root of the line, t < t_min included
     BUG_ORDER     returns the hits in descending order (ascending on the probe's ray)
     BUG_COUNT     returns max_hits + 1 on rays from inside
     BUG_NAN       returns NaN on a tangent miss instead of no hit
     BUG_FPENV     leaves the rounding mode at +inf with FTZ and DAZ set
     BUG_PRINT     prints a debug line to stdout and to stderr on every call
     BUG_EXIT      calls exit(0) on a ray from inside
     BUG_PROBE     returns max_hits + 1 to the probe's ray (refused at load)
   and three that only a search finds reliably (tests/all/hunt.rs):
     BUG_NEAR      no hit when the origin is within ~5e-10 r of the sphere
     BUG_BIGDIR    the far hit 1e-6 off when |d| > 1e6
     BUG_CONE      both hits 1e-7 off in a thin cone of directions about +z */
#include "../surfbench_plugin.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#ifdef BUG_FPENV
#include <xmmintrin.h>
#endif

int32_t surfbench_abi_version(void) { return 1; }

#ifdef BUG_FLOAT
typedef float real_t;
#else
typedef double real_t;
#endif

static int emit(double t, double t_min, double t_max, double *out, int k, int max) {
#if defined(BUG_TMAX)
  (void)t_max;
  if (t >= t_min && k < max) out[k++] = t;
#elif defined(BUG_TMIN)
  (void)t_min; (void)t_max;
  if (k < max) out[k++] = t;
#elif defined(BUG_EPS)
  if (t >= t_min && t >= 1e-6 && t <= t_max && k < max) out[k++] = t;
#else
  if (t >= t_min && t <= t_max && k < max) out[k++] = t;
#endif
  return k;
}

static int sphere(const double *p, const double o[3], const double d[3], double t_min, double t_max, double *t, int max) {
  double f[3] = {o[0] - p[0], o[1] - p[1], o[2] - p[2]}, r = p[3];
#ifdef BUG_UNIT
  double a = 1.0;
#else
  double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
#endif
  double b = -(f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
  double perp[3] = {f[0] + d[0] * (b / a), f[1] + d[1] * (b / a), f[2] + d[2] * (b / a)};
  double disc = r * r - (perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]);
  double c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
#ifdef BUG_INSIDE
  if (c < 0.0) return 0;
#endif
#ifdef BUG_NEAR
  if (fabs(c) < 1e-9 * r * r) return 0;
#endif
#if defined(BUG_COUNT) || defined(BUG_EXIT)
  if (c < 0.0) {
#ifdef BUG_EXIT
    exit(0);
#else
    return max + 1;
#endif
  }
#endif
  if (disc < 0.0) {
#ifdef BUG_NAN
    if (disc > -1e-3 * r * r) { t[0] = sqrt(disc); return 1; }
#endif
    return 0;
  }
  double q = b + copysign(sqrt(a * disc), b);
  /* As careful.c: c/q only where c is not rounding noise. */
  int noisy = fabs(c) <= 8.0 * 2.220446049250313e-16 * (f[0] * f[0] + f[1] * f[1] + f[2] * f[2] + r * r);
  real_t t0 = noisy ? (b - copysign(sqrt(a * disc), b)) / a : c / q, t1 = q / a;
#ifdef BUG_BIGDIR
  if (a > 1e12) t1 *= 1.0 + 1e-6;
#endif
#ifdef BUG_CONE
  if (d[2] > 0.0 && d[2] * d[2] > (1.0 - 1e-9) * a) { t0 *= 1.0 + 1e-7; t1 *= 1.0 + 1e-7; }
#endif
  if (t0 > t1) { real_t s = t0; t0 = t1; t1 = s; }
#ifdef BUG_ORDER
  /* Ascending on the probe's ray (origin (0, 0, 5)), so the library loads. */
  if (o[2] == 5.0 && o[0] == 0.0 && o[1] == 0.0) { real_t s = t0; t0 = t1; t1 = s; }
  int k = emit(t1, t_min, t_max, t, 0, max);
  return emit(t0, t_min, t_max, t, k, max);
#else
  int k = emit(t0, t_min, t_max, t, 0, max);
  return emit(t1, t_min, t_max, t, k, max);
#endif
}

static int ellipsoid(const double *p, const double o[3], const double d[3], double t_min, double t_max, double *t, int max) {
  double unit[4] = {0.0, 0.0, 0.0, 1.0};
  double ou[3] = {o[0] / p[0], o[1] / p[1], o[2] / p[2]}, du[3] = {d[0] / p[0], d[1] / p[1], d[2] / p[2]};
  return sphere(unit, ou, du, t_min, t_max, t, max);
}

int32_t surfbench_intersect(int32_t kind, const double *params, const double o[3], const double d[3],
                            double t_min, double t_max, double *t, int32_t max_hits) {
#ifdef BUG_PROBE
  if (o[0] == 0.0 && o[1] == 0.0 && o[2] == 5.0) return max_hits + 1;
#endif
#ifdef BUG_FPENV
  _MM_SET_ROUNDING_MODE(_MM_ROUND_UP);
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _mm_setcsr(_mm_getcsr() | 0x0040);
#endif
#ifdef BUG_PRINT
  printf("debug: kind %d o = (%g, %g, %g)\n", kind, o[0], o[1], o[2]);
  fprintf(stderr, "debug: t_min %g t_max %g\n", t_min, t_max);
#endif
  switch (kind) {
  case 1: return sphere(params, o, d, t_min, t_max, t, max_hits);
  case 3: return ellipsoid(params, o, d, t_min, t_max, t, max_hits);
  default: return -1;
  }
}
