//! The colour bar of the error images (`images/legend.png`): log10 of the relative t error
//! from −17 to 0 with labelled ticks, and the colours of missed, spurious and no hits.

use crate::checks::images::{ramp, BACKGROUND, LOG_RANGE, MISSED, SPURIOUS};
use plotters::prelude::*;
use std::path::Path;

/// Draw the colour bar into `path` (PNG).
pub fn write(path: &Path) -> anyhow::Result<()> {
    super::chart::write_font();
    let root = BitMapBackend::new(path, (760, 92)).into_drawing_area();
    let p = path.display().to_string();
    let e = |x: DrawingAreaErrorKind<<BitMapBackend as DrawingBackend>::ErrorType>| anyhow::anyhow!("{p}: {x}");
    root.fill(&WHITE).map_err(e)?;
    let (x0, x1, top, h) = (40i32, 560i32, 22i32, 22i32);
    let n = (x1 - x0) as usize;
    for i in 0..n {
        let c = ramp(i as f64 / (n - 1) as f64);
        root.draw(&Rectangle::new([(x0 + i as i32, top), (x0 + i as i32 + 1, top + h)], RGBColor(c[0], c[1], c[2]).filled())).map_err(e)?;
    }
    root.draw(&Rectangle::new([(x0, top), (x1, top + h)], BLACK.stroke_width(1))).map_err(e)?;
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    root.draw(&Text::new("log10 relative t error of the nearest hit", (x0, 3), font.clone())).map_err(e)?;
    let (lo, hi) = LOG_RANGE;
    let mut k = lo;
    while k <= hi + 1e-9 {
        let x = x0 + ((k - lo) / (hi - lo) * (x1 - x0) as f64).round() as i32;
        root.draw(&PathElement::new(vec![(x, top + h), (x, top + h + 5)], BLACK.stroke_width(1))).map_err(e)?;
        root.draw(&Text::new(format!("1e{}", k as i32), (x - 14, top + h + 8), ("sans-serif", 11).into_font().color(&BLACK))).map_err(e)?;
        k += if hi - lo > 10.0 { 2.0 } else { 1.0 };
    }
    for (i, (c, name)) in [(MISSED, "missed"), (SPURIOUS, "spurious"), (BACKGROUND, "no hit")].iter().enumerate() {
        let y = 8 + 26 * i as i32;
        let x = 590;
        root.draw(&Rectangle::new([(x, y), (x + 16, y + 16)], RGBColor(c[0], c[1], c[2]).filled())).map_err(e)?;
        root.draw(&Rectangle::new([(x, y), (x + 16, y + 16)], BLACK.stroke_width(1))).map_err(e)?;
        root.draw(&Text::new(*name, (x + 22, y + 2), font.clone())).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}
