//! The root-solver comparison: every registered solver on the same seeded families, the
//! same error metric against the certified reference, and the time per solve.

use crate::checks::roots::compare;
use crate::inputs::families::{generate, Problem};
use crate::numeric::stats::summarize;
pub use crate::rows::solver::{SolverRow, SolverTiming, COLUMNS};
use crate::solver::Solver;
use crate::spec::names::SolverFamily;
use std::hint::black_box;
use std::time::Instant;

/// Rounds of [`time_solvers`]: in each, every solver solves every problem once.
const ROUNDS: usize = 6;

/// Untimed solves before each timed pass of [`time_solvers`].
const WARM_UP: usize = 64;

/// Times per solve of one solver on its polynomials ([`time_solvers`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Times {
    /// The median of the chunk means, ns.
    pub median: f64,
    /// The 99th percentile over the polynomials, each timed alone ([`ALONE`] solves in a
    /// row), ns; NaN for a batch peer.
    pub p99: f64,
}

/// Solves of one polynomial in a row when it is timed alone (for [`Times::p99`]): enough
/// that the two clock reads (~25 ns) are a few ns a solve.
const ALONE: usize = 8;

/// Median time per solve in ns of each solver on the same problems, from chunks of 32
/// (median of the chunk means), and the tail over the problems. The solvers take turns, a
/// whole pass over the problems each, in an order that rotates from round to round, so a
/// drift of the machine's speed (frequency, the other core's load) reaches them alike and
/// their ratios are measured in the same run. Each pass starts with [`WARM_UP`] untimed
/// solves, so it is timed warm as a solver timed alone is (the effect of the turns on the
/// times, 0–30 %, could not be told from this machine's noise). Every solver reads the same
/// copy of the coefficients, side by side in one buffer, and solves those of the degrees it
/// takes (a family may mix degrees). A solver in another process (a batch peer) is timed by
/// one batch call over every problem. After the rounds, each problem is timed alone for each
/// solver ([`ALONE`] solves in a row): the 99th percentile of those is the tail that a rare
/// slow path (a fallback) adds, which the chunk means smooth away.
pub fn time_solvers(solvers: &[&dyn Solver], problems: &[Problem]) -> Vec<Times> {
    let mut ns = vec![Times { median: f64::NAN, p99: f64::NAN }; solvers.len()];
    let mut timed = vec![];
    for (i, s) in solvers.iter().enumerate() {
        if s.timing_note().is_some() {
            let polys: Vec<&[f64]> = problems.iter().map(|p| p.coeffs.as_slice()).collect();
            let t0 = Instant::now();
            let _ = black_box(s.solve_batch(&polys));
            ns[i].median = t0.elapsed().as_nanos() as f64 / problems.len().max(1) as f64;
        } else {
            timed.push(i);
        }
    }
    // The coefficients side by side in one buffer, as a renderer would hold them: where the
    // problems' own vectors lie on the heap (after the certification's big integers) is not
    // the solvers' cost.
    let flat: Vec<f64> = problems.iter().flat_map(|p| p.coeffs.iter().copied()).collect();
    let mut polys: Vec<&[f64]> = Vec::with_capacity(problems.len());
    let mut rest = flat.as_slice();
    for p in problems {
        let (c, tail) = rest.split_at(p.coeffs.len());
        polys.push(c);
        rest = tail;
    }
    // Each solver's polynomials: the one shared list where it takes every degree (the
    // common case), its own filtered copy only in a family that mixes degrees.
    let own: Vec<Option<Vec<&[f64]>>> = solvers
        .iter()
        .map(|s| {
            let takes_all = polys.iter().all(|c| s.supports(c.len() - 1));
            (!takes_all).then(|| polys.iter().copied().filter(|c| s.supports(c.len() - 1)).collect())
        })
        .collect();
    let mine: Vec<&[&[f64]]> = own.iter().map(|o| o.as_deref().unwrap_or(&polys)).collect();
    let mut per: Vec<Vec<f64>> = vec![vec![]; solvers.len()];
    for round in 0..ROUNDS {
        for j in 0..timed.len() {
            let i = timed[(j + round) % timed.len()];
            // Warm again: the solver before it may have left its own code, branch history
            // and heap state behind. A plugin's floating-point environment is checked once a
            // pass (the answers are not kept; `evaluate` judges each call).
            crate::plugin::fpenv::checked_once(|| {
                for c in mine[i].iter().take(WARM_UP) {
                    let _ = black_box(solvers[i].solve(black_box(c)));
                }
                for chunk in mine[i].chunks(32) {
                    let t0 = Instant::now();
                    for c in chunk {
                        let _ = black_box(solvers[i].solve(black_box(c)));
                    }
                    per[i].push(t0.elapsed().as_nanos() as f64 / chunk.len() as f64);
                }
            });
        }
    }
    for &i in &timed {
        let alone: Vec<f64> = crate::plugin::fpenv::checked_once(|| {
            mine[i]
                .iter()
                .map(|c| {
                    let t0 = Instant::now();
                    for _ in 0..ALONE {
                        let _ = black_box(solvers[i].solve(black_box(c)));
                    }
                    t0.elapsed().as_nanos() as f64 / ALONE as f64
                })
                .collect()
        });
        ns[i] = Times { median: summarize(&per[i]).median, p99: summarize(&alone).p99 };
    }
    ns
}

