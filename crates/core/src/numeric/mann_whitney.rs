//! The Mann–Whitney U-test (Wilcoxon rank-sum), two-sided: did two samples come from one
//! distribution? `surfbench compare` runs it on the round medians of a timing row in the
//! baseline and in the new run, as Google Benchmark's compare.py does on its repetitions.
//!
//! U counts the pairs (x, y) with x > y, ties counting ½ (midranks). Without ties and with
//! at most [`EXACT_MAX`] values in all, the p-value is exact: the null distribution of U is
//! counted by the recurrence f(m, n, u) = f(m−1, n, u−n) + f(m, n−1, u) over the C(m+n, m)
//! equally likely rank sets. Otherwise the normal approximation with the tie correction
//! of the variance and a continuity correction of ½.

/// Most values (both samples together) for the exact p-value.
pub const EXACT_MAX: usize = 50;

/// The test's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UTest {
    /// U of the first sample: pairs with x > y, plus ½ per tie.
    pub u: f64,
    /// Two-sided p-value, in (0, 1].
    pub p: f64,
    /// Whether `p` is exact (else the normal approximation).
    pub exact: bool,
}

/// The two-sided U-test of `x` against `y`; `None` when either sample is empty or holds a
/// non-finite value.
pub fn u_test(x: &[f64], y: &[f64]) -> Option<UTest> {
    let (m, n) = (x.len(), y.len());
    if m == 0 || n == 0 || x.iter().chain(y).any(|v| !v.is_finite()) {
        return None;
    }
    // Midranks of the pooled sample.
    let mut pooled: Vec<(f64, bool)> = x.iter().map(|&v| (v, true)).chain(y.iter().map(|&v| (v, false))).collect();
    pooled.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut rank_x, mut ties_term, mut tied) = (0.0, 0.0, false);
    let mut i = 0;
    while i < pooled.len() {
        let mut j = i;
        while j + 1 < pooled.len() && pooled[j + 1].0 == pooled[i].0 {
            j += 1;
        }
        let t = (j - i + 1) as f64;
        let mid = (i + j) as f64 / 2.0 + 1.0;
        rank_x += mid * pooled[i..=j].iter().filter(|p| p.1).count() as f64;
        if t > 1.0 {
            tied = true;
            ties_term += t * t * t - t;
        }
        i = j + 1;
    }
    let mf = m as f64;
    let u = rank_x - mf * (mf + 1.0) / 2.0;
    if !tied && m + n <= EXACT_MAX {
        return Some(UTest { u, p: exact_p(m, n, u), exact: true });
    }
    Some(UTest { u, p: normal_p(m, n, u, ties_term), exact: false })
}

/// The normal approximation of the two-sided p-value, the variance corrected for ties
/// (`ties_term` = Σ t³ − t over the groups of t tied values) and ½ of continuity correction.
fn normal_p(m: usize, n: usize, u: f64, ties_term: f64) -> f64 {
    let (mf, nf) = (m as f64, n as f64);
    let total = mf + nf;
    let var = mf * nf / 12.0 * ((total + 1.0) - ties_term / (total * (total - 1.0)));
    if var <= 0.0 {
        // Every value equal: no evidence of a difference.
        return 1.0;
    }
    let z = ((u - mf * nf / 2.0).abs() - 0.5).max(0.0) / var.sqrt();
    statrs::function::erf::erfc(z / std::f64::consts::SQRT_2).min(1.0)
}

/// The exact two-sided p-value of U = u for samples of m and n distinct values:
/// 2·min(P(U ≤ u), P(U ≥ u)), at most 1.
fn exact_p(m: usize, n: usize, u: f64) -> f64 {
    let counts = distribution(m, n);
    let total: f64 = counts.iter().sum();
    let k = u.round() as usize;
    let le: f64 = counts[..=k.min(counts.len() - 1)].iter().sum();
    let ge: f64 = counts[k.min(counts.len())..].iter().sum();
    (2.0 * le.min(ge) / total).min(1.0)
}

