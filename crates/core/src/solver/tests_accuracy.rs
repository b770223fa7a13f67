//! Accuracy tests that pin the solvers' numbers, not only their root counts: complex root
//! values, and the certified accuracy of the closed-form solvers across magnitudes (these
//! were added where mutation testing showed the count-only tests let wrong values through).

use super::*;
use crate::numeric::certified::{expanded, real_roots};
use crate::numeric::poly::{Coeff, Poly1};
use num_rational::BigRational;

/// The certified real roots of the f64 polynomial `c`.
fn certified(c: &[f64]) -> Vec<f64> {
    let p = Poly1::new(c.iter().map(|x| BigRational::from_f64(*x)).collect());
    expanded(&real_roots(&p, f64::NEG_INFINITY, f64::INFINITY).expect("certifiable"))
}

/// Each wanted root matched to its own found one within `tol` (by nearest unused: sorting
/// both lists would pair 2 + 3i with 2.0000000000000004 − 3i).
fn close(got: &[(f64, f64)], want: &[(f64, f64)], tol: f64) -> bool {
    let mut used = vec![false; got.len()];
    got.len() == want.len()
        && want.iter().all(|w| {
            let d = |g: &(f64, f64)| (g.0 - w.0).abs().max((g.1 - w.1).abs());
            let best = (0..got.len()).filter(|i| !used[*i]).min_by(|a, b| d(&got[*a]).total_cmp(&d(&got[*b])));
            match best {
                Some(i) if d(&got[i]) <= tol => {
                    used[i] = true;
                    true
                }
                _ => false,
            }
        })
}

#[test]
fn complex_roots_have_the_right_values() {
    // t² + 2t + 5 = 0: −1 ± 2i.
    for s in [&QuadraticNaive as &dyn Solver, &QuadraticStable] {
        let r = s.solve(&[5.0, 2.0, 1.0]).unwrap();
        assert!(r.real.is_empty(), "{}", s.name());
        assert!(close(&r.complex, &[(-1.0, 2.0), (-1.0, -2.0)], 1e-15), "{}: {r:?}", s.name());
    }
    // (t − 1)(t² + 2t + 5) = t³ + t² + 3t − 5.
    for s in [&CubicCardano as &dyn Solver, &CubicBlinn] {
        let r = s.solve(&[-5.0, 3.0, 1.0, 1.0]).unwrap();
        assert_eq!(r.real.len(), 1, "{}: {r:?}", s.name());
        assert!((r.real[0] - 1.0).abs() < 1e-14, "{}: {r:?}", s.name());
        if !r.complex.is_empty() {
            assert!(close(&r.complex, &[(-1.0, 2.0), (-1.0, -2.0)], 1e-13), "{}: {r:?}", s.name());
        }
    }
    // (t² + 2t + 5)(t² − 4t + 13) = t⁴ − 2t³ + 10t² + 6t + 65: −1 ± 2i, 2 ± 3i.
    let want = [(-1.0, 2.0), (-1.0, -2.0), (2.0, 3.0), (2.0, -3.0)];
    for s in [&QuarticOdm as &dyn Solver, &QuarticFerrari, &CompanionEigen, &Aberth] {
        let r = s.solve(&[65.0, 6.0, 10.0, -2.0, 1.0]).unwrap();
        assert!(r.real.is_empty(), "{}: {r:?}", s.name());
        assert!(close(&r.complex, &want, 1e-12), "{}: {r:?}", s.name());
    }
}

/// Max relative error of `got` against `want` (∞ on a count mismatch).
fn max_rel(got: &[f64], want: &[f64]) -> f64 {
    if got.len() != want.len() {
        return f64::INFINITY;
    }
    got.iter().zip(want).map(|(g, w)| (g - w).abs() / w.abs().max(f64::MIN_POSITIVE)).fold(0.0, f64::max)
}