/// Evaluate one solver on one family; `ns_median` is its time ([`time_solvers`]).
pub fn evaluate(family: SolverFamily, s: &dyn Solver, problems: &[Problem], times: Times) -> Option<SolverRow> {
    // The polynomials of the degrees it takes (a family may mix degrees: wide-range's cubics
    // are not a quartic solver's misses).
    let problems: Vec<&Problem> = problems.iter().filter(|p| s.supports(p.coeffs.len() - 1)).collect();
    if problems.is_empty() {
        return None;
    }
    let mut errs = vec![];
    let mut nominal = vec![];
    let (mut wrong, mut missed, mut spurious) = (0, 0, 0);
    let polys: Vec<&[f64]> = problems.iter().map(|p| p.coeffs.as_slice()).collect();
    crate::plugin::take_violations();
    let before = s.fallbacks_so_far();
    let solved = s.solve_batch(&polys);
    let fallbacks = s.fallbacks_so_far().zip(before).map(|(a, b)| (a - b) as usize);
    let mut contract = crate::plugin::take_violations().len();
    let mut failure = String::new();
    for r in &solved {
        if let Err(crate::solver::SolveError::Failed { why, .. }) = r {
            contract += 1;
            if failure.is_empty() {
                failure = why.clone();
            }
        }
    }
    let mut off_floor = 0;
    let (mut complex_missed, mut complex_spurious) = (0, 0);
    for (p, r) in problems.iter().zip(solved) {
        let roots = r.unwrap_or_default();
        let floor = crate::checks::roots::at_floor(&roots, &p.coeffs, &p.reference);
        off_floor += usize::from(!floor);
        if s.all_roots() {
            // The degree of this polynomial: a family may mix degrees (Mignotte's, wide-range).
            let (m, sp) = complex_counts(&roots, p.coeffs.len() - 1, p.reference.len());
            complex_missed += m;
            complex_spurious += if floor { 0 } else { sp };
        }
        let found = roots.real;
        let e = compare(&found, &p.reference, 0.0);
        errs.push(e.max_rel);
        wrong += (!e.count_ok) as usize;
        missed += e.missed;
        spurious += e.spurious;
        if let Some(nom) = &p.nominal {
            nominal.push(compare(&found, nom, 0.0).max_rel);
        }
    }
    let sm = summarize(&errs);
    Some(SolverRow {
        case: String::new(),
        family: family.name().into(),
        solver: s.name().into(),
        n: problems.len(),
        ns_median: times.median,
        ns_p99: times.p99,
        err_median: sm.median,
        err_p99: sm.p99,
        err_max: sm.max,
        wrong_count: wrong,
        missed,
        spurious,
        off_floor,
        fallbacks,
        complex_missed,
        complex_spurious,
        contract,
        nominal_err_max: if nominal.is_empty() { f64::NAN } else { summarize(&nominal).max },
        pareto: false,
        timing: SolverTiming::of_note(s.timing_note()),
        abi_ns: f64::NAN,
        failure,
    })
}

