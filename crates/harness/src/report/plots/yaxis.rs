//! The y axis of a chart: its finite range (spanning the data and the thresholds within
//! [`THRESHOLD_DECADES`] of it) and the 0 and ∞ bands, each present only when a point lies in it.

/// Decades beyond the data within which a threshold line is still drawn (and widens the axis).
pub(super) const THRESHOLD_DECADES: f64 = 2.0;

/// The smallest and largest finite value the axis spans, and the most it spans (values
/// beyond are drawn at its ends): its ends and bands stay normal and their ratio finite.
const FLOOR: f64 = 1e-290;
const CEIL: f64 = 1e290;
const SPAN: f64 = 1e280;

/// The y axis: the finite range, and where the 0 and ∞ bands are (when a point is in one).
pub(super) struct YAxis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) zero: Option<(f64, f64)>, // (separator, where zeros are drawn)
    pub(super) inf: Option<(f64, f64)>,
    /// Whether any finite positive value is drawn (else the finite ticks are not labelled).
    pub(super) finite: bool,
}

impl YAxis {
    /// The axis of the values `ys` drawn (points, reference lines, marks) and of the
    /// `thresholds` (value, legend name).
    pub(super) fn of(ys: impl Iterator<Item = f64>, thresholds: &[(f64, String)]) -> YAxis {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        let (mut zeros, mut infs) = (false, false);
        for y in ys {
            if y == 0.0 {
                zeros = true;
            } else if y.is_infinite() {
                infs = infs || y > 0.0;
            } else if y > 0.0 {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
        let finite = lo <= hi;
        if finite {
            // Thresholds near the data widen the axis to show them.
            let reach = 10f64.powf(THRESHOLD_DECADES);
            for &(t, _) in thresholds {
                if t > 0.0 && t >= lo / reach && t <= hi * reach {
                    lo = lo.min(t);
                    hi = hi.max(t);
                }
            }
        } else {
            // Nothing finite: one unlabelled decade between the bands.
            (lo, hi) = (1.0, 10.0);
        }
        // The axis stays within [FLOOR, CEIL] and spans at most SPAN: plotters' log axis
        // counts its decades as ln(end/start), and a hunt's ratios from 1e-320 to 1e300 made
        // end/start overflow to ∞, so its key-point loop never ended. Values beyond are drawn
        // at the axis's ends.
        (lo, hi) = (lo.clamp(FLOOR, CEIL), hi.clamp(FLOOR, CEIL));
        lo = lo.max(hi / SPAN);
        if lo == hi {
            (lo, hi) = (lo / 10.0, hi * 10.0);
        }
        let (lo, hi) = (lo / 2.0, hi * 2.0);
        YAxis {
            lo: if zeros { lo / 30.0 } else { lo },
            hi: if infs { hi * 30.0 } else { hi },
            zero: zeros.then_some((lo / 2.0, lo / 8.0)),
            inf: infs.then_some((hi * 2.0, hi * 8.0)),
            finite,
        }
    }

    /// Where a value is drawn (None: not drawn).
    pub(super) fn at(&self, y: f64) -> Option<f64> {
        if y.is_nan() || y < 0.0 || y == f64::NEG_INFINITY {
            None
        } else if y == 0.0 {
            self.zero.map(|z| z.1)
        } else if y.is_infinite() {
            self.inf.map(|i| i.1)
        } else {
            Some(y.clamp(self.zero.map_or(self.lo, |z| z.0), self.inf.map_or(self.hi, |i| i.0)))
        }
    }

    /// A tick's label: none inside a band (each band is named once, by its own text) or on
    /// an axis with no finite value.
    pub(super) fn label(&self, v: f64) -> String {
        let in_band = self.inf.is_some_and(|(s, _)| v > s) || self.zero.is_some_and(|(s, _)| v < s);
        if in_band || !self.finite {
            String::new()
        } else {
            format!("{v:.0e}")
        }
    }

    /// Whether a threshold at t lies on the finite part of the axis.
    pub(super) fn shows(&self, t: f64) -> bool {
        t >= self.lo && t <= self.hi && self.inf.is_none_or(|(s, _)| t < s) && self.zero.is_none_or(|(s, _)| t > s)
    }
}
