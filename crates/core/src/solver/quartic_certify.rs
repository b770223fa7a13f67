//! `quartic-fast`'s a-posteriori test (issue #32): a root from Ferrari's fast path is kept only
//! when a few more operations prove it within [`PROVED_FLOORS`] conditioning floors of a real
//! root of its own, and no real root is missing; otherwise the quartic goes to the robust path
//! (`quartic_fast`'s `fallback`). The proof is a Newton–Kantorovich certificate per root, the
//! signs of p′ at the roots, and the sign of the discriminant for the count (§3.1: the first hit
//! is the smallest root in range, so a lost or an invented root is a wrong hit).
//!
//! Per root x₀ (before its Newton step), with p, p′ by Estrin's scheme and the magnitudes
//! m = Σ|kᵢ||x₀|ⁱ, m₁ = Σ i|kᵢ||x₀|ⁱ⁻¹, m₂ = Σ i(i−1)|kᵢ||x₀|ⁱ⁻²:
//!
//! - the rounding of p and p′ is at most e₀ = γ₈·m and e₁ = 3γ₈·m₁ (Horner's bounds with a
//!   separate multiply and add per step, with room; Estrin's scheme rounds each term fewer
//!   times, [`horner_d`]), and 16e₁ ≤ |p′|;
//! - so, when 16e₁ ≤ |p′|, |p′(x₀)| ≥ A = 15/16·|p′| and the true Newton step
//!   |h| ≤ H = (|p| + e₀)/A (the test is multiplied through by |p′|², without a division on
//!   its path);
//! - on the disc |x − x₀| ≤ 2H, with 128H ≤ |x₀|, |p″| ≤ L = (1 + 1/64)²·m₂, and
//!   m₂ ≤ 12m/x₀² (and m₁ ≤ 4m/|x₀|), term by term: only m is computed;
//! - Kantorovich: with L·H/A ≤ 1/16 (< 1/2), p has exactly one root t in |x − x₀| ≤ 2H, and
//!   none other within A/L ≥ 16H; one root in a disc centred on the real axis is real (its
//!   conjugate would be a second);
//! - the step lands within |t − x₁| ≤ L/(2A)·(2H)² of t, plus the rounding of the step,
//!   (e₀ + H·e₁)/A + ε(H + |x₁|).
//!
//! The harness's tolerance at t is 16ε(m(t)/|p′(t)| + |t|) ([`PROVED_FLOORS`]
//! floors plus as many ulps); from the bounds above, |p′(t)| ≤ (1 + 1/16 + 1/8)|p′(x₀)|,
//! m(t) ≥ (1 − 1/64)⁴·m and |t| ≥ (1 − 1/64)|x₀|, so it is at least 0.79 of the same
//! expression at x₀, and (times A ≥ 15/16·|p′|) the test asks for [`ACCEPT`] = 0.72 of it,
//! leaving room for the test's own roundings: 2L·H² + e₀ + H·e₁ + ε(H + |x₁|)|p′| ≤
//! ACCEPT·ε(m + |x₀||p′|). The rounding terms are bounded by multiples of m and |x₀||p′|
//! (H ≤ |x₀|/128, |x₀|·m₁ ≤ 4m) and moved into the constants ([`ON_M`], [`ON_PX`]), so the
//! test computes 2L·H² alone.
//!
//! The count: roots proved this way in distinct discs are distinct, and consecutive simple real
//! roots have p′ of alternating signs, the largest the sign of k₄; two found roots in one disc
//! have the same sign and fail. Four distinct real roots are all of a quartic's; two are all
//! when the discriminant is negative beyond its rounding bound (exactly two real roots,
//! [`super::quartic_fast`]'s `Depressed::real_count`); none is all only by the early out.

use crate::numeric::lanes::Lane;

/// γ₈ = 8ε/(1 − 8ε), rounded up: Horner's a-priori rounding bound relative to Σ|kᵢ||x|ⁱ on a
/// quartic, one multiply and one add per step (Higham, *Accuracy and Stability*, §5.1), which
/// bounds Estrin's too.
const GAMMA8: f64 = 8.000_001 * f64::EPSILON;

/// The floors (and ulps) the test proves a root within: the harness's `solver-floor` entry of
/// the tolerance table, which sits above this layer (`tests/all/solver_certificate.rs` holds
/// the two equal).
pub const PROVED_FLOORS: f64 = 16.0;

/// The share of the harness's tolerance the certified bound may use (the module's derivation:
/// 0.79 · 15/16 = 0.74 of [`PROVED_FLOORS`], less the test's own roundings).
const ACCEPT: f64 = 0.718_75 * PROVED_FLOORS;

