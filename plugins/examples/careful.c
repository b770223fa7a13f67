/* A renderer-style intersector written carefully (plugin:careful), the way a renderer team
   would bring its own code to surfbench: kind 1, the sphere, by the geometric test of Ray
   Tracing Gems ch. 7 (the discriminant from the distance of the centre to the line, then
   q = b' + sign(b') sqrt(a disc), t = c/q and q/a); kind 2, the torus, with the ray origin
   moved to its point closest to the centre (as POV-Ray does) and the quartic's real roots
   found between the roots of its derivatives (bisection-safeguarded Newton); kind 3, the
   axis-aligned ellipsoid, by the same sphere test on the unit sphere after dividing the
   ray's coordinates by the axes (t is preserved by the map). Every t is kept only inside
   [t_min, t_max], and no step assumes |d| = 1. */
#include "../surfbench_plugin.h"
#include <math.h>

int32_t surfbench_abi_version(void) { return 1; }

static int emit(double t, double t_min, double t_max, double *out, int k, int max) {
  if (t >= t_min && t <= t_max && k < max) out[k++] = t;
  return k;
}

static int sphere(const double *p, const double o[3], const double d[3], double t_min, double t_max, double *t, int max) {
  double f[3] = {o[0] - p[0], o[1] - p[1], o[2] - p[2]}, r = p[3];
  double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  double b = -(f[0] * d[0] + f[1] * d[1] + f[2] * d[2]);
  double perp[3] = {f[0] + d[0] * (b / a), f[1] + d[1] * (b / a), f[2] + d[2] * (b / a)};
  double disc = r * r - (perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]);
  if (disc < 0.0) return 0;
  double c = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r * r;
  double q = b + copysign(sqrt(a * disc), b);
  /* c = |f|^2 - r^2 is accurate to a few eps (|f|^2 + r^2) only: where it is that small
     (a near-tangent ray from the surface) c/q is noise over a small q, and the near root
     is the closest approach less the half chord (surfbench hunt found it). */
  double noisy = fabs(c) <= 8.0 * 2.220446049250313e-16 * (f[0] * f[0] + f[1] * f[1] + f[2] * f[2] + r * r);
  double t0 = noisy ? (b - copysign(sqrt(a * disc), b)) / a : c / q, t1 = q / a;
  if (t0 > t1) { double s = t0; t0 = t1; t1 = s; }
  int k = emit(t0, t_min, t_max, t, 0, max);
  return emit(t1, t_min, t_max, t, k, max);
}

static int ellipsoid(const double *p, const double o[3], const double d[3], double t_min, double t_max, double *t, int max) {
  double unit[4] = {0.0, 0.0, 0.0, 1.0};
  double ou[3] = {o[0] / p[0], o[1] / p[1], o[2] / p[2]}, du[3] = {d[0] / p[0], d[1] / p[1], d[2] / p[2]};
  return sphere(unit, ou, du, t_min, t_max, t, max);
}

static double horner(const double *c, int n, double x) { /* c lowest power first */
  double v = c[n];
  for (int i = n - 1; i >= 0; i--) v = v * x + c[i];
  return v;
}

/* Real roots of c (degree n, lowest first) in [lo, hi], ascending; returns their number. */
static int roots(const double *c, int n, double lo, double hi, double *out) {
  if (n == 1) {
    double x = -c[0] / c[1];
    if (x >= lo && x <= hi) { out[0] = x; return 1; }
    return 0;
  }
  double dc[8], crit[8];
  for (int i = 1; i <= n; i++) dc[i - 1] = i * c[i];
  int m = roots(dc, n - 1, lo, hi, crit);
  double ends[10];
  int ne = 0;
  ends[ne++] = lo;
  for (int i = 0; i < m; i++) ends[ne++] = crit[i];
  ends[ne++] = hi;
  int k = 0;
  for (int i = 0; i + 1 < ne; i++) {
    double a = ends[i], b = ends[i + 1], fa = horner(c, n, a), fb = horner(c, n, b);
    if (fa == 0.0) { if (k == 0 || out[k - 1] != a) out[k++] = a; continue; }
    if ((fa < 0) == (fb < 0)) continue;
    double x = 0.5 * (a + b);
    for (int it = 0; it < 100; it++) {
      double fx = horner(c, n, x);
      if (fx == 0.0) break;
      if ((fx < 0) == (fa < 0)) a = x; else b = x;
      double dfx = horner(dc, n - 1, x);
      double nx = x - fx / dfx;
      if (!(nx > a && nx < b)) nx = 0.5 * (a + b);
      if (nx == x) break;
      x = nx;
    }
    out[k++] = x;
  }
  return k;
}

static int torus(const double *p, const double o[3], const double d[3], double t_min, double t_max, double *t, int max) {
  double R = p[0], r = p[1];
  double s = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  double ts = -(o[0] * d[0] + o[1] * d[1] + o[2] * d[2]) / s;
  double q[3] = {o[0] + ts * d[0], o[1] + ts * d[1], o[2] + ts * d[2]};
  double e = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
  double f0 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + R * R - r * r;
  double sxy = d[0] * d[0] + d[1] * d[1], exy = q[0] * d[0] + q[1] * d[1], oxy = q[0] * q[0] + q[1] * q[1];
  double r4 = 4.0 * R * R;
  double c[5] = {f0 * f0 - r4 * oxy, 4.0 * e * f0 - 2.0 * r4 * exy, 4.0 * e * e + 2.0 * s * f0 - r4 * sxy, 4.0 * s * e, s * s};
  /* Every root lies within the torus's bounding sphere: |u| |d| <= R + r. */
  double reach = (R + r) / sqrt(s) * 1.0000001;
  double u[4];
  int m = roots(c, 4, -reach, reach, u), k = 0;
  for (int i = 0; i < m; i++) k = emit(u[i] + ts, t_min, t_max, t, k, max);
  return k;
}

int32_t surfbench_intersect(int32_t kind, const double *params, const double o[3], const double d[3],
                            double t_min, double t_max, double *t, int32_t max_hits) {
  switch (kind) {
  case 1: return sphere(params, o, d, t_min, t_max, t, max_hits);
  case 2: return torus(params, o, d, t_min, t_max, t, max_hits);
  case 3: return ellipsoid(params, o, d, t_min, t_max, t, max_hits);
  default: return -1;
  }
}