#[test]
fn closed_form_solvers_stay_accurate_across_magnitudes() {
    // Roots scaled by 10^k: k = ±100 takes the quartic through TOMS 1010's rescaling and
    // large-coefficient branches (the coefficients reach 1e±400 before scaling).
    let shapes: [&[f64]; 3] = [&[-3.1, -0.7, 0.4, 2.9], &[-2.0, 1e-3, 5.0, 7.5], &[0.5, 1.5, 2.5, 3.5]];
    for k in (-100..=100).step_by(10) {
        let s = 10f64.powi(k);
        for shape in shapes {
            let roots: Vec<f64> = shape.iter().map(|r| r * s).collect();
            let c = crate::numeric::poly::from_roots(&roots);
            if c.iter().any(|x| !x.is_finite() || (*x != 0.0 && x.abs() < 1e-300)) {
                continue;
            }
            let want = certified(&c);
            let got = QuarticOdm.solve(&c).unwrap().real;
            let e = max_rel(&got, &want);
            assert!(e <= 1e-12, "quartic-odm, roots {roots:?}: {got:?} vs {want:?} ({e:e})");
            // Cubic and quadratic parts of the same shapes.
            let c3 = crate::numeric::poly::from_roots(&roots[..3]);
            let w3 = certified(&c3);
            // Cardano is the textbook form, unscaled: it underflows below ~1e-50 (recorded in
            // `cardano_underflows_for_tiny_roots`), so it is held to this range only.
            let solvers: &[&dyn Solver] = if k >= -50 { &[&CubicBlinn, &CubicCardano] } else { &[&CubicBlinn] };
            for solver in solvers {
                let g3 = solver.solve(&c3).unwrap().real;
                let e3 = max_rel(&g3, &w3);
                assert!(e3 <= 1e-9, "{}, roots {:?}: {g3:?} vs {w3:?} ({e3:e})", solver.name(), &roots[..3]);
            }
            let c2 = crate::numeric::poly::from_roots(&roots[..2]);
            let g2 = QuadraticStable.solve(&c2).unwrap().real;
            let e2 = max_rel(&g2, &certified(&c2));
            assert!(e2 <= 4.0 * f64::EPSILON, "quadratic-stable {:?}: {e2:e}", &roots[..2]);
        }
    }
}

#[test]
fn quartic_odm_mixed_real_and_complex_at_scale() {
    // (t − 2s)(t + 3s)(t² + 2s t + 5s²) = t⁴ + 3s t³ + s² t² − 7s³ t − 30s⁴: two real
    // roots beside a complex pair, s = 10^k.
    for k in [-60, -20, 0, 20, 60] {
        let s = 10f64.powi(k);
        let c = [-30.0 * s.powi(4), -7.0 * s.powi(3), s * s, 3.0 * s, 1.0];
        let want = certified(&c);
        let r = QuarticOdm.solve(&c).unwrap();
        let e = max_rel(&r.real, &want);
        assert!(e <= 1e-13, "s = {s:e}: {r:?} vs {want:?}");
        assert!(close(&r.complex, &[(-s, 2.0 * s), (-s, -2.0 * s)], 1e-12 * s), "s = {s:e}: {r:?}");
    }
}

#[test]
fn cardano_underflows_for_tiny_roots_unless_scaled() {
    // An expected failure, recorded: if Cardano's own algorithm (unscaled, as the lecture's
    // references print it) starts meeting 1e-9 at 1e-70, say so.
    let roots = [-3.1e-70, -0.7e-70, 0.4e-70];
    let c = crate::numeric::poly::from_roots(&roots);
    let e = max_rel(&CubicCardano.solve_exact_degree(&c).real, &certified(&c));
    assert!(e > 1e-9, "cubic-cardano now handles roots of 1e-70 unscaled ({e:e})");
    // The root-scaled Blinn form does, by itself.
    let eb = max_rel(&CubicBlinn.solve_exact_degree(&c).real, &certified(&c));
    assert!(eb <= 1e-14, "{eb:e}");
    // And so does Cardano through the shared entry point, which scales the roots by an
    // exact power of two before any solver sees them (scale_for_solving).
    let es = max_rel(&CubicCardano.solve(&c).unwrap().real, &certified(&c));
    assert!(es <= 1e-13, "scaled cubic-cardano: {es:e}");
}

#[test]
fn cubics_with_one_real_root_in_both_blinn_branches_and_non_monic() {
    // (t − r)(t² + p t + q) with q > p²/4, scaled by a non-power-of-two leading coefficient,
    // so that both of Blinn's one-real-root branches (b³d ≥ ac³ and its complement) and
    // Cardano's normalisation by the leading coefficient are exercised.
    for (r, p, q) in [(5.0, 2.0, 5.0), (-0.1, -4.0, 13.0), (0.3, 0.1, 40.0), (-7.0, 1.0, 0.5)] {
        for lead in [1.0, 3.7, -0.29] {
            let c: Vec<f64> = [-r * q, q - r * p, p - r, 1.0].iter().map(|x| x * lead).collect();
            let want = certified(&c);
            assert_eq!(want.len(), 1, "{c:?}");
            for s in [&CubicBlinn as &dyn Solver, &CubicCardano] {
                let got = s.solve(&c).unwrap().real;
                let e = max_rel(&got, &want);
                assert!(e <= 1e-13, "{} on r = {r}, p = {p}, q = {q}, lead {lead}: {got:?} vs {want:?}", s.name());
            }
        }
    }
}

