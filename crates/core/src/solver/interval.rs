//! Real roots in a range by monotonic intervals, in the spirit of Yuksel, "High-Performance
//! Polynomial Root Finding for Graphics" (HPG 2022): the real roots of p′ (found the same
//! way, recursively, down to a quadratic) split [lo, hi] into intervals on which p is
//! monotonic; an interval whose ends differ in sign holds exactly one root, found by Newton
//! steps kept inside the bracket (bisection when a step leaves it); one whose ends do not
//! holds none and costs two evaluations.
//!
//! The stopping rule is the conditioning floor, not an x tolerance: stop when |p(x)| is
//! below Higham's running bound of Horner's own rounding error at x (x is then a root of a
//! polynomial within that backward error), or when the bracket is two ulps wide. The
//! accurate form (`interval`) then takes one Newton step on p(x) from compensated Horner,
//! which is as accurate as Horner in twice the precision; `interval-fast` stops at a
//! relative step of 2⁻³⁰ and does not polish.
//!
//! Roots at a critical point (|p| within its bound where p′ = 0: a multiple root, a tangent
//! ray) are reported with multiplicity j + 1 when p′ has that point j times. Only real roots
//! are found.

use super::{Degrees, Roots, SolveError, Solver};
use crate::numeric::eft::{comp_horner, horner_with_bound};

/// Highest degree: the cost grows as n² (n levels of derivatives, n intervals each).
pub const MAX_INTERVAL_DEGREE: usize = 10;

/// Most Newton–bisection steps per root: bisection alone halves a bracket of 2^1024 to one
/// ulp in ~2100 steps, Newton's quadratic convergence needs ~10 from a bracket.
const MAX_STEPS: usize = 200;

/// The accurate (`fast` false) or the fast variant.
pub struct Interval {
    /// The fast variant: one Newton polish less per root.
    pub fast: bool,
}

impl Solver for Interval {
    fn name(&self) -> &'static str {
        if self.fast {
            "interval-fast"
        } else {
            "interval"
        }
    }
    fn degrees(&self) -> Degrees {
        Degrees::Range(1, MAX_INTERVAL_DEGREE)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let b = root_bound(k);
        Roots::from_real(real_roots_in(k, -b, b, self.fast))
    }
    fn solve_in_exact_degree(&self, k: &[f64], lo: f64, hi: f64) -> Result<Roots, SolveError> {
        let b = root_bound(k);
        Ok(Roots::from_real(real_roots_in(k, lo.max(-b), hi.min(b), self.fast)))
    }
}

/// A bound on the magnitude of every root (Fujiwara: 2·max |kᵢ/kₙ|^(1/(n−i))), times 1.01
/// so that a root on the bound lies inside.
pub fn root_bound(k: &[f64]) -> f64 {
    let n = k.len() - 1;
    let an = k[n].abs();
    let b = (0..n)
        .map(|i| {
            let r = (k[i].abs() / an).powf(1.0 / (n - i) as f64);
            if i == 0 {
                r / 2f64.powf(1.0 / n as f64)
            } else {
                r
            }
        })
        .fold(0.0, f64::max);
    let b = 2.0 * b * 1.01;
    if b.is_finite() {
        b.max(f64::MIN_POSITIVE)
    } else {
        f64::MAX
    }
}

/// Coefficient arrays on the stack: degree ≤ [`MAX_INTERVAL_DEGREE`].
const N: usize = MAX_INTERVAL_DEGREE + 1;

/// Up to N roots, on the stack.
struct Found {
    r: [f64; 2 * N],
    n: usize,
}

impl Found {
    fn new() -> Found {
        Found { r: [0.0; 2 * N], n: 0 }
    }
    fn push(&mut self, x: f64) {
        if self.n < self.r.len() {
            self.r[self.n] = x;
            self.n += 1;
        }
    }
    fn sorted(&mut self) -> &[f64] {
        let s = &mut self.r[..self.n];
        s.sort_unstable_by(f64::total_cmp);
        s
    }
}

