//! Quadratics a t² + b t + c.

use super::{Degrees, Roots, Solver};

/// The textbook formula t = (−b ± √(b² − 4ac)) / 2a. Cancels catastrophically when
/// b² ≫ 4ac (one root loses all digits) and overflows b² for |b| > 1e154.
pub struct QuadraticNaive;

impl Solver for QuadraticNaive {
    fn name(&self) -> &'static str {
        "quadratic-naive"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(2)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let (c, b, a) = (k[0], k[1], k[2]);
        let d = b * b - 4.0 * a * c;
        if d < 0.0 {
            let (re, im) = (-b / (2.0 * a), (-d).sqrt() / (2.0 * a));
            return Roots { real: vec![], complex: vec![(re, im.abs()), (re, -im.abs())] };
        }
        let s = d.sqrt();
        Roots::from_real(vec![(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)])
    }
}

/// The stable form (Numerical Recipes, pbrt): q = −½(b + sign(b)√D), roots q/a and c/q,
/// with the discriminant D = b² − 4ac computed by Kahan's FMA-compensated product
/// difference, and the coefficients scaled by a power of two so b² cannot overflow.
pub struct QuadraticStable;

/// b² − 4ac with one rounding error in the worst case (Kahan's algorithm via FMA):
/// w = 4ac rounded, e = fma(−4a, c, w) its error, D = fma(b, b, −w) + e.
/// Written over [`Real`](crate::numeric::dd::Real), so the precision family (`sphere-stable@<p>`)
/// runs the same steps in f32, f64 and double-double.
pub fn discriminant_fma<T: crate::numeric::dd::Real>(a: T, b: T, c: T) -> T {
    let four = T::of(4.0);
    let w = four * a * c;
    let e = (-(four * a)).mul_add(c, w);
    b.mul_add(b, -w) + e
}

/// Scale all coefficients by a power of two (exact) so the largest has magnitude ~1.
pub fn scale_pow2(k: &[f64]) -> Vec<f64> {
    let m = k.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || !m.is_finite() {
        return k.to_vec();
    }
    let e = m.log2().round() as i32;
    let s = 2f64.powi(-e.clamp(-1000, 1000));
    k.iter().map(|x| x * s).collect()
}

impl Solver for QuadraticStable {
    fn name(&self) -> &'static str {
        "quadratic-stable"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(2)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let k = scale_pow2(k);
        let (c, b, a) = (k[0], k[1], k[2]);
        let d = discriminant_fma(a, b, c);
        if d < 0.0 {
            let (re, im) = (-b / (2.0 * a), (-d).sqrt() / (2.0 * a));
            return Roots { real: vec![], complex: vec![(re, im.abs()), (re, -im.abs())] };
        }
        let q = -0.5 * (b + b.signum() * d.sqrt());
        if q == 0.0 {
            // b = 0 and d = 0, so c = 0: a double root at 0.
            return Roots::from_real(vec![0.0, 0.0]);
        }
        Roots::from_real(vec![q / a, c / q])
    }
}
