//! Error-free transformations and polynomial evaluation with an error bound: Horner's rule
//! with a running bound of its rounding error (Higham, *Accuracy and Stability of Numerical
//! Algorithms*, 2nd ed., Algorithm 5.1), and compensated Horner (Graillat, Langlois and
//! Louvet, "Compensated Horner scheme", 2005), which returns p(x) as accurately as Horner's
//! rule in twice the working precision, then rounded.
//!
//! Coefficients are lowest power first, as everywhere in surfbench.

/// a + b = s + e exactly (Knuth's TwoSum).
#[inline]
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// a·b = p + e exactly (with a fused multiply–add).
#[inline]
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// p(x), p′(x) and a bound on the rounding error of the computed p(x): |fl(p(x)) − p(x)| ≤
/// the third value (Higham's running error bound, ε·(2μ − |p|), plus a margin of a few ulps
/// for the bound's own rounding).
#[inline]
pub fn horner_with_bound(c: &[f64], x: f64) -> (f64, f64, f64) {
    let n = c.len() - 1;
    let (mut p, mut dp) = (c[n], 0.0);
    let mut mu = p.abs() / 2.0;
    let ax = x.abs();
    for i in (0..n).rev() {
        dp = dp * x + p;
        p = p * x + c[i];
        mu = mu * ax + p.abs();
    }
    let u = f64::EPSILON / 2.0;
    let bound = u * (2.0 * mu - p.abs()).max(0.0) * (1.0 + 4.0 * (n as f64 + 2.0) * u);
    (p, dp, bound)
}

/// p(x) by compensated Horner: as accurate as Horner in twice the precision.
pub fn comp_horner(c: &[f64], x: f64) -> f64 {
    let n = c.len() - 1;
    let mut s = c[n];
    let mut err = 0.0;
    for i in (0..n).rev() {
        let (p, pi) = two_prod(s, x);
        let (t, sigma) = two_sum(p, c[i]);
        s = t;
        err = err * x + (pi + sigma);
    }
    s + err
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_rational::BigRational;
    use num_traits::{FromPrimitive, ToPrimitive};

    fn exact(c: &[f64], x: f64) -> f64 {
        let x = BigRational::from_f64(x).unwrap();
        let mut acc = BigRational::from_f64(0.0).unwrap();
        for a in c.iter().rev() {
            acc = acc * &x + BigRational::from_f64(*a).unwrap();
        }
        acc.to_f64().unwrap()
    }

    #[test]
    fn the_bound_holds_and_compensation_recovers_the_digits() {
        // (x − 1)⁵ expanded, near its 5-fold root: Horner is all rounding error there.
        let c = [-1.0, 5.0, -10.0, 10.0, -5.0, 1.0];
        for k in 1..200 {
            let x = 1.0 + (k as f64 - 100.0) * 1e-5;
            let (p, _, b) = horner_with_bound(&c, x);
            let want = exact(&c, x);
            assert!((p - want).abs() <= b, "x = {x}: |{p} − {want}| > {b}");
            let pc = comp_horner(&c, x);
            // Compensated: error ≤ ε|p| + γ²·Σ|aᵢ||x|ⁱ, with Σ|aᵢ||x|ⁱ ≈ 32.
            assert!((pc - want).abs() <= f64::EPSILON * want.abs() + 1e-28, "x = {x}: {pc} vs {want}");
        }
    }

    #[test]
    fn error_free_transformations_are_exact() {
        let (s, e) = two_sum(1.0, 1e-20);
        assert_eq!((s, e), (1.0, 1e-20));
        let (p, e) = two_prod(1.0 + f64::EPSILON, 1.0 + f64::EPSILON);
        assert_eq!(p, 1.0 + 2.0 * f64::EPSILON);
        assert_eq!(e, f64::EPSILON * f64::EPSILON);
    }
}
