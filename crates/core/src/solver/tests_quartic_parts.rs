//! Unit tests of the parts of TOMS 1010 (`quartic.rs`) against values known exactly: the
//! dominant cubic root, φ₀ against the pairing sums of the roots, the backward errors, the
//! candidate expressions, Newton on the factors and the stable complex quadratic. The
//! end-to-end accuracy tests are in `tests_accuracy.rs`; these pin each part down, so that a
//! part that is wrong but rescued by a later stage (Newton, the backward-error pick) is seen.

use super::*;

const TIGHT: f64 = 4.0 * f64::EPSILON;

fn close(got: f64, want: f64, tol: f64) -> bool {
    (got - want).abs() <= tol * want.abs().max(f64::MIN_POSITIVE)
}

/// x³ + g x + h from three roots summing to zero.
fn depressed(r: [f64; 3]) -> (f64, f64) {
    assert_eq!(r[0] + r[1] + r[2], 0.0, "the roots of a depressed cubic sum to zero");
    (r[0] * r[1] + r[0] * r[2] + r[1] * r[2], -r[0] * r[1] * r[2])
}

fn dominant_of(r: [f64; 3]) -> f64 {
    r.into_iter().fold(0.0, |m, x| if x.abs() > m.abs() { x } else { m })
}

#[test]
fn thresholds_and_rescale_factors_sit_just_below_overflow() {
    // q³ and r² must not overflow below maxf3 and maxf2, and must above 100× them; the
    // rescale factors bring MAX down to MAX/rf⁴ = 1.618⁴ and MAX/rf³ = 1.618³.
    assert!(maxf2().powi(2).is_finite() && (100.0 * maxf2()).powi(2).is_infinite());
    assert!(maxf3().powi(3).is_finite() && (100.0 * maxf3()).powi(3).is_infinite());
    let golden = 1.618034f64;
    assert!(close(f64::MAX / quartic_rescale().powi(4), golden.powi(4), 1e-12));
    assert!(close(f64::MAX / cubic_rescale().powi(3), golden.powi(3), 1e-12));
}

/// Cubics whose every branch of the two dominant-root formulas is taken: three real roots
/// with θ below and above π/2, |q| below and above |r|, one real root, r = 0, and the tie
/// r² = q³ (a double root), where both branches give the same root.
const CUBICS_THREE_REAL: [[f64; 3]; 8] = [
    [3.0, -1.0, -2.0],
    // r/q^{3/2} ≈ 0.34: θ ≈ 1.23, between π mod 2 and π/2.
    [-1.0, 0.125, 0.875],
    [-3.0, 1.0, 2.0],
    [0.25, -0.125, -0.125],
    [0.375, -0.125, -0.25],
    [1.0, -0.4375, -0.5625],
    [1.0, 1.0, -2.0],
    [2.0, 0.0, -2.0],
];

/// (x − r)(x² + r x + s) with s > r²/4: one real root r. Lowest first: (g, h, r).
const CUBICS_ONE_REAL: [(f64, f64, f64); 4] = [
    // (x + 0.25)(x² − 0.25x + 5) = x³ + 4.9375x + 1.25
    (4.9375, 1.25, -0.25),
    // (x − 2)(x² + 2x + 2) = x³ − 2x − 4
    (-2.0, -4.0, 2.0),
    // (x + 2)(x² − 2x + 5) = x³ + x + 10
    (1.0, 10.0, -2.0),
    // (x − 0.5)(x² + 0.5x + 64) = x³ + 63.75x − 32
    (63.75, -32.0, 0.5),
];