/// The complex roots a solver that returns every root missed and invented on a polynomial of
/// degree n with `real` certified real roots: each member without its conjugate within
/// [`crate::checks::roots::MATCH`] is a missing member, and so is every root short of n;
/// complex roots beyond the n − real the polynomial has are spurious.
pub fn complex_counts(found: &crate::solver::Roots, n: usize, real: usize) -> (usize, usize) {
    let z = &found.complex;
    let mut used = vec![false; z.len()];
    let mut unpaired = 0;
    for i in 0..z.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let near =
            |j: &usize| !used[*j] && (z[*j].0 - z[i].0).hypot(z[*j].1 + z[i].1) <= crate::checks::roots::MATCH * z[i].0.hypot(z[i].1);
        match (0..z.len()).find(near) {
            Some(j) => used[j] = true,
            None => unpaired += 1,
        }
    }
    let total = found.real.len() + z.len();
    let missed = unpaired + n.saturating_sub(total + unpaired);
    let spurious = (z.len() - unpaired).saturating_sub(n.saturating_sub(real));
    (missed, spurious)
}

/// Mark the Pareto front (minimal median time and minimal max error, a wrong, missed or
/// spurious root counting as ∞) within each family.
pub fn mark_pareto(rows: &mut [SolverRow]) {
    let fams: Vec<String> = rows.iter().map(|r| r.family.clone()).collect();
    for i in 0..rows.len() {
        let dominated = (0..rows.len()).any(|j| {
            j != i
                && fams[j] == fams[i]
                && rows[j].timing.is_here()
                && rows[j].ns_median <= rows[i].ns_median
                && rows[j].front_error() <= rows[i].front_error()
                && (rows[j].ns_median < rows[i].ns_median || rows[j].front_error() < rows[i].front_error())
        });
        // A time that includes a process start-up is not comparable: never on the front.
        rows[i].pareto = !dominated && rows[i].front_error().is_finite() && rows[i].timing.is_here();
    }
}

/// The check rows of the plugin solvers of a solver table: per family, the calls that broke
/// the contract and the complex roots missed or invented (each passes at 0), so that a
/// plugin's broken answers fail the run, not only its row of `solvers.csv`.
pub fn plugin_rows(ctx: &mut crate::checks::CheckCtx, rows: &[SolverRow]) {
    use crate::rows::{Input, Label, MethodId, Metric, Oracle, Value};
    for r in rows.iter().filter(|r| r.solver.starts_with("plugin:")) {
        // Labelled 3.1, as the cluster sweeps of a [solvers] item are: declarable in `expect_fail`.
        let row = |metric, error: usize, value: String| crate::checks::ctx::Measured {
            label: Label::Formula(crate::geom::formula::Formula::IntersectImplicit),
            method: MethodId::named(r.solver.clone()),
            oracle: Oracle::Certified,
            sample: 0,
            metric,
            error: error as f64,
            tolerance: 0.0,
            value: Value::Text(value),
            reference: Value::Text(format!("family {}, {} polynomials", r.family, r.n)),
            sweep: None,
            input: Input::None,
        };
        let said = if r.failure.is_empty() { String::new() } else { format!(": {}", r.failure) };
        ctx.push(row(Metric::Contract, r.contract, format!("{} calls broke the plugin contract{said}", r.contract)));
        let m = r.complex_missed + r.complex_spurious;
        ctx.push(row(Metric::Misclassified, m, format!("complex roots: missed {} spurious {}", r.complex_missed, r.complex_spurious)));
    }
}

