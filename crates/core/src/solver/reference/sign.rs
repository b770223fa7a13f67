//! Certified signs of an integer polynomial at dyadic points: a double-double Horner
//! evaluation with a rigorous error bound decides, the exact `BigInt` evaluation only when
//! the bound does not (issue #30, the filter's sign predicate, after Shewchuk's adaptive
//! predicates and CGAL's filtered kernels: a cheap evaluation with a proven error bound,
//! the exact one behind it).
//!
//! The polynomial is held scaled, p(2^s·u) = 2^top · q(u), with q's coefficients as
//! double-doubles hiᵢ + loᵢ of the exact pᵢ / 2^(top − s·i) (|qᵢ| ≤ 1). A point x = xh + xl
//! (an exact dyadic: an f64, or the midpoint of two) is scaled by 2^−s exactly (power of two,
//! no underflow: checked), so the sign of p(x) is the sign of q(u).
//!
//! **The bound.** Write u₂ = 2⁻¹⁰⁶ (the unit roundoff squared) and A = Σ|hiᵢ||u|ⁱ. Each
//! double-double product and sum in Horner's rule commits an error of at most 7u₂ of its
//! operands' magnitudes (Joldes, Muller and Popescu, "Tight and rigorous error bounds for
//! basic building blocks of double-word arithmetic", 2017: DWTimesDW ≤ 7u²; the sloppy sum,
//! renormalised by TwoSum, ≤ 3u² of |a| + |b|), so n steps commit at most 2n·7u₂·A(1 + O(u)); each coefficient's
//! double-double carries at most u₂·|hiᵢ|. That is below (n + 1)·2⁻¹⁰¹·A. The filter
//! decides when |q̃(u)| > (n + 2)·2⁻⁹⁶·A + (n + 1)·2⁻¹⁰⁶⁰·max(1, |u|)ⁿ: 32 times the proven
//! bound, the last term for coefficients and products below the normal range (absolute
//! errors of 2⁻¹⁰⁷⁴ each).

use crate::numeric::eft::{two_prod, two_sum};
use crate::numeric::exact::{decompose, degree, dyadic_to_f64, sign_at, Dyadic, IPoly};
use num_bigint::BigInt;
use num_traits::Zero;

/// A polynomial prepared for filtered signs: the exact integers and the scaled
/// double-double coefficients.
pub struct Scaled<'a> {
    /// The exact polynomial (lowest power first).
    pub p: &'a IPoly,
    /// Its degree (≥ 1).
    pub n: usize,
    /// t = 2^s·u.
    pub s: i64,
    /// The leading words of q's coefficients, |hiᵢ| ≤ 1.
    pub hi: Vec<f64>,
    /// The trailing words (0 where hi is exact).
    pub lo: Vec<f64>,
}

/// How often each evaluator answered (for the cost measurements and the tests).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct SignCounts {
    /// Signs decided by the double-double evaluation and its bound.
    pub float: u64,
    /// Signs decided exactly.
    pub exact: u64,
}

thread_local! {
    static COUNTS: std::cell::Cell<SignCounts> = const { std::cell::Cell::new(SignCounts { float: 0, exact: 0 }) };
}

/// This thread's sign evaluations so far, by evaluator.
pub fn counts() -> SignCounts {
    COUNTS.with(|c| c.get())
}

fn count(float: bool) {
    COUNTS.with(|c| {
        let mut v = c.get();
        if float {
            v.float += 1;
        } else {
            v.exact += 1;
        }
        c.set(v);
    });
}

