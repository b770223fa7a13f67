//! [`F1`]: one f64 in one lane, whose arithmetic the compiler keeps scalar.
//!
//! LLVM's SLP vectorizer packs independent scalar operations of a long scalar routine into
//! pairs, with shuffles between them that lengthen its chains: on `quartic-fast`'s scalar
//! path, built without that pass, the no-root quartics took 20–22 ns instead of 24–25 and
//! the two-root ones 93 instead of 101–110. Turning the pass off for the whole program slows
//! the sphere's intersection instead (8 → 13 ns a ray). On x86_64, `F1`'s + − × ÷ and √ are
//! each one SSE2 scalar instruction the vectorizer does not look into; the bits are f64's.

use super::Lane;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// One f64 lane (the bits of f64's operations; see the module).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct F1(pub f64);

/// `$tr` for F1 by the SSE2 scalar instruction `$ins` on x86_64, by f64's elsewhere.
macro_rules! scalar_op {
    ($tr:ident, $f:ident, $ins:literal) => {
        impl $tr for F1 {
            type Output = F1;
            #[inline(always)]
            fn $f(self, o: F1) -> F1 {
                #[cfg(target_arch = "x86_64")]
                {
                    let mut a = self.0;
                    // SAFETY: one SSE2 scalar instruction (SSE2 is in the x86_64 baseline) on
                    // two registers: no memory, no stack, no flags.
                    unsafe {
                        std::arch::asm!(concat!($ins, " {a}, {b}"), a = inout(xmm_reg) a, b = in(xmm_reg) o.0, options(pure, nomem, nostack, preserves_flags));
                    }
                    F1(a)
                }
                #[cfg(not(target_arch = "x86_64"))]
                F1($tr::$f(self.0, o.0))
            }
        }
    };
}

scalar_op!(Add, add, "addsd");
scalar_op!(Sub, sub, "subsd");
scalar_op!(Mul, mul, "mulsd");
scalar_op!(Div, div, "divsd");

impl Neg for F1 {
    type Output = F1;
    #[inline(always)]
    fn neg(self) -> F1 {
        F1(-self.0)
    }
}

impl Lane for F1 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> F1 {
        F1(x)
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> F1 {
        F1(f(0))
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self.0
    }
    #[inline(always)]
    fn sqrt(self) -> F1 {
        #[cfg(target_arch = "x86_64")]
        {
            let mut a = self.0;
            // SAFETY: as for the arithmetic above.
            unsafe {
                std::arch::asm!("sqrtsd {a}, {a}", a = inout(xmm_reg) a, options(pure, nomem, nostack, preserves_flags));
            }
            F1(a)
        }
        #[cfg(not(target_arch = "x86_64"))]
        F1(self.0.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> F1 {
        F1(self.0.abs())
    }
    #[inline(always)]
    fn copysign(self, sign: F1) -> F1 {
        F1(self.0.copysign(sign.0))
    }
    #[inline(always)]
    fn max(self, o: F1) -> F1 {
        F1(self.0.max(o.0))
    }
    #[inline(always)]
    fn min(self, o: F1) -> F1 {
        F1(self.0.min(o.0))
    }
    #[inline(always)]
    fn lt(self, o: F1) -> bool {
        self.0 < o.0
    }
    #[inline(always)]
    fn le(self, o: F1) -> bool {
        self.0 <= o.0
    }
    #[inline(always)]
    fn eq(self, o: F1) -> bool {
        self.0 == o.0
    }
    #[inline(always)]
    fn select(m: bool, a: F1, b: F1) -> F1 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.0.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F1 gives f64's bits, op by op, on signed zeros, NaN, infinities, subnormals, huge and
    /// tiny values.
    #[test]
    fn one_lane_gives_the_f64_bits() {
        let special =
            [0.0, -0.0, 1.0, -2.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 5e-324, -1e-310, 1e300, -1e-300, std::f64::consts::PI, 0.1];
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for &x in &special {
            for &y in &special {
                let (a, b) = (F1(x), F1(y));
                let ops = [
                    ((a + b).0, x + y),
                    ((a - b).0, x - y),
                    ((a * b).0, x * y),
                    ((a / b).0, x / y),
                    ((-a).0, -x),
                    (a.sqrt().0, x.sqrt()),
                    (a.copysign(b).0, x.copysign(y)),
                ];
                for (k, (got, want)) in ops.into_iter().enumerate() {
                    assert!(same(got, want), "op {k} on {x:e}, {y:e}: {got:e} vs {want:e}");
                }
                assert_eq!([a.lt(b), a.le(b), a.eq(b), a.is_finite()], [x < y, x <= y, x == y, x.is_finite()]);
            }
        }
    }
}
