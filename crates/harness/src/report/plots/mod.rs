//! The plots of the report, by section ([`Group`]). No series is dropped: a plot with more
//! series than [`FACET`] is split into parts, so every method appears in one.

pub mod chart;
pub mod legend;
pub mod trend;
mod yaxis;

use crate::analysis::Analysis;
use crate::geom::derivative::Method;
use crate::geom::formula::{Formula, Quantity};
use crate::numeric::unique;
use crate::rows::{Label, MethodId, Metric, Results};
use chart::{Chart, Mark, Series};
use std::path::Path;

/// Most series drawn in one plot (more are split into parts).
pub const FACET: usize = 8;

/// The section a plot belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Error distributions (CDFs).
    Distributions,
    /// The extreme sweeps.
    Sweeps,
    /// The finite-difference step curves.
    FdStep,
    /// The Embree oracle.
    Embree,
    /// The root solvers.
    Solvers,
}

/// A written plot: `plots/<file>.png` and `.svg`.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Its file stem under `plots/`.
    pub file: String,
    /// Its title.
    pub title: String,
    /// The section it belongs to.
    pub group: Group,
    /// The series it draws (for the "every method is drawn" test).
    pub series: Vec<String>,
}

/// A file-name-safe form of a name (see [`crate::rows::image::file_stem`]).
pub fn file_name(s: &str) -> String {
    crate::rows::image::file_stem(s)
}

struct Writer<'a> {
    dir: &'a Path,
    out: Vec<Plot>,
}

impl Writer<'_> {
    /// Write `c`, split into parts of at most [`FACET`] series.
    fn write(&mut self, file: &str, group: Group, c: Chart) -> anyhow::Result<()> {
        let parts: Vec<Vec<Series>> = c.series.chunks(FACET).map(|x| x.to_vec()).collect();
        let n = parts.len().max(1);
        for (i, part) in parts.into_iter().enumerate() {
            let (file, title) = if n == 1 {
                (file_name(file), c.title.clone())
            } else {
                (file_name(&format!("{file}-{}", i + 1)), format!("{} (part {} of {n})", c.title, i + 1))
            };
            let names = part.iter().map(|s| s.name.clone()).collect();
            // The front's points drawn in this part: a line through points of other parts
            // would run to points this plot does not have.
            let front = c.front.as_ref().map(|f| {
                f.iter()
                    .filter(|q| {
                        part.iter().any(|s| s.points.iter().any(|p| p.0.to_bits() == q.0.to_bits() && p.1.to_bits() == q.1.to_bits()))
                    })
                    .copied()
                    .collect::<Vec<_>>()
            });
            let front = front.filter(|f| !f.is_empty());
            let chart = Chart { title: title.clone(), series: part, front, ..c.clone() };
            chart::write(self.dir, &file, &chart)?;
            self.out.push(Plot { file, title, group, series: names });
        }
        Ok(())
    }
}

/// The empirical CDF: points (fraction ≤ error, error).
fn cdf(errors: &[f64]) -> Vec<(f64, f64)> {
    let mut e: Vec<f64> = errors.iter().map(|x| if x.is_nan() { f64::INFINITY } else { *x }).collect();
    e.sort_by(f64::total_cmp);
    let n = e.len();
    let point = |i: usize| ((i + 1) as f64 / n as f64, e[i]);
    if n <= CDF_POINTS {
        return (0..n).map(point).collect();
    }
    // Evenly spaced ranks, the first and the last (the max error) among them.
    (0..CDF_POINTS).map(|k| point(k * (n - 1) / (CDF_POINTS - 1))).collect()
}

/// Most points an error CDF is drawn with: what the eye can tell apart on a 640-pixel-wide
/// chart, and its SVG stays under 50 KB with eight series (10⁶ rays would make a 100 MB one).
pub const CDF_POINTS: usize = 300;

/// Every plot the report has data for.
pub fn write_all(dir: &Path, r: &Results, a: &Analysis) -> anyhow::Result<Vec<Plot>> {
    let mut w = Writer { dir, out: vec![] };
    distributions(&mut w, r)?;
    sweeps(&mut w, a)?;
    fd(&mut w, a)?;
    embree(&mut w, r)?;
    solvers(&mut w, r)?;
    Ok(w.out)
}

