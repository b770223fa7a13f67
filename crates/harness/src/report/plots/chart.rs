//! One chart (PNG and SVG, plotters, text in the vendored DejaVu Sans): series of points on
//! a log y axis, with the values a log axis cannot show drawn in labelled bands — exact
//! zeros in a `0` band at the bottom, ∞ (a wrong count, no hit) in an `∞` band at the top —
//! and optional threshold lines, a reference slope, a Pareto front and point labels.

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

static FONT: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// Register the vendored font (once).
pub fn write_font() {
    ensure_font();
}

fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    // No grey and no near-black: those are the bands', the thresholds' and the front's.
    RGBColor(0, 0, 128),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One named series of (x, y) points; y may be 0 or +∞ (drawn in their bands), NaN is skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// Lines through the points, or points only (fewer than five x values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    Lines,
    Points,
}

/// A chart to draw.
#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub series: Vec<Series>,
    pub mark: Mark,
    /// Horizontal threshold lines, with their legend names.
    pub thresholds: Vec<(f64, String)>,
    /// A dashed reference line (e.g. an O(h²) slope).
    pub reference: Option<Series>,
    /// The Pareto front, drawn as a black line through its points.
    pub front: Option<Vec<(f64, f64)>>,
    /// Write each series' name beside its points.
    pub label_points: bool,
    /// Marked points (x, y, label), drawn as red triangles: the regressions of a trend.
    pub marks: Vec<(f64, f64, String)>,
}

impl Chart {
    pub fn new(title: impl Into<String>, x_label: &str, y_label: &str, series: Vec<Series>) -> Chart {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            series,
            mark: Mark::Lines,
            thresholds: vec![],
            reference: None,
            front: None,
            label_points: false,
            marks: vec![],
        }
    }
}

/// The y axis: the finite range, and where the 0 and ∞ bands are (when needed).
struct YAxis {
    lo: f64,
    hi: f64,
    zero: Option<(f64, f64)>, // (separator, where zeros are drawn)
    inf: Option<(f64, f64)>,
}

