//! No solver hangs on any input: every registered solver on every polynomial family (the
//! hard ones of the literature included) and on the inputs that once hung (x⁸ + x⁴ + 1 for
//! companion-eigen), each under a deadline, in a thread that is abandoned when it expires.
//! A solver may fail (an error, or roots off the floor); it may not run unbounded.

use std::sync::mpsc;
use std::time::Duration;
use surfbench::inputs::families::generate;
use surfbench::spec::names::SolverFamily;

/// Per (solver, family) of 20 polynomials: far above the slowest measured (companion-eigen
/// on Wilkinson-20, ~10 ms per polynomial in a debug build), far below "hangs".
const DEADLINE: Duration = Duration::from_secs(60);

#[test]
fn every_solver_finishes_on_every_family_and_the_inputs_that_hung() {
    let mut polys: Vec<(String, Vec<Vec<f64>>)> =
        SolverFamily::ALL.iter().map(|f| (f.name().to_string(), generate(*f, 20, 5).into_iter().map(|p| p.coeffs).collect())).collect();
    polys.push((
        "once-hung".into(),
        vec![
            vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            vec![1e-300, 0.0, 0.0, 0.0, 1e300],
        ],
    ));
    for s in surfbench::solver::registry() {
        for (fam, ps) in &polys {
            let ps = ps.clone();
            let (tx, rx) = mpsc::channel();
            let solver = *s;
            std::thread::spawn(move || {
                for c in &ps {
                    let _ = solver.solve(c);
                }
                let _ = tx.send(());
            });
            assert!(rx.recv_timeout(DEADLINE).is_ok(), "{} did not finish {fam} within {DEADLINE:?}", s.name());
        }
    }
}

#[test]
fn hard_families_are_certified_and_of_their_degree() {
    for (f, degrees) in [
        (SolverFamily::Wilkinson10, 10..=10),
        (SolverFamily::Wilkinson20, 20..=20),
        (SolverFamily::Mignotte, 5..=10),
        (SolverFamily::WideRange, 3..=4),
        (SolverFamily::Repeated, 3..=7),
        (SolverFamily::Kahan, 2..=2),
    ] {
        let ps = generate(f, 30, 1);
        assert_eq!(ps.len(), 30, "{f:?}");
        for p in &ps {
            assert!(degrees.contains(&(p.coeffs.len() - 1)), "{f:?}: degree {}", p.coeffs.len() - 1);
        }
    }
    // Wilkinson-10's coefficients are exact: its certified roots are 1..10 times 2^j.
    for p in generate(SolverFamily::Wilkinson10, 10, 2) {
        let nominal = p.nominal.as_ref().unwrap();
        assert_eq!(&p.reference, nominal);
    }
    // Repeated roots come back with their multiplicity.
    for p in generate(SolverFamily::Repeated, 10, 3) {
        assert_eq!(&p.reference, p.nominal.as_ref().unwrap());
    }
    // Mignotte: two real roots near 1/a (within 5%: their gap is ~a^−(n+2)/2 ≤ 3^−3.5), the pair being the hard part.
    for p in generate(SolverFamily::Mignotte, 10, 4) {
        let a = p.coeffs[1] / 4.0;
        let near = p.reference.iter().filter(|t| ((**t * a) - 1.0).abs() < 0.05).count();
        assert_eq!(near, 2, "{:?}: {:?}", p.coeffs, p.reference);
    }
}

#[test]
fn aberth_is_at_the_floor_on_every_hard_family() {
    // Wilkinson-20's pseudo-zero components around 192 and 208 (×2^j) merge: Aberth once
    // froze three approximations in one of them and lost the root at 160 (40 of 200 off the
    // floor); Mignotte's pair near 1/a is 1e-5 apart. Wide-range: after root scaling p′ at a
    // root 1e-93 is ~1e-157, whose square the textbook complex division underflowed (46 of
    // 200 off; Smith's division), and top-normalised coefficients went subnormal (9 more;
    // centred exponents). Repeated: zero roots sat about 1e-154 (deflated exactly).
    use surfbench::checks::roots::at_floor;
    let aberth = surfbench::solver::by_name("aberth").unwrap();
    for f in [
        SolverFamily::Wilkinson10,
        SolverFamily::Wilkinson20,
        SolverFamily::Mignotte,
        SolverFamily::WideRange,
        SolverFamily::Repeated,
        SolverFamily::Clustered,
    ] {
        let n = if f == SolverFamily::Wilkinson20 { 40 } else { 300 };
        for p in generate(f, n, 7) {
            let r = aberth.solve(&p.coeffs).unwrap();
            assert!(at_floor(&r, &p.coeffs, &p.reference), "{f:?} {:?}: {r:?} vs {:?}", p.coeffs, p.reference);
        }
    }
}

#[test]
fn the_fast_quartics_early_out_holds_only_without_real_roots() {
    // quartic-fast returns no root, without solving, when its discriminant test says all
    // four are complex. On every quartic of every family with a certified real root it must
    // not say so, and it must say so on nearly all of the torus rays and random quartics
    // without one (else it buys nothing). Clustered roots (Δ near 0) are in doubt: Ferrari
    // decides them.
    for fam in SolverFamily::ALL {
        // Quartic families only (one problem tells; certifying the others costs seconds).
        if generate(fam, 1, 5).first().is_none_or(|p| p.coeffs.len() != 5) {
            continue;
        }
        let (mut none, mut fired) = (0, 0);
        for seed in [5, 6] {
            for p in generate(fam, 400, seed) {
                let Ok(k) = <&[f64; 5]>::try_from(p.coeffs.as_slice()) else { continue };
                let out = surfbench::solver::quartic_certainly_complex(k);
                assert!(!out || p.reference.is_empty(), "{}: {k:?} has the real roots {:?}", fam.name(), p.reference);
                none += usize::from(p.reference.is_empty());
                fired += usize::from(out);
            }
        }
        if matches!(fam, SolverFamily::TorusRays | SolverFamily::RandomCoeffs) {
            assert!(none > 100 && fired * 100 >= none * 99, "{}: fired on {fired} of {none} without a real root", fam.name());
        }
    }
}
