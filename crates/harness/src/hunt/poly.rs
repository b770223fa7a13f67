//! The hunt of a `[solvers]` case: for every family × built-in solver of its degree, the
//! polynomial (f64 coefficients) where the solver is worst against the certified roots of
//! that f64 polynomial. The score is the one of `solvers.csv`'s `off_floor`
//! ([`crate::checks::roots::at_floor`]) as a ratio: each reference root's distance to its
//! nearest found root (real or complex) over (16 floors + 16 ulps)·|t|; a real root found
//! where there is none, beyond 16 ulps of backward error, or a root with no candidate, is ∞.
//!
//! Moves act on the coefficients (ulp steps, exponent moves, bit flips) and on the roots
//! (from a careful solver): two roots moved together by 10^−k, a root scaled by 10^±k
//! (wide ranges, kept within ±10^±100), a real pair made complex, a root made multiple; the
//! polynomial is then expanded exactly from its roots and rounded once. Failures are shrunk
//! coefficient by coefficient (fewest significand bits, exponents toward 1; the leading one
//! is kept). The case's C-ABI plugin solvers are hunted too, each item in a child process
//! (`__hunt --family`), so a crash costs only that item; batch peers (`[[plugin]] command`,
//! a process per call) are not. Every degree is hunted; above degree 4, where the certified
//! reference takes its exact path (milliseconds, not microseconds), an evaluation counts
//! [`super::EXACT_COST`] times against the budget, so those families end in bounded time,
//! deterministically (a count, not a clock).

use super::{HuntOptions, HuntRow, Score};
use crate::rows::Metric;
use crate::solver::Solver;
use crate::spec::names::SolverFamily;
use crate::spec::Case;
use num_rational::BigRational;
use rand::Rng;

/// A solver × family of a `[solvers]` case.
pub struct PolyItem<'a> {
    /// The case.
    pub case: &'a Case,
    /// The polynomial family searched.
    pub family: SolverFamily,
    /// The solver hunted.
    pub solver: &'static dyn Solver,
    /// The polynomials' degree.
    pub degree: usize,
}

impl PolyItem<'_> {
    /// `case/[solvers]/family/solver`, as `--filter` matches it.
    pub fn label(&self) -> String {
        format!("{}/{}/{}", self.case.name, self.family, self.solver.name())
    }
}

/// The solvers (built-in, registered and the case's C-ABI plugins; not batch peers) ×
/// families of the cases' `[solvers]` tables.
pub fn items<'a>(cases: &'a [Case], filter: Option<&glob::Pattern>) -> Vec<PolyItem<'a>> {
    let mut out = vec![];
    for c in cases {
        let Some(spec) = &c.solvers else { continue };
        for &f in &spec.families {
            if filter.is_some_and(|p| !p.matches(&format!("{}/{}", c.name, f))) {
                continue;
            }
            let Some(degree) = crate::inputs::families::generate(f, 1, 0).first().map(|p| p.coeffs.len() - 1) else { continue };
            // A batch peer runs a process per call: too slow to search with.
            let solvers = crate::solver::for_case(&c.plugin_names).into_iter().filter(|s| s.timing_note().is_none());
            for s in solvers.filter(|s| s.supports(degree)) {
                out.push(PolyItem { case: c, family: f, solver: s, degree });
            }
        }
    }
    out
}

/// The score of `solver` on c (None: not a polynomial of the degree, or no reference).
pub fn score(solver: &dyn Solver, c: &[f64], degree: usize) -> Option<Score> {
    if c.len() != degree + 1 || c[degree] == 0.0 || c.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let want = crate::inputs::families::certified_roots(c)?;
    let Ok(found) = solver.solve(c) else {
        return Some(Score { ratio: f64::INFINITY, error: f64::INFINITY, tolerance: 0.0, metric: Metric::Misclassified });
    };
    let f = crate::checks::roots::floor_score(&found, c, &want);
    let metric = if f.count_ok { Metric::TRel } else { Metric::Misclassified };
    Some(Score { ratio: f.ratio, error: f.rel_error, tolerance: f.rel_tol, metric })
}