/// What 2L·H² may use of ACCEPT·ε·m: the rounding of p and of the step, e₀ + H·e₁ ≤
/// (γ₈ + 3γ₈·4/128)·m = 8.75ε·m (H ≤ |x₀|/128 and |x₀|·m₁ ≤ 4m), taken off.
const ON_M: f64 = ACCEPT - 8.8;

/// What it may use of ACCEPT·ε·|x₀||p′|: the roundings ε(H + |x₁|)|p′| ≤ ε(1 + 2/128)|x₀||p′|
/// taken off.
const ON_PX: f64 = ACCEPT - 1.02;

/// The range of m = Σ|kᵢ||x|ⁱ and of |x||p′| inside which the test's products (m·(|x||p′|)² at
/// most) neither overflow nor, where it would matter, underflow (an underflow to 0 on the left of a
/// test can only make true what is true: its right side is then above 10⁻²⁴¹); roots outside
/// go to the fallback.
const TINY: f64 = 1.0e-75;

/// See [`TINY`]: above, the products could overflow.
const HUGE: f64 = 1.0e75;

/// One Newton step on x (a root of the quartic k) and its certificate: the stepped root, whether it is proved within [`ACCEPT`] of the tolerance of
/// a real root of its own (the module's test), and p′(x), whose sign the count uses.
#[inline(always)]
pub(super) fn polish_certified<T: Lane>(k: &[T; 5], x: T) -> (T, T::Mask, T) {
    let s = T::splat;
    let eps = f64::EPSILON;
    let (p, d) = horner_d(k, x);
    let ax = x.abs();
    // m, and through it m₁ ≤ 4m/|x₀| and m₂ ≤ 12m/x₀² (term by term): the test is multiplied
    // through by x₀² as well.
    let m = magnitude(k, ax);
    let y = x - p / d;
    let ad = d.abs();
    // Everything but |p| is ready before p is: the chain after it is an add, a
    // square, a multiply and the comparisons (P₀ = |p| + γ₈m, H·|p′| ≤ c·P₀).
    let c = 16.0 / 15.0 * (1.0 + 4.0 * eps);
    let l12 = s(12.0 * (1.0 + 1.0 / 64.0) * (1.0 + 1.0 / 64.0)) * m;
    let (dd, xx, xd) = (ad * ad, ax * ax, ax * ad);
    let p0 = p.abs() + s(GAMMA8) * m;
    let ok = (s(4.0 * 48.0 * GAMMA8) * m).le(xd)
        & (s(16.0 * c) * l12 * p0).le(s(15.0 / 16.0) * dd * xx)
        & (s(128.0 * c) * p0).le(xd)
        & (s(2.0 * c * c) * l12 * (p0 * p0)).le((s(ON_M * eps) * m + s(ON_PX * eps) * xd) * dd * xx)
        & m.ge(s(TINY))
        & m.le(s(HUGE))
        & xd.ge(s(TINY))
        & xd.le(s(HUGE));
    (y, ok, d)
}

/// k(x) and k′(x) by Estrin's scheme, ((k₀ + k₁x) + x²(k₂ + k₃x)) + x⁴k₄ and
/// (k₁ + 2k₂x) + x²(3k₃ + 4k₄x): half the dependent steps of Horner's (the step and the test
/// wait on them). Each term takes at most six roundings, so the rounding of p is within
/// γ₆·Σ|kᵢ||x|ⁱ and that of p′ within γ₇·Σ i|kᵢ||x|ⁱ⁻¹ (the 3k₃ rounds once more): both
/// inside the bounds the test assumes (γ₈ and 3γ₈).
#[inline(always)]
fn horner_d<T: Lane>(k: &[T; 5], x: T) -> (T, T) {
    let s = T::splat;
    let x2 = x * x;
    let p = ((k[0] + k[1] * x) + x2 * (k[2] + k[3] * x)) + x2 * x2 * k[4];
    let d = (k[1] + s(2.0) * k[2] * x) + x2 * (s(3.0) * k[3] + s(4.0) * k[4] * x);
    (p, d)
}

/// Σ|kᵢ||x|ⁱ (|x| = `ax`) by Estrin's scheme: a short chain beside p, off the test's
/// critical path (a sum of nonnegative terms: within a few ulps, which the test's slack
/// covers). The |kᵢ| are taken here, not kept beside the kᵢ: five more live registers made
/// the whole quartic spill (22 ns a quartic, measured).
#[inline(always)]
fn magnitude<T: Lane>(k: &[T; 5], ax: T) -> T {
    let x2 = ax * ax;
    (k[0].abs() + k[1].abs() * ax) + x2 * (k[2].abs() + k[3].abs() * ax) + x2 * x2 * k[4].abs()
}