impl YAxis {
    fn of(c: &Chart) -> YAxis {
        let ys = c
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(c.thresholds.iter().map(|t| t.0))
            .chain(c.reference.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        let (mut zeros, mut infs) = (false, false);
        for y in ys {
            if y == 0.0 {
                zeros = true;
            } else if y.is_infinite() {
                infs = true;
            } else if y > 0.0 {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
        if !(lo <= hi) {
            (lo, hi) = (1e-16, 1.0);
        }
        if lo == hi {
            (lo, hi) = (lo / 10.0, hi * 10.0);
        }
        let (lo, hi) = (lo / 2.0, hi * 2.0);
        YAxis {
            lo: if zeros { lo / 30.0 } else { lo },
            hi: if infs { hi * 30.0 } else { hi },
            zero: zeros.then_some((lo / 2.0, lo / 8.0)),
            inf: infs.then_some((hi * 2.0, hi * 8.0)),
        }
    }

    /// Where a value is drawn (None: not drawn).
    fn at(&self, y: f64) -> Option<f64> {
        if y.is_nan() || y < 0.0 {
            None
        } else if y == 0.0 {
            self.zero.map(|z| z.1)
        } else if y.is_infinite() {
            self.inf.map(|i| i.1)
        } else {
            Some(y)
        }
    }

    fn label(&self, v: f64) -> String {
        if self.inf.is_some_and(|(s, _)| v > s) {
            "∞".into()
        } else if self.zero.is_some_and(|(s, _)| v < s) {
            "0".into()
        } else {
            format!("{v:.0e}")
        }
    }
}

fn x_range(c: &Chart) -> (f64, f64) {
    let xs = c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).filter(|x| x.is_finite() && (!c.log_x || *x > 0.0));
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in xs {
        x0 = x0.min(x);
        x1 = x1.max(x);
    }
    if !(x0 < x1) {
        let m = if x0.is_finite() { x0 } else { 1.0 };
        return if c.log_x { (m / 10.0, m * 10.0) } else { (m - 1.0, m + 1.0) };
    }
    if c.log_x {
        // Whole decades, so a log axis always has labelled ticks.
        let (a, b) = (10f64.powf(x0.log10().floor()), 10f64.powf(x1.log10().ceil()));
        (a, if b > a { b } else { a * 10.0 })
    } else {
        let pad = (x1 - x0) * 0.04;
        (x0 - pad, x1 + pad)
    }
}

/// A legend entry: its glyph and colour, and its text.
#[derive(Clone, Copy)]
enum Glyph {
    Dot,
    Line,
    Dashed,
    Cross,
    Triangle,
}

fn body<'a, DB, X>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, plotters::coord::combinators::LogCoord<f64>>>,
    c: &Chart,
    y: &YAxis,
    legend: &mut Vec<(Glyph, RGBColor, String)>,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let log_x = c.log_x;
    // Few distinct x values (a short sweep): one tick per value.
    let xs: std::collections::HashSet<u64> = c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0.to_bits())).collect();
    let ticks = if !log_x && xs.len() <= 12 { xs.len().max(2) } else { 10 };
    chart
        .configure_mesh()
        .x_labels(ticks)
        .light_line_style(RGBColor(238, 238, 238))
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .label_style(("sans-serif", 13))
        .y_label_formatter(&|v: &f64| y.label(*v))
        .x_label_formatter(&|v: &f64| {
            if log_x {
                format!("{v:.0e}")
            } else if v.abs() >= 100.0 || *v == v.round() {
                format!("{v:.0}")
            } else {
                format!("{v:.2}")
            }
        })
        .draw()
        .map_err(e)?;
    let grey = RGBColor(150, 150, 150);
    let (xa, xb) = (chart.x_range().start, chart.x_range().end);
    for sep in [y.zero.map(|z| z.0), y.inf.map(|i| i.0)].into_iter().flatten() {
        chart.draw_series(DashedLineSeries::new(vec![(xa, sep), (xb, sep)], 2, 4, grey.stroke_width(1))).map_err(e)?;
    }
    // Name the bands where they are (a log axis may put no tick in them).
    let band_font = ("sans-serif", 12).into_font().color(&grey);
    if let Some((_, at)) = y.inf {
        chart.draw_series(std::iter::once(Text::new("∞", (xa, at), band_font.clone()))).map_err(e)?;
    }
    if let Some((_, at)) = y.zero {
        chart.draw_series(std::iter::once(Text::new("0", (xa, at), band_font.clone()))).map_err(e)?;
    }
    if y.zero.is_some() {
        legend.push((Glyph::Cross, grey, "0 band: exact zeros".into()));
    }
    if y.inf.is_some() {
        legend.push((Glyph::Triangle, grey, "∞ band: wrong count, no hit".into()));
    }
    // Thresholds in a style no series has (the palette has no near-black): dark grey,
    // dashed, told apart by their dash lengths.
    for (i, (t, name)) in c.thresholds.iter().enumerate() {
        let col = RGBColor(40, 40, 40);
        let (dash, gap) = [(3, 3), (10, 4)][i % 2];
        chart.draw_series(DashedLineSeries::new(vec![(xa, *t), (xb, *t)], dash, gap, col.stroke_width(2))).map_err(e)?;
        legend.push((Glyph::Dashed, col, name.clone()));
    }
    if let Some(r) = &c.reference {
        let pts: Vec<(f64, f64)> = r.points.iter().filter_map(|&(x, v)| Some((x, y.at(v)?))).collect();
        chart.draw_series(DashedLineSeries::new(pts, 8, 5, BLACK.stroke_width(1))).map_err(e)?;
        legend.push((Glyph::Dashed, BLACK, r.name.clone()));
    }
    if let Some(f) = &c.front {
        let mut pts: Vec<(f64, f64)> = f.iter().filter_map(|&(x, v)| Some((x, y.at(v)?))).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(pts, BLACK.stroke_width(2))).map_err(e)?;
        legend.push((Glyph::Line, BLACK, "Pareto front".into()));
    }
    let n = c.series.len() as f64;
    for (i, s) in c.series.iter().enumerate() {
        let col = PALETTE[i % PALETTE.len()];
        // Points (not lines) in a band have no exact height: spread them sideways so none
        // hides another.
        let spread = (i as f64 - (n - 1.0) / 2.0) * 0.012;
        let shift = |x: f64| if log_x { x * (xb / xa).powf(spread) } else { x + spread * (xb - xa) };
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|(x, _)| x.is_finite())
            .filter_map(|&(x, v)| {
                let at = y.at(v)?;
                let in_band = v == 0.0 || v.is_infinite();
                Some((if in_band && c.mark == Mark::Points { shift(x) } else { x }, at))
            })
            .collect();
        if c.mark == Mark::Lines && pts.len() > 1 {
            chart.draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)).point_size(3)).map_err(e)?;
        } else {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 5, col.filled()))).map_err(e)?;
        }
        legend.push((if c.mark == Mark::Lines { Glyph::Line } else { Glyph::Dot }, col, s.name.clone()));
        if c.label_points {
            chart
                .draw_series(pts.iter().map(|&p| Text::new(s.name.clone(), p, ("sans-serif", 11).into_font().color(&BLACK))))
                .map_err(e)?;
        }
    }
    if !c.marks.is_empty() {
        let red = RGBColor(210, 0, 0);
        let pts: Vec<((f64, f64), &str)> = c.marks.iter().filter_map(|(x, v, l)| Some(((*x, y.at(*v)?), l.as_str()))).collect();
        chart.draw_series(pts.iter().map(|&(p, _)| TriangleMarker::new(p, 8, red.filled()))).map_err(e)?;
        chart.draw_series(pts.iter().map(|&(p, l)| Text::new(l.to_string(), p, ("sans-serif", 12).into_font().color(&red)))).map_err(e)?;
        legend.push((Glyph::Triangle, red, "regression (a step up)".into()));
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, c: &Chart) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(&c.title, ("sans-serif", 18)).map_err(e)?;
    let (w, _) = root.dim_in_pixel();
    let (plot, side) = root.split_horizontally(w as i32 - 250);
    let y = YAxis::of(c);
    let (x0, x1) = x_range(c);
    let mut b = ChartBuilder::on(&plot);
    b.margin(10).x_label_area_size(45).y_label_area_size(70);
    let mut legend = vec![];
    if c.log_x {
        body(b.build_cartesian_2d((x0..x1).log_scale(), (y.lo..y.hi).log_scale()).map_err(e)?, c, &y, &mut legend)?;
    } else {
        let xr: RangedCoordf64 = (x0..x1).into();
        body(b.build_cartesian_2d(xr, (y.lo..y.hi).log_scale()).map_err(e)?, c, &y, &mut legend)?;
    }
    // The legend, beside the plot (it never covers a point).
    let font = ("sans-serif", 12).into_font().color(&BLACK);
    for (i, (g, col, name)) in legend.iter().enumerate() {
        let yy = 14 + 18 * i as i32;
        let (x, col) = (6, *col);
        match g {
            Glyph::Dot => side.draw(&Circle::new((x + 8, yy), 5, col.filled())),
            Glyph::Line => side.draw(&PathElement::new(vec![(x, yy), (x + 16, yy)], col.stroke_width(2))),
            Glyph::Dashed => side
                .draw(&PathElement::new(vec![(x, yy), (x + 5, yy)], col.stroke_width(2)))
                .and_then(|_| side.draw(&PathElement::new(vec![(x + 10, yy), (x + 16, yy)], col.stroke_width(2)))),
            Glyph::Cross => side.draw(&Cross::new((x + 8, yy), 4, col.stroke_width(2))),
            Glyph::Triangle => side.draw(&TriangleMarker::new((x + 8, yy), 5, col.filled())),
        }
        .map_err(e)?;
        let short: String = if name.chars().count() > 34 { name.chars().take(33).chain(['…']).collect() } else { name.clone() };
        side.draw(&Text::new(short, (x + 24, yy - 7), font.clone())).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// Write `c` as `dir/<file>.png` and `.svg`.
pub fn write(dir: &Path, file: &str, c: &Chart) -> anyhow::Result<()> {
    ensure_font();
    std::fs::create_dir_all(dir)?;
    let png = dir.join(format!("{file}.png"));
    let svg = dir.join(format!("{file}.svg"));
    draw(BitMapBackend::new(&png, (1000, 560)).into_drawing_area(), c).map_err(|e| anyhow::anyhow!("{}: {e}", png.display()))?;
    draw(SVGBackend::new(&svg, (1000, 560)).into_drawing_area(), c).map_err(|e| anyhow::anyhow!("{}: {e}", svg.display()))?;
    Ok(())
}
