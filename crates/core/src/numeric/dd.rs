//! Double-double arithmetic for references (~32 significant digits), on top of
//! `twofloat`, with one repair.
//!
//! **twofloat 0.8.4's `TwoFloat / TwoFloat` is only f64-accurate**: its Joldes et al.
//! Algorithm 18 computes the residual `1 − y_h·t_h` with a plain multiply instead of an
//! FMA, so the residual rounds to 0 and e.g. 1/9 comes back with a zero low word (the
//! test `twofloat_division_is_repaired` shows both). `Dd` divides as
//! (a / b_h)·(1 − b_l/b_h), using twofloat's accurate `TwoFloat / f64` (Algorithm 15);
//! the dropped term is (b_l/b_h)² ≤ 2⁻¹⁰⁶.

use std::ops::{Add, Div, Mul, Neg, Sub};
use twofloat::TwoFloat;

/// A number type the closed-form references are written over (f64 or [`Dd`]).
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> + PartialOrd
{
    /// x, exactly.
    fn of(x: f64) -> Self;
    /// The square root.
    fn sqrt(self) -> Self;
    /// Rounded to the nearest f64.
    fn to_f64(self) -> f64;
    /// self·a + b: fused (one rounding) for f32 and f64; for [`Dd`] the double-double
    /// product and sum (whose error is already far below one f64 rounding).
    fn mul_add(self, a: Self, b: Self) -> Self;
}

impl Real for f64 {
    fn of(x: f64) -> Self {
        x
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn mul_add(self, a: f64, b: f64) -> f64 {
        f64::mul_add(self, a, b)
    }
}

/// f32: inputs are rounded to single precision by `of`, every operation is single.
impl Real for f32 {
    fn of(x: f64) -> Self {
        x as f32
    }
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    fn to_f64(self) -> f64 {
        self as f64
    }
    fn mul_add(self, a: f32, b: f32) -> f32 {
        f32::mul_add(self, a, b)
    }
}

/// A double-double number.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Dd(pub TwoFloat);

impl Dd {
    /// The leading f64.
    pub fn hi(&self) -> f64 {
        self.0.hi()
    }
    /// The trailing f64 (|lo| ≤ ulp(hi)/2).
    pub fn lo(&self) -> f64 {
        self.0.lo()
    }
}

impl Real for Dd {
    fn of(x: f64) -> Self {
        Dd(TwoFloat::from(x))
    }
    fn sqrt(self) -> Self {
        Dd(self.0.sqrt())
    }
    /// Rounded to nearest: hi + lo in f64 (hi is already the rounded value of a normalized pair).
    fn to_f64(self) -> f64 {
        self.0.hi() + self.0.lo()
    }
    fn mul_add(self, a: Dd, b: Dd) -> Dd {
        self * a + b
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, o: Dd) -> Dd {
        Dd(self.0 + o.0)
    }
}
impl Sub for Dd {
    type Output = Dd;
    fn sub(self, o: Dd) -> Dd {
        Dd(self.0 - o.0)
    }
}
impl Mul for Dd {
    type Output = Dd;
    fn mul(self, o: Dd) -> Dd {
        Dd(self.0 * o.0)
    }
}
impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd(-self.0)
    }
}
impl Div for Dd {
    type Output = Dd;
    fn div(self, o: Dd) -> Dd {
        let (bh, bl) = (o.0.hi(), o.0.lo());
        let q = self.0 / bh;
        Dd(q - q * (bl / bh))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twofloat_division_is_repaired() {
        let upstream = TwoFloat::from(1.0) / TwoFloat::from(9.0);
        let ours = Dd::of(1.0) / Dd::of(9.0);
        // 1/9 − fl(1/9) ≈ 6.2e-18 ≠ 0.
        assert_ne!(ours.lo(), 0.0);
        let residual = (ours * Dd::of(9.0) - Dd::of(1.0)).to_f64().abs();
        assert!(residual < 1e-31, "{residual:e}");
        // Records the upstream defect; if twofloat fixes it, this assert tells us.
        assert_eq!(upstream.lo(), 0.0, "twofloat's TwoFloat/TwoFloat division changed: re-check the repair");
    }

    #[test]
    fn division_by_a_double_double() {
        let b = Dd::of(3.0) / Dd::of(7.0); // a full double-double divisor
        let q = Dd::of(1.0) / b; // 7/3
        let r = (q * Dd::of(3.0) - Dd::of(7.0)).to_f64().abs();
        assert!(r < 1e-30, "{r:e}");
        let s = Dd::of(2.0).sqrt();
        assert!((s * s - Dd::of(2.0)).to_f64().abs() < 1e-31);
    }
}