#[test]
fn dominant_root_on_cubics_with_known_roots() {
    for r in CUBICS_THREE_REAL {
        let (g, h) = depressed(r);
        let want = dominant_of(r);
        for (name, got) in [("dominant_root", dominant_root(g, h)), ("dominant_root_large", dominant_root_large(g, h))] {
            assert!(close(got.abs(), want.abs(), TIGHT), "{name}: roots {r:?}: {got} vs ±{want}");
        }
    }
    for (g, h, want) in CUBICS_ONE_REAL {
        for (name, got) in [("dominant_root", dominant_root(g, h)), ("dominant_root_large", dominant_root_large(g, h))] {
            assert!(close(got, want, TIGHT), "{name}: x³ + {g}x + {h}: {got} vs {want}");
        }
    }
    // r = 0: x³ + g x has the roots 0 and ±√(−g).
    assert_eq!(dominant_root_large(-4.0, 0.0), 2.0);
    assert_eq!(dominant_root_large(4.0, 0.0), 0.0);
    assert_eq!(dominant_root(0.0, 0.0), 0.0);
}

#[test]
fn dominant_root_at_scales_where_q_cubed_overflows() {
    // Roots scaled by s: g by s², h by s³. At s = 1e60 and 1e90, q > maxf3 and r > maxf2,
    // so dominant_root hands over to the ratio form.
    for s in [1e60, 1e90] {
        for r in CUBICS_THREE_REAL {
            let (g, h) = depressed(r);
            let want = dominant_of(r) * s;
            let got = dominant_root(g * s * s, h * s * s * s);
            assert!(close(got.abs(), want.abs(), 1e-13), "roots {r:?}·{s:e}: {got:e} vs ±{want:e}");
        }
        for (g, h, want) in CUBICS_ONE_REAL {
            let got = dominant_root(g * s * s, h * s * s * s);
            assert!(close(got, want * s, 1e-13), "x³ + {g}x + {h} at {s:e}: {got:e} vs {:e}", want * s);
        }
    }
}

#[test]
fn refine_cubic_root_reaches_the_root_and_keeps_an_exact_one() {
    for r in CUBICS_THREE_REAL {
        let (g, h) = depressed(r);
        let want = dominant_of(r);
        if r.iter().filter(|&&x| x == want).count() > 1 {
            continue; // a double dominant root: Newton is only linear there
        }
        assert_eq!(refine_cubic_root(g, h, want), want, "an exact root is kept");
        let got = refine_cubic_root(g, h, want * (1.0 + 1e-6));
        assert!(close(got, want, TIGHT), "roots {r:?}: Newton from 1e-6 off gives {got}");
    }
}

