//! `quartic-fast`: the real roots of a quartic (§3.1 on the torus, degree 4) on the stack —
//! an early out, with an error bound, when there is no real root; otherwise Ferrari's
//! factorisation and one Newton step on each real root.
//!
//! Real roots only, as `roots-crate`: the early out decides that all four are complex
//! without computing them.

use super::{Degrees, Roots, Solver};

/// Ferrari's factorisation, then Newton, for the real roots of k₀ + k₁x + … + k₄x⁴:
///
/// 1. Monic and shifted, x = y − a/4: y⁴ + py² + qy + r ([`Depressed`]).
/// 2. No real root when the discriminant Δ(p, q, r) > 0 and (p > 0 or 64r − 16p² > 0),
///    each decided only beyond its rounding error ([`Depressed::has_no_real_root`]).
/// 3. Otherwise (y² + sy + u)(y² − sy + v) with s = √(2m) from the largest real root m of the
///    resolvent m³ + pm² + (p²/4 − r)m − q²/8 ([`resolvent_root`]), u, v = p/2 + m ∓ q/(2s),
///    each quadratic solved in its cancellation-free form. When q² ≤ ε²(|p|³ + |r|^{3/2})
///    (the biquadratic: s → 0 and q/(2s) would be 0/0), y² solves w² + pw + r = 0.
/// 4. Each real root x: one Newton step on the original coefficients, kept when it lowers
///    |p(x)| ([`polish`]).
pub struct QuarticFast;

/// At most four real roots, ascending, without a heap allocation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RealRoots4 {
    t: [f64; 4],
    n: usize,
}

impl RealRoots4 {
    pub fn as_slice(&self) -> &[f64] {
        &self.t[..self.n]
    }
}

/// y⁴ + py² + qy + r, the monic quartic shifted by x = y − shift, and the monic coefficients
/// it came from (the magnitudes of the terms each of p, q, r sums bound their rounding).
struct Depressed {
    shift: f64,
    p: f64,
    q: f64,
    r: f64,
    /// The monic coefficients of x³, x², x, 1, for the magnitudes ([`Depressed::mags`]).
    monic: [f64; 4],
}

impl Depressed {
    #[inline]
    fn of(k: &[f64; 5]) -> Depressed {
        let inv = 1.0 / k[4];
        let (a, b, c, d) = (k[3] * inv, k[2] * inv, k[1] * inv, k[0] * inv);
        let aa = a * a;
        Depressed {
            shift: 0.25 * a,
            p: b - 0.375 * aa,
            q: c - 0.5 * a * b + 0.125 * aa * a,
            r: d - 0.25 * a * c + 0.0625 * aa * b - (3.0 / 256.0) * aa * aa,
            monic: [a, b, c, d],
        }
    }

    /// The magnitudes of the terms each of p, q, r sums (computed only when the early out
    /// needs them).
    #[inline]
    fn mags(&self) -> (f64, f64, f64) {
        let [a, b, c, d] = self.monic;
        let aa = a * a;
        (
            b.abs() + 0.375 * aa,
            c.abs() + (0.5 * a * b).abs() + 0.125 * aa * a.abs(),
            d.abs() + (0.25 * a * c).abs() + 0.0625 * aa * b.abs() + (3.0 / 256.0) * aa * aa,
        )
    }

