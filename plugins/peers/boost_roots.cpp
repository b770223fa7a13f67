// Boost.Math's closed forms as a surfbench solver (plugin:boost-roots):
// boost::math::tools::cubic_roots and quartic_roots (Ferrari with a Halley polish), real
// roots only (Boost returns NaN for the complex ones).
#include <boost/math/tools/cubic_roots.hpp>
#include <boost/math/tools/quartic_roots.hpp>
#include <cmath>
extern "C" {
#include "../surfbench_plugin.h"
}

extern "C" int32_t surfbench_abi_version(void) { return 1; }

extern "C" int32_t surfbench_solve(const double *c, int32_t n, double *re, double *im) {
  int k = 0;
  auto put = [&](double x) { if (!std::isnan(x)) { re[k] = x; im[k] = 0.0; k++; } };
  if (n == 3) {
    for (double x : boost::math::tools::cubic_roots(c[0], c[1], c[2], c[3])) put(x);
  } else if (n == 4) {
    for (double x : boost::math::tools::quartic_roots(c[0], c[1], c[2], c[3], c[4])) put(x);
  } else {
    return -1;
  }
  return k;
}
