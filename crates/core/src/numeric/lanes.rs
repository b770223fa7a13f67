//! Lane-wise f64 arithmetic, so that one routine is written once and runs on one ray (`f64`)
//! or on two rays at a time ([`F2`], two lanes of one SSE2 register on x86_64).
//!
//! Every operation is the IEEE operation of f64, lane by lane, with no fused multiply-add: a
//! routine generic over [`Lane`] gives in each lane of [`F2`] the bits it gives on `f64`.
//! Branches become masks: a comparison gives a [`Lane::Mask`], [`Lane::select`] picks lane by
//! lane, and `Mask::any` lets a routine skip work no lane needs.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

mod one;
pub use one::F1;

/// A comparison's result, lane by lane.
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// Is any lane set?
    fn any(self) -> bool;
    /// Is every lane set?
    fn all(self) -> bool;
    /// Lane i.
    fn lane(self, i: usize) -> bool;
}

/// f64 in one or more lanes.
pub trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    /// The comparison result of this lane type.
    type Mask: Mask;
    /// x in every lane.
    fn splat(x: f64) -> Self;
    /// Lane i is f(i).
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane i.
    fn lane(self, i: usize) -> f64;
    /// Lane by lane √.
    fn sqrt(self) -> Self;
    /// Lane by lane |x|.
    fn abs(self) -> Self;
    /// |self| with the sign of `sign` (f64::copysign).
    fn copysign(self, sign: Self) -> Self;
    /// f64::max and f64::min: a NaN operand yields the other.
    fn max(self, o: Self) -> Self;
    /// Lane by lane f64::min.
    fn min(self, o: Self) -> Self;
    /// Lane by lane <.
    fn lt(self, o: Self) -> Self::Mask;
    /// Lane by lane ≤.
    fn le(self, o: Self) -> Self::Mask;
    /// Lane by lane ==.
    fn eq(self, o: Self) -> Self::Mask;
    /// Lane by lane: `a` where the mask is set, `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Lane by lane >.
    fn gt(self, o: Self) -> Self::Mask {
        o.lt(self)
    }
    /// Lane by lane ≥.
    fn ge(self, o: Self) -> Self::Mask {
        o.le(self)
    }
    /// Lane by lane: finite (not NaN, not ±∞).
    fn is_finite(self) -> Self::Mask {
        self.abs().lt(Self::splat(f64::INFINITY))
    }
    /// Lane i is f(lane i of self): for bit operations with no lane-wise instruction.
    fn map(self, mut f: impl FnMut(f64) -> f64) -> Self {
        Self::from_fn(|i| f(self.lane(i)))
    }
}

