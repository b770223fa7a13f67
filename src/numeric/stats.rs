//! Error statistics. Quantiles are statrs' `OrderStatistics::quantile`, which is
//! Hyndman & Fan's definition 8 (median-unbiased): h = (n + 1/3)τ + 1/3, linear
//! interpolation between the order statistics ⌊h⌋ and ⌊h⌋+1. Non-finite errors count as +∞.

use statrs::statistics::{Data, OrderStatistics};

/// n, max, p99 and median of a set of errors.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Summary {
    pub n: usize,
    pub max: f64,
    pub p99: f64,
    pub median: f64,
}

fn fix(x: f64) -> f64 {
    if x.is_nan() {
        f64::INFINITY
    } else {
        x
    }
}

/// Summarize `errors` (NaN is treated as +∞).
pub fn summarize(errors: &[f64]) -> Summary {
    if errors.is_empty() {
        return Summary {
            n: 0,
            max: f64::NAN,
            p99: f64::NAN,
            median: f64::NAN,
        };
    }
    // statrs interpolates, and ∞ − ∞ is NaN: cap at f64::MAX for the quantiles, restore ∞ after.
    let capped: Vec<f64> = errors.iter().map(|e| fix(*e).min(f64::MAX)).collect();
    let mut d = Data::new(capped);
    let back = |x: f64| if x >= f64::MAX { f64::INFINITY } else { x };
    Summary {
        n: errors.len(),
        max: errors.iter().copied().map(fix).fold(0.0, f64::max),
        p99: back(d.quantile(0.99)),
        median: back(d.median()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles() {
        let v: Vec<f64> = (1..=100).map(|i| i as f64).collect();
        let s = summarize(&v);
        assert_eq!(s.max, 100.0);
        assert_eq!(s.median, 50.5);
        // Definition 8: h = (100 + 1/3)·0.99 + 1/3 = 99.66 → 99 + 0.66·(100 − 99)
        assert!((s.p99 - 99.663333).abs() < 1e-5, "{}", s.p99);
        let s = summarize(&[1.0, f64::INFINITY, f64::NAN]);
        assert_eq!(s.max, f64::INFINITY);
        assert_eq!(s.median, f64::INFINITY);
    }
}