    /// All four roots are complex: Δ = 256r³ − 128p²r² + 144pq²r − 27q⁴ + 16p⁴r − 4p³q² > 0
    /// (four distinct roots, all real or all complex) and p > 0 or 64r − 16p² > 0 (not all
    /// real) — each beyond its error bound; in doubt, false.
    ///
    /// The bound: a, b, c, d carry two roundings each, so to first order p, q, r are off by
    /// at most δp = 4ε·p_mag, δq = 8ε·q_mag, δr = 10ε·r_mag, and Δ by Σ |∂Δ/∂x|·δx (the
    /// partials bounded by the absolute values of their terms), plus 16ε times the
    /// magnitude of Δ's terms for its own evaluation; the sum is doubled twice for the
    /// second-order terms. The same for p and 64r − 16p². Where p, q, r are so uncertain
    /// that second order matters, the first-order bound is already of Δ's size, and the
    /// test falls through to Ferrari, which decides the count itself.
    #[inline]
    fn has_no_real_root(&self) -> bool {
        let (p, q, r) = (self.p, self.q, self.r);
        let (pp, qq, rr) = (p * p, q * q, r * r);
        let disc = 256.0 * rr * r - 128.0 * pp * rr + 144.0 * p * qq * r - 27.0 * qq * qq + 16.0 * pp * pp * r
            - 4.0 * pp * p * qq;
        if !(disc > 0.0) {
            return false;
        }
        let eps = f64::EPSILON;
        let (p_mag, q_mag, r_mag) = self.mags();
        let (dp, dq, dr) = (4.0 * eps * p_mag, 8.0 * eps * q_mag, 10.0 * eps * r_mag);
        let (ap, aq, ar) = (p.abs(), q.abs(), r.abs());
        let gp = 256.0 * ap * rr + 144.0 * qq * ar + 64.0 * pp * ap * ar + 12.0 * pp * qq;
        let gq = aq * (288.0 * ap * ar + 108.0 * qq + 8.0 * pp * ap);
        let gr = 768.0 * rr + 256.0 * pp * ar + 144.0 * ap * qq + 16.0 * pp * pp;
        let terms = 256.0 * rr * ar
            + 128.0 * pp * rr
            + 144.0 * ap * qq * ar
            + 27.0 * qq * qq
            + 16.0 * pp * pp * ar
            + 4.0 * pp * ap * qq;
        let margin = 4.0 * (gp * dp + gq * dq + gr * dr) + 16.0 * eps * terms;
        let dd = 64.0 * r - 16.0 * pp;
        let dd_margin = 4.0 * (64.0 * dr + 32.0 * ap * dp) + 16.0 * eps * (64.0 * ar + 16.0 * pp);
        disc > margin && (p > 4.0 * dp || dd > dd_margin)
    }
}

/// The largest real root of m³ + am² + bm + c. With one real root (Cardano's discriminant
/// > 0), Cardano's form without cancellation in u = ∛(−Q/2 − sgn(Q)√disc); t = u − P/(3u)
/// cancels only when |t| ≪ |u| (P > 0, small Q), and m = t − a/3 only when |m| ≪ |a|/3:
/// then Newton refines it. With three,
/// Viète's 2ρ·cos(θ/3), refined by Newton (θ near π loses half the digits).
#[inline]
fn resolvent_root(a: f64, b: f64, c: f64) -> f64 {
    let p = b - a * a * (1.0 / 3.0);
    let q = 2.0 * a * a * a * (1.0 / 27.0) - a * b * (1.0 / 3.0) + c;
    let disc = 0.25 * q * q + p * p * p * (1.0 / 27.0);
    if disc > 0.0 {
        let u = cbrt(-0.5 * q - q.signum() * disc.sqrt());
        let t = if u == 0.0 { 0.0 } else { u - p / (3.0 * u) };
        let m = t - a * (1.0 / 3.0);
        let cancels = t.abs() < 0.25 * u.abs() || m.abs() < 0.25 * (a * (1.0 / 3.0)).abs();
        return if cancels { newton3(a, b, c, m) } else { m };
    }
    let rho = (-p * (1.0 / 3.0)).sqrt();
    let cos = (-0.5 * q / (rho * rho * rho)).clamp(-1.0, 1.0);
    newton3(a, b, c, 2.0 * rho * (cos.acos() * (1.0 / 3.0)).cos() - a * (1.0 / 3.0))
}

/// Two Newton steps on m³ + am² + bm + c from m (stopping at a zero value or derivative, or
/// a step that leaves the finite numbers).
#[inline]
fn newton3(a: f64, b: f64, c: f64, mut m: f64) -> f64 {
    for _ in 0..2 {
        let f = ((m + a) * m + b) * m + c;
        let df = (3.0 * m + 2.0 * a) * m + b;
        if df == 0.0 || f == 0.0 {
            break;
        }
        let next = m - f / df;
        if !next.is_finite() {
            break;
        }
        m = next;
    }
    m
}

/// ∛x: the binary exponent divided by three on the bits (Kahan's constant, within 3.2 %),
/// then two Halley steps (cubic convergence: 3e-2 → 3e-5 → 3e-14, below the 1e-13 the
/// resolvent needs before the Newton steps on the roots). Zero, subnormals and non-finite
/// values go to the library's cbrt.
#[inline]
fn cbrt(x: f64) -> f64 {
    let ax = x.abs();
    if !(ax >= f64::MIN_POSITIVE) || ax == f64::INFINITY {
        return x.cbrt();
    }
    let mut y = f64::from_bits(ax.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * ax) / (2.0 * y3 + ax);
    }
    y.copysign(x)
}

/// The real roots of y² + by + c, appended: the larger in magnitude by the formula, the
/// other from the product c.
#[inline]
fn quadratic(b: f64, c: f64, out: &mut RealRoots4) {
    let d = b * b - 4.0 * c;
    if d >= 0.0 {
        let h = -0.5 * (b + b.signum() * d.sqrt());
        let (x1, x2) = if h == 0.0 { (0.0, 0.0) } else { (h, c / h) };
        out.t[out.n] = x1;
        out.t[out.n + 1] = x2;
        out.n += 2;
    }
}