#[test]
fn fma_discriminant_is_nearly_exact() {
    // Kahan: b² − 4ac with an error of at most ~2 ulp of the result, even when b² ≈ 4ac.
    use super::quadratic::discriminant_fma;
    let q = |x: f64| BigRational::from_f64(x);
    for (a, b, c) in [
        (1.0, 2.0 + 2f64.powi(-30), 1.0),
        (0.1, 0.6324555320336759, 1.0),
        (3.0, 1e8, 8.333333333333333e14),
        (1.0 + f64::EPSILON, 2.0, 1.0 - f64::EPSILON),
    ] {
        let exact = q(b) * q(b) - q(4.0) * q(a) * q(c);
        let d = discriminant_fma(a, b, c);
        let diff = q(d) - exact.clone();
        let err = if diff < q(0.0) { -diff } else { diff };
        let ulp = f64::EPSILON * crate::numeric::exact::div_to_f64(exact.numer(), exact.denom()).abs().max(f64::MIN_POSITIVE);
        assert!(err <= q(2.0 * ulp), "a = {a}, b = {b}, c = {c}: D = {d:e}");
    }
}

#[test]
fn a_zero_discriminant_gives_a_real_double_root() {
    // (t − 1)² and (t + 0.5)²: D = 0 exactly.
    for (c, r) in [([1.0, -2.0, 1.0], 1.0), ([0.25, 1.0, 1.0], -0.5)] {
        for s in [&QuadraticNaive as &dyn Solver, &QuadraticStable] {
            let got = s.solve(&c).unwrap();
            assert_eq!(got.real, vec![r, r], "{}: {got:?}", s.name());
            assert!(got.complex.is_empty());
        }
    }
    // Cardano's Δ = 0 branch: (t − 1)²(t + 2) = t³ − 3t + 2 has p = −3, q = 2 and
    // Δ = q²/4 + p³/27 = 0 exactly; the double root is real, twice, and nothing is complex.
    // Blinn's Δ = 4Δ₁Δ₃ − Δ₂² is 0 exactly too (Δ₁ = Δ₃ = −1, Δ₂ = 2): the three-real-root
    // branch, not the one-real-root one.
    for c in [[2.0, -3.0, 0.0, 1.0], [-2.0, 3.0, 0.0, -1.0]] {
        for s in [&CubicCardano as &dyn Solver, &CubicBlinn] {
            let got = s.solve_exact_degree(&c);
            assert_eq!(got.real, vec![-2.0, 1.0, 1.0], "{}: {got:?}", s.name());
            assert!(got.complex.is_empty(), "{got:?}");
        }
    }
    // The degree message names what each solver supports.
    let e = QuadraticNaive.solve(&[1.0, 1.0, 1.0, 1.0]).unwrap_err().to_string();
    assert!(e.contains("supports degree 2"), "{e}");
}

#[test]
fn blinn_picks_the_end_that_avoids_cancellation() {
    // One real root r beside a complex pair u ± iv far larger or far smaller: the A-end
    // depression is accurate for a root large against the pair, the D-end one for a small
    // root; the wrong end cancels. (t − r)(t² − 2ut + u² + v²), coefficients rounded once.
    for (r, u, v) in [(1e-6, 3.0, 1e3), (-2e-7, -1.0, 5e2), (1e6, 0.5, 1e-2), (-3e5, -2.0, 1e-3), (0.7, 1e4, 1e4), (1.3, -1e-4, 1e-4)] {
        let (p, q) = (-2.0 * u, u * u + v * v);
        let c = [-r * q, q - r * p, p - r, 1.0];
        let want = certified(&c);
        let got = CubicBlinn.solve_exact_degree(&c);
        let e = max_rel(&got.real, &want);
        assert!(e <= 1e-13, "r = {r}, u ± iv = {u} ± {v}i: {:?} vs {want:?} ({e:e})", got.real);
    }
}

