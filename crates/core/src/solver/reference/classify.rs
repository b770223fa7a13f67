//! How many distinct real roots: the classical classification of degrees 1 to 4 by the
//! signs of the discriminant Δ and, for a quartic with Δ > 0, of P = 8ac − 3b² and
//! D = 64a³e − 16a²c² + 16ab²c − 16a²bd − 3b⁴. Each sign is filtered: evaluated in f64 on
//! the scaled coefficients with a rigorous error bound, and in exact integers only when the
//! bound does not decide.
//!
//! The signs of the scaled polynomial's quantities are p's: Δ, P and D are homogeneous
//! (of degrees 2n − 2, 2, 4) and isobaric (of weights n(n − 1), 6, 12), so scaling the
//! coefficients by 2^−top and the variable by 2^s multiplies each by a positive power of 2.
//!
//! **The bound.** A term K·Πcᵢ of k factors: each hiᵢ carries a relative error of at most u
//! (when normal: checked), and k roundings more; summing m terms adds (m − 1)·u of their
//! magnitudes M = Σ|terms| (Higham, §4.2). So |Δ̃ − Δ| ≤ (2k + m)·u·M·(1 + O(u)); the filter
//! decides when |Δ̃| > 2·(2k + m)·u·M + 2⁻¹⁰⁰⁰ (the last term for products below the normal
//! range).

use crate::numeric::exact::{degree, IPoly};
use num_bigint::BigInt;
use num_traits::{Signed, Zero};

/// A signed quantity of the classification.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The discriminant Δ.
    Discriminant,
    /// P = 8ac − 3b² of a quartic.
    P,
    /// D = 64a³e − 16a²c² + 16ab²c − 16a²bd − 3b⁴ of a quartic.
    D,
}

/// Terms K·Π c[i] (indices are powers of t: a quartic's a is 4, its e is 0).
type Terms = &'static [(f64, &'static [usize])];

const QUADRATIC: Terms = &[(1.0, &[1, 1]), (-4.0, &[2, 0])];
const CUBIC: Terms = &[(18.0, &[3, 2, 1, 0]), (-4.0, &[2, 2, 2, 0]), (1.0, &[2, 2, 1, 1]), (-4.0, &[3, 1, 1, 1]), (-27.0, &[3, 3, 0, 0])];
const QUARTIC: Terms = &[
    (256.0, &[4, 4, 4, 0, 0, 0]),
    (-192.0, &[4, 4, 3, 1, 0, 0]),
    (-128.0, &[4, 4, 2, 2, 0, 0]),
    (144.0, &[4, 4, 2, 1, 1, 0]),
    (-27.0, &[4, 4, 1, 1, 1, 1]),
    (144.0, &[4, 3, 3, 2, 0, 0]),
    (-6.0, &[4, 3, 3, 1, 1, 0]),
    (-80.0, &[4, 3, 2, 2, 1, 0]),
    (18.0, &[4, 3, 2, 1, 1, 1]),
    (16.0, &[4, 2, 2, 2, 2, 0]),
    (-4.0, &[4, 2, 2, 2, 1, 1]),
    (-27.0, &[3, 3, 3, 3, 0, 0]),
    (18.0, &[3, 3, 3, 2, 1, 0]),
    (-4.0, &[3, 3, 3, 1, 1, 1]),
    (-4.0, &[3, 3, 2, 2, 2, 0]),
    (1.0, &[3, 3, 2, 2, 1, 1]),
];
const QUARTIC_P: Terms = &[(8.0, &[4, 2]), (-3.0, &[3, 3])];
const QUARTIC_D: Terms =
    &[(64.0, &[4, 4, 4, 0]), (-16.0, &[4, 4, 2, 2]), (16.0, &[4, 3, 3, 2]), (-16.0, &[4, 4, 3, 1]), (-3.0, &[3, 3, 3, 3])];

fn terms(n: usize, q: Quantity) -> Option<Terms> {
    match (n, q) {
        (2, Quantity::Discriminant) => Some(QUADRATIC),
        (3, Quantity::Discriminant) => Some(CUBIC),
        (4, Quantity::Discriminant) => Some(QUARTIC),
        (4, Quantity::P) => Some(QUARTIC_P),
        (4, Quantity::D) => Some(QUARTIC_D),
        _ => None,
    }
}

/// The sign of a sum of terms on f64 coefficients, or None when its bound does not decide.
pub fn float_sign(t: Terms, c: &[f64]) -> Option<i8> {
    float_sign_with(t, c, 1.0)
}

/// The same with the bound multiplied by `factor` (1 in use; the tests shrink it).
pub fn float_sign_with(t: Terms, c: &[f64], factor: f64) -> Option<i8> {
    let (mut sum, mut mag) = (0.0f64, 0.0f64);
    let mut k = 0;
    for (kk, idx) in t {
        let v = idx.iter().fold(*kk, |acc, &i| acc * c[i]);
        sum += v;
        mag += v.abs();
        k = k.max(idx.len());
    }
    let u = f64::EPSILON / 2.0;
    let bound = factor * (2.0 * (2 * k + t.len()) as f64 * u * mag + 2f64.powi(-1000));
    if !sum.is_finite() || !mag.is_finite() || sum.abs() <= bound {
        return None;
    }
    Some(if sum > 0.0 { 1 } else { -1 })
}