/// One Newton step on x, checked when it is large.
#[inline]
fn polish(k: &[f64; 5], x: f64) -> f64 {
    let (p, d) = crate::numeric::poly::horner_d(k, x);
    if p == 0.0 || d == 0.0 {
        return x;
    }
    let step = p / d;
    let y = x - step;
    // A step below 2^-20·|x| moves x by less than the root's error unless the first
    // digits are right: kept unchecked (a Newton step from six correct digits of a simple
    // root lands at the floor). A larger one is kept only when it lowers |p|.
    if step.abs() <= x.abs() * (1.0 / 1048576.0) || crate::numeric::poly::horner_d(k, y).0.abs() < p.abs() {
        y
    } else {
        x
    }
}

/// [`QuarticFast`]'s early out: true when all four roots of k₀ + k₁x + … + k₄x⁴ (k₄ ≠ 0)
/// are complex beyond the rounding of the test; false when not, or in doubt.
#[inline]
pub fn certainly_no_real_root(k: &[f64; 5]) -> bool {
    Depressed::of(k).has_no_real_root()
}

/// The real roots of k₀ + k₁x + … + k₄x⁴ (k₄ ≠ 0), ascending — [`QuarticFast`]'s steps,
/// without the checks and scaling of [`Solver::solve`]: the caller keeps the coefficients in
/// range (as [`super::plain`] does).
#[inline]
pub fn real_roots(k: &[f64; 5]) -> RealRoots4 {
    let dep = Depressed::of(k);
    let mut out = RealRoots4::default();
    if dep.has_no_real_root() {
        return out;
    }
    let (p, q, r) = (dep.p, dep.q, dep.r);
    let m = resolvent_root(p, 0.25 * p * p - r, -0.125 * q * q);
    let s = (2.0 * m).sqrt();
    // q² ≤ ε²(|p|³ + |r|^{3/2}): q below rounding against p and r (no powf).
    // The first test is a cheaper sufficient one for "not negligible" (|r|^{3/2} ≤ |r| + r²),
    // so the square root is taken only when it fails; the answer is the second test's.
    let (e2, p3, ar) = (f64::EPSILON * f64::EPSILON, p * p * p.abs(), r.abs());
    let negligible = !(q * q > e2 * (p3 + ar + ar * ar)) && q * q <= e2 * (p3 + ar * ar.sqrt());
    if negligible || !(s > 0.0) || !s.is_finite() {
        // Biquadratic: y² = w, w² + pw + r = 0; the real roots ±√w of each w ≥ 0.
        let mut w = RealRoots4::default();
        quadratic(p, r, &mut w);
        for &w in w.as_slice().iter().filter(|w| **w >= 0.0) {
            let y = w.sqrt();
            out.t[out.n] = -y;
            out.t[out.n + 1] = y;
            out.n += 2;
        }
    } else {
        let h = 0.5 * q / s;
        quadratic(s, 0.5 * p + m - h, &mut out);
        quadratic(-s, 0.5 * p + m + h, &mut out);
    }
    for x in &mut out.t[..out.n] {
        *x = polish(k, *x - dep.shift);
    }
    // Ascending: a compare-and-swap network for two or four.
    let t = &mut out.t;
    let mut cs = |i: usize, j: usize| {
        if t[j] < t[i] {
            t.swap(i, j)
        }
    };
    match out.n {
        2 => cs(0, 1),
        4 => [(0, 1), (2, 3), (0, 2), (1, 3), (1, 2)]
            .into_iter()
            .for_each(|(i, j)| cs(i, j)),
        _ => {}
    }
    out
}