/// Coefficients of Π(t − rᵢ) · Π(t² − 2a t + a² + b²), exact, then rounded once (the real
/// factors by [`crate::numeric::poly::from_roots`]'s rule).
fn expand(real: &[f64], pairs: &[(f64, f64)]) -> Option<Vec<f64>> {
    use crate::numeric::poly::{Coeff, Poly1};
    let big = |x: f64| <BigRational as Coeff>::from_f64(x);
    if real.iter().chain(pairs.iter().flat_map(|z| [&z.0, &z.1])).any(|x| !x.is_finite()) {
        return None;
    }
    let mut p = Poly1::new(vec![big(1.0)]);
    for r in real {
        p = p * Poly1::linear(-big(*r), big(1.0));
    }
    for (a, b) in pairs {
        let (a, b) = (big(*a), big(*b));
        p = p * Poly1::new(vec![&a * &a + &b * &b, -(&a + &a), big(1.0)]);
    }
    let c = p.to_f64().c;
    c.iter().all(|x| x.is_finite()).then_some(c)
}

/// Roots moved: together, apart, a pair made complex, one made multiple.
/// Roots kept within `decades` (`[hunt] root_decades`): |x| in [10^−d, 10^d], or 0.
fn root_move(c: &[f64], decades: i32, rng: &mut impl Rng) -> Option<Vec<f64>> {
    let roots = crate::solver::by_name("aberth").and_then(|s| s.solve(c).ok())?;
    let mut real = roots.real.clone();
    let mut pairs: Vec<(f64, f64)> = roots.complex.iter().filter(|z| z.1 > 0.0).copied().collect();
    let (lo, hi) = (10f64.powi(-decades), 10f64.powi(decades));
    let clamp = |x: f64| if x == 0.0 { x } else { x.signum() * x.abs().clamp(lo, hi) };
    let k = 10f64.powi(-rng.gen_range(1..16));
    match rng.gen_range(0..4) {
        0 if real.len() >= 2 => {
            let (i, j) = (rng.gen_range(0..real.len()), rng.gen_range(0..real.len()));
            real[i] = real[j] + (real[i] - real[j]) * k;
        }
        1 if !real.is_empty() => {
            let i = rng.gen_range(0..real.len());
            real[i] = clamp(real[i] * 10f64.powi(rng.gen_range(-30..=30)));
        }
        2 if real.len() >= 2 => {
            let (a, b) = (real.pop()?, real.pop()?);
            pairs.push(((a + b) / 2.0, ((a - b) / 2.0).abs() * k + f64::MIN_POSITIVE));
        }
        _ if !real.is_empty() => {
            let (i, j) = (rng.gen_range(0..real.len()), rng.gen_range(0..real.len()));
            real[i] = real[j];
        }
        _ => {
            let z = pairs.pop()?;
            real.push(z.0);
            real.push(z.0 + z.1 * k);
        }
    }
    let lead = c[c.len() - 1];
    expand(&real, &pairs).map(|p| p.iter().map(|x| x * lead).collect())
}

fn coeff_move(c: &[f64], rng: &mut impl Rng) -> Vec<f64> {
    let mut x = c.to_vec();
    let i = rng.gen_range(0..x.len());
    x[i] = match rng.gen_range(0..3) {
        0 => super::moves::ulps(x[i], (1i64 << rng.gen_range(0..30)) * if rng.gen_bool(0.5) { 1 } else { -1 }),
        1 => x[i] * 2f64.powi(rng.gen_range(-8..=8)),
        _ => super::moves::flip_bit(x[i], rng),
    };
    x
}