fn distributions(w: &mut Writer, r: &Results) -> anyhow::Result<()> {
    let pick = |f: Formula, m: &MethodId, metric: Metric| -> Vec<f64> {
        r.checks
            .groups()
            .iter()
            .filter(|c| c.label == Label::Formula(f) && &c.method == m && c.metric == metric)
            .flat_map(|c| c.errors.iter().copied())
            .collect()
    };
    let autodiff = MethodId::Derivative(Method::Autodiff);
    let series: Vec<Series> = Formula::ALL
        .into_iter()
        .filter(|f| matches!(f.quantity(), Some(Quantity::Gaussian | Quantity::Mean)))
        .map(|f| Series { name: f.label().into(), points: cdf(&pick(f, &autodiff, Metric::Rel)) })
        .filter(|s| !s.points.is_empty())
        .collect();
    if !series.is_empty() {
        w.write(
            "cdf-curvature-formulas",
            Group::Distributions,
            Chart::new("Error CDF of the curvature formulas (autodiff derivatives)", "fraction of samples", "relative error", series),
        )?;
    }
    let mut methods = unique(
        r.checks
            .groups()
            .iter()
            .filter(|c| c.label == Label::Formula(Formula::KImplicitStd) && c.metric == Metric::Rel)
            .map(|c| c.method.clone()),
    );
    methods.sort_by_key(|m| m.to_string());
    let series: Vec<Series> =
        methods.iter().map(|m| Series { name: m.to_string(), points: cdf(&pick(Formula::KImplicitStd, m, Metric::Rel)) }).collect();
    if !series.is_empty() {
        w.write(
            "cdf-derivative-methods",
            Group::Distributions,
            Chart::new("Error CDF of K (4.1-std) by derivative method", "fraction of samples", "relative error", series),
        )?;
    }
    let mut rmethods = unique(r.checks.groups().iter().filter(|c| c.metric == Metric::TRel).map(|c| c.method.to_string()));
    rmethods.sort();
    let series: Vec<Series> = rmethods
        .iter()
        .map(|m| Series {
            name: m.clone(),
            points: cdf(&r
                .checks
                .groups()
                .iter()
                .filter(|c| c.metric == Metric::TRel && &c.method.to_string() == m)
                .flat_map(|c| c.errors.iter().copied())
                .collect::<Vec<_>>()),
        })
        .collect();
    if !series.is_empty() {
        w.write(
            "cdf-intersections",
            Group::Distributions,
            Chart::new("Error CDF of the hit t by intersection method (all surfaces)", "fraction of rays", "relative t error", series),
        )?;
    }
    Ok(())
}

fn sweeps(w: &mut Writer, a: &Analysis) -> anyhow::Result<()> {
    let pts = &a.sweeps;
    for (case, surface, sweep) in unique(pts.iter().map(|p| (p.case.clone(), p.surface.clone(), p.sweep))) {
        let mine: Vec<_> = pts.iter().filter(|p| p.case == case && p.surface == surface && p.sweep == sweep && p.k.is_finite()).collect();
        let methods = unique(mine.iter().map(|p| p.method.clone()));
        let series: Vec<Series> = methods
            .iter()
            .map(|m| Series { name: m.clone(), points: mine.iter().filter(|p| &p.method == m).map(|p| (p.k, p.t_rel)).collect() })
            .collect();
        let ks = unique(mine.iter().map(|p| p.k.to_bits())).len();
        let mut c = Chart::new(format!("{surface}: {sweep} sweep"), "k (larger is more extreme)", "relative t error", series);
        c.mark = if ks < 5 { Mark::Points } else { Mark::Lines };
        c.thresholds = crate::analysis::sweeps::THRESHOLDS.iter().map(|t| (*t, format!("{t:e} breakdown threshold"))).collect();
        // Surface names are unique in a run; a section (`[solvers]`) is named with its case.
        let file = if surface.starts_with('[') { format!("sweep-{case}-{surface}-{sweep}") } else { format!("sweep-{surface}-{sweep}") };
        w.write(&file, Group::Sweeps, c)?;
    }
    Ok(())
}

fn fd(w: &mut Writer, a: &Analysis) -> anyhow::Result<()> {
    for (case, surface) in unique(a.fd.iter().map(|p| (p.case.clone(), p.surface.clone()))) {
        let mine: Vec<_> = a.fd.iter().filter(|p| p.case == case && p.surface == surface).collect();
        let series: Vec<Series> = unique(mine.iter().map(|p| p.formula.clone()))
            .into_iter()
            .map(|f| Series { points: mine.iter().filter(|p| p.formula == f).map(|p| (p.h, p.err_max)).collect(), name: f })
            .collect();
        let mut c = Chart::new(
            format!("{surface}: finite-difference step (worst error per h)"),
            "step h (relative to the length scale)",
            "worst error",
            series,
        );
        c.log_x = true;
        w.write(&format!("fd-step-{case}-{surface}"), Group::FdStep, c)?;
    }
    Ok(())
}