impl Solver for QuarticFast {
    fn name(&self) -> &'static str {
        "quartic-fast"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(4)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let k: &[f64; 5] = k.try_into().expect("degree 4");
        Roots {
            real: real_roots(k).as_slice().to_vec(),
            complex: vec![],
        }
    }
    fn quartic_real_roots(&self, k: &[f64; 5]) -> Option<RealRoots4> {
        // Solved first, tested after: `plain` reads the coefficients in vector loads, which
        // stall on the caller's scalar stores just made (the torus path's); by the end of
        // the solve they have landed. Solving coefficients that are not plain does no harm.
        let r = real_roots(k);
        super::plain(k).then_some(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::poly::from_roots;

    #[test]
    fn roots_of_known_quartics() {
        for roots in [
            [-3.0, -1.0, 0.5, 2.0],
            [1.0, 1.0 + 1e-6, 5.0, 7.0],
            [-1e3, 1e-3, 2.0, 3.0],
        ] {
            let r = QuarticFast.solve(&from_roots(&roots)).unwrap();
            assert_eq!(r.real.len(), 4, "{roots:?}: {r:?}");
            for (x, t) in r.real.iter().zip(roots) {
                assert!((x - t).abs() <= 1e-9 * t.abs().max(1.0), "{roots:?}: {r:?}");
            }
        }
        // Biquadratic (q = 0): ±1, ±2; two real, two complex: (x² + 1)(x − 1)(x − 3).
        let r = QuarticFast.solve(&[4.0, 0.0, -5.0, 0.0, 1.0]).unwrap();
        assert_eq!(r.real, vec![-2.0, -1.0, 1.0, 2.0]);
        let r = QuarticFast.solve(&[3.0, -4.0, 4.0, -4.0, 1.0]).unwrap();
        assert_eq!(r.real.len(), 2);
        assert!(
            (r.real[0] - 1.0).abs() < 1e-15 && (r.real[1] - 3.0).abs() < 4e-15,
            "{r:?}"
        );
        assert!(r.complex.is_empty(), "real roots only: {r:?}");
        // No real root: (x² + 1)(x² + 4), and (x² + 1)² + 1e-6 (Δ tiny: decided by Ferrari).
        assert!(QuarticFast.solve(&[4.0, 0.0, 5.0, 0.0, 1.0]).unwrap().real.is_empty());
        assert!(QuarticFast
            .solve(&[1.0 + 1e-6, 0.0, 2.0, 0.0, 1.0])
            .unwrap()
            .real
            .is_empty());
    }

    #[test]
    fn the_early_out_is_in_doubt_at_a_double_root() {
        // Two complex pairs a rounding apart from a real double root: in doubt, no early
        // out. (x² + 1)² + δ with δ = ±1e-15: Δ ∝ δ, well inside the bound.
        for d in [1e-15, -1e-15, 0.0] {
            assert!(!Depressed::of(&[1.0 + d, 0.0, 2.0, 0.0, 1.0]).has_no_real_root());
        }
        // A tangent double root at x = 2 beside a complex pair: (x − 2)²(x² + 1), Δ = 0.
        assert!(!Depressed::of(&[4.0, -4.0, 5.0, -4.0, 1.0]).has_no_real_root());
        let r = QuarticFast.solve(&[4.0, -4.0, 5.0, -4.0, 1.0]).unwrap();
        assert!(
            !r.real.is_empty() && r.real.iter().all(|x| (x - 2.0).abs() < 1e-7),
            "{r:?}"
        );
    }

    #[test]
    fn the_resolvent_root_is_the_largest() {
        // (m − 1)(m − 2)(m − 3), (m − 2)(m² + 1), and a cancelling Cardano (P > 0, tiny Q):
        // (m − 1e-9)(m² + m + 1).
        assert!((resolvent_root(-6.0, 11.0, -6.0) - 3.0).abs() < 1e-15);
        assert!((resolvent_root(-2.0, 1.0, -2.0) - 2.0).abs() < 1e-15);
        let r = 1e-9;
        assert!(
            (resolvent_root(1.0 - r, 1.0 - r, -r) - r).abs() < 1e-24,
            "{}",
            resolvent_root(1.0 - r, 1.0 - r, -r)
        );
    }

    #[test]
    fn the_fast_cube_root_is_within_its_halley_bound() {
        // Two Halley steps from Kahan's 3.2 %: 3e-14 at most, as stated (measured 6.2e-15
        // over this sweep).
        let (mut x, mut worst) = (1.234e-300, 0.0f64);
        while x < 1e300 {
            for v in [x, -x] {
                let (a, b) = (cbrt(v), v.cbrt());
                worst = worst.max((a - b).abs() / b.abs());
            }
            x *= 1.0137;
        }
        assert!(worst <= 3e-14, "{worst:e}");
        assert_eq!(
            (cbrt(0.0), cbrt(-0.0).to_bits(), cbrt(f64::INFINITY)),
            (0.0, (-0.0f64).to_bits(), f64::INFINITY)
        );
        assert!(cbrt(f64::NAN).is_nan() && (cbrt(-8.0) + 2.0).abs() < 1e-15);
    }

    #[test]
    fn polishing_only_keeps_steps_that_lower_the_residual() {
        let k: [f64; 5] = from_roots(&[1.0, 2.0, 3.0, 4.0]).try_into().unwrap();
        assert_eq!(polish(&k, 1.0), 1.0);
        assert!((polish(&k, 1.0 + 1e-9) - 1.0).abs() < 1e-15);
    }
}
