//! Root-cluster sweeps of the solver comparison (`[solvers] sweeps`): quartics with a pair
//! of roots 10^−k apart (`pair-gap`, k = 1..15) and with a root of multiplicity k
//! (`multiplicity`, k = 2, 3, 4). Each polynomial is Π(t − rᵢ) expanded exactly and rounded
//! once to f64; the reference is the certified real roots of that f64 polynomial.
//!
//! Each (k, solver) becomes two check rows tagged `sweep=<name>:k=<k>`, so the sweep table
//! and plots show where each solver breaks: `t-rel`, the worst relative root error over
//! [`PER_K`] polynomials (∞ for a wrong real-root count), and `misclassified`, their total
//! missed plus spurious roots.

use crate::spec::Case;
use crate::rows::check::{hex, Check};
use crate::inputs::families::{compare, from_roots};
use crate::inputs::samples::rng_for;
use crate::solver::registry;
use crate::tolerance;
use rand::Rng;

/// Every sweep name a case may list.
pub const SWEEPS: &[&str] = &["pair-gap", "multiplicity"];

/// Polynomials per sweep point.
pub const PER_K: usize = 8;

/// The nominal roots of the i-th polynomial at k: a cluster at b plus two roots away from it.
fn nominal(sweep: &str, k: i32, rng: &mut impl Rng) -> Vec<f64> {
    let b: f64 = rng.gen_range(-0.8..0.8);
    let mut away = || loop {
        let r: f64 = rng.gen_range(-1.0..1.0);
        if (r - b).abs() > 0.2 {
            return r;
        }
    };
    let (r3, r4) = (away(), away());
    let mut v = match sweep {
        "pair-gap" => vec![b, b + 10f64.powi(-k), r3, r4],
        _ => {
            let mut v = vec![b; k as usize];
            v.extend([r3, r4].iter().take(4 - k as usize));
            v
        }
    };
    v.sort_by(f64::total_cmp);
    v
}

fn exponents(sweep: &str) -> std::ops::RangeInclusive<i32> {
    match sweep {
        "pair-gap" => 1..=15,
        _ => 2..=4,
    }
}

/// The check rows of one sweep for every quartic solver.
pub fn checks(case: &Case, sweep: &str, seed: u64) -> Vec<Check> {
    let mut out = vec![];
    for k in exponents(sweep) {
        let mut rng = rng_for(seed, &format!("cluster/{sweep}"), &k.to_string());
        let polys: Vec<(Vec<f64>, Vec<f64>)> = (0..PER_K)
            .filter_map(|_| {
                let c = from_roots(&nominal(sweep, k, &mut rng));
                let exact = crate::numeric::poly::Poly1::new(
                    c.iter()
                        .map(|x| <num_rational::BigRational as crate::numeric::poly::Coeff>::from_f64(*x))
                        .collect(),
                );
                let r =
                    crate::numeric::certified::real_roots(&exact, f64::NEG_INFINITY, f64::INFINITY).ok()?;
                Some((c, crate::numeric::certified::expanded(&r)))
            })
            .collect();
        let input = format!(
            "sweep={sweep}:k={k};coeffs={}",
            polys
                .first()
                .map(|p| p.0.iter().map(|x| hex(*x)).collect::<Vec<_>>().join(","))
                .unwrap_or_default()
        );
        for s in registry().iter().filter(|s| s.supports(4)) {
            let (mut worst, mut miscl, mut tol) = (0.0f64, 0usize, 0.0f64);
            for (c, reference) in &polys {
                let found = s.solve(c).map(|r| r.real).unwrap_or_default();
                let e = compare(&found, reference, 0.0);
                worst = if e.max_rel.is_nan() {
                    f64::INFINITY
                } else {
                    worst.max(e.max_rel)
                };
                miscl += e.missed + e.spurious;
                let cond = reference
                    .iter()
                    .map(|t| crate::checks::rays::root_condition(c, *t, 1.0))
                    .fold(0.0, f64::max);
                tol = tol.max(case.tol(tolerance::INTERSECT_T).value * f64::EPSILON * cond);
            }
            let row = |metric: &str, error: f64, tolerance: f64, value: String| Check {
                case: case.name.clone(),
                surface: "[solvers]".into(),
                formula: "3.1".into(),
                method: s.name().into(),
                oracle: "certified".into(),
                sample: k as usize,
                metric: metric.into(),
                error,
                tolerance,
                pass: error <= tolerance && !(metric == "t-rel" && error.is_infinite()),
                value,
                reference: format!("{} polynomials", polys.len()),
                input: input.clone(),
            };
            out.push(row("t-rel", worst, tol, String::new()));
            out.push(row(
                "misclassified",
                miscl as f64,
                0.0,
                format!("missed + spurious {miscl}"),
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_roots_have_the_cluster() {
        let mut rng = rng_for(1, "t", "t");
        let v = nominal("pair-gap", 6, &mut rng);
        assert_eq!(v.len(), 4);
        assert!(v.windows(2).any(|w| ((w[1] - w[0]) - 1e-6).abs() < 1e-12));
        for m in 2..=4 {
            let v = nominal("multiplicity", m, &mut rng);
            assert_eq!(v.len(), 4);
            let most = v.iter().map(|x| v.iter().filter(|y| *y == x).count()).max();
            assert_eq!(most, Some(m as usize), "{v:?}");
        }
    }
}
