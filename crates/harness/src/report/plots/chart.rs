//! One chart (SVG and PNG, plotters, text in the vendored DejaVu Sans): series of points on
//! a log y axis, with the values a log axis cannot show drawn in labelled bands — exact
//! zeros in a `0` band at the bottom, ∞ (a wrong count, no hit) in an `∞` band at the top,
//! each only when a point lies in it — and optional threshold lines, a reference slope, a
//! Pareto front and point labels.
//!
//! Drawn for a page as narrow as a phone's: 640 px wide with 13–19 px text (legible when
//! the SVG is scaled to 400 px), the legend below the plot, one entry per drawn series. The
//! y axis spans the data (thresholds within two decades of it are drawn, the others are
//! named in the legend as off the axis); a series with nothing to draw has no legend entry;
//! a series hidden exactly under another is drawn dashed on top and its entry says so;
//! a point label that would overprint another is left out (the legend names the series).

use super::yaxis::YAxis;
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

pub(crate) const PALETTE: [RGBColor; 10] = [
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

/// Width of every chart, px.
pub const WIDTH: u32 = 640;
/// Height of the plot area (axes included), px; the title above and the legend below add to it.
const PLOT_HEIGHT: u32 = 420;
const LEGEND_ROW: i32 = 22;
const TITLE_LINE: i32 = 24;
/// Characters of a title line (19 px text in 640 px).
const TITLE_CHARS: usize = 58;
/// Characters of a legend entry (16 px text).
const LEGEND_CHARS: usize = 66;

/// One named series of (x, y) points; y may be 0 or +∞ (drawn in their bands), NaN is skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its legend name.
    pub name: String,
    /// Its (x, y) points.
    pub points: Vec<(f64, f64)>,
}

/// Lines through the points, or points only (fewer than five x values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// Lines through the points.
    Lines,
    /// Points only.
    Points,
}

/// A chart to draw.
#[derive(Debug, Clone)]
pub struct Chart {
    /// The title.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// A logarithmic x axis.
    pub log_x: bool,
    /// x values are Unix seconds, labelled as dates (the history plots).
    pub x_dates: bool,
    /// The series drawn.
    pub series: Vec<Series>,
    /// Lines or points.
    pub mark: Mark,
    /// Horizontal threshold lines, with their legend names.
    pub thresholds: Vec<(f64, String)>,
    /// A dashed reference line (e.g. an O(h²) slope).
    pub reference: Option<Series>,
    /// The Pareto front, drawn as a black line through its points.
    pub front: Option<Vec<(f64, f64)>>,
    /// Write each series' name beside its points (where it overprints nothing).
    pub label_points: bool,
    /// Marked points (x, y, label), drawn as red triangles: the regressions of a trend.
    pub marks: Vec<(f64, f64, String)>,
}

