//! Tests of `quartic-fast`'s steps (`quartic_fast.rs`).
use super::*;
use crate::numeric::poly::from_roots;

#[test]
fn roots_of_known_quartics() {
    for roots in [[-3.0, -1.0, 0.5, 2.0], [1.0, 1.0 + 1e-6, 5.0, 7.0], [-1e3, 1e-3, 2.0, 3.0]] {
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
    assert!((r.real[0] - 1.0).abs() < 1e-15 && (r.real[1] - 3.0).abs() < 4e-15, "{r:?}");
    assert!(r.complex.is_empty(), "real roots only: {r:?}");
    // No real root: (x² + 1)(x² + 4), and (x² + 1)² + 1e-6 (Δ tiny: decided by Ferrari).
    assert!(QuarticFast.solve(&[4.0, 0.0, 5.0, 0.0, 1.0]).unwrap().real.is_empty());
    assert!(QuarticFast.solve(&[1.0 + 1e-6, 0.0, 2.0, 0.0, 1.0]).unwrap().real.is_empty());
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
    assert!(!r.real.is_empty() && r.real.iter().all(|x| (x - 2.0).abs() < 1e-7), "{r:?}");
}

#[test]
fn the_resolvent_root_is_the_largest() {
    // (m − 1)(m − 2)(m − 3), (m − 2)(m² + 1), and a cancelling Cardano (P > 0, tiny Q):
    // (m − 1e-9)(m² + m + 1) (m = t − a/3 cancels); and t = u + v cancelling (a = 0):
    // m³ + m − 1e-9, whose root is 1e-9 − 1e-27 + …, 1e-9 to the last bit.
    assert_eq!(resolvent_root(0.0, 1.0, -1e-9), 1e-9);
    assert!((resolvent_root(-6.0, 11.0, -6.0) - 3.0).abs() < 1e-15);
    assert!((resolvent_root(-2.0, 1.0, -2.0) - 2.0).abs() < 1e-15);
    let r = 1e-9;
    assert!((resolvent_root(1.0 - r, 1.0 - r, -r) - r).abs() < 1e-24, "{}", resolvent_root(1.0 - r, 1.0 - r, -r));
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
    assert_eq!((cbrt(0.0), cbrt(-0.0).to_bits(), cbrt(f64::INFINITY)), (0.0, (-0.0f64).to_bits(), f64::INFINITY));
    assert!(cbrt(f64::NAN).is_nan() && (cbrt(-8.0) + 2.0).abs() < 1e-15);
}

proptest::proptest! {
    /// The cheap cap is never below the margin it stands in for (so the early out decides
    /// as with the margin alone), on quartics with coefficients over 2^±40 and of either
    /// sign, p, q, r cancelling or not.
    #[test]
    fn the_margin_cap_is_never_below_the_margin(
        m in proptest::collection::vec(-1.0f64..1.0, 5),
        e in proptest::collection::vec(-40i32..40, 5),
    ) {
        let k: [f64; 5] = std::array::from_fn(|i| crate::numeric::pow2(m[i], e[i]));
        proptest::prop_assume!(k[4] != 0.0);
        let dep = Depressed::of(&k);
        let mags = dep.mags();
        let (cap, margin) = (Depressed::<f64>::margin_cap(mags), dep.margin(mags));
        proptest::prop_assert!(cap >= margin, "{k:?}: cap {cap:e} < margin {margin:e}");
    }
}

/// Issue #32: x⁴ − x³ (roots 0, 0, 0, 1) gave −0.268 and 0.886. Its resolvent has a
/// triple root (P = Q = 0), where Viète's cos θ was 0/0, so s = √(2m) was NaN and the
/// biquadratic fallback solved a quartic whose q is not 0. Triple roots of the resolvent
/// come from quartics whose roots pair alike: (x − a)³(x − b), (x − a)⁴.
#[test]
fn a_triple_root_of_the_resolvent_is_not_a_biquadratic() {
    // The tolerance: 16 conditioning floors of the multiple root, (m!·ε·Σ|cᵢ||t|ⁱ /
    // |p⁽ᵐ⁾(t)|)^(1/m): ε^(1/3)·(9·27/(3·3))^(1/3)·16 ≈ 1.5e-4·16 at the triple 2, and
    // (ε·6⁴)^(1/4)·16 ≈ 7e-4·16 at the quadruple 3 (its fallback's roots came out 3.2e-4
    // off, well inside).
    for (k, want, tol) in [
        ([0.0, 0.0, 0.0, -1.0, 1.0], vec![0.0, 0.0, 0.0, 1.0], 1e-4),
        (from_roots(&[2.0, 2.0, 2.0, -1.0]).try_into().unwrap(), vec![-1.0, 2.0, 2.0, 2.0], 16.0 * 1.5e-4),
        (from_roots(&[3.0, 3.0, 3.0, 3.0]).try_into().unwrap(), vec![3.0; 4], 16.0 * 7.3e-4),
    ] {
        let r = real_roots(&k);
        let got = r.as_slice();
        assert!(!got.is_empty() && got.iter().all(|x| x.is_finite()), "{k:?}: {got:?}");
        for x in got {
            assert!(want.iter().any(|w| (x - w).abs() <= tol), "{k:?}: {x} is no root of {want:?} ({got:?})");
        }
        for w in &want {
            assert!(got.iter().any(|x| (x - w).abs() <= tol), "{k:?}: {w} missed ({got:?})");
        }
    }
}
