//! Plots (plotters, PNG and SVG). Text is drawn with the vendored DejaVu Sans
//! (`assets/DejaVuSans.ttf`, through plotters' `ab_glyph` feature), so no system font is needed.

use crate::analysis::Analysis;
use crate::geom::formula::{Formula, Quantity};
use crate::geom::derivative::Method;
use crate::rows::{Label, Metric, MethodId, Results};
use crate::numeric::unique;
use plotters::prelude::*;
use std::path::Path;

/// A written plot: `plots/<file>.png` and `.svg`.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    pub file: String,
    pub title: String,
}

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Errors below this are drawn at it on log axes (an exact 0 has no logarithm).
pub const LOG_FLOOR: f64 = 1e-18;
/// Errors above this (and ∞, a wrong hit or root count) are drawn at it.
pub const LOG_CAP: f64 = 1e3;

/// One named series of (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

fn bounds(series: &[Series], logx: bool) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for &(x, y) in &s.points {
            if x.is_finite() && (!logx || x > 0.0) {
                x0 = x0.min(x);
                x1 = x1.max(x);
            }
            if y.is_finite() && y > 0.0 {
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if !(x0 < x1) {
        x1 = x0.max(1.0) * 10.0;
        x0 = if logx { x1 / 100.0 } else { 0.0 };
    }
    if !(y0 < y1) {
        y0 = LOG_FLOOR;
        y1 = 1.0;
    }
    if logx {
        // Whole decades, so a log axis always has labelled ticks.
        x0 = 10f64.powf(x0.log10().floor());
        x1 = 10f64.powf(x1.log10().ceil());
        if x1 <= x0 {
            x1 = x0 * 10.0;
        }
    }
    (
        (x0, x1),
        (
            (y0 / 2.0).max(LOG_FLOOR / 2.0),
            (y1 * 2.0).min(LOG_CAP * 2.0),
        ),
    )
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xl: &str,
    yl: &str,
    series: &[Series],
    logx: bool,
    lines: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let ((x0, x1), (y0, y1)) = bounds(series, logx);
    let mut b = ChartBuilder::on(&root);
    b.caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(85);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(xl)
                .y_desc(yl)
                .label_style(("sans-serif", 13))
                .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
                .x_label_formatter(&|v: &f64| {
                    if logx {
                        format!("{v:.0e}")
                    } else {
                        format!("{v:.2}")
                    }
                })
                .draw()
                .map_err(|e| e.to_string())?;
            for (i, s) in series.iter().enumerate() {
                let c = PALETTE[i % PALETTE.len()];
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .filter(|(x, y)| x.is_finite() && !y.is_nan())
                    .map(|&(x, y)| (x, y.clamp(y0, y1)))
                    .collect();
                if lines {
                    chart
                        .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                        .map_err(|e| e.to_string())?
                        .label(s.name.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                        });
                } else {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 5, c.filled())))
                        .map_err(|e| e.to_string())?
                        .label(s.name.clone())
                        .legend(move |(x, y)| Circle::new((x + 8, y), 5, c.filled()));
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(|e| e.to_string())?;
        }};
    }
    if logx {
        body!(b
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| e.to_string())?);
    } else {
        body!(b
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
            .map_err(|e| e.to_string())?);
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// Write one plot as PNG and SVG.
#[allow(clippy::too_many_arguments)]
pub fn write_plot(
    dir: &Path,
    file: &str,
    title: &str,
    xl: &str,
    yl: &str,
    series: &[Series],
    logx: bool,
    lines: bool,
) -> anyhow::Result<Plot> {
    ensure_font();
    std::fs::create_dir_all(dir)?;
    let png = dir.join(format!("{file}.png"));
    let svg = dir.join(format!("{file}.svg"));
    draw(
        BitMapBackend::new(&png, (900, 560)).into_drawing_area(),
        title,
        xl,
        yl,
        series,
        logx,
        lines,
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", png.display()))?;
    draw(
        SVGBackend::new(&svg, (900, 560)).into_drawing_area(),
        title,
        xl,
        yl,
        series,
        logx,
        lines,
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", svg.display()))?;
    Ok(Plot {
        file: file.into(),
        title: title.into(),
    })
}

/// The empirical CDF of log10 errors: points (error, fraction ≤ error) — y is the error
/// axis here, so the series is (fraction, error) for a log-y plot.
fn cdf(errors: &[f64]) -> Vec<(f64, f64)> {
    let mut e: Vec<f64> = errors
        .iter()
        .map(|x| {
            if x.is_finite() {
                x.clamp(LOG_FLOOR, LOG_CAP)
            } else {
                LOG_CAP
            }
        })
        .collect();
    e.sort_by(f64::total_cmp);
    let n = e.len() as f64;
    e.iter()
        .enumerate()
        .map(|(i, x)| ((i + 1) as f64 / n, *x))
        .collect()
}

/// Every plot the report has data for.
pub fn write_all(
    dir: &Path,
    r: &Results,
    derived: &Analysis,
) -> anyhow::Result<Vec<Plot>> {
    let mut out = vec![];
    let pick = |formula: Formula, method: &MethodId, metric: Metric| -> Vec<f64> {
        r.checks
            .iter()
            .filter(|c| c.label == Label::Formula(formula) && &c.method == method && c.metric == metric)
            .map(|c| c.error)
            .collect()
    };
    // Error distributions of the curvature formulas (exact derivatives).
    let autodiff = MethodId::Derivative(Method::Autodiff);
    let series: Vec<Series> = Formula::ALL
        .into_iter()
        .filter(|f| matches!(f.quantity(), Some(Quantity::Gaussian | Quantity::Mean)))
        .map(|f| Series {
            name: f.label().into(),
            points: cdf(&pick(f, &autodiff, Metric::Rel)),
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    if !series.is_empty() {
        out.push(write_plot(
            dir,
            "cdf-curvature-formulas",
            "Error CDF of the curvature formulas (autodiff derivatives)",
            "fraction of samples",
            "relative error",
            &series,
            false,
            true,
        )?);
    }
    // Error distributions of the derivative methods on the standard forms.
    let mut methods = unique(
        r.checks
            .iter()
            .filter(|c| c.label == Label::Formula(Formula::KImplicitStd) && c.metric == Metric::Rel)
            .map(|c| c.method.clone()),
    );
    methods.sort_by_key(|m| m.to_string());
    let series: Vec<Series> = methods
        .iter()
        .map(|m| Series {
            name: m.to_string(),
            points: cdf(&pick(Formula::KImplicitStd, m, Metric::Rel)),
        })
        .collect();
    if !series.is_empty() {
        out.push(write_plot(
            dir,
            "cdf-derivative-methods",
            "Error CDF of K (4.1-std) by derivative method",
            "fraction of samples",
            "relative error",
            &series,
            false,
            true,
        )?);
    }
    // Intersection error distributions per method (every surface).
    let mut rmethods = unique(
        r.checks
            .iter()
            .filter(|c| c.metric == Metric::TRel)
            .map(|c| c.method.to_string()),
    );
    rmethods.sort();
    let series: Vec<Series> = rmethods
        .iter()
        .map(|m| Series {
            name: m.clone(),
            points: cdf(&r
                .checks
                .iter()
                .filter(|c| c.metric == Metric::TRel && &c.method.to_string() == m)
                .map(|c| c.error)
                .collect::<Vec<_>>()),
        })
        .collect();
    if !series.is_empty() {
        out.push(write_plot(
            dir,
            "cdf-intersections",
            "Error CDF of the hit t, by intersection method (all surfaces)",
            "fraction of rays",
            "relative t error",
            &series[..series.len().min(10)],
            false,
            true,
        )?);
    }
    // Error against the sweep parameter, one line per method, per (surface, sweep).
    let pts = &derived.sweeps;
    let keys = unique(pts.iter().map(|p| (p.surface.clone(), p.sweep)));
    for (surface, sweep) in keys {
        let methods = unique(
            pts.iter()
                .filter(|p| p.surface == surface && p.sweep == sweep)
                .map(|p| p.method.clone()),
        );
        let series: Vec<Series> = methods
            .iter()
            .map(|m| Series {
                name: m.clone(),
                points: pts
                    .iter()
                    .filter(|p| {
                        p.surface == surface
                            && p.sweep == sweep
                            && &p.method == m
                            && p.k.is_finite()
                    })
                    .map(|p| {
                        (
                            p.k,
                            if p.t_rel.is_finite() {
                                p.t_rel.clamp(LOG_FLOOR, LOG_CAP)
                            } else {
                                LOG_CAP
                            },
                        )
                    })
                    .collect(),
            })
            .collect();
        let file = format!("sweep-{surface}-{sweep}");
        out.push(write_plot(
            dir,
            &file,
            &format!("{surface}: {sweep} sweep (wrong hit count drawn at 1e3)"),
            "k",
            "relative t error",
            &series[..series.len().min(10)],
            false,
            true,
        )?);
    }
    // The FD step sweep: worst error against h, one line per formula, per (case, surface).
    let fd = &derived.fd;
    for (case, surface) in unique(fd.iter().map(|p| (p.case.clone(), p.surface.clone()))) {
        let mine: Vec<&crate::analysis::fd_step::FdPoint> = fd
            .iter()
            .filter(|p| p.case == case && p.surface == surface)
            .collect();
        let series: Vec<Series> = unique(mine.iter().map(|p| p.formula.clone()))
            .into_iter()
            .map(|f| Series {
                points: mine
                    .iter()
                    .filter(|p| p.formula == f)
                    .map(|p| (p.h, p.err_max.clamp(LOG_FLOOR, LOG_CAP)))
                    .collect(),
                name: f,
            })
            .collect();
        out.push(write_plot(
            dir,
            &format!("fd-step-{case}-{surface}"),
            &format!("{surface}: finite-difference step (worst error per h)"),
            "step h (relative to the length scale)",
            "worst error",
            &series[..series.len().min(10)],
            true,
            true,
        )?);
    }
    // Embree convergence: max |Δt| against triangle count, one line per surface.
    let surfaces = unique(r.embree.iter().map(|e| e.surface.clone()));
    if !surfaces.is_empty() {
        let series: Vec<Series> = surfaces
            .iter()
            .map(|s| Series {
                name: s.clone(),
                points: r
                    .embree
                    .iter()
                    .filter(|e| &e.surface == s)
                    .map(|e| (e.triangles as f64, e.t_err_p99.clamp(LOG_FLOOR, LOG_CAP)))
                    .collect(),
            })
            .collect();
        for sname in &surfaces {
            let mine: Vec<&crate::rows::embree::EmbreeRow> =
                r.embree.iter().filter(|e| &e.surface == sname).collect();
            let mut series: Vec<Series> = mine
                .iter()
                .map(|e| Series {
                    name: format!("Embree {} triangles", e.triangles),
                    points: vec![(e.embree_ns_single, e.t_err_p99.clamp(LOG_FLOOR, LOG_CAP))],
                })
                .collect();
            if let Some(e) = mine.first() {
                series.push(Series {
                    name: format!("analytic {}", e.analytic_method),
                    points: vec![(
                        e.analytic_ns_t_only.max(1e-3),
                        e.analytic_err_max.clamp(LOG_FLOOR, LOG_CAP),
                    )],
                });
            }
            out.push(write_plot(dir, &format!("pareto-embree-{sname}"), &format!("{sname}: speed against accuracy, one point per mesh resolution and the analytic method"), "ns per ray (one thread)", "p99 |Δt| (analytic: max)", &series, true, false)?);
        }
        out.push(write_plot(
            dir,
            "embree-convergence",
            "Embree mesh oracle: p99 |t_embree − t_ref| against triangles (O(h²) = O(1/triangles))",
            "triangles",
            "p99 |Δt| (non-grazing hits)",
            &series,
            true,
            true,
        )?);
    }
    // Speed against accuracy per solver family.
    let mut fams: Vec<&str> = r.solvers.iter().map(|s| s.family.as_str()).collect();
    fams.dedup();
    for f in fams {
        let series: Vec<Series> = r
            .solvers
            .iter()
            .filter(|s| s.family == f)
            .map(|s| Series {
                name: format!("{}{}", s.solver, if s.pareto { " ★" } else { "" }),
                points: vec![(
                    s.ns_median,
                    if s.err_p99.is_finite() {
                        s.err_p99.clamp(LOG_FLOOR, LOG_CAP)
                    } else {
                        LOG_CAP
                    },
                )],
            })
            .collect();
        out.push(write_plot(
            dir,
            &format!("pareto-{f}"),
            &format!("Speed against accuracy: {f} (★ Pareto front; ∞ drawn at 1e3)"),
            "median ns per solve",
            "p99 relative error",
            &series,
            true,
            false,
        )?);
    }
    Ok(out)
}
