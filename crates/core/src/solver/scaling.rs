//! Exact power-of-two scaling of a polynomial before solving (§3.1: a ray far from the surface,
//! or a surface of size 1e±150, puts the roots far from 1): the root bound from the binary
//! exponents, the scaling [`super::Solver::solve`] applies, and whether one scaling holds a polynomial.

use super::{plain, pow2, Roots};

/// Binary orders of magnitude between the largest and smallest scaled coefficient beyond
/// which normalising the largest to 1 would put the smallest near the subnormal range.
const SUBNORMAL_RISK: i32 = 960;

/// Fujiwara's bound of the root magnitudes, max |kᵢ/kₙ|^(1/(n−i)), as a binary exponent from
/// the coefficients' exponents alone (`ex`, no division or logarithm): the one bound both
/// power-of-two scalings below take. None when every lower coefficient is zero.
fn fujiwara_exponent(k: &[f64], ex: impl Fn(f64) -> i32) -> Option<i32> {
    let n = k.len() - 1;
    let en = ex(k[n]);
    (0..n).filter(|&i| k[i] != 0.0).map(|i| (ex(k[i]) - en).div_euclid((n - i) as i32)).max()
}

/// Exact power-of-two scaling for solving: when the roots' magnitude (a Fujiwara-type bound
/// from the binary exponents) lies outside 2^±32, t = 2^e·u; then the coefficients of the
/// polynomial in u are multiplied by one power of two so the largest is about 1, when it is
/// outside 2^±64 — or, when the coefficients span more than 2^960, so that their exponents
/// are centred on 0 (the smallest stays normal as long as they span less than 2^1920).
/// Both scalings are exact, except that a coefficient smaller than 2^-1022 becomes
/// subnormal or 0. Returns the scaled coefficients (None: none needed) and e.
pub fn scale_for_solving(k: &[f64]) -> (Option<Vec<f64>>, i32) {
    use crate::numeric::exponent;
    let n = k.len() - 1;
    let e = fujiwara_exponent(k, exponent).unwrap_or(0);
    let e = if e.abs() <= 32 { 0 } else { e };
    // The exponent of each scaled coefficient, and the normalisation of the largest.
    let exps = || (0..=n).filter(|&i| k[i] != 0.0).map(|i| exponent(k[i]) + i as i32 * e);
    let (top, bot) = (exps().max().unwrap_or(0), exps().min().unwrap_or(0));
    let mu = if bot - top < -SUBNORMAL_RISK {
        // Normalising the largest to 1 would make the smallest subnormal (roots spread over
        // 1e±90: the smallest root lost its digits). Put the smallest at 2^−960 instead, so
        // the largest is as small as it can be, 2^(span − 960): centring them (the largest
        // at 2^(span/2), 2^511 for x² + 2^−1021·x − 1) made a product of two overflow (b² −
        // 4ac = −∞: the naive quadratic returned −∞, interval no root).
        if top - bot <= 2 * SUBNORMAL_RISK {
            -bot - SUBNORMAL_RISK
        } else {
            -top
        }
    } else if top.abs() <= 64 {
        0
    } else {
        -top
    };
    if e == 0 && mu == 0 {
        return (None, 0);
    }
    let scaled: Vec<f64> = (0..=n).map(|i| pow2(k[i], i as i32 * e + mu)).collect();
    if scaled[n] == 0.0 || scaled.iter().any(|x| !x.is_finite()) {
        return (None, 0);
    }
    (Some(scaled), e)
}

/// Whether [`scale_for_solving`] keeps every nonzero coefficient of k normal and nonzero (one
/// exact scaling holds the polynomial), and leaves it [`plain`].
pub(crate) fn scales_losslessly(k: &[f64]) -> bool {
    let (scaled, _) = scale_for_solving(k);
    let scaled = scaled.as_deref().unwrap_or(k);
    k.iter().zip(scaled).all(|(a, b)| *a == 0.0 || b.abs() >= f64::MIN_POSITIVE) && plain(scaled)
}

/// Solve k (lowest first, exact degree n) by `inner` after scaling the roots by a power of
/// two σ = 2^e ≈ max |kᵢ/kₙ|^(1/(n−i)) (a Fujiwara-type bound of the root magnitudes):
/// u = t/σ has coefficients kᵢ/σ^(n−i), exact in binary unless they under- or overflow, in
/// which case `inner` runs on k unscaled. Roots are scaled back by σ.
///
/// The bound is taken from the binary exponents alone (no division or logarithm), and roots
/// within 2^±32 are solved unscaled, so the common case costs a few integer operations.
pub fn with_root_scaling(k: &[f64], inner: fn(&[f64]) -> Roots) -> Roots {
    let n = k.len() - 1;
    // Binary exponent of a finite non-zero (subnormals count as −1023).
    let ex = |x: f64| ((x.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let Some(e) = fujiwara_exponent(k, ex) else {
        return inner(k);
    };
    if e.abs() <= 32 {
        return inner(k);
    }
    let scaled: Vec<f64> = (0..=n).map(|i| pow2(k[i], -e * (n - i) as i32)).collect();
    if scaled.iter().any(|x| !x.is_finite() || (*x != 0.0 && x.abs() < f64::MIN_POSITIVE)) {
        return inner(k);
    }
    let r = inner(&scaled);
    Roots {
        real: r.real.iter().map(|x| pow2(*x, e)).collect(),
        complex: r.complex.iter().map(|(re, im)| (pow2(*re, e), pow2(*im, e))).collect(),
    }
}