impl Mask for bool {
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
    #[inline(always)]
    fn lane(self, _: usize) -> bool {
        self
    }
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> f64 {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn copysign(self, sign: f64) -> f64 {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn max(self, o: f64) -> f64 {
        f64::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: f64) -> f64 {
        f64::min(self, o)
    }
    #[inline(always)]
    fn lt(self, o: f64) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: f64) -> bool {
        self <= o
    }
    #[inline(always)]
    fn eq(self, o: f64) -> bool {
        self == o
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    //! [`F2`] in one SSE2 register. SSE2 is part of the x86_64 baseline: every x86_64 CPU has
    //! it and the compiler assumes it, so these intrinsics are always available (that is the
    //! whole of the `unsafe` below: the intrinsics are marked unsafe because they are
    //! `#[target_feature]` functions, not because of memory).
    use super::{Lane, Mask};
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// Two f64 lanes.
    #[derive(Clone, Copy, Debug)]
    pub struct F2(__m128d);

    /// Two lanes of a comparison (all bits set or clear in each).
    #[derive(Clone, Copy, Debug)]
    pub struct M2(__m128d);

    macro_rules! binop {
        ($t:ident, $tr:ident, $f:ident, $intr:ident) => {
            impl $tr for $t {
                type Output = $t;
                #[inline(always)]
                fn $f(self, o: $t) -> $t {
                    // SAFETY: SSE2 is always present on x86_64 (see the module's note).
                    $t(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    binop!(F2, Add, add, _mm_add_pd);
    binop!(F2, Sub, sub, _mm_sub_pd);
    binop!(F2, Mul, mul, _mm_mul_pd);
    binop!(F2, Div, div, _mm_div_pd);
    binop!(M2, BitAnd, bitand, _mm_and_pd);
    binop!(M2, BitOr, bitor, _mm_or_pd);

    impl Neg for F2 {
        type Output = F2;
        #[inline(always)]
        fn neg(self) -> F2 {
            // SAFETY: as above.
            F2(unsafe { _mm_xor_pd(self.0, _mm_set1_pd(-0.0)) })
        }
    }

    impl Not for M2 {
        type Output = M2;
        #[inline(always)]
        fn not(self) -> M2 {
            // SAFETY: as above.
            M2(unsafe { _mm_xor_pd(self.0, _mm_castsi128_pd(_mm_set1_epi64x(-1))) })
        }
    }

    impl Mask for M2 {
        #[inline(always)]
        fn any(self) -> bool {
            // SAFETY: as above.
            unsafe { _mm_movemask_pd(self.0) != 0 }
        }
        #[inline(always)]
        fn all(self) -> bool {
            // SAFETY: as above.
            unsafe { _mm_movemask_pd(self.0) == 3 }
        }
        #[inline(always)]
        fn lane(self, i: usize) -> bool {
            // SAFETY: as above.
            unsafe { (_mm_movemask_pd(self.0) >> i) & 1 == 1 }
        }
    }

    impl Lane for F2 {
        type Mask = M2;
        #[inline(always)]
        fn splat(x: f64) -> F2 {
            // SAFETY: as above.
            F2(unsafe { _mm_set1_pd(x) })
        }
        #[inline(always)]
        fn from_fn(mut f: impl FnMut(usize) -> f64) -> F2 {
            let (a, b) = (f(0), f(1));
            // SAFETY: as above.
            F2(unsafe { _mm_set_pd(b, a) })
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            let mut out = [0.0; 2];
            // SAFETY: as above; the store writes the two f64 of `out`.
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            out[i]
        }
        #[inline(always)]
        fn sqrt(self) -> F2 {
            // SAFETY: as above.
            F2(unsafe { _mm_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> F2 {
            // SAFETY: as above.
            F2(unsafe { _mm_andnot_pd(_mm_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn copysign(self, sign: F2) -> F2 {
            // SAFETY: as above.
            unsafe {
                let s = _mm_set1_pd(-0.0);
                F2(_mm_or_pd(_mm_andnot_pd(s, self.0), _mm_and_pd(s, sign.0)))
            }
        }
        #[inline(always)]
        fn max(self, o: F2) -> F2 {
            // maxpd gives its second operand when either is NaN: o first, so that a NaN `o`
            // gives self, then a NaN self gives o.
            // SAFETY: as above.
            let m = F2(unsafe { _mm_max_pd(o.0, self.0) });
            F2::select(self.eq(self), m, o)
        }
        #[inline(always)]
        fn min(self, o: F2) -> F2 {
            // SAFETY: as above.
            let m = F2(unsafe { _mm_min_pd(o.0, self.0) });
            F2::select(self.eq(self), m, o)
        }
        #[inline(always)]
        fn lt(self, o: F2) -> M2 {
            // SAFETY: as above.
            M2(unsafe { _mm_cmplt_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn le(self, o: F2) -> M2 {
            // SAFETY: as above.
            M2(unsafe { _mm_cmple_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn eq(self, o: F2) -> M2 {
            // SAFETY: as above.
            M2(unsafe { _mm_cmpeq_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn select(m: M2, a: F2, b: F2) -> F2 {
            // SAFETY: as above.
            F2(unsafe { _mm_or_pd(_mm_and_pd(m.0, a.0), _mm_andnot_pd(m.0, b.0)) })
        }
    }
}

#[cfg(any(test, not(target_arch = "x86_64")))]
mod portable {
    //! [`F2`] as two f64 where there is no SSE2: the same results, lane by lane (compiled
    //! and tested on x86_64 too).
    use super::{Lane, Mask};
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    #[derive(Clone, Copy, Debug)]
    pub struct F2([f64; 2]);
    #[derive(Clone, Copy, Debug)]
    pub struct M2([bool; 2]);

    impl Add for F2 {
        type Output = F2;
        fn add(self, o: F2) -> F2 {
            F2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
        }
    }
    impl Sub for F2 {
        type Output = F2;
        fn sub(self, o: F2) -> F2 {
            F2([self.0[0] - o.0[0], self.0[1] - o.0[1]])
        }
    }
    impl Mul for F2 {
        type Output = F2;
        fn mul(self, o: F2) -> F2 {
            F2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
        }
    }
    impl Div for F2 {
        type Output = F2;
        fn div(self, o: F2) -> F2 {
            F2([self.0[0] / o.0[0], self.0[1] / o.0[1]])
        }
    }
    impl Neg for F2 {
        type Output = F2;
        fn neg(self) -> F2 {
            F2([-self.0[0], -self.0[1]])
        }
    }
    impl BitAnd for M2 {
        type Output = M2;
        fn bitand(self, o: M2) -> M2 {
            M2([self.0[0] & o.0[0], self.0[1] & o.0[1]])
        }
    }
    impl BitOr for M2 {
        type Output = M2;
        fn bitor(self, o: M2) -> M2 {
            M2([self.0[0] | o.0[0], self.0[1] | o.0[1]])
        }
    }
    impl Not for M2 {
        type Output = M2;
        fn not(self) -> M2 {
            M2([!self.0[0], !self.0[1]])
        }
    }
    impl Mask for M2 {
        fn any(self) -> bool {
            self.0[0] | self.0[1]
        }
        fn all(self) -> bool {
            self.0[0] & self.0[1]
        }
        fn lane(self, i: usize) -> bool {
            self.0[i]
        }
    }
    impl Lane for F2 {
        type Mask = M2;
        fn splat(x: f64) -> F2 {
            F2([x, x])
        }
        fn from_fn(f: impl FnMut(usize) -> f64) -> F2 {
            F2(std::array::from_fn(f))
        }
        fn lane(self, i: usize) -> f64 {
            self.0[i]
        }
        fn sqrt(self) -> F2 {
            F2(self.0.map(f64::sqrt))
        }
        fn abs(self) -> F2 {
            F2(self.0.map(f64::abs))
        }
        fn copysign(self, s: F2) -> F2 {
            F2([self.0[0].copysign(s.0[0]), self.0[1].copysign(s.0[1])])
        }
        fn max(self, o: F2) -> F2 {
            F2([self.0[0].max(o.0[0]), self.0[1].max(o.0[1])])
        }
        fn min(self, o: F2) -> F2 {
            F2([self.0[0].min(o.0[0]), self.0[1].min(o.0[1])])
        }
        fn lt(self, o: F2) -> M2 {
            M2([self.0[0] < o.0[0], self.0[1] < o.0[1]])
        }
        fn le(self, o: F2) -> M2 {
            M2([self.0[0] <= o.0[0], self.0[1] <= o.0[1]])
        }
        fn eq(self, o: F2) -> M2 {
            M2([self.0[0] == o.0[0], self.0[1] == o.0[1]])
        }
        fn select(m: M2, a: F2, b: F2) -> F2 {
            F2([if m.0[0] { a.0[0] } else { b.0[0] }, if m.0[1] { a.0[1] } else { b.0[1] }])
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
pub use portable::{F2, M2};
#[cfg(target_arch = "x86_64")]
pub use sse2::{F2, M2};

#[cfg(test)]
mod tests {
    use super::*;

    /// Values where lane-wise and scalar results could part: signed zeros, NaN, infinities,
    /// subnormals, huge and tiny.
    const SPECIAL: [f64; 12] =
        [0.0, -0.0, 1.0, -2.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 5e-324, -1e-310, 1e300, -1e-300, std::f64::consts::PI];

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Each lane of a two-lane type gives f64's bits, op by op, on every pair of values.
    fn lanes_match_f64<L: Lane>() {
        for &x in &SPECIAL {
            for &y in &SPECIAL {
                let (a, b) = (L::from_fn(|i| [x, y][i]), L::from_fn(|i| [y, x][i]));
                let ops: [(L, [f64; 2]); 9] = [
                    (a + b, [x + y, y + x]),
                    (a - b, [x - y, y - x]),
                    (a * b, [x * y, y * x]),
                    (a / b, [x / y, y / x]),
                    (-a, [-x, -y]),
                    (a.sqrt(), [x.sqrt(), y.sqrt()]),
                    (a.copysign(b), [x.copysign(y), y.copysign(x)]),
                    (a.max(b), [x.max(y), y.max(x)]),
                    (a.min(b), [x.min(y), y.min(x)]),
                ];
                for (k, (got, want)) in ops.iter().enumerate() {
                    for (i, &w) in want.iter().enumerate() {
                        // max/min of +0 and −0 may give either zero, as f64's may.
                        let zeros = k >= 7 && w == 0.0 && got.lane(i) == 0.0;
                        assert!(same(got.lane(i), w) || zeros, "op {k} on {x:e}, {y:e}: lane {i} {} vs {w}", got.lane(i));
                    }
                }
                let masks = [
                    (a.lt(b), [x < y, y < x]),
                    (a.le(b), [x <= y, y <= x]),
                    (a.eq(b), [x == y, y == x]),
                    (a.is_finite(), [x.is_finite(), y.is_finite()]),
                ];
                for (m, want) in masks {
                    assert_eq!([m.lane(0), m.lane(1)], want, "{x:e}, {y:e}");
                    assert_eq!(m.any(), want[0] | want[1]);
                    assert_eq!(m.all(), want[0] & want[1]);
                    assert_eq!([(!m).lane(0), (!m).lane(1)], [!want[0], !want[1]]);
                    let s = L::select(m, a, b);
                    assert!(same(s.lane(0), if want[0] { x } else { y }) && same(s.lane(1), if want[1] { y } else { x }));
                }
            }
        }
    }

    #[test]
    fn two_lanes_give_the_scalar_bits_in_each_lane() {
        lanes_match_f64::<F2>();
        // The portable pair, which other targets use, on this one too.
        lanes_match_f64::<portable::F2>();
    }
}