/// The real roots of k (lowest first, exact degree ≤ 10) in [lo, hi], ascending.
pub fn real_roots_in(k: &[f64], lo: f64, hi: f64, fast: bool) -> Vec<f64> {
    if !(lo <= hi) || k.len() > N {
        return vec![];
    }
    let mut c = [0.0; N];
    c[..k.len()].copy_from_slice(k);
    let mut out = Found::new();
    roots_rec(&c, k.len() - 1, lo, hi, fast, &mut out);
    out.sorted().to_vec()
}

/// The roots of c (degree n) in [lo, hi]. The critical points (roots of p′) need only
/// separate the monotonic intervals, so they are found by the fast stop; p's own roots
/// by the caller's.
fn roots_rec(c: &[f64; N], n: usize, lo: f64, hi: f64, fast: bool, out: &mut Found) {
    let k = &c[..=n];
    match n {
        0 => {}
        1 => {
            let r = -k[0] / k[1];
            if (lo..=hi).contains(&r) {
                out.push(r);
            }
        }
        2 => quadratic_in(k, lo, hi, out),
        _ => {
            let mut d = [0.0; N];
            for i in 1..=n {
                d[i - 1] = k[i] * i as f64;
            }
            let mut crit = Found::new();
            roots_rec(&d, n - 1, lo, hi, true, &mut crit);
            let crit = crit.sorted();
            // The ends of the monotonic intervals and p there ("zero" within Horner's bound).
            // mult[i]: how often p′ has ends[i] as a root (a root of p′ of multiplicity j
            // is reported j times, so a zero of p there is a root of multiplicity j + 1).
            let mut ends = [0.0; N + 1];
            let mut mult = [0usize; N + 1];
            let mut m = 0;
            ends[m] = lo;
            m += 1;
            for &x in crit {
                if x > lo && x < hi {
                    if x != ends[m - 1] {
                        ends[m] = x;
                        m += 1;
                    }
                    mult[m - 1] += 1;
                }
            }
            ends[m] = hi;
            m += 1;
            let mut vals = [(0.0, false); N + 1];
            for i in 0..m {
                let (p, _, b) = horner_with_bound(k, ends[i]);
                vals[i] = (p, p.abs() <= b);
                if vals[i].1 {
                    // A root at an end of the range counts once, at a critical point of
                    // multiplicity j (as a root of p′) j + 1 times.
                    let times = if i > 0 && i + 1 < m { mult[i] + 1 } else { 1 };
                    for _ in 0..times {
                        out.push(ends[i]);
                    }
                }
            }
            for i in 0..m - 1 {
                let ((fa, za), (fb, zb)) = (vals[i], vals[i + 1]);
                if za || zb || fa.signum() == fb.signum() {
                    continue;
                }
                out.push(bracketed(k, ends[i], ends[i + 1], fa, fb, fast));
            }
        }
    }
}