fn embree(w: &mut Writer, r: &Results) -> anyhow::Result<()> {
    let surfaces = unique(r.embree.iter().map(|e| e.surface.clone()));
    if surfaces.is_empty() {
        return Ok(());
    }
    for s in &surfaces {
        let mine: Vec<_> = r.embree.iter().filter(|e| &e.surface == s).collect();
        let mut series: Vec<Series> = mine
            .iter()
            .map(|e| Series { name: format!("Embree, {} triangles", e.triangles), points: vec![(e.embree_ns_single, e.t_err_p99)] })
            .collect();
        if let Some(e) = mine.first() {
            series.push(Series {
                name: format!("analytic {} (max)", e.analytic_method),
                points: vec![(e.analytic_ns_t_only.max(1e-3), e.analytic_err_max)],
            });
        }
        let mut c = Chart::new(
            format!("{s}: speed against accuracy, per mesh resolution and the analytic method"),
            "ns per ray (one thread)",
            "p99 |Δt| (analytic: max)",
            series,
        );
        c.log_x = true;
        c.mark = Mark::Points;
        c.label_points = true;
        w.write(&format!("pareto-embree-{s}"), Group::Embree, c)?;
    }
    let series: Vec<Series> = surfaces
        .iter()
        .map(|s| Series {
            name: s.clone(),
            points: r.embree.iter().filter(|e| &e.surface == s).map(|e| (e.triangles as f64, e.t_err_p99)).collect(),
        })
        .collect();
    // The O(h²) = O(1/triangles) slope through the first surface's coarsest mesh.
    let reference = series.first().and_then(|s| s.points.first()).map(|&(t0, e0)| {
        let t1 = r.embree.iter().map(|e| e.triangles as f64).fold(t0, f64::max);
        Series { name: "O(h²) = O(1/triangles) reference".into(), points: vec![(t0, e0), (t1, e0 * t0 / t1)] }
    });
    let mut c =
        Chart::new("Embree mesh oracle: p99 |t_embree − t_ref| against triangles", "triangles", "p99 |Δt| (non-grazing hits)", series);
    c.log_x = true;
    c.reference = reference;
    w.write("embree-convergence", Group::Embree, c)
}

fn solvers(w: &mut Writer, r: &Results) -> anyhow::Result<()> {
    for f in unique(r.solvers.iter().map(|s| s.family.clone())) {
        // A batch peer's time includes its process: not on the same axis.
        let mine: Vec<_> = r.solvers.iter().filter(|s| s.family == f && s.timing.is_here()).collect();
        let err = |s: &crate::rows::solver::SolverRow| s.front_error();
        let series: Vec<Series> = mine.iter().map(|s| Series { name: s.solver.clone(), points: vec![(s.ns_median, err(s))] }).collect();
        let front: Vec<(f64, f64)> = mine.iter().filter(|s| s.pareto).map(|s| (s.ns_median, err(s))).collect();
        let title = if front.is_empty() {
            format!("Speed against accuracy: {f} (no front: every solver has a wrong, missed or spurious root)")
        } else {
            format!("Speed against accuracy: {f}")
        };
        let mut c = Chart::new(title, "median ns per solve", "max relative error (∞: a wrong, missed or spurious root)", series);
        c.log_x = true;
        c.mark = Mark::Points;
        c.label_points = true;
        c.front = (!front.is_empty()).then_some(front);
        w.write(&format!("pareto-{f}"), Group::Solvers, c)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_long_cdf_is_thinned_to_ranks_that_keep_both_ends() {
        let e: Vec<f64> = (0..100_000).rev().map(|i| i as f64).collect();
        let c = super::cdf(&e);
        assert_eq!(c.len(), super::CDF_POINTS);
        assert_eq!(c[0], (1e-5, 0.0));
        assert_eq!(*c.last().unwrap(), (1.0, 99_999.0));
        assert!(c.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 <= w[1].1));
        // Short ones are drawn whole; NaN counts as ∞.
        assert_eq!(super::cdf(&[2.0, f64::NAN, 1.0]), vec![(1.0 / 3.0, 1.0), (2.0 / 3.0, 2.0), (1.0, f64::INFINITY)]);
    }

    /// Issue #34: a CDF SVG reached 494 KB (every point a marker). Eight series of 10⁵
    /// errors spanning 30 decades, zeros and ∞ included: at most 50 KB.
    #[test]
    fn a_cdf_of_eight_long_series_is_at_most_50_kb() {
        let series: Vec<super::Series> = (0..8)
            .map(|k| {
                let e: Vec<f64> = (0..100_000)
                    .map(|i| match i % 997 {
                        0 => 0.0,
                        1 => f64::INFINITY,
                        _ => 10f64.powf(-30.0 + 30.0 * ((i * (k + 3)) % 100_000) as f64 / 1e5),
                    })
                    .collect();
                super::Series { name: format!("method-{k}"), points: super::cdf(&e) }
            })
            .collect();
        let dir = std::env::temp_dir().join(format!("surfbench-cdf-{}", std::process::id()));
        let c = super::Chart::new("CDF", "fraction", "error", series);
        super::chart::write(&dir, "cdf", &c).unwrap();
        let kb = std::fs::metadata(dir.join("cdf.svg")).unwrap().len() as f64 / 1024.0;
        let _ = std::fs::remove_dir_all(&dir);
        assert!(kb <= 50.0, "{kb:.1} KB");
    }
}