#[test]
fn blinn_three_real_roots_of_every_sign_pattern() {
    // Blinn picks the large root from the A end (x₁ or x₃, by x₁ + x₃ > 2B) and the small one
    // from the D end (by x₁ + x₃ < 2C), then the middle one from the remaining factor. A wrong
    // pick returns a root twice and loses another; it shows only for some sign patterns of the
    // roots (all negative, mixed, all positive), so each pattern is sampled, with the roots
    // at least 0.1 apart (condition ≲ 10²).
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut n = 0;
    while n < 3000 {
        let mut r: Vec<f64> = (0..3).map(|_| rng.gen_range(-3.0..3.0)).collect();
        r.sort_by(f64::total_cmp);
        if r[1] - r[0] < 0.1 || r[2] - r[1] < 0.1 {
            continue;
        }
        n += 1;
        let c = crate::numeric::poly::from_roots(&r);
        let want = certified(&c);
        let got = CubicBlinn.solve_exact_degree(&c);
        let e = max_rel(&got.real, &want);
        assert!(e <= 1e-11, "roots {r:?}: {:?} vs {want:?} ({e:e})", got.real);
    }
}

#[test]
fn blinn_one_real_root_with_random_coefficients() {
    // One real root beside a complex pair, from coefficients of random sign and magnitude
    // (10^±3): both depressions (A and D end) with C̄ ≤ 0 and C̄ > 0 occur, so each of
    // blinn_one_real's two forms must be right.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let mut n = 0;
    while n < 4000 {
        let mut c = [0.0; 4];
        for x in c.iter_mut() {
            *x = if rng.gen_bool(0.5) { 1.0 } else { -1.0 } * 10f64.powf(rng.gen_range(-3.0..3.0));
        }
        let want = certified(&c);
        if want.len() != 1 {
            continue;
        }
        n += 1;
        let got = CubicBlinn.solve_exact_degree(&c);
        let e = max_rel(&got.real, &want);
        assert!(e <= 1e-10, "{c:?}: {:?} vs {want:?} ({e:e})", got.real);
    }
}

#[test]
fn toms_1010_rescales_when_its_resolvent_overflows() {
    // Roots near 1e60–1e76 without the entry point's power-of-two scaling: φ₀'s resolvent
    // cubic overflows, and TOMS 1010's own rescaling (by MAX^(1/4)/1.618) and its
    // large-coefficient dominant root take over. The roots must still be accurate.
    for r in [1e60, 1e66, 1e70, 1e76] {
        for roots in [[1.0, 2.0, -3.0, -0.5], [1.0, 1.5, 2.5, 4.0], [-1.0, -2.0, 0.25, 3.0]] {
            let x: Vec<f64> = roots.iter().map(|v| v * r).collect();
            let c = crate::numeric::poly::from_roots(&x);
            let want = certified(&c);
            let got = super::quartic::odm(&c);
            let e = max_rel(&got.real, &want);
            assert!(e <= 1e-12, "roots {x:?}: {:?} vs {want:?} ({e:e})", got.real);
        }
    }
}

#[test]
fn blinn_large_root_pick_with_the_roots_far_from_zero() {
    // Three real roots c + {−1, 0.3, 1.2} with the centre c far from 0: B = −c·A is large,
    // and the A-end pick x₁ + x₃ > 2B is decided by B's size as well as its sign.
    for c in [-100.0, -20.0, -5.0, 5.0, 20.0, 100.0] {
        let r = [c - 1.0, c + 0.3, c + 1.2];
        let k = crate::numeric::poly::from_roots(&r);
        let want = certified(&k);
        let got = CubicBlinn.solve_exact_degree(&k);
        let e = max_rel(&got.real, &want);
        // A wrong pick returns one root twice (an error of order 1); the roots' own
        // condition grows as c², so at c = 100 Blinn's honest error is ~7e-11.
        assert!(e <= 1e-8, "roots {r:?}: {:?} vs {want:?} ({e:e})", got.real);
    }
}

#[test]
fn blinn_one_real_root_uses_the_form_without_cancellation() {
    // A small real root beside a large complex pair, at either end of the cubic (t and its
    // reverse 1/t): with C̄ > 0 the sum p + q cancels to the size of the root, so Blinn
    // uses −D̄/(p² + q² + C̄); with C̄ ≤ 0 the sum is safe.
    for (r, v) in [(3e-5, 1e2), (-2e-4, 3e2), (1e-3, 1e3)] {
        // (t − r)(t² + v²) and its reverse (r t − 1)(v² t² + 1)·(−1).
        for k in [[-r * v * v, v * v, -r, 1.0], [1.0, -r, v * v, -r * v * v]] {
            let want = certified(&k);
            let got = CubicBlinn.solve_exact_degree(&k);
            let e = max_rel(&got.real, &want);
            assert!(e <= 4.0 * f64::EPSILON, "{k:?}: {:?} vs {want:?} ({e:e})", got.real);
        }
    }
}

