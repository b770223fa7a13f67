//! Issue #32: `quartic-fast`'s a-posteriori test is judged by the harness's own floor. On every
//! family of quartics, a quartic the test passes is at the floor (it never lets a wrong answer
//! through), the fast path's wrong answers exist (the test has work to do) and each of them
//! went to the robust path, which is at the floor too.

use surfbench::checks::roots::at_floor;
use surfbench::inputs::families::generate;
use surfbench::solver::{quartic_fallbacks_on_this_thread, quartic_real_roots_unproved, QuarticFast, Roots, Solver};
use surfbench::spec::names::SolverFamily;

/// `quartic-fast` without its test: the fast path's answers as they are (behind the same
/// checks and exact scaling of `Solver::solve`).
struct Unproved;

impl Solver for Unproved {
    fn name(&self) -> &'static str {
        "unproved"
    }
    fn degrees(&self) -> surfbench::solver::Degrees {
        surfbench::solver::Degrees::Exactly(4)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        Roots::from_real(quartic_real_roots_unproved(k.try_into().unwrap()).as_slice().to_vec())
    }
}

/// Per family: (quartics, passed the test, fast path off the floor, of those sent on).
fn tally(family: SolverFamily, n: usize) -> (usize, usize, usize, usize) {
    let (mut total, mut passed, mut raw_off, mut caught) = (0, 0, 0, 0);
    for p in generate(family, n, 5).iter().filter(|p| p.coeffs.len() == 5) {
        total += 1;
        let before = quartic_fallbacks_on_this_thread();
        let got = QuarticFast.solve(&p.coeffs).unwrap();
        let sent = quartic_fallbacks_on_this_thread() > before;
        assert!(at_floor(&got, &p.coeffs, &p.reference), "{family:?}: quartic-fast off the floor on {:?}: {got:?}", p.coeffs);
        let raw = Unproved.solve(&p.coeffs).unwrap_or_default();
        let raw_at = at_floor(&raw, &p.coeffs, &p.reference);
        if !sent {
            passed += 1;
            // What passed is the fast path's own answer, bit for bit.
            assert_eq!(got, raw, "{family:?}: {:?}", p.coeffs);
        }
        if !raw_at {
            raw_off += 1;
            caught += usize::from(sent);
        }
    }
    (total, passed, raw_off, caught)
}

#[test]
fn the_test_proves_the_harness_floor() {
    // The solver layer cannot read the tolerance table, which sits above it: the two agree.
    assert_eq!(surfbench::solver::QUARTIC_FAST_PROVED_FLOORS, surfbench::tolerance::SOLVER_FLOOR.value);
}

#[test]
fn what_the_test_passes_is_at_the_floor_and_what_it_catches_is_every_fast_miss() {
    let mut rows = vec![];
    for f in SolverFamily::ALL.iter().copied() {
        let (total, passed, raw_off, caught) = tally(f, 300);
        if total > 0 {
            // Every fast-path answer off the floor was sent to the robust path.
            assert_eq!(caught, raw_off, "{}: the test let {} of {raw_off} wrong fast answers through", f.name(), raw_off - caught);
            rows.push((f.name(), total, passed, raw_off));
        }
    }
    eprintln!("family, quartics, passed the test, fast path off the floor (all sent on): {rows:?}");
    // The test has work to do: the fast path is off the floor on the hard families...
    let off = |name: &str| rows.iter().find(|r| r.0 == name).map(|r| r.3).unwrap_or(0);
    assert!(off("clustered") > 0 && off("wide-quartic") > 0 && off("close-pair") > 0, "{rows:?}");
    // ...and passes the common case: almost every ray at a torus, every sample-b quartic.
    let pass = |name: &str| rows.iter().find(|r| r.0 == name).map(|r| (r.2, r.1)).unwrap();
    assert!(pass("torus-rays").0 * 100 >= 99 * pass("torus-rays").1, "{rows:?}");
    assert!(pass("sample-b").0 * 100 >= 99 * pass("sample-b").1, "{rows:?}");
}

/// A planted bug: `quartic-fast` without its test (the fast path's answers returned as they
/// are) is flagged off the floor by the solver table on the hard families, where the careful
/// one is not.
#[test]
fn the_fast_path_without_its_test_is_flagged() {
    let t = |ns| surfbench::checks::solvers::Times { median: ns, p99: ns };
    for f in [SolverFamily::Clustered, SolverFamily::ClosePair, SolverFamily::WideQuartic] {
        let problems = generate(f, 200, 3);
        let bad = surfbench::checks::solvers::evaluate(f, &Unproved, &problems, t(1.0)).unwrap();
        let good = surfbench::checks::solvers::evaluate(f, &QuarticFast, &problems, t(1.0)).unwrap();
        assert!(bad.off_floor > 0, "{f:?}: the planted bug is not flagged: {bad:?}");
        assert_eq!(good.off_floor, 0, "{f:?}: {good:?}");
        assert!(good.fallbacks.unwrap() > 0 && bad.fallbacks.is_none(), "{good:?} {bad:?}");
    }
}

/// Two inputs `surfbench hunt` found on wide-quartic, where the judge, not the solvers, was
/// wrong: the floor of a root of 1e-89 beside coefficients of 2^-878 underflowed to 0 (16 ulps
/// of tolerance for a root whose floor is 9e-14), and at roots of 1e91 the backward-error test
/// of a real root left over overflowed (inf ≤ inf). Both are now evaluated on the exactly
/// scaled polynomial; both solvers are at the floor on both.
#[test]
fn the_floor_neither_underflows_nor_overflows_at_extreme_roots() {
    use surfbench::checks::roots::{floor_score, floors};
    let tiny = [0.0, -1.203125 * 2f64.powi(-878), 1.347198486328125 * 2f64.powi(-584), -1.00518798828125 * 2f64.powi(-291), 1.0];
    let reference = surfbench::inputs::families::certified_roots(&tiny).unwrap();
    let f = floors(&tiny, &reference);
    assert!(f[1] > 1e-14 && f[1] < 1e-12, "{f:?}");
    let huge = [
        -2f64.powi(-240),
        -2f64.powi(235),
        f64::from_bits(0x65b8_1966_5263_be6a),
        f64::from_bits(0x52e3_a2e9_e5b9_d709),
        f64::from_bits(0x3fef_ffff_fc00_0000),
    ];
    let huge_ref = surfbench::inputs::families::certified_roots(&huge).unwrap();
    for (k, r) in [(&tiny[..], &reference), (&huge[..], &huge_ref)] {
        for s in [&QuarticFast as &dyn Solver, &surfbench::solver::Aberth] {
            let got = s.solve(k).unwrap();
            let score = floor_score(&got, k, r);
            assert!(score.ratio <= 1.0, "{}: {k:?}: {got:?} against {r:?}: {score:?}", s.name());
        }
    }
}