/// The count half of the test: the roots `x` (any order, distinct discs proved) with p′ = `d`
/// at each are consecutive simple real roots, largest first with the sign of k₄, only when
/// their p′ alternate in sign in their order; a repeated x (two found at one root) fails.
pub(super) fn alternates(x: &[f64], d: &[f64], lead: f64) -> bool {
    // At most four: sorted with their slopes, then [`alternates_sorted`] (one rule).
    let n = x.len().min(4);
    let mut order = [0, 1, 2, 3];
    order[..n].sort_by(|&i, &j| x[i].total_cmp(&x[j]));
    let xs: [f64; 4] = std::array::from_fn(|i| if i < n { x[order[i]] } else { 0.0 });
    let ds: [f64; 4] = std::array::from_fn(|i| if i < n { d[order[i]] } else { 0.0 });
    alternates_sorted(&xs[..n], &ds[..n], lead)
}

/// [`alternates`] on roots already ascending: strictly, p′ alternating, the last of k₄'s sign.
#[inline(always)]
pub(super) fn alternates_sorted(x: &[f64], d: &[f64], lead: f64) -> bool {
    let n = x.len();
    let mut ok = n == 0 || (d[n - 1] > 0.0) == (lead > 0.0);
    for i in 1..n {
        ok &= x[i - 1] < x[i] && (d[i - 1] > 0.0) != (d[i] > 0.0);
    }
    ok & d.iter().all(|v| *v != 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::poly::from_roots;

    fn cert(k: [f64; 5], x: f64) -> (f64, bool, f64) {
        polish_certified(&k, x)
    }

    #[test]
    fn a_good_root_is_proved_and_a_poor_one_is_not() {
        let k: [f64; 5] = from_roots(&[-3.0, -1.0, 0.5, 2.0]).try_into().unwrap();
        let (y, ok, d) = cert(k, 2.0 * (1.0 + 1e-12));
        assert!(ok && (y - 2.0).abs() <= 4.0 * f64::EPSILON && d > 0.0, "{y} {ok} {d}");
        // Three correct digits: one Newton step leaves ~1e-6, far above the floor.
        assert!(!cert(k, 2.0 * (1.0 + 1e-3)).1);
        // A double root: p′ vanishes, Kantorovich cannot hold.
        let dbl: [f64; 5] = from_roots(&[1.0, 1.0, 3.0, 4.0]).try_into().unwrap();
        assert!(!cert(dbl, 1.0 + 1e-9).1);
        // Not a root at all (a spurious root a fast path may invent).
        assert!(!cert(k, 1.0).1);
    }

    #[test]
    fn the_signs_of_the_slope_count_the_roots() {
        // (x + 3)(x + 1)(x − 0.5)(x − 2): p′ < 0, > 0, < 0, > 0 from the left.
        assert!(alternates(&[2.0, -3.0, 0.5, -1.0], &[1.0, -1.0, -1.0, 1.0], 1.0));
        // Two found at one root: the same sign twice in a row.
        assert!(!alternates(&[2.0, 2.0 + 1e-15, 0.5, -1.0], &[1.0, 1.0, -1.0, 1.0], 1.0));
        assert!(!alternates(&[2.0, 2.0], &[1.0, -1.0], 1.0));
        // A negative leading coefficient flips every sign.
        assert!(alternates(&[1.0, 2.0], &[1.0, -1.0], -1.0));
        assert!(!alternates(&[1.0, 2.0], &[1.0, -1.0], 1.0));
        // The sorted form decides alike.
        for (x, d, lead) in [
            (vec![-3.0, -1.0, 0.5, 2.0], vec![-1.0, 1.0, -1.0, 1.0], 1.0),
            (vec![-3.0, -1.0, 0.5, 2.0], vec![-1.0, 1.0, 1.0, 1.0], 1.0),
            (vec![2.0, 2.0], vec![-1.0, 1.0], 1.0),
            (vec![1.0, 2.0], vec![1.0, -1.0], -1.0),
            (vec![1.0, 2.0], vec![1.0, -1.0], 1.0),
        ] {
            assert_eq!(alternates_sorted(&x, &d, lead), alternates(&x, &d, lead), "{x:?} {d:?}");
        }
    }
}