/// The whole table: every family × every applicable solver, and what the certified
/// reference did for each family's polynomials.
/// `solvers` is the case's list ([`crate::solver::for_case`]).
pub fn table(
    families: &[SolverFamily],
    n: usize,
    seed: u64,
    solvers: &[&'static dyn Solver],
) -> (Vec<SolverRow>, Vec<(SolverFamily, crate::solver::reference::Tally)>) {
    let mut rows = vec![];
    let mut used = vec![];
    for &f in families {
        let (problems, tally) = crate::solver::reference::traced(|| generate(f, n, seed));
        used.push((f, tally));
        let takes = |s: &dyn Solver| problems.iter().any(|p| s.supports(p.coeffs.len() - 1));
        let mut used: Vec<&dyn Solver> = solvers.iter().map(|s| *s as &dyn Solver).filter(|s| takes(*s)).collect();
        // With a plugin, the ABI path's own cost in the same loop: surfbench's empty solver
        // behind it, less the same answer from a direct call.
        let plugins = used.iter().any(|s| s.name().starts_with("plugin:"));
        let extra = if plugins { 2 } else { 0 };
        if plugins {
            used.extend(crate::plugin::empty_solvers());
        }
        let times = time_solvers(&used, &problems);
        let n = used.len();
        let abi_ns = if plugins { times[n - 2].median - times[n - 1].median } else { f64::NAN };
        let first = rows.len();
        rows.extend(used.iter().zip(times).take(n - extra).filter_map(|(s, ns)| evaluate(f, *s, &problems, ns)));
        // A batch peer is timed by its process, not by calls: no share of the ABI path.
        for r in rows[first..].iter_mut().filter(|r| r.solver.starts_with("plugin:") && r.timing.is_here()) {
            r.abi_ns = abi_ns;
        }
    }
    mark_pareto(&mut rows);
    (rows, used)
}

#[cfg(test)]
mod tests {
    //! Accuracy targets of the solvers measured on the families (above the solver layer).
    use crate::inputs::families::generate;
    use crate::solver::*;
    use crate::spec::names::SolverFamily;

    fn max_rel(got: &[f64], want: &[f64]) -> f64 {
        if got.len() != want.len() {
            return f64::INFINITY;
        }
        got.iter().zip(want).map(|(g, w)| (g - w).abs() / w.abs().max(f64::MIN_POSITIVE)).fold(0.0, f64::max)
    }

    /// A solver that counts its solves, in this process or as a batch peer.
    struct Counting(std::sync::atomic::AtomicUsize, bool);

    impl Solver for Counting {
        fn name(&self) -> &'static str {
            "counting"
        }
        fn degrees(&self) -> Degrees {
            Degrees::Exactly(4)
        }
        fn solve_exact_degree(&self, c: &[f64]) -> Roots {
            self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            QuarticFast.solve_exact_degree(c)
        }
        fn timing_note(&self) -> Option<&'static str> {
            self.1.then_some("a batch peer")
        }
    }

    #[test]
    fn complex_roots_are_judged_in_pairs() {
        use super::complex_counts;
        // x⁴ + 2x² + 1 = (x² + 1)²: no real root, ±i twice.
        let all = Roots { real: vec![], complex: vec![(0.0, 1.0), (0.0, -1.0), (0.0, 1.0), (0.0, -1.0)] };
        assert_eq!(complex_counts(&all, 4, 0), (0, 0));
        // One member of each pair only.
        let half = Roots { real: vec![], complex: vec![(0.0, 1.0), (0.0, 1.0)] };
        assert_eq!(complex_counts(&half, 4, 0), (2, 0));
        // A whole pair dropped.
        let short = Roots { real: vec![], complex: vec![(0.0, 1.0), (0.0, -1.0)] };
        assert_eq!(complex_counts(&short, 4, 0), (2, 0));
        // A pair where the polynomial has only real roots.
        let extra = Roots { real: vec![1.0, 2.0], complex: vec![(1.5, 1.0), (1.5, -1.0)] };
        assert_eq!(complex_counts(&extra, 4, 4), (0, 2));
    }

    #[test]
    fn every_solver_is_timed_on_every_problem_in_every_round() {
        // The turns rotate, but each solver in this process solves its warm-up and every
        // problem once per round; a batch peer solves them once, in one batch.
        let problems = generate(SolverFamily::SampleB, 100, 3);
        let s: Vec<Counting> = [false, false, true, false].iter().map(|b| Counting(0.into(), *b)).collect();
        let solvers: Vec<&dyn Solver> = s.iter().map(|c| c as &dyn Solver).collect();
        let ns = super::time_solvers(&solvers, &problems);
        assert_eq!(ns.len(), 4);
        assert!(ns.iter().all(|t| t.median.is_finite() && t.median > 0.0), "{ns:?}");
        // The tail is measured in this process only: a batch peer has none.
        assert!(ns.iter().zip([true, true, false, true]).all(|(t, here)| t.p99.is_finite() == here && !(t.p99 <= 0.0)), "{ns:?}");
        let calls: Vec<usize> = s.iter().map(|c| c.0.load(std::sync::atomic::Ordering::Relaxed)).collect();
        let n = problems.len();
        // Six rounds of warm-up and pass, then each problem alone, ALONE times.
        let each = super::ROUNDS * (super::WARM_UP.min(n) + n) + super::ALONE * n;
        assert_eq!(calls, vec![each, each, n, each]);
    }

    #[test]
    fn quartic_odm_meets_its_accuracy_target_on_sample_b() {
        // TOMS 1010's own test set (4 real roots uniform in (−0.5, 0.5)): the target of the
        // solver comparison is a median relative error ≤ 1e-15, with no wrong root count; p99 ≤
        // 1e-12. Degrading the candidate selection (the backward-error estimates) or the
        // refinement shows up here even when every root stays within 1e-9.
        let problems = generate(SolverFamily::SampleB, 400, 7);
        let mut errs: Vec<f64> = problems
            .iter()
            .map(|p| {
                let got = QuarticOdm.solve(&p.coeffs).unwrap().real;
                max_rel(&got, &p.reference)
            })
            .collect();
        errs.sort_by(f64::total_cmp);
        let (median, p99) = (errs[errs.len() / 2], errs[errs.len() * 99 / 100]);
        assert!(errs.iter().all(|e| e.is_finite()), "a wrong root count");
        assert!(median <= 1e-15, "median {median:e}");
        assert!(p99 <= 1e-12, "p99 {p99:e}");
    }

    /// Monic coefficients (lowest first) of Π (t − root) over the real roots and complex pairs.
    fn expand_roots(r: &Roots) -> Vec<f64> {
        let mut c = vec![1.0];
        let mul = |c: &[f64], f: &[f64]| {
            let mut out = vec![0.0; c.len() + f.len() - 1];
            for (i, a) in c.iter().enumerate() {
                for (j, b) in f.iter().enumerate() {
                    out[i + j] += a * b;
                }
            }
            out
        };
        for x in &r.real {
            c = mul(&c, &[-x, 1.0]);
        }
        for (re, im) in r.complex.iter().filter(|(_, im)| *im > 0.0) {
            c = mul(&c, &[re * re + im * im, -2.0 * re, 1.0]);
        }
        c
    }

    #[test]
    fn quartic_odm_is_backward_stable() {
        // TOMS 1010's claim: the roots are the exact roots of a quartic whose coefficients are
        // within a few ε of the input's (relative to the largest monic coefficient). The chain —
        // φ₀, the LDLᵀ candidates chosen by their backward errors, the Newton refinement — shows
        // up here as a whole.
        let mut worst = 0.0f64;
        for fam in [SolverFamily::SampleB, SolverFamily::RandomCoeffs, SolverFamily::TorusRays, SolverFamily::Clustered] {
            for p in generate(fam, 400, 3) {
                let k = &p.coeffs;
                let monic: Vec<f64> = k.iter().map(|x| x / k[4]).collect();
                let r = QuarticOdm.solve(k).unwrap();
                assert_eq!(r.real.len() + r.complex.len(), 4, "{fam:?}: {r:?}");
                let back = expand_roots(&r);
                let norm = monic.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let e = (0..4).map(|i| (back[i] - monic[i]).abs()).fold(0.0, f64::max) / norm;
                worst = worst.max(e);
            }
        }
        // Measured worst 1.04e-15 (4.7ε) over these 1600; expanding the roots back in f64 adds a
        // few roundings more, so 16ε.
        assert!(worst <= 16.0 * f64::EPSILON, "worst backward error {worst:e}");
    }
}
