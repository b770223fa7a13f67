//! `quartic-fast`: Ferrari's factorisation with no heap until the answer, then Newton on
//! each real root — a closed form for the count and the first digits, one or two Newton steps
//! for the rest.

use super::{Degrees, Roots, Solver};

/// The monic quartic x⁴ + ax³ + bx² + cx + d, shifted x = y − a/4 to y⁴ + py² + qy + r,
/// factored as (y² + sy + u)(y² − sy + v) with s = √(2m) from the largest real root m of the
/// resolvent m³ + pm² + (p²/4 − r)m − q²/8 (Viète or Cardano's stable form, then Newton),
/// u, v = p/2 + m ∓ q/(2s); each quadratic solved in its cancellation-free form. Each real
/// root is then polished by Newton on the original coefficients (at most two steps, kept
/// while |p(x)| drops). When q² ≤ ε²(|p|³ + |r|^{3/2}) (the biquadratic, where s → 0
/// and q/(2s) would be 0/0) y² solves z² + pz + r. Roots as from [`Roots::from_complex`].
pub struct QuarticFast;

/// The largest real root of m³ + a m² + b m + c, refined by Newton.
fn resolvent_root(a: f64, b: f64, c: f64) -> f64 {
    let p = b - a * a / 3.0;
    let q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
    let disc = 0.25 * q * q + p * p * p / 27.0;
    let t = if disc > 0.0 {
        // One real root, Cardano's form without cancellation.
        let u = (-0.5 * q - q.signum() * disc.sqrt()).cbrt();
        if u == 0.0 {
            0.0
        } else {
            u - p / (3.0 * u)
        }
    } else {
        // Three real roots (Viète): the largest.
        let rho = (-p / 3.0).sqrt();
        let cos = (-0.5 * q / (rho * rho * rho)).clamp(-1.0, 1.0);
        2.0 * rho * (cos.acos() / 3.0).cos()
    };
    let mut m = t - a / 3.0;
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

/// The roots of y² + by + c: (re, im) pairs, the larger real root by the formula and the
/// other from the product c.
fn quadratic(b: f64, c: f64, out: &mut [(f64, f64); 4], at: usize) {
    let d = b * b - 4.0 * c;
    if d >= 0.0 {
        let h = -0.5 * (b + b.signum() * d.sqrt());
        let (x1, x2) = if h == 0.0 { (0.0, 0.0) } else { (h, c / h) };
        out[at] = (x1, 0.0);
        out[at + 1] = (x2, 0.0);
    } else {
        let im = 0.5 * (-d).sqrt();
        out[at] = (-0.5 * b, im);
        out[at + 1] = (-0.5 * b, -im);
    }
}

/// Newton on x with p, p′ by Horner on k: at most two steps, each kept only when it lowers
/// |p|.
fn polish(k: &[f64], mut x: f64) -> f64 {
    let eval = |x: f64| crate::numeric::poly::horner_d(k, x);
    let (mut p, mut d) = eval(x);
    for _ in 0..2 {
        if p == 0.0 || d == 0.0 {
            break;
        }
        let y = x - p / d;
        let (py, dy) = eval(y);
        if !(py.abs() < p.abs()) {
            break;
        }
        (x, p, d) = (y, py, dy);
    }
    x
}

impl Solver for QuarticFast {
    fn name(&self) -> &'static str {
        "quartic-fast"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(4)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let (shift, p, q, r) = super::quartic::depressed(k);
        let mut z = [(0.0, 0.0); 4];
        let m = resolvent_root(p, 0.25 * p * p - r, -0.125 * q * q);
        let s = (2.0 * m).sqrt();
        // q² ≤ ε²(|p|³ + |r|^{3/2}): q below rounding against p and r (no powf).
        let negligible =
            q * q <= f64::EPSILON * f64::EPSILON * (p * p * p.abs() + r.abs() * r.abs().sqrt());
        if negligible || !(s > 0.0) || !s.is_finite() {
            // Biquadratic: y² = w, w² + pw + r = 0.
            let mut w = [(0.0, 0.0); 4];
            quadratic(p, r, &mut w, 0);
            for (i, &(re, im)) in w[..2].iter().enumerate() {
                let root = nalgebra::Complex::new(re, im).sqrt();
                z[2 * i] = (root.re, root.im);
                z[2 * i + 1] = (-root.re, -root.im);
            }
        } else {
            let h = 0.5 * q / s;
            quadratic(s, 0.5 * p + m - h, &mut z, 0);
            quadratic(-s, 0.5 * p + m + h, &mut z, 2);
        }
        let mut real = Vec::with_capacity(4);
        let mut complex = Vec::new();
        for (re, im) in z {
            if im == 0.0 {
                real.push(polish(k, re - shift));
            } else {
                complex.push((re - shift, im));
            }
        }
        real.sort_by(f64::total_cmp);
        Roots { real, complex }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_known_quartics() {
        let from = crate::numeric::poly::from_roots;
        for roots in [
            [-3.0, -1.0, 0.5, 2.0],
            [1.0, 1.0 + 1e-6, 5.0, 7.0],
            [-1e3, 1e-3, 2.0, 3.0],
        ] {
            let r = QuarticFast.solve(&from(&roots)).unwrap();
            assert_eq!(r.real.len(), 4, "{roots:?}: {r:?}");
            for (x, t) in r.real.iter().zip(roots) {
                assert!((x - t).abs() <= 1e-9 * t.abs().max(1.0), "{roots:?}: {r:?}");
            }
        }
        // Biquadratic (q = 0): ±1, ±2; and two real, two complex: (x² + 1)(x − 1)(x − 3).
        let r = QuarticFast.solve(&[4.0, 0.0, -5.0, 0.0, 1.0]).unwrap();
        assert_eq!(r.real, vec![-2.0, -1.0, 1.0, 2.0]);
        let r = QuarticFast.solve(&[3.0, -4.0, 4.0, -4.0, 1.0]).unwrap();
        assert_eq!(r.real.len(), 2);
        assert!(
            (r.real[0] - 1.0).abs() < 1e-15 && (r.real[1] - 3.0).abs() < 4e-15,
            "{r:?}"
        );
        assert_eq!(r.complex.len(), 2);
        assert!(
            r.complex
                .iter()
                .all(|z| z.0.abs() < 1e-14 && (z.1.abs() - 1.0).abs() < 1e-14),
            "{r:?}"
        );
        // No real root: (x² + 1)(x² + 4).
        let r = QuarticFast.solve(&[4.0, 0.0, 5.0, 0.0, 1.0]).unwrap();
        assert!(r.real.is_empty() && r.complex.len() == 4, "{r:?}");
    }

    #[test]
    fn the_resolvent_root_is_the_largest() {
        // (m − 1)(m − 2)(m − 3) and (m − 2)(m² + 1).
        assert!((resolvent_root(-6.0, 11.0, -6.0) - 3.0).abs() < 1e-15);
        assert!((resolvent_root(-2.0, 1.0, -2.0) - 2.0).abs() < 1e-15);
    }

    #[test]
    fn polishing_only_keeps_steps_that_lower_the_residual() {
        let k = crate::numeric::poly::from_roots(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(polish(&k, 1.0), 1.0);
        assert!((polish(&k, 1.0 + 1e-9) - 1.0).abs() < 1e-15);
    }
}