/// The exact value of a quantity of p.
pub fn exact_value(t: Terms, p: &IPoly) -> BigInt {
    let mut sum = BigInt::zero();
    for (kk, idx) in t {
        let mut v = BigInt::from(*kk as i64);
        for &i in *idx {
            v *= &p[i];
        }
        sum += v;
    }
    sum
}

/// The discriminant of a quartic p (lowest power first), exactly.
pub fn quartic_discriminant(p: &IPoly) -> BigInt {
    exact_value(QUARTIC, p)
}

/// The exact sign of a quantity of p.
pub fn exact_sign(t: Terms, p: &IPoly) -> i8 {
    let sum = exact_value(t, p);
    if sum.is_zero() {
        0
    } else if sum.is_positive() {
        1
    } else {
        -1
    }
}

/// Counts of how the classification's signs were decided (float, exact), this thread.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct ClassifyCounts {
    /// Signs decided in f64 with an error bound.
    pub float: u64,
    /// Signs decided exactly.
    pub exact: u64,
}

thread_local! {
    static COUNTS: std::cell::Cell<ClassifyCounts> = const { std::cell::Cell::new(ClassifyCounts { float: 0, exact: 0 }) };
}

/// This thread's classification signs so far, by evaluator.
pub fn counts() -> ClassifyCounts {
    COUNTS.with(|c| c.get())
}

/// The number of distinct real roots of p (degree 1 to 4), `hi` its scaled coefficients
/// (None: no usable f64 form, every sign exact); None when a root is multiple (Δ = 0) or the
/// classification is not decided.
pub fn distinct_real_roots(p: &IPoly, hi: Option<&[f64]>) -> Option<usize> {
    let n = degree(p);
    if n == 1 {
        return Some(1);
    }
    // Every nonzero coefficient normal in f64: each carries a relative error of at most u.
    let usable = hi.filter(|c| p.iter().zip(c.iter()).all(|(x, y)| x.is_zero() || y.abs() >= 2f64.powi(-1000)));
    let sign = |q: Quantity| -> Option<i8> {
        let t = terms(n, q)?;
        let f = usable.and_then(|c| float_sign(t, c));
        COUNTS.with(|c| {
            let mut v = c.get();
            if f.is_some() {
                v.float += 1;
            } else {
                v.exact += 1;
            }
            c.set(v);
        });
        Some(f.unwrap_or_else(|| exact_sign(t, p)))
    };
    match (n, sign(Quantity::Discriminant)?) {
        (2, 1) => Some(2),
        (2, -1) => Some(0),
        (3, 1) => Some(3),
        (3, -1) => Some(1),
        (4, -1) => Some(2),
        (4, 1) => match (sign(Quantity::P)?, sign(Quantity::D)?) {
            (-1, -1) => Some(4),
            (1, _) | (_, 1) => Some(0),
            _ => None,
        },
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::reference::sign::Scaled;
    use num_rational::BigRational;
    use rand::{Rng, SeedableRng};

    /// Polynomials from chosen roots, near-double pairs among them (Δ tiny), each rounded
    /// once to f64 coefficients and made exact; every quantity's float sign against its exact
    /// sign on the scaled coefficients. Returns (decided, wrong).
    fn agreement(factor: f64) -> (usize, usize) {
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (mut decided, mut wrong) = (0, 0);
        for _ in 0..4000 {
            let n = r.gen_range(2..=4);
            let x: f64 = r.gen_range(-3.0..3.0);
            let w = 2f64.powi(-r.gen_range(1..30));
            let mut roots = vec![x, x + w];
            while roots.len() < n {
                roots.push(r.gen_range(-5.0..5.0));
            }
            let mut c = vec![1.0f64];
            for z in roots {
                let mut q = vec![0.0; c.len() + 1];
                for (i, a) in c.iter().enumerate() {
                    q[i + 1] += a;
                    q[i] -= a * z;
                }
                c = q;
            }
            let p = crate::numeric::exact::from_rational(&c.iter().map(|v| BigRational::from_float(*v).unwrap()).collect::<Vec<_>>());
            let Some(sc) = Scaled::new(&p) else { continue };
            for q in [Quantity::Discriminant, Quantity::P, Quantity::D] {
                let Some(t) = terms(sc.n, q) else { continue };
                if let Some(s) = float_sign_with(t, &sc.hi, factor) {
                    decided += 1;
                    wrong += usize::from(s != exact_sign(t, &p));
                }
            }
        }
        (decided, wrong)
    }

    #[test]
    fn the_float_classification_signs_are_never_wrong_and_a_bound_too_small_is_caught() {
        let (decided, wrong) = agreement(1.0);
        assert_eq!(wrong, 0);
        assert!(decided > 3000, "decided only {decided}");
        let (_, wrong) = agreement(2f64.powi(-45));
        assert!(wrong > 0, "a bound 2^-45 too small went unnoticed");
    }
}
