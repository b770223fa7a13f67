#include <stdint.h>
/* ABI version 1. A plugin exports surfbench_abi_version and at least one of the others. */
int32_t surfbench_abi_version(void);                 /* returns 1 */
/* Roots of c[0] x^n + c[1] x^(n-1) + ... + c[n] (highest power first). Writes every root, real
   (im = 0) and complex (both of a pair), to re[k], im[k], k < n; returns their number, or -1 when
   the degree or input is not supported. */
int32_t surfbench_solve(const double *c, int32_t n, double *re, double *im);
/* Every t in [t_min, t_max] where o + t d meets the surface (d need not be unit length), ascending,
   at most max_hits written to t; returns the number of hits, or -1 when the kind is not supported.
   kind 1 sphere: params = cx, cy, cz, R; 2 torus about z at the origin: R, r; 3 axis-aligned
   ellipsoid at the origin: a, b, c; 4 quadric: A..J of Ax²+By²+Cz²+Dxy+Eyz+Fxz+Gx+Hy+Iz+J. */
int32_t surfbench_intersect(int32_t kind, const double *params, const double o[3], const double d[3],
                            double t_min, double t_max, double *t, int32_t max_hits);