/// The quartic with the given roots (real, or complex pairs (re, im)), monic, lowest first.
fn monic_from(real: &[f64], pairs: &[(f64, f64)]) -> [f64; 5] {
    let mut p = vec![1.0];
    let mul = |p: &[f64], q: &[f64]| {
        let mut out = vec![0.0; p.len() + q.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in q.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        out
    };
    for &x in real {
        p = mul(&p, &[-x, 1.0]);
    }
    for &(re, im) in pairs {
        p = mul(&p, &[re * re + im * im, -2.0 * re, 1.0]);
    }
    [p[0], p[1], p[2], p[3], p[4]]
}

#[test]
fn phi0_is_the_dominant_pairing_sum_less_b_over_3() {
    // Factor x⁴ + ax³ + bx² + cx + d = (x − r₁)(x − r₂)·(x − r₃)(x − r₄): then
    // β₁ + β₂ = r₁r₂ + r₃r₄ = 2 l₃ = b/3 + φ. The three pairings give the three roots of the
    // resolvent; φ₀ is the one of largest magnitude. All three are real when the roots are
    // real or two conjugate pairs.
    let real_sets: [[f64; 4]; 5] =
        [[1.0, 2.0, -3.0, -0.5], [1.0, 1.5, 2.5, 4.0], [-1.0, -2.0, 0.25, 3.0], [0.125, 0.25, 8.0, 16.0], [-7.0, 0.5, 0.75, 6.0]];
    for r in real_sets {
        let k = monic_from(&r, &[]);
        let sums = [r[0] * r[1] + r[2] * r[3], r[0] * r[2] + r[1] * r[3], r[0] * r[3] + r[1] * r[2]];
        check_phi0(&k, sums, &format!("roots {r:?}"));
    }
    for pairs in [[(1.0, 2.0), (-0.5, 0.25)], [(0.0, 1.0), (3.0, 0.5)], [(-2.0, 4.0), (-2.0, 0.125)]] {
        let k = monic_from(&[], &pairs);
        let (z, w) = (C64::new(pairs[0].0, pairs[0].1), C64::new(pairs[1].0, pairs[1].1));
        // z z̄ + w w̄, z w + z̄ w̄ = 2 Re(z w), z w̄ + z̄ w = 2 Re(z w̄).
        let sums = [z.norm_sqr() + w.norm_sqr(), 2.0 * (z * w).re, 2.0 * (z * w.conj()).re];
        check_phi0(&k, sums, &format!("pairs {pairs:?}"));
    }
}

#[test]
fn phi0_rescales_its_cubic_when_the_resolvent_overflows() {
    // Roots spread over 1e120 (and a cluster near 1e77): g and h of the shifted resolvent
    // overflow, the ratio form gives no finite root, and with `scaled` φ₀ comes from the cubic
    // rescaled by MAX^(1/3)/1.618 and scaled back.
    for r in [[1e120, 1e-10, 2.0, 3.0], [1e77, 1e76, -1e77, 3e76]] {
        let k = monic_from(&r, &[]);
        let sums = [r[0] * r[1] + r[2] * r[3], r[0] * r[2] + r[1] * r[3], r[0] * r[3] + r[1] * r[2]];
        let b = k[2];
        let phis = sums.map(|y| y - b / 3.0);
        let want = dominant_of(phis);
        let got = phi0(k[3], k[2], k[1], k[0], true);
        assert!(close(got, want, 1e-12), "roots {r:?}: φ₀ = {got:e} vs {want:e} (all {phis:?})");
    }
}

#[test]
fn phi0_rescaled_branch_in_the_flow_of_odm() {
    // As odm calls it: the quartic first divided by rf = MAX^(1/4)/1.618 (t = rf·u), then
    // φ₀ with `scaled`. Roots 1e300, −1e-5, 1e-6, 1 still overflow the resolvent after that,
    // so the cubic is rescaled as well; φ₀ scales like b (by rf²).
    let r = [1e300, -1e-5, 1e-6, 1.0];
    let k = monic_from(&r, &[]);
    let sums = [r[0] * r[1] + r[2] * r[3], r[0] * r[2] + r[1] * r[3], r[0] * r[3] + r[1] * r[2]];
    let want = dominant_of(sums.map(|y| y - k[2] / 3.0));
    let rf = quartic_rescale();
    let got = phi0(k[3] / rf, k[2] / (rf * rf), k[1] / (rf * rf * rf), k[0] / (rf * rf * rf * rf), true) * rf * rf;
    assert!(close(got, want, 1e-13), "φ₀ = {got:e} vs {want:e}");
}

fn check_phi0(k: &[f64; 5], sums: [f64; 3], what: &str) {
    let b = k[2];
    let phis = sums.map(|y| y - b / 3.0);
    let want = dominant_of(phis);
    let scale = phis.iter().fold(b.abs(), |m, p| m.max(p.abs()));
    let got = phi0(k[3], k[2], k[1], k[0], false);
    assert!((got - want).abs() <= 1e-13 * scale, "{what}: φ₀ = {got} vs {want} (all {phis:?})");
    // The scaled branch gives the same φ₀ on modest coefficients.
    let got = phi0(k[3], k[2], k[1], k[0], true);
    assert!((got - want).abs() <= 1e-13 * scale, "{what}, scaled: φ₀ = {got} vs {want}");
}

#[test]
fn backward_errors_weigh_each_coefficient() {
    // LDLᵀ with d₂ = 1, l₁ = 2, l₂ = 3, l₃ = 4 gives b = 13, c = 22, d = 25 exactly.
    assert_eq!(err_ldlt(13.0, 22.0, 25.0, 1.0, 2.0, 3.0, 4.0), 0.0);
    assert_eq!(err_ldlt(26.0, 22.0, 25.0, 1.0, 2.0, 3.0, 4.0), 0.5);
    assert_eq!(err_ldlt(13.0, 11.0, 25.0, 1.0, 2.0, 3.0, 4.0), 1.0);
    assert_eq!(err_ldlt(13.0, 22.0, 50.0, 1.0, 2.0, 3.0, 4.0), 0.5);
    // (x² + x + 2)(x² + 3x + 4) = x⁴ + 4x³ + 9x² + 10x + 8.
    let x = [1.0, 2.0, 3.0, 4.0];
    assert_eq!(err_abc(4.0, 9.0, 10.0, x), 0.0);
    assert_eq!(err_abc(8.0, 9.0, 10.0, x), 0.5);
    assert_eq!(err_abc(4.0, 18.0, 10.0, x), 0.5);
    assert_eq!(err_abc(4.0, 9.0, 20.0, x), 0.5);
    assert_eq!(err_abcd(4.0, 9.0, 10.0, 8.0, x), 0.0);
    assert_eq!(err_abcd(4.0, 9.0, 10.0, 16.0, x), 0.5);
    // A zero target counts the absolute value.
    assert_eq!(rel(0.5, 0.0), 0.5);
    assert_eq!(crel(C64::new(0.0, 3.0), 0.0), 3.0);
    assert_eq!(crel(C64::new(2.0, 0.0), 1.0), 1.0);
    let xc = x.map(|v| C64::new(v, 0.0));
    assert_eq!(err_abcd_complex(4.0, 9.0, 10.0, 8.0, xc), 0.0);
    for (k, want) in
        [([8.0, 9.0, 10.0, 8.0], 0.5), ([4.0, 18.0, 10.0, 8.0], 0.5), ([4.0, 9.0, 20.0, 8.0], 0.5), ([4.0, 9.0, 10.0, 16.0], 0.5)]
    {
        assert_eq!(err_abcd_complex(k[0], k[1], k[2], k[3], xc), want, "{k:?}");
    }
    // (x² + (1+i)x + (2+i))(x² + (1−i)x + (2−i)) = x⁴ + 2x³ + 6x² + 6x + 5.
    let (a1, b1) = (C64::new(1.0, 1.0), C64::new(2.0, 1.0));
    assert!(err_abcd_complex(2.0, 6.0, 6.0, 5.0, [a1, b1, a1.conj(), b1.conj()]) <= TIGHT);
}

/// (x² − 3x + 2)(x² + 3.5x + 1.5) = x⁴ + 0.5x³ − 7x² + 2.5x + 3: roots 1, 2, −3, −0.5.
const A: f64 = 0.5;
const B: f64 = -7.0;
const C: f64 = 2.5;
const D: f64 = 3.0;
const FACTORS: [f64; 4] = [-3.0, 2.0, 3.5, 1.5];

#[test]
fn candidate_expressions_agree_on_exact_factors() {
    let [a1, b1, a2, b2] = FACTORS;
    let c1 = alpha1_candidates(A, B, C, b1, a2, b2);
    assert_eq!(c1.len(), 3);
    assert!(c1.iter().all(|&v| close(v, a1, TIGHT)), "α₁ candidates {c1:?}");
    let c2 = alpha1_candidates(A, B, C, b2, a1, b1);
    assert_eq!(c2.len(), 3);
    assert!(c2.iter().all(|&v| close(v, a2, TIGHT)), "α₂ candidates {c2:?}");
    // A zero divisor drops that expression.
    assert_eq!(alpha1_candidates(A, B, C, b1, 0.0, 0.0).len(), 1);
    assert_eq!(alpha1_candidates(A, B, C, 0.0, 0.0, b2).len(), 2, "β₂ ≠ 0 keeps the first");
    // LDLᵀ: d₂ = 2, l₂ = 3 give δ₂ = 2 d₂ l₂ = 12 and d₃ = d₂ l₂² = 18.
    assert_eq!(ldlt_candidates(2.0, 12.0, 18.0), vec![(2.0, 3.0); 3]);
    assert_eq!(ldlt_candidates(0.0, 12.0, 18.0).len(), 2);
    assert_eq!(ldlt_candidates(2.0, 0.0, 18.0), vec![(2.0, 0.0)]);
    assert_eq!(ldlt_candidates(2.0, 12.0, 0.0).len(), 2, "l₂ = 0 drops δ₂/(2 l₂)");
}

#[test]
fn balance_betas_recomputes_the_smaller() {
    assert_eq!(balance_betas(4.0, 0.4, 2.0), (4.0, 0.5));
    assert_eq!(balance_betas(0.4, -4.0, 2.0), (-0.5, -4.0));
    // A tie keeps both: recomputing either would give the same value (−4/2 = −2), which
    // is why the mutants turning < into <= or > into >= survive: they are equivalent.
    assert_eq!(balance_betas(2.0, -2.0, -4.0), (2.0, -2.0));
}

#[test]
fn d2_is_near_zero_relative_to_each_of_its_terms() {
    let s = EPS.sqrt();
    assert!(d2_near_zero(0.5 * s, 1.5, 0.0, 0.0));
    assert!(!d2_near_zero(2.0 * s, 1.5, 0.0, 0.0));
    assert!(d2_near_zero(-5.0 * s, 0.0, -10.0, 0.0));
    assert!(!d2_near_zero(20.0 * s, 0.0, -10.0, 0.0));
    assert!(d2_near_zero(8.0 * s, 0.0, 0.0, -3.0));
    assert!(!d2_near_zero(10.0 * s, 0.0, 0.0, -3.0));
    assert!(d2_near_zero(11.0 * s, 1.5, 1.0, 3.0));
}

fn max_abs_diff(x: [f64; 4], y: [f64; 4]) -> f64 {
    x.iter().zip(y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
}

#[test]
fn newton_on_the_factors_converges_quadratically() {
    let off = [1e-6, -2e-6, 1.5e-6, -1e-6];
    let x0: [f64; 4] = std::array::from_fn(|i| FACTORS[i] + off[i]);
    let f = [x0[1] * x0[3] - D, x0[1] * x0[2] + x0[0] * x0[3] - C, x0[1] + x0[0] * x0[2] + x0[3] - B, x0[0] + x0[2] - A];
    let dx = newton_step(&x0, &f).expect("a regular Jacobian");
    let x1: [f64; 4] = std::array::from_fn(|i| x0[i] - dx[i]);
    let (e0, e1) = (max_abs_diff(x0, FACTORS), max_abs_diff(x1, FACTORS));
    assert!(e1 <= 10.0 * e0 * e0, "one step: {e0:e} → {e1:e}");
    let x = newton_factors(A, B, C, D, x0);
    assert!(max_abs_diff(x, FACTORS) <= 1e-14, "{x:?}");
    assert_eq!(newton_factors(A, B, C, D, FACTORS), FACTORS, "exact factors are kept");
    // A singular Jacobian (all zero) gives no step.
    assert!(newton_step(&[0.0; 4], &[1.0; 4]).is_none());
}

#[test]
fn quadratic_complex_takes_the_large_root_first() {
    // Roots of very different size: the small one from b / z_max, not by cancellation.
    let (r1, r2) = (C64::new(-1e8, 3.0), C64::new(1e-8, 2e-8));
    let (a, b) = (-(r1 + r2), r1 * r2);
    let [big, small] = quadratic_complex(a, b);
    assert!((big - r1).norm() <= 1e-14 * r1.norm(), "{big} vs {r1}");
    assert!((small - r2).norm() <= 1e-14 * r2.norm(), "{small} vs {r2}");
    // Zero roots: z_max = 0 gives z_min = 0.
    assert_eq!(quadratic_complex(C64::new(0.0, 0.0), C64::new(0.0, 0.0)), [C64::new(0.0, 0.0); 2]);
}
#[test]
fn case_iii_symmetric_root_pairs_take_the_d2_zero_factorization() {
    // Roots in two pairs with the same sum (u ± v, u ± w; u ± v, u ± iw; u ± iv, u ± iw):
    // both quadratic factors have α = −2u, so d₂ = 0 in exact arithmetic and rounding leaves
    // it tiny, of either sign. Without trying the d₂ = 0 factorization (Case III) the real
    // and complex pairs come out wrong (measured: about one quartic in five of these).
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for i in 0..600 {
        let u: f64 = rng.gen_range(-4.0..4.0);
        let v: f64 = rng.gen_range(0.1..4.0);
        let w: f64 = rng.gen_range(0.1..3.0);
        if (v - w).abs() < 0.05 {
            continue; // nearly a double pair: conditioned like √ε
        }
        let (k, real, complex) = match i % 3 {
            0 => (monic_from(&[u - v, u + v, u - w, u + w], &[]), 4, 0),
            1 => (monic_from(&[u - v, u + v], &[(u, w)]), 2, 2),
            _ => (monic_from(&[], &[(u, w), (u, v)]), 0, 4),
        };
        let got = odm(&k);
        assert_eq!((got.real.len(), got.complex.len()), (real, complex), "u = {u}, v = {v}, w = {w}: {got:?}");
        for z in got.complex.iter() {
            assert!((z.0 - u).abs() <= 1e-8 * (1.0 + u.abs()), "u = {u}, v = {v}, w = {w}: {got:?}");
        }
    }
}

#[test]
fn dominant_root_hands_over_when_only_q_cubed_would_overflow() {
    // q = 1e103 > maxf3 while r = 1e153 < maxf2: only q³ overflows, and r/q^{3/2} ≈ 0.03 is
    // not negligible, so the direct formula would return the r = 0 root. The reference is
    // the same cubic scaled by σ = 2^170 (exact): y³ + (g/σ²) y + h/σ³.
    let (g, h) = (-3e103, 2e153);
    assert!(-g / 3.0 > maxf3() && 0.5 * h < maxf2());
    let sigma = 2f64.powi(170);
    let want = dominant_root(g / (sigma * sigma), h / (sigma * sigma * sigma)) * sigma;
    assert!(close(dominant_root(g, h), want, 1e-13), "{:e} vs {want:e}", dominant_root(g, h));
    // At the threshold itself both forms are finite and agree: the choice of > or ≥ there
    // is not observable (the surviving mutant is equivalent).
    let q = maxf3();
    let (g, h) = (-3.0 * q, 0.1 * q.powf(1.5));
    assert!(close(dominant_root(g, h), dominant_root_large(g, h), TIGHT));
}

#[test]
fn phi0_shift_at_the_tie_of_its_discriminant() {
    // 9a² = 24b (a = 4, b = 6): both forms of the shift give s = −2b/(3a) = −a/4 = −1, so
    // taking the tie into either branch (the > versus ≥ mutant) is not observable. Roots
    // −1 ± 1/2 and −1 ± i/2 keep a = 4, b = 6; the resolvent's one real root is
    // r₁r₂ + |z|² − b/3 = 0.75 + 1.25 − 2 = 0.
    let k = monic_from(&[-1.5, -0.5], &[(-1.0, 0.5)]);
    assert_eq!((k[3], k[2]), (4.0, 6.0));
    let got = phi0(k[3], k[2], k[1], k[0], false);
    assert!(got.abs() <= 1e-14, "φ₀ = {got:e}");
}
