//! `quartic-fast`'s robust path ([`super::quartic_certify::fallback`]), and `aberth`'s own for
//! polynomials one scaling cannot hold: Aberth–Ehrlich on the polynomial scaled exactly, once
//! per group of root magnitudes.
//!
//! A quartic whose roots spread over ±150 decades (10¹⁴¹ beside 10⁻¹³²) cannot be scaled once
//! so that every root and every term of p stays in range: after one scaling to the largest
//! root, the smallest is below 2⁻¹⁰⁷⁴ and comes out as 0. The Newton polygon of the
//! coefficients (the upper hull of (i, log₂|kᵢ|)) tells the root magnitudes: an edge from i to
//! j holds j − i roots of modulus near (|kᵢ|/|kⱼ|)^{1/(j−i)} (Bini 1996, as the starting points
//! of [`super::Aberth`]). Edges within [`GROUP_BITS`] of each other are one group; each group
//! is solved on the polynomial scaled by a power of two to its magnitudes (x = 2^s·u, then
//! every coefficient by one power of two, the largest term near 1: terms far from the group
//! underflow, and none overflows, since the hull's terms are the largest at that modulus), and
//! keeps the roots whose modulus lies between the midpoints to its neighbouring groups. With one
//! group (roots within 2^±100 of each other: every shipped family but the widest) it is one
//! Aberth solve of the exactly normalised quartic.

use super::Solver;
use crate::numeric::pow2;

/// Root magnitudes (in bits) one scaling holds: a quartic's terms over a span of s bits of
/// modulus differ by up to 4s bits, and must stay within f64's ~2000.
const GROUP_BITS: f64 = 200.0;

/// The real roots of k₀ + … + k₄x⁴ (k₄ ≠ 0, finite), ascending, by group of magnitudes.
pub(super) fn real_roots_by_magnitude(k: &[f64; 5]) -> Vec<f64> {
    roots_by_magnitude(k).real
}

/// The groups of root magnitudes of k (log₂ of the smallest and largest edge modulus of
/// each, ascending), after `z` zero roots.
fn groups(k: &[f64], z: usize) -> Vec<(f64, f64)> {
    let hull = crate::numeric::poly::newton_polygon(k, z);
    // log₂ of each edge's root modulus, and its number of roots.
    let edges: Vec<(f64, usize)> = hull.windows(2).map(|w| ((w[0].1 - w[1].1) / (w[1].0 - w[0].0) as f64, w[1].0 - w[0].0)).collect();
    // Groups of consecutive edges (the hull's order is ascending modulus: its slopes fall).
    let mut groups: Vec<(f64, f64)> = vec![];
    for &(r, _) in &edges {
        match groups.last_mut() {
            Some(g) if r - g.0 <= GROUP_BITS => g.1 = r,
            _ => groups.push((r, r)),
        }
    }
    groups
}

/// Whether k's roots spread over more than one group of magnitudes (more than one scaling
/// needs), for [`super::Aberth`]'s `solve`.
pub(super) fn is_wide(k: &[f64]) -> bool {
    let z = k.iter().take_while(|c| **c == 0.0).count();
    z + 1 < k.len() && groups(k, z).len() > 1
}

/// Every root of k₀ + … + kₙxⁿ (kₙ ≠ 0, finite) by group of magnitudes: each group's roots
/// from Aberth–Ehrlich on k scaled exactly to that group, those whose modulus lies between
/// the midpoints to the neighbouring groups; real roots ascending, complex pairs as both.
pub(super) fn roots_by_magnitude(k: &[f64]) -> super::Roots {
    let n = k.len() - 1;
    // Zero roots first: c₀ = … = c_{z−1} = 0.
    let z = k.iter().take_while(|c| **c == 0.0).count();
    let mut out = super::Roots { real: vec![0.0; z], complex: vec![] };
    let groups = groups(k, z);
    for (gi, &(lo, hi)) in groups.iter().enumerate() {
        let below = if gi == 0 { f64::NEG_INFINITY } else { 0.5 * (groups[gi - 1].1 + lo) };
        let above = if gi + 1 == groups.len() { f64::INFINITY } else { 0.5 * (hi + groups[gi + 1].0) };
        let s = (0.5 * (lo + hi)).round() as i32;
        let top = (0..=n).filter(|&i| k[i] != 0.0).map(|i| crate::numeric::exponent(k[i]) + s * i as i32).max().unwrap_or(0);
        let scaled: Vec<f64> = (0..=n).map(|i| pow2(k[i], s * i as i32 - top)).collect();
        // The terms of larger roots' groups may underflow to 0 (their roots, huge in u, are
        // not this group's): the degree drops.
        let Some(top_index) = scaled.iter().rposition(|c| *c != 0.0).filter(|n| *n >= 1) else {
            continue;
        };
        if scaled.iter().any(|c| !c.is_finite()) {
            continue;
        }
        let r = super::Aberth.solve_exact_degree(&scaled[..=top_index]);
        let mine = |m: f64| m >= below && m < above;
        for u in r.real {
            let x = pow2(u, s);
            if x != 0.0 && mine(x.abs().log2()) {
                out.real.push(x);
            }
        }
        for (re, im) in r.complex {
            let (re, im) = (pow2(re, s), pow2(im, s));
            if mine(re.hypot(im).log2()) {
                out.complex.push((re, im));
            }
        }
    }
    out.real.sort_by(f64::total_cmp);
    out
}

/// The quartic as [`super::Solver::solve`] hands it to `solve_as_given` (trimmed, checked, not
/// plain), when [`super::scale_for_solving`] would not hold it: not plain even after the exact
/// scaling, or plain only by pushing a coefficient into the subnormals or to 0 (its smallest
/// roots lost); None for everything else.
pub(super) fn wide_quartic(t: &[f64]) -> Option<[f64; 5]> {
    let k: [f64; 5] = t.try_into().ok()?;
    (!super::scales_losslessly(&k)).then_some(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_over_three_hundred_decades_each_keep_their_digits() {
        // Roots −1e91, −1e−55, −1e−144, 1e−111 (a wide-quartic polynomial): one scaling
        // loses the two smallest as 0.
        let k = [-9.999999999999997e-220, -1e-75, 1.0000000000000002e36, 1.0000000000000003e91, 1.0];
        let want = [-1.0000000000000003e91, -1e-55, -9.999999999999998e-145, 9.999999999999997e-112];
        let mut got = real_roots_by_magnitude(&k);
        got.sort_by(f64::total_cmp);
        assert_eq!(got.len(), 4, "{got:?}");
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-14 * w.abs(), "{got:?} vs {want:?}");
        }
    }

    #[test]
    fn one_group_is_one_solve_and_zero_roots_stay() {
        let k: [f64; 5] = crate::numeric::poly::from_roots(&[-2.0, 0.5, 1.0, 3.0]).try_into().unwrap();
        let got = real_roots_by_magnitude(&k);
        assert_eq!(got.len(), 4);
        assert_eq!(real_roots_by_magnitude(&[0.0, 0.0, -1.0, 0.0, 1.0]), vec![-1.0, 0.0, 0.0, 1.0]);
    }
}