/// The real roots of k₂x² + k₁x + k₀ in [lo, hi], stably (no cancellation), a double root
/// twice.
fn quadratic_in(k: &[f64], lo: f64, hi: f64, out: &mut Found) {
    let (a, b, c) = (k[2], k[1], k[0]);
    let disc = super::discriminant_fma(a, b, c);
    if disc < 0.0 {
        return;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    for r in [r1, r2] {
        if (lo..=hi).contains(&r) {
            out.push(r);
        }
    }
}

/// The one root of k in (a, b), where p is monotonic and p(a) = fa, p(b) = fb differ in
/// sign. Starts at the secant point, takes Newton steps kept in the bracket.
/// p(x), p′(x), p″(x)/2 and Higham's running bound on the rounding error of p(x), in one
/// Horner pass.
#[inline]
fn eval2(k: &[f64], x: f64) -> (f64, f64, f64, f64) {
    let m = k.len();
    let (mut p, mut d1, mut d2) = (k[m - 1], 0.0, 0.0);
    let mut mu = p.abs() / 2.0;
    let ax = x.abs();
    for i in (0..m - 1).rev() {
        d2 = d2 * x + d1;
        d1 = d1 * x + p;
        p = p * x + k[i];
        mu = mu * ax + p.abs();
    }
    let u = f64::EPSILON / 2.0;
    let bound = u * (2.0 * mu - p.abs()).max(0.0) * (1.0 + 4.0 * (m as f64 + 1.0) * u);
    (p, d1, d2, bound)
}

/// Laguerre's step n/(G ± √((n−1)(nH − G²))), G = p′/p, H = G² − p″/p: exact in one step
/// for (x − r)ⁿ, so it closes in on a root from far away where Newton crawls (each Newton
/// step on xⁿ removes only 1/n of the distance); Newton's step where the square root is not
/// real. `half_d2` is p″/2.
#[inline]
fn laguerre_step(n: usize, f: f64, df: f64, half_d2: f64) -> f64 {
    let nf = n as f64;
    let g = df / f;
    let h = g * g - 2.0 * half_d2 / f;
    let disc = (nf - 1.0) * (nf * h - g * g);
    if disc >= 0.0 {
        let den = g + g.signum() * disc.sqrt();
        if den != 0.0 {
            return nf / den;
        }
    }
    f / df
}

fn bracketed(k: &[f64], mut a: f64, mut b: f64, fa: f64, fb: f64, fast: bool) -> f64 {
    let sa = fa.signum();
    let mut x = if a.is_finite() && b.is_finite() { a - fa * ((b - a) / (fb - fa)) } else { f64::NAN };
    if !(x > a && x < b) {
        x = a / 2.0 + b / 2.0;
    }
    for _ in 0..MAX_STEPS {
        let (f, df, half_d2, bound) = eval2(k, x);
        if f.abs() <= bound {
            break;
        }
        if f.signum() == sa {
            a = x;
        } else {
            b = x;
        }
        let mut next = x - laguerre_step(k.len() - 1, f, df, half_d2);
        if !(next > a && next < b) {
            next = a / 2.0 + b / 2.0;
        }
        if fast && (next - x).abs() <= 2f64.powi(-30) * x.abs() {
            return next;
        }
        // Two ulps of bracket left: the next value would be one of its ends.
        if next == x || next <= a || next >= b {
            x = next;
            break;
        }
        x = next;
    }
    if fast {
        return x;
    }
    // One Newton step on the compensated value, kept in the bracket.
    let (_, df, _) = horner_with_bound(k, x);
    let f = comp_horner(k, x);
    if df != 0.0 && f != 0.0 {
        let polished = x - f / df;
        if polished >= a && polished <= b && polished.is_finite() {
            return polished;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::poly::from_roots;

    #[test]
    fn finds_the_real_roots_of_a_quartic_in_range() {
        let c = from_roots(&[-2.0, -0.5, 1.0, 3.0]);
        let r = Interval { fast: false }.solve(&c).unwrap();
        assert_eq!(r.real, vec![-2.0, -0.5, 1.0, 3.0]);
        let r = Interval { fast: false }.solve_in(&c, 0.0, 2.0).unwrap();
        assert_eq!(r.real, vec![1.0]);
        // No real roots: (x² + 1)(x² + 4).
        assert!(Interval { fast: false }.solve(&[4.0, 0.0, 5.0, 0.0, 1.0]).unwrap().real.is_empty());
    }

    #[test]
    fn a_double_root_at_a_critical_point_counts_twice() {
        // (x − 1)²(x + 2)(x − 4): the double root is where p′ = 0.
        let c = from_roots(&[1.0, 1.0, -2.0, 4.0]);
        let r = Interval { fast: false }.solve(&c).unwrap().real;
        assert_eq!(r.len(), 4, "{r:?}");
        assert!((r[1] - 1.0).abs() < 1e-7 && (r[2] - 1.0).abs() < 1e-7, "{r:?}");
    }
}