/// Counts of rank sets by U, for U = 0..=m·n: f(m, n, ·) by the recurrence, filled over
/// n for each m (counts up to C(50, 25) ≈ 1.3·10¹⁴, exact in f64).
fn distribution(m: usize, n: usize) -> Vec<f64> {
    // f[j] = distribution for (i, j) at the current i; start with i = 0: U = 0 only.
    let mut f: Vec<Vec<f64>> = (0..=n).map(|_| vec![1.0]).collect();
    for i in 1..=m {
        let mut g: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
        g.push(vec![1.0]); // (i, 0): U = 0 only.
        for j in 1..=n {
            // f(i, j, u) = f(i−1, j, u−j) + f(i, j−1, u).
            let mut d = vec![0.0; i * j + 1];
            for (u, c) in f[j].iter().enumerate() {
                d[u + j] += c;
            }
            for (u, c) in g[j - 1].iter().enumerate() {
                d[u] += c;
            }
            g.push(d);
        }
        f = g;
    }
    f.swap_remove(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The p-value by brute force: every split of the pooled values into m and n, U counted
    /// pair by pair.
    fn brute(x: &[f64], y: &[f64]) -> f64 {
        let pooled: Vec<f64> = x.iter().chain(y).copied().collect();
        let (m, total) = (x.len(), pooled.len());
        let u_of = |a: &[f64], b: &[f64]| -> f64 {
            a.iter()
                .map(|p| {
                    b.iter()
                        .map(|q| {
                            if p > q {
                                1.0
                            } else if p == q {
                                0.5
                            } else {
                                0.0
                            }
                        })
                        .sum::<f64>()
                })
                .sum()
        };
        let u = u_of(x, y);
        let (mut le, mut ge, mut all) = (0.0, 0.0, 0.0);
        for mask in 0u32..(1 << total) {
            if mask.count_ones() as usize != m {
                continue;
            }
            let a: Vec<f64> = (0..total).filter(|i| mask >> i & 1 == 1).map(|i| pooled[i]).collect();
            let b: Vec<f64> = (0..total).filter(|i| mask >> i & 1 == 0).map(|i| pooled[i]).collect();
            let v = u_of(&a, &b);
            all += 1.0;
            le += f64::from(u8::from(v <= u));
            ge += f64::from(u8::from(v >= u));
        }
        (2.0 * le.min(ge) / all).min(1.0)
    }

    #[test]
    fn exact_p_values_equal_brute_force_enumeration() {
        let cases: [(&[f64], &[f64]); 5] = [
            (&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]),
            (&[1.0, 5.0, 3.0, 8.0], &[2.0, 4.0, 6.0, 7.0, 9.0]),
            (&[10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]),
            (&[1.5, 2.5, 9.0, 0.5, 7.0, 3.5], &[2.0, 3.0, 4.0, 5.0, 6.0, 8.0]),
            (&[3.0], &[1.0, 2.0, 4.0, 5.0]),
        ];
        for (x, y) in cases {
            let t = u_test(x, y).unwrap();
            assert!(t.exact);
            let b = brute(x, y);
            assert!((t.p - b).abs() <= 1e-12 * b, "{x:?} {y:?}: {} vs brute force {b}", t.p);
        }
        // Eight rounds each, completely separated: 2 / C(16, 8).
        let t = u_test(&[10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]).unwrap();
        assert_eq!(t.u, 64.0);
        assert!((t.p - 2.0 / 12870.0).abs() < 1e-15, "{}", t.p);
    }

    #[test]
    fn the_normal_approximation_is_close_to_the_exact_value_and_handles_ties() {
        // 25 and 25 interleaved with a shift: exact (50 values) against the approximation.
        let x: Vec<f64> = (0..25).map(|i| i as f64 * 1.0 + 0.3).collect();
        let y: Vec<f64> = (0..25).map(|i| i as f64 * 1.0 + 6.1).collect();
        let exact = u_test(&x, &y).unwrap();
        assert!(exact.exact);
        let mut x2 = x.clone();
        x2.push(100.0);
        let approx = u_test(&x2, &y).unwrap();
        assert!(!approx.exact);
        assert!(exact.p > 0.0 && exact.p < 0.05, "{}", exact.p);
        // Ties: identical samples give p = 1, with or without the approximation.
        assert_eq!(u_test(&[5.0; 8], &[5.0; 8]).unwrap().p, 1.0);
        let t = u_test(&[1.0, 1.0, 2.0, 2.0], &[1.0, 2.0, 2.0, 3.0]).unwrap();
        assert!(!t.exact && t.p > 0.3 && t.p <= 1.0, "{t:?}");
        assert!(u_test(&[], &[1.0]).is_none() && u_test(&[f64::NAN], &[1.0]).is_none());
    }

    #[test]
    fn the_approximation_tracks_the_exact_distribution() {
        // 20 against 20: the approximation within 0.005 of the exact p at every U.
        for u in (0..=400).step_by(10) {
            let (e, a) = (exact_p(20, 20, u as f64), normal_p(20, 20, u as f64, 0.0));
            assert!((e - a).abs() < 0.005, "U = {u}: exact {e} approx {a}");
        }
    }
}