#[test]
fn blinn_one_real_step_avoids_cancellation_when_c_bar_is_positive() {
    // The step itself on x³ + 3C̄x + D̄ (Ã = 1, Δ = −(D̄² + 4C̄³)): with C̄ = 10⁴, D̄ = 1 the
    // root is ≈ −1/(3·10⁴) while p ≈ −q ≈ 100, so p + q would lose ~10 digits; Blinn's
    // −D̄/(p² + q² + C̄) keeps them. With C̄ ≤ 0 (x³ − 3x + 10) the sum p + q is safe.
    // (5, 0): D̄ = 0 makes t₁ = t₀, the branch q = −p; with C̄ > 0 the result −D̄/(…) = 0
    // does not depend on q (and D̄ = 0 with C̄ ≤ 0 has Δ ≥ 0: three real roots, not this
    // step), so the sign of that q is unobservable: the surviving mutant there is equivalent.
    for (cbar, dbar) in [(1e4, 1.0), (1e6, -3.0), (-1.0, 10.0), (-4.0, -40.0), (5.0, 0.0)] {
        let disc = -(dbar * dbar + 4.0 * cbar * cbar * cbar);
        let x = super::cubic::blinn_one_real(1.0, cbar, dbar, disc);
        if dbar == 0.0 {
            assert_eq!(x, 0.0, "the root of x³ + 3C̄x is 0");
            continue;
        }
        let want = certified(&[dbar, 3.0 * cbar, 0.0, 1.0]);
        let e = max_rel(&[x], &want);
        assert!(e <= 4.0 * f64::EPSILON, "C̄ = {cbar}, D̄ = {dbar}: {x} vs {want:?} ({e:e})");
    }
}

#[test]
fn ferrari_on_non_monic_and_biquadratic_quartics() {
    // Ferrari divides by the leading coefficient first (a non-monic quartic shows it), and a
    // biquadratic (q = 0) takes ±√z of each root z of the quadratic in t².
    for (lead, roots) in [(2.0, [-3.0, -0.5, 1.0, 2.0]), (-0.25, [-2.0, -1.0, 0.5, 4.0]), (8.0, [-1.5, 0.25, 0.75, 3.0])] {
        // The leads are powers of two: the scaling is exact.
        let c: Vec<f64> = crate::numeric::poly::from_roots(&roots).iter().map(|k| k * lead).collect();
        let got = QuarticFerrari.solve_exact_degree(&c);
        let e = max_rel(&got.real, &certified(&c));
        assert!(e <= 1e-9, "{lead}·Π(t − {roots:?}): {:?} ({e:e})", got.real);
    }
    // (t² − 1)(t² − 4) and (t² − 2)(t² + 3).
    let got = QuarticFerrari.solve_exact_degree(&[4.0, 0.0, -5.0, 0.0, 1.0]);
    assert!(max_rel(&got.real, &[-2.0, -1.0, 1.0, 2.0]) <= 1e-15, "{got:?}");
    let got = QuarticFerrari.solve_exact_degree(&[-6.0, 0.0, 1.0, 0.0, 1.0]);
    let s2 = 2f64.sqrt();
    assert!(max_rel(&got.real, &[-s2, s2]) <= 1e-15 && got.complex.len() == 2, "{got:?}");
}

#[test]
fn interval_reports_multiple_roots_with_their_multiplicity() {
    // (t − 1)³(t + 0.5), (t − 0.5)⁴(t − 2), (t − 1.25)²(t + 0.75)³: exact dyadic coefficients.
    // p′ has the root j times, so p's zero there counts j + 1 (it used to count 2 always).
    for roots in [&[1.0, 1.0, 1.0, -0.5][..], &[0.5, 0.5, 0.5, 0.5, 2.0], &[1.25, 1.25, -0.75, -0.75, -0.75]] {
        let c = crate::numeric::poly::from_roots(roots);
        let mut want = roots.to_vec();
        want.sort_by(f64::total_cmp);
        assert_eq!(super::Interval { fast: false }.solve(&c).unwrap().real, want);
        // The fast variant stops at a relative step of 2⁻³⁰: the count is the point here.
        let got = super::Interval { fast: true }.solve(&c).unwrap().real;
        assert!(got.len() == want.len() && max_rel(&got, &want) <= 1e-9, "{got:?}");
    }
}
