//! Cubics a t³ + b t² + c t + d.

use super::{Degrees, Roots, Solver};
use std::f64::consts::PI;

/// Cardano's formula on the depressed cubic y³ + p y + q (t = y − b/3a), with the
/// trigonometric (Viète) form when there are three real roots (Δ = q²/4 + p³/27 < 0).
pub struct CubicCardano;

impl Solver for CubicCardano {
    fn name(&self) -> &'static str {
        "cubic-cardano"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(3)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let (bb, cc, dd) = (k[2] / k[3], k[1] / k[3], k[0] / k[3]);
        let shift = bb / 3.0;
        let p = cc - bb * bb / 3.0;
        let q = 2.0 * bb * bb * bb / 27.0 - bb * cc / 3.0 + dd;
        let disc = q * q / 4.0 + p * p * p / 27.0;
        if disc > 0.0 {
            let s = disc.sqrt();
            let u = (-q / 2.0 + s).cbrt();
            let v = (-q / 2.0 - s).cbrt();
            let re = -(u + v) / 2.0 - shift;
            let im = (3f64.sqrt() / 2.0 * (u - v)).abs();
            Roots { real: vec![u + v - shift], complex: vec![(re, im), (re, -im)] }
        } else if disc == 0.0 {
            let u = (-q / 2.0).cbrt();
            Roots::from_real(vec![2.0 * u - shift, -u - shift, -u - shift])
        } else {
            let r = 2.0 * (-p / 3.0).sqrt();
            let arg = (3.0 * q / (p * r)).clamp(-1.0, 1.0);
            let phi = arg.acos() / 3.0;
            // The three angles written out (a loop over j would make φ ± 2πj/3 the same set).
            let third = 2.0 * PI / 3.0;
            Roots::from_real([phi, phi - third, phi + third].iter().map(|a| r * a.cos() - shift).collect())
        }
    }
}

/// Blinn's robust cubic ("How to solve a cubic equation", IEEE CG&A 2006–07, part 5).
/// On A t³ + 3B t² + 3C t + D with the Hessian terms δ₁ = AC − B², δ₂ = AD − BC,
/// δ₃ = BD − C² and Δ = 4δ₁δ₃ − δ₂²: for one real root it picks the depression (at the
/// A end or the D end) that avoids cancellation; for three real roots it takes the large
/// root from the A-depressed and the small root from the D-depressed cubic, and the middle
/// one from the quadratic that remains, all in homogeneous (t, s) form.
pub struct CubicBlinn;

impl Solver for CubicBlinn {
    fn name(&self) -> &'static str {
        "cubic-blinn"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(3)
    }
    /// Blinn's products (a·c − b², 4Δ₁Δ₃ − Δ₂²) underflow for roots ≲ 1e-50, so the roots
    /// are first scaled to magnitude ~1 ([`super::with_root_scaling`]).
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        super::with_root_scaling(k, blinn)
    }
}

/// Blinn's method proper, on k (lowest first, k[3] ≠ 0).
fn blinn(k: &[f64]) -> Roots {
    // A root at exactly 0 (d = 0: a ray that starts on the surface) makes the D-end
    // depression 0/0. It is exact to take it out: t · (a t² + b t + c).
    if k[0] == 0.0 {
        let mut r = super::quadratic::QuadraticStable.solve_exact_degree(&k[1..]);
        r.real.push(0.0);
        r.real.sort_by(f64::total_cmp);
        return r;
    }
    let (a, b, c, d) = (k[3], k[2] / 3.0, k[1] / 3.0, k[0]);
    let d1 = a * c - b * b;
    let d2 = a * d - b * c;
    let d3 = b * d - c * c;
    let disc = 4.0 * d1 * d3 - d2 * d2;
    if disc < 0.0 {
        // One real root.
        let (t, s) = if b * b * b * d >= a * c * c * c {
            let (cbar, dbar) = (d1, -2.0 * b * d1 + a * d2);
            let x = blinn_one_real(a, cbar, dbar, disc);
            (x - b, a)
        } else {
            let (cbar, dbar) = (d3, -d * d2 + 2.0 * c * d3);
            let x = blinn_one_real(d, cbar, dbar, disc);
            (-d, x + c)
        };
        return Roots::from_real(vec![t / s]);
    }
    // Three real roots (Δ ≥ 0).
    let sq = disc.sqrt();
    // Large root from the A end.
    let (ca, da) = (d1, -2.0 * b * d1 + a * d2);
    let tha = (a * sq).atan2(-da).abs() / 3.0;
    let r = 2.0 * (-ca).max(0.0).sqrt();
    let x1a = r * tha.cos();
    let x3a = r * (-0.5 * tha.cos() - 3f64.sqrt() / 2.0 * tha.sin());
    let xl = if x1a + x3a > 2.0 * b { x1a } else { x3a };
    let (lt, ls) = (xl - b, a);
    // Small root from the D end.
    let (cd, ddd) = (d3, -d * d2 + 2.0 * c * d3);
    let thd = (d * sq).atan2(-ddd).abs() / 3.0;
    let r = 2.0 * (-cd).max(0.0).sqrt();
    let x1d = r * thd.cos();
    let x3d = r * (-0.5 * thd.cos() - 3f64.sqrt() / 2.0 * thd.sin());
    let xs = if x1d + x3d < 2.0 * c { x1d } else { x3d };
    let (st, ss) = (-d, xs + c);
    // Middle root from the remaining factor.
    let e = ls * ss;
    let f = -lt * ss - ls * st;
    let g = lt * st;
    let (mt, ms) = (c * f - b * g, -b * f + c * e);
    Roots::from_real(vec![lt / ls, mt / ms, st / ss])
}

/// Blinn's single-real-root step on a depressed cubic x³ + 3C̄x + D̄ (scaled by Ã).
pub(super) fn blinn_one_real(at: f64, cbar: f64, dbar: f64, disc: f64) -> f64 {
    let t0 = -dbar.signum() * at.abs() * (-disc).sqrt();
    let t1 = -dbar + t0;
    let p = (t1 / 2.0).cbrt();
    let q = if t1 == t0 { -p } else { -cbar / p };
    if cbar <= 0.0 {
        p + q
    } else {
        -dbar / (p * p + q * q + cbar)
    }
}