impl Chart {
    /// A chart of `series`, log y, linear x, no thresholds.
    pub fn new(title: impl Into<String>, x_label: &str, y_label: &str, series: Vec<Series>) -> Chart {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            x_dates: false,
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

fn x_range(c: &Chart) -> (f64, f64) {
    let xs = c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).filter(|x| x.is_finite() && (!c.log_x || *x > 0.0));
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in xs {
        x0 = x0.min(x);
        x1 = x1.max(x);
    }
    if !(x0 < x1) {
        let m = if x0.is_finite() { x0 } else { 1.0 };
        return if c.log_x {
            (m / 10.0, m * 10.0)
        } else if c.x_dates {
            (m - 43_200.0, m + 43_200.0)
        } else {
            (m - 1.0, m + 1.0)
        };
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

/// A legend entry's glyph.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Glyph {
    Dot,
    Line,
    Dashed,
    Cross,
    Triangle,
}

/// A series as it is drawn: its colour, its points on the axis, and the earlier series it
/// coincides with exactly (then it is drawn dashed on top, and its legend entry says so).
struct Drawn {
    colour: RGBColor,
    name: String,
    points: Vec<(f64, f64)>,
    under: Option<String>,
}

/// What is drawn, decided before drawing (so the legend's height is known).
struct Plan {
    y: YAxis,
    x: (f64, f64),
    series: Vec<Drawn>,
    legend: Vec<(Glyph, RGBColor, String)>,
}

fn plan(c: &Chart) -> Plan {
    let ys = c
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter(|p| p.0.is_finite()).map(|p| p.1))
        .chain(c.reference.iter().flat_map(|s| s.points.iter().map(|p| p.1)))
        .chain(c.marks.iter().map(|m| m.1));
    let y = YAxis::of(ys, &c.thresholds);
    let x = x_range(c);
    let mut series: Vec<Drawn> = vec![];
    for (i, s) in c.series.iter().enumerate() {
        let points: Vec<(f64, f64)> =
            s.points.iter().filter(|(x, _)| x.is_finite() && (!c.log_x || *x > 0.0)).filter_map(|&(x, v)| Some((x, y.at(v)?))).collect();
        if points.is_empty() {
            continue;
        }
        let under = series.iter().find(|d| d.points == points).map(|d| d.name.clone());
        series.push(Drawn { colour: PALETTE[i % PALETTE.len()], name: s.name.clone(), points, under });
    }
    let grey = RGBColor(150, 150, 150);
    let mut legend = vec![];
    let drawn = |v: f64| series.iter().any(|d| d.points.iter().any(|p| p.1 == v));
    if let Some((_, at)) = y.zero {
        if drawn(at) {
            legend.push((Glyph::Cross, grey, "0 band: exact zeros".to_string()));
        }
    }
    if let Some((_, at)) = y.inf {
        if drawn(at) {
            legend.push((Glyph::Triangle, grey, "∞ band: wrong count, no hit".to_string()));
        }
    }
    for (t, name) in &c.thresholds {
        let where_ = if y.shows(*t) {
            ""
        } else if *t > y.hi || y.inf.is_some_and(|(s, _)| *t >= s) {
            " (above the axis)"
        } else {
            " (below the axis)"
        };
        legend.push((Glyph::Dashed, RGBColor(40, 40, 40), format!("{name}{where_}")));
    }
    if let Some(r) = &c.reference {
        legend.push((Glyph::Dashed, BLACK, r.name.clone()));
    }
    if c.front.as_ref().is_some_and(|f| !f.is_empty()) {
        legend.push((Glyph::Line, BLACK, "Pareto front (its points ringed)".to_string()));
    }
    for d in &series {
        let glyph = if c.mark == Mark::Lines && d.points.len() > 1 { Glyph::Line } else { Glyph::Dot };
        let name = match &d.under {
            Some(u) => format!("{} (the same points as {u}: dashed on top)", d.name),
            None => d.name.clone(),
        };
        legend.push((if d.under.is_some() { Glyph::Dashed } else { glyph }, d.colour, name));
    }
    if !c.marks.is_empty() {
        legend.push((Glyph::Triangle, RGBColor(210, 0, 0), "regression (a step up)".to_string()));
    }
    Plan { y, x, series, legend }
}

/// A date (Unix seconds) as `YYYY-MM-DD`, or `MM-DD HH:MM` on an axis of under two days.
fn date_label(secs: f64, span: f64) -> String {
    let t = crate::rows::env::rfc3339(secs.max(0.0) as u64);
    if span < 2.0 * 86_400.0 {
        format!("{} {}", &t[5..10], &t[11..16])
    } else {
        t[..10].to_string()
    }
}

/// Does box `a` overlap box `b` (x0, y0, x1, y1 in pixels)?
fn overlaps(a: (i32, i32, i32, i32), b: (i32, i32, i32, i32)) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

fn body<'a, DB, X>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, plotters::coord::combinators::LogCoord<f64>>>,
    c: &Chart,
    p: &Plan,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let (log_x, dates, y) = (c.log_x, c.x_dates, &p.y);
    let span = p.x.1 - p.x.0;
    // Few distinct x values (a short sweep): one tick per value.
    let xs: std::collections::HashSet<u64> = c.series.iter().flat_map(|s| s.points.iter().map(|p| p.0.to_bits())).collect();
    let ticks = if dates {
        5
    } else if !log_x && xs.len() <= 12 {
        xs.len().max(2)
    } else {
        8
    };
    chart
        .configure_mesh()
        .x_labels(ticks)
        .light_line_style(RGBColor(238, 238, 238))
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 15))
        .y_label_formatter(&|v: &f64| y.label(*v))
        .x_label_formatter(&|v: &f64| {
            if dates {
                date_label(*v, span)
            } else if log_x {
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
    // Name the bands where they are (their ticks carry no label).
    let band_font = ("sans-serif", 20).into_font().color(&RGBColor(110, 110, 110));
    if let Some((_, at)) = y.inf {
        chart.draw_series(std::iter::once(Text::new("∞", (xa, at), band_font.clone()))).map_err(e)?;
    }
    if let Some((_, at)) = y.zero {
        chart.draw_series(std::iter::once(Text::new("0", (xa, at), band_font.clone()))).map_err(e)?;
    }
    // Thresholds in a style no series has (the palette has no near-black): dark grey,
    // dashed, told apart by their dash lengths.
    for (i, (t, _)) in c.thresholds.iter().enumerate() {
        if !y.shows(*t) {
            continue;
        }
        let (dash, gap) = [(3, 3), (10, 4)][i % 2];
        chart.draw_series(DashedLineSeries::new(vec![(xa, *t), (xb, *t)], dash, gap, RGBColor(40, 40, 40).stroke_width(2))).map_err(e)?;
    }
    if let Some(r) = &c.reference {
        let pts: Vec<(f64, f64)> = r.points.iter().filter_map(|&(x, v)| Some((x, y.at(v)?))).collect();
        chart.draw_series(DashedLineSeries::new(pts, 8, 5, BLACK.stroke_width(1))).map_err(e)?;
    }
    // The front's points where they are drawn (a point in a band is spread sideways).
    let on_front =
        |q: (f64, f64)| c.front.as_ref().is_some_and(|f| f.iter().any(|&(x, v)| x.to_bits() == q.0.to_bits() && y.at(v) == Some(q.1)));
    let mut front: Vec<(f64, f64)> = vec![];
    let n = p.series.len() as f64;
    // Every drawn point's place (label boxes must not cover a point), then the labels.
    let mut taken: Vec<(i32, i32, i32, i32)> = vec![];
    let mut placed: Vec<(String, Vec<(f64, f64)>)> = vec![];
    for (i, d) in p.series.iter().enumerate() {
        let col = d.colour;
        // Points (not lines) in a band have no exact height: spread them sideways so none
        // hides another.
        let spread = (i as f64 - (n - 1.0) / 2.0) * 0.012;
        let shift = |x: f64| if log_x { x * (xb / xa).powf(spread) } else { x + spread * (xb - xa) };
        let in_band = |v: f64| y.zero.is_some_and(|z| z.1 == v) || y.inf.is_some_and(|z| z.1 == v);
        let pts: Vec<(f64, f64)> =
            d.points.iter().map(|&(x, v)| (if in_band(v) && c.mark == Mark::Points { shift(x) } else { x }, v)).collect();
        front.extend(d.points.iter().zip(&pts).filter(|(q, _)| on_front(**q)).map(|(_, s)| *s));
        if c.mark == Mark::Lines && pts.len() > 1 {
            // Markers only where the eye can tell them apart (a CDF is a curve).
            let size = if pts.len() <= 40 { 3 } else { 0 };
            if d.under.is_some() {
                chart.draw_series(DashedLineSeries::new(pts.clone(), 6, 4, col.stroke_width(2))).map_err(e)?;
            } else {
                chart.draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)).point_size(size)).map_err(e)?;
            }
        } else {
            let r = if d.under.is_some() { 3 } else { 5 };
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, r, col.filled()))).map_err(e)?;
            for q in &pts {
                let (px, py) = chart.backend_coord(q);
                taken.push((px - 6, py - 6, px + 6, py + 6));
            }
        }
        placed.push((d.name.clone(), pts));
    }
    if !front.is_empty() {
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        // A ring round each front point (a front of one point is then still seen).
        chart.draw_series(front.iter().map(|&q| Circle::new(q, 9, BLACK.stroke_width(2)))).map_err(e)?;
        chart.draw_series(LineSeries::new(front, BLACK.stroke_width(2))).map_err(e)?;
    }
    if c.label_points {
        let font = ("sans-serif", 13).into_font().color(&BLACK);
        let (right, down) = chart.plotting_area().get_pixel_range();
        let pixels = chart.plotting_area().strip_coord_spec();
        for (name, pts) in &placed {
            for &q in pts {
                let (px, py) = chart.backend_coord(&q);
                let w = (name.chars().count() as f64 * 7.4) as i32;
                // Right of the point, else left of it; neither: the legend names it.
                let spots = [(px + 8, py - 15, px + 8 + w, py), (px - 8 - w, py - 15, px - 8, py)];
                let Some(b) = spots.into_iter().find(|b| b.0 >= right.start && b.2 <= right.end && !taken.iter().any(|t| overlaps(*t, *b)))
                else {
                    continue;
                };
                taken.push(b);
                pixels.draw(&Text::new(name.clone(), (b.0 - right.start, b.1 + 1 - down.start), font.clone())).map_err(e)?;
            }
        }
    }
    if !c.marks.is_empty() {
        let red = RGBColor(210, 0, 0);
        let pts: Vec<((f64, f64), &str)> = c.marks.iter().filter_map(|(x, v, l)| Some(((*x, y.at(*v)?), l.as_str()))).collect();
        chart.draw_series(pts.iter().map(|&(p, _)| TriangleMarker::new(p, 8, red.filled()))).map_err(e)?;
        chart.draw_series(pts.iter().map(|&(p, l)| Text::new(l.to_string(), p, ("sans-serif", 12).into_font().color(&red)))).map_err(e)?;
    }
    Ok(())
}