impl<'a> Scaled<'a> {
    /// p scaled so its roots u are near 1 (s from the Fujiwara bound's exponents) and its
    /// largest coefficient near 1; None for degree 0 or a leading coefficient that does
    /// not survive the rounding (then the exact path decides).
    pub fn new(p: &'a IPoly) -> Option<Scaled<'a>> {
        let n = degree(p);
        if p.is_empty() || n == 0 {
            return None;
        }
        let bits = |i: usize| p[i].bits() as i64;
        let s = (0..n).filter(|&i| !p[i].is_zero()).map(|i| (bits(i) - bits(n)).div_euclid((n - i) as i64)).max().unwrap_or(0);
        let top = (0..=n).filter(|&i| !p[i].is_zero()).map(|i| bits(i) + s * i as i64).max().unwrap_or(0);
        let k: Vec<i64> = (0..=n).map(|i| top - s * i as i64).collect();
        let hi: Vec<f64> = (0..=n).map(|i| dyadic_to_f64(&p[i], k[i])).collect();
        if hi[n] == 0.0 || hi.iter().any(|x| !x.is_finite()) || s.abs() > 1023 {
            return None;
        }
        let lo = hi
            .iter()
            .zip(p)
            .zip(&k)
            .map(|((h, x), k)| {
                let (m, e) = decompose(*h);
                if e + k < 0 {
                    return 0.0; // h carries every bit of x / 2^k
                }
                dyadic_to_f64(&(x - (m << ((e + k) as usize))), *k)
            })
            .collect();
        Some(Scaled { p, n, s, hi, lo })
    }

    /// u = t / 2^s for an f64 t (exact unless it underflows: callers check with
    /// [`Scaled::exact_scale`]).
    pub fn to_u(&self, t: f64) -> f64 {
        pow2(t, -self.s)
    }

    /// t = 2^s·u (rounded only when it leaves the f64 range).
    pub fn to_t(&self, u: f64) -> f64 {
        pow2(u, self.s)
    }

    /// The sign of p at the f64 x.
    pub fn sign(&self, x: f64) -> i8 {
        self.sign_dd(x, 0.0)
    }

    /// The sign of p at (a + b) / 2, exactly (a, b finite f64).
    pub fn sign_mid(&self, a: f64, b: f64) -> i8 {
        let (h, l) = two_sum(a, b);
        // Halving is exact unless it lands below the normal range: then the exact path.
        let (h2, l2) = (h * 0.5, l * 0.5);
        if (l2 != 0.0 && l2.abs() < f64::MIN_POSITIVE) || (h2 != 0.0 && h2.abs() < f64::MIN_POSITIVE) || !h.is_finite() {
            count(false);
            let m = Dyadic::midpoint(&Dyadic::from_f64(a), &Dyadic::from_f64(b));
            return sign_at(self.p, &m);
        }
        self.sign_dd(h2, l2)
    }

    /// The sign of p at xh + xl (an exact dyadic, |xl| ≤ ulp(xh)).
    fn sign_dd(&self, xh: f64, xl: f64) -> i8 {
        if let Some(s) = self.float_sign(xh, xl) {
            count(true);
            return s;
        }
        count(false);
        let x = add(&Dyadic::from_f64(xh), &Dyadic::from_f64(xl));
        sign_at(self.p, &x)
    }

    /// The filtered sign, or None when the bound does not decide.
    pub fn float_sign(&self, xh: f64, xl: f64) -> Option<i8> {
        self.float_sign_with(xh, xl, 1.0)
    }

    /// The same with the bound multiplied by `factor` (1 in use; the tests shrink it to show
    /// that a bound too small is caught).
    pub fn float_sign_with(&self, xh: f64, xl: f64, factor: f64) -> Option<i8> {
        let (uh, ul) = (self.to_u(xh), self.to_u(xl));
        if !exact_scale(xh, uh) || !exact_scale(xl, ul) {
            return None;
        }
        let n = self.n;
        let (mut rh, mut rl) = (self.hi[n], self.lo[n]);
        for i in (0..n).rev() {
            (rh, rl) = dd_mul(rh, rl, uh, ul);
            (rh, rl) = dd_add(rh, rl, self.hi[i], self.lo[i]);
        }
        let au = uh.abs();
        let a = self.hi.iter().rev().fold(0.0, |acc, k| acc * au + k.abs());
        let bound = factor * ((n as f64 + 2.0) * 2f64.powi(-96) * a + (n as f64 + 1.0) * 2f64.powi(-1060) * au.max(1.0).powi(n as i32));
        let v = rh + rl;
        if !v.is_finite() || !bound.is_finite() || v.abs() <= bound {
            return None;
        }
        Some(if v > 0.0 { 1 } else { -1 })
    }
}

/// x · 2^e for |e| up to 2 × 1023 (two steps, so each factor is a normal power of two).
pub fn pow2(x: f64, e: i64) -> f64 {
    let e = e.clamp(-2100, 2100);
    let (a, b) = (e / 2, e - e / 2);
    x * 2f64.powi(a as i32) * 2f64.powi(b as i32)
}

/// Whether scaling x to y by a power of two was exact: y finite, and zero only for zero,
/// and normal (a subnormal may have lost bits).
pub fn exact_scale(x: f64, y: f64) -> bool {
    y.is_finite() && (x == 0.0) == (y == 0.0) && (y == 0.0 || y.abs() >= f64::MIN_POSITIVE)
}

/// a + b exactly.
fn add(a: &Dyadic, b: &Dyadic) -> Dyadic {
    let k = a.k.max(b.k);
    let m: BigInt = (&a.m << ((k - a.k) as usize)) + (&b.m << ((k - b.k) as usize));
    Dyadic { m, k }.reduced()
}

/// |b| ≤ ulp(a) or a = 0: a + b = s + e exactly (Dekker's FastTwoSum).
#[inline]
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// Double-double product (Joldes–Muller–Popescu DWTimesDW1: relative error ≤ 7u²).
#[inline]
fn dd_mul(ah: f64, al: f64, bh: f64, bl: f64) -> (f64, f64) {
    let (p, e) = two_prod(ah, bh);
    let e = e + (ah * bl + al * bh);
    fast_two_sum(p, e)
}

/// Double-double sum: the sloppy one, renormalised by TwoSum (FastTwoSum's precondition
/// fails under cancellation), so its only errors are the two roundings of the low words:
/// at most 3u² of |a| + |b|.
#[inline]
fn dd_add(ah: f64, al: f64, bh: f64, bl: f64) -> (f64, f64) {
    let (s, e) = two_sum(ah, bh);
    let e = e + (al + bl);
    two_sum(s, e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::certified::{next_down, next_up};
    use rand::{Rng, SeedableRng};

    /// Polynomials with an f64 root x and points within a few ulps of it (where the sign is
    /// hardest), plus random points; the float sign against the exact one. Returns (decided,
    /// wrong) over all the points.
    fn agreement(factor: f64) -> (usize, usize) {
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (mut decided, mut wrong) = (0, 0);
        for _ in 0..3000 {
            let n = r.gen_range(1..=4);
            // p = (t − x)·q(t) with f64 x and small random integer q, times 2^e: exact ints.
            let x: f64 = r.gen_range(-4.0..4.0) * 2f64.powi(r.gen_range(-40..40));
            let (m, e) = decompose(x);
            let mut p: IPoly = vec![BigInt::from(1)];
            // (2^-e t − m) when e < 0, else (t − m 2^e).
            let lin: IPoly = if e < 0 {
                vec![-m.clone(), BigInt::from(1) << ((-e) as usize)]
            } else {
                vec![-(m.clone() << (e as usize)), BigInt::from(1)]
            };
            for _ in 1..n {
                // Wide integers: p's coefficients outgrow the double-double's 106 bits, so its
                // value at the exact root x is rounding error only.
                let q: IPoly = vec![BigInt::from(r.gen_range(i64::MIN / 2..i64::MAX / 2)), BigInt::from(r.gen_range(1i64..i64::MAX / 2))];
                p = crate::numeric::exact::mul(&p, &q);
            }
            p = crate::numeric::exact::mul(&p, &lin);
            let Some(sc) = Scaled::new(&p) else { continue };
            let mut pts = vec![x, next_up(x), next_down(x), r.gen_range(-10.0..10.0)];
            let mut y = x;
            for _ in 0..6 {
                y = next_up(next_up(y));
                pts.push(y);
            }
            for t in pts {
                for (xh, xl) in [(t, 0.0), {
                    let (h, l) = crate::numeric::eft::two_sum(t, next_up(t));
                    (h * 0.5, l * 0.5)
                }] {
                    let exact = sign_at(&p, &add(&Dyadic::from_f64(xh), &Dyadic::from_f64(xl)));
                    if let Some(s) = sc.float_sign_with(xh, xl, factor) {
                        decided += 1;
                        wrong += usize::from(s != exact);
                    }
                }
            }
        }
        (decided, wrong)
    }

    #[test]
    fn the_float_sign_is_never_wrong_and_a_bound_too_small_is_caught() {
        let (decided, wrong) = agreement(1.0);
        assert_eq!(wrong, 0, "the filtered sign disagreed with the exact one");
        assert!(decided > 20_000, "the filter decided only {decided} signs");
        // The same points with the bound 2^-40 times too small: the test sees wrong signs.
        let (_, wrong) = agreement(2f64.powi(-40));
        assert!(wrong > 0, "a bound 2^-40 too small went unnoticed: the points are too easy");
    }
}