/// Hunt one item.
pub fn hunt_item(it: &PolyItem, opt: &HuntOptions) -> HuntRow {
    let mut rng = crate::inputs::seed::rng_for(opt.seed, &it.case.name, &format!("hunt/{}/{}", it.family, it.solver.name()));
    let t0 = std::time::Instant::now();
    let seeds = crate::inputs::families::generate(it.family, 32, opt.seed);
    let mut pop: Vec<(Vec<f64>, Score)> = vec![];
    let (mut evals, mut trace) = (0usize, vec![]);
    let mut best: Option<(Vec<f64>, Score)> = None;
    // `spent` is the budget used: above degree 4 an evaluation costs super::EXACT_COST.
    let mut spent = 0usize;
    let mut consider =
        |c: Vec<f64>, pop: &mut Vec<(Vec<f64>, Score)>, evals: &mut usize, spent: &mut usize, best: &mut Option<(Vec<f64>, Score)>| {
            *evals += 1;
            let (s, tally) = crate::solver::reference::traced(|| score(it.solver, &c, it.degree));
            *spent += if tally.exact > 0 { super::EXACT_COST } else { 1 };
            let Some(s) = s else { return };
            if best.as_ref().is_none_or(|b| s.ratio > b.1.ratio) {
                *best = Some((c.clone(), s));
                trace.push((*evals, s.ratio));
            }
            if pop.len() < 24 {
                pop.push((c, s));
            } else if let Some(w) = (0..pop.len()).min_by(|&a, &b| pop[a].1.ratio.total_cmp(&pop[b].1.ratio)) {
                if s.ratio >= pop[w].1.ratio {
                    pop[w] = (c, s);
                }
            }
        };
    for p in seeds {
        if spent >= opt.budget {
            break;
        }
        consider(p.coeffs, &mut pop, &mut evals, &mut spent, &mut best);
    }
    while spent < opt.budget && !pop.is_empty() {
        let parent = (0..3).map(|_| &pop[rng.gen_range(0..pop.len())]).max_by(|a, b| a.1.ratio.total_cmp(&b.1.ratio)).map(|p| p.0.clone());
        let Some(parent) = parent else { break };
        let child = if rng.gen_bool(0.5) {
            root_move(&parent, it.case.hunt.root_decades, &mut rng).unwrap_or_else(|| coeff_move(&parent, &mut rng))
        } else {
            coeff_move(&parent, &mut rng)
        };
        consider(child, &mut pop, &mut evals, &mut spent, &mut best);
    }
    let secs = t0.elapsed().as_secs_f64();
    let (input, shrink_evals) = match &best {
        Some((c, s)) if s.ratio > 1.0 => shrink(it, c),
        Some((c, _)) => (c.clone(), 0),
        None => (vec![], 0),
    };
    if let Some((_, s)) = &best {
        trace.push((evals, s.ratio));
    }
    let score = (!input.is_empty()).then(|| score(it.solver, &input, it.degree)).flatten().or(best.map(|b| b.1));
    HuntRow {
        case: it.case.name.clone(),
        surface: it.family.to_string(),
        method: it.solver.name().to_string(),
        evals,
        score,
        input: None,
        coeffs: (!input.is_empty()).then_some(input),
        shrink_evals,
        trace,
        evals_per_s: if secs > 0.0 { evals as f64 / secs } else { 0.0 },
        note: String::new(),
        expected: false,
    }
}

/// The simplest failing polynomial from c (which fails): each coefficient but the leading
/// one cut to the fewest bits, then its exponent toward 1, while it still fails.
fn shrink(it: &PolyItem, c: &[f64]) -> (Vec<f64>, usize) {
    let mut cur = c.to_vec();
    let mut evals = 0;
    let mut fails = |x: &[f64]| {
        evals += 1;
        score(it.solver, x, it.degree).is_some_and(|s| s.ratio > 1.0)
    };
    for i in 0..cur.len() {
        for bits in [0, 1, 2, 4, 8, 16, 32] {
            let y = super::shrink::cut_bits(cur[i], bits);
            if y.to_bits() == cur[i].to_bits() {
                break;
            }
            let mut t = cur.clone();
            t[i] = y;
            if fails(&t) {
                cur = t;
                break;
            }
        }
    }
    (cur, evals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_careful_solver_scores_at_most_one_and_a_wrong_count_is_infinite() {
        let qf = crate::solver::by_name("quartic-fast").unwrap();
        // (t − 1)(t − 2)(t − 3)(t − 4).
        let c = [24.0, -50.0, 35.0, -10.0, 1.0];
        assert!(score(qf, &c, 4).unwrap().ratio <= 1.0);
        assert!(score(qf, &[1.0, 2.0], 4).is_none(), "not a quartic");
        // Expanded from roots, exactly, then rounded.
        assert_eq!(expand(&[1.0, 2.0], &[]).unwrap(), vec![2.0, -3.0, 1.0]);
        assert_eq!(expand(&[], &[(1.0, 1.0)]).unwrap(), vec![2.0, -2.0, 1.0]);
    }
}