/// Split a title into lines of at most `max` characters, at spaces.
fn wrap(t: &str, max: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for w in t.split_whitespace() {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && last.chars().count() + 1 + w.chars().count() > max {
            lines.push(w.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(w);
        }
    }
    lines
}

/// The canvas size of `c` with its plan: the title lines, the plot, the legend rows.
fn size(c: &Chart, p: &Plan) -> (u32, u32) {
    let title = wrap(&c.title, TITLE_CHARS).len() as i32 * TITLE_LINE + 10;
    (WIDTH, (title + PLOT_HEIGHT as i32 + 8 + p.legend.len() as i32 * LEGEND_ROW + 6) as u32)
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, c: &Chart, p: &Plan) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let lines = wrap(&c.title, TITLE_CHARS);
    for (i, l) in lines.iter().enumerate() {
        root.draw(&Text::new(l.clone(), (12, 8 + TITLE_LINE * i as i32), ("sans-serif", 19).into_font().color(&BLACK))).map_err(e)?;
    }
    let title_h = lines.len() as i32 * TITLE_LINE + 10;
    let (_, rest) = root.split_vertically(title_h);
    let (plot, side) = rest.split_vertically(PLOT_HEIGHT);
    let (x0, x1) = p.x;
    let y = &p.y;
    let mut b = ChartBuilder::on(&plot);
    b.margin(10).margin_right(18).x_label_area_size(48).y_label_area_size(70);
    if c.log_x {
        body(b.build_cartesian_2d((x0..x1).log_scale(), (y.lo..y.hi).log_scale()).map_err(e)?, c, p)?;
    } else {
        let xr: RangedCoordf64 = (x0..x1).into();
        body(b.build_cartesian_2d(xr, (y.lo..y.hi).log_scale()).map_err(e)?, c, p)?;
    }
    // The legend, below the plot (it never covers a point), one entry per row.
    let font = ("sans-serif", 16).into_font().color(&BLACK);
    for (i, (g, col, name)) in p.legend.iter().enumerate() {
        let yy = 12 + LEGEND_ROW * i as i32;
        let (x, col) = (14, *col);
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
        let short: String =
            if name.chars().count() > LEGEND_CHARS { name.chars().take(LEGEND_CHARS - 1).chain(['…']).collect() } else { name.clone() };
        side.draw(&Text::new(short, (x + 26, yy - 8), font.clone())).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// Write `c` as `dir/<file>.svg` and `.png`.
pub fn write(dir: &Path, file: &str, c: &Chart) -> anyhow::Result<()> {
    ensure_font();
    std::fs::create_dir_all(dir)?;
    let p = plan(c);
    let dims = size(c, &p);
    let png = dir.join(format!("{file}.png"));
    let svg = dir.join(format!("{file}.svg"));
    draw(SVGBackend::new(&svg, dims).into_drawing_area(), c, &p).map_err(|e| anyhow::anyhow!("{}: {e}", svg.display()))?;
    draw(BitMapBackend::new(&png, dims).into_drawing_area(), c, &p).map_err(|e| anyhow::anyhow!("{}: {e}", png.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(series: Vec<Series>) -> Chart {
        Chart::new("t", "x", "y", series)
    }

    /// A hunt's ratios from 1e-320 to 1e300 once made plotters' log axis count
    /// ln(end/start) = ∞ decades, and its key points looped forever: the axis now stays
    /// within [1e-290, 1e290] and spans at most 1e280, the values beyond drawn at its ends.
    #[test]
    fn subnormal_and_huge_values_keep_the_axis_finite() {
        let c = chart(vec![Series { name: "a".into(), points: vec![(1.0, 1e-320), (2.0, 1e-3), (3.0, 1e300), (4.0, 0.0)] }]);
        let p = plan(&c);
        assert!(p.y.lo > 0.0 && (p.y.hi / p.y.lo).is_finite() && p.y.hi / p.y.lo < 1e300, "{} to {}", p.y.lo, p.y.hi);
        assert!(p.y.at(1e-320).is_some_and(|y| y >= p.y.lo) && p.y.at(1e300).is_some_and(|y| y <= p.y.hi));
        let dir = std::env::temp_dir().join(format!("surfbench-chart-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        write(&dir, "subnormal", &c).unwrap();
        assert!(dir.join("subnormal.svg").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_axis_spans_the_data_and_bands_appear_only_with_points_in_them() {
        // Every point ∞ (Wilkinson-20): no finite decade is labelled, the thresholds are off
        // the axis and say so, and the ∞ band is in the legend.
        let mut c = chart(vec![Series { name: "a".into(), points: vec![(10.0, f64::INFINITY), (20.0, f64::INFINITY)] }]);
        c.thresholds = vec![(1e-12, "1e-12".into())];
        let p = plan(&c);
        assert!(!p.y.finite && p.y.label(3.0).is_empty());
        assert!(p.y.hi / p.y.lo < 1e4, "{} decades drawn", (p.y.hi / p.y.lo).log10());
        assert!(p.legend.iter().any(|l| l.2.contains("∞ band")) && p.legend.iter().any(|l| l.2 == "1e-12 (below the axis)"));
        // No tick inside a band is labelled (one "∞", drawn once as the band's name).
        let (_, at) = p.y.inf.unwrap();
        assert!(p.y.label(at).is_empty() && p.y.label(at * 2.0).is_empty());
        // Finite data near a threshold: the axis reaches it.
        let mut c = chart(vec![Series { name: "a".into(), points: vec![(1.0, 1e-14), (2.0, 1e-13)] }]);
        c.thresholds = vec![(1e-12, "1e-12".into()), (1e-6, "1e-6".into())];
        let p = plan(&c);
        assert!(p.y.shows(1e-12) && !p.y.shows(1e-6) && p.y.zero.is_none() && p.y.inf.is_none());
        assert!(p.legend.iter().any(|l| l.2 == "1e-6 (above the axis)"));
    }

    #[test]
    fn only_drawn_series_have_entries_and_coincident_ones_are_marked() {
        let same = vec![(1.0, 1e-3), (2.0, 1e-2)];
        let c = chart(vec![
            Series { name: "a".into(), points: same.clone() },
            Series { name: "nothing".into(), points: vec![(f64::NAN, 1.0), (1.0, f64::NAN)] },
            Series { name: "b".into(), points: same },
        ]);
        let p = plan(&c);
        let names: Vec<&str> = p.legend.iter().map(|l| l.2.as_str()).collect();
        assert_eq!(names, ["a", "b (the same points as a: dashed on top)"]);
        assert_eq!(p.legend[1].0, Glyph::Dashed);
    }

    #[test]
    fn titles_wrap_at_spaces() {
        let t = "Speed against accuracy: wilkinson-20 (no front: every solver has a wrong, missed or spurious root)";
        let l = wrap(t, TITLE_CHARS);
        assert!(l.len() == 2 && l.iter().all(|x| x.chars().count() <= TITLE_CHARS), "{l:?}");
        assert_eq!(l.join(" "), t);
    }
}
