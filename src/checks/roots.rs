//! How a solver's or a method's roots compare with the certified reference: the relative error
//! of matched roots (∞ for a wrong count) and the missed and spurious roots.

/// How a solver's real roots compare with a reference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RootErrors {
    /// Largest relative error |t − t_ref| / max(|t_ref|, scale) over matched roots; +∞ when
    /// the counts differ.
    pub max_rel: f64,
    pub count_ok: bool,
    /// Reference roots with no found root within `MATCH` relative.
    pub missed: usize,
    /// Found roots with no reference root within `MATCH` relative.
    pub spurious: usize,
}

/// Relative distance within which a found root "is" a reference root for classification.
pub const MATCH: f64 = 1e-6;

/// Compare `found` with `reference` (both with multiplicity).
pub fn compare(found: &[f64], reference: &[f64], scale: f64) -> RootErrors {
    let mut f: Vec<f64> = found.to_vec();
    f.sort_by(f64::total_cmp);
    let rel = |a: f64, r: f64| (a - r).abs() / r.abs().max(scale).max(f64::MIN_POSITIVE);
    let count_ok = f.len() == reference.len();
    let max_rel = if count_ok {
        f.iter()
            .zip(reference)
            .map(|(a, r)| rel(*a, *r))
            .fold(0.0, f64::max)
    } else {
        f64::INFINITY
    };
    // Greedy matching for classification.
    let mut used = vec![false; f.len()];
    let mut missed = 0;
    for r in reference {
        let best = f
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .min_by(|a, b| rel(*a.1, *r).total_cmp(&rel(*b.1, *r)));
        match best {
            Some((i, a)) if rel(*a, *r) <= MATCH => used[i] = true,
            _ => missed += 1,
        }
    }
    let spurious = used.iter().filter(|u| !**u).count();
    RootErrors {
        max_rel: if max_rel.is_nan() {
            f64::INFINITY
        } else {
            max_rel
        },
        count_ok,
        missed,
        spurious,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_classifies() {
        let e = compare(&[1.0, 2.0 + 1e-12], &[1.0, 2.0], 0.0);
        assert!(e.count_ok && e.missed == 0 && e.spurious == 0 && e.max_rel < 1e-11);
        let e = compare(&[1.0], &[1.0, 2.0], 0.0);
        assert!(!e.count_ok && e.missed == 1 && e.max_rel.is_infinite());
        let e = compare(&[1.0, 5.0], &[1.0], 0.0);
        assert_eq!((e.missed, e.spurious), (0, 1));
    }
}
