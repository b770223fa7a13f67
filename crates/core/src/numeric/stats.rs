//! Error statistics. Quantiles follow Hyndman & Fan's definition 8 (median-unbiased, the
//! definition statrs implements): h = (n + 1/3)τ + 1/3, then linear interpolation between
//! the order statistics x₍⌊h⌋₎ and x₍⌊h⌋+1₎ — but only between finite ones. An error can be
//! +∞ (a wrong hit or root count); a quantile whose rank reaches an infinite order
//! statistic with non-zero weight is +∞ itself, never an interpolation against a cap.
//! NaN errors count as +∞.

/// n, max, p99 and median of a set of errors.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Summary {
    /// How many errors.
    pub n: usize,
    /// The largest.
    pub max: f64,
    /// The 99th percentile.
    pub p99: f64,
    /// The median.
    pub median: f64,
}

fn fix(x: f64) -> f64 {
    if x.is_nan() {
        f64::INFINITY
    } else {
        x
    }
}

/// The τ-quantile of ascending `sorted` data by definition 8, +∞ when the rank falls on +∞.
pub fn quantile_sorted(sorted: &[f64], tau: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n as f64 + 1.0 / 3.0) * tau + 1.0 / 3.0;
    if h <= 1.0 {
        return sorted[0];
    }
    if h >= n as f64 {
        return sorted[n - 1];
    }
    let lo = h.floor() as usize; // 1-based rank
    let frac = h - lo as f64;
    let (a, b) = (sorted[lo - 1], sorted[lo]);
    if frac == 0.0 {
        return a;
    }
    if a.is_infinite() || b.is_infinite() {
        return f64::INFINITY;
    }
    a + frac * (b - a)
}

/// The τ-quantile of `data` (any order; NaN counts as +∞).
pub fn quantile(data: &[f64], tau: f64) -> f64 {
    let mut v: Vec<f64> = data.iter().copied().map(fix).collect();
    v.sort_by(f64::total_cmp);
    quantile_sorted(&v, tau)
}

/// Summarize `errors` (NaN is treated as +∞).
pub fn summarize(errors: &[f64]) -> Summary {
    if errors.is_empty() {
        return Summary { n: 0, max: f64::NAN, p99: f64::NAN, median: f64::NAN };
    }
    let mut v: Vec<f64> = errors.iter().copied().map(fix).collect();
    v.sort_by(f64::total_cmp);
    Summary { n: v.len(), max: v.iter().copied().fold(0.0, f64::max), p99: quantile_sorted(&v, 0.99), median: quantile_sorted(&v, 0.5) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::statistics::{Data, OrderStatistics};

    #[test]
    fn quantiles_match_statrs_on_finite_data() {
        let v: Vec<f64> = (1..=100).map(|i| i as f64).collect();
        let s = summarize(&v);
        assert_eq!(s.max, 100.0);
        assert_eq!(s.median, 50.5);
        // Definition 8: h = (100 + 1/3)·0.99 + 1/3 = 99.66 → 99 + 0.66·(100 − 99)
        assert!((s.p99 - 99.663333).abs() < 1e-5, "{}", s.p99);
        for n in [1usize, 2, 3, 7, 50, 333] {
            let d: Vec<f64> = (0..n).map(|i| ((i * 7919) % 101) as f64 * 0.37).collect();
            let mut st = Data::new(d.clone());
            for tau in [0.0, 0.1, 0.5, 0.9, 0.99, 1.0] {
                let (a, b) = (quantile(&d, tau), st.quantile(tau));
                assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "n {n} τ {tau}: {a} vs statrs {b}");
            }
        }
    }

    #[test]
    fn a_rank_on_infinity_is_infinity_never_a_huge_number() {
        // 100 errors, 2 of them ∞: the p99 rank 99.66 interpolates x99 = ∞ and x100 = ∞.
        let mut v: Vec<f64> = (1..=98).map(|i| i as f64 * 1e-16).collect();
        v.extend([f64::INFINITY, f64::NAN]);
        let s = summarize(&v);
        assert_eq!(s.p99, f64::INFINITY);
        assert_eq!(s.max, f64::INFINITY);
        assert!(s.median < 1e-13);
        // One ∞ in 100: the p99 rank sits between x99 (finite) and x100 = ∞ → ∞, not 1e308.
        let mut w: Vec<f64> = (1..=99).map(|i| i as f64).collect();
        w.push(f64::INFINITY);
        assert_eq!(summarize(&w).p99, f64::INFINITY);
        assert_eq!(quantile(&w, 0.5), 50.5);
        assert!(summarize(&[]).median.is_nan());
    }
}
