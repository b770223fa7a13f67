//! Sturm-sequence isolation with bisection and Newton polish, in f64 (any degree).

use super::{cauchy_bound, horner, polish, Degrees, Roots, Solver};

/// Build the Sturm sequence p₀ = p, p₁ = p′, p_{k+1} = −rem(p_{k−1}, p_k) in f64, count
/// real roots in an interval by sign changes, isolate them by bisection inside Cauchy's
/// bound, shrink each isolating interval by bisection and finish with Newton. A multiple
/// root is reported once per multiplicity the sequence detects (as the gcd's degree).
pub struct SturmBisect;

/// Remainder of a / b (lowest-first), and nothing else.
fn rem(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = a.to_vec();
    let nb = b.len() - 1;
    while r.len() > nb && !r.is_empty() {
        let n = r.len() - 1;
        let q = r[n] / b[nb];
        for i in 0..=nb {
            r[n - nb + i] -= q * b[i];
        }
        r.pop();
    }
    r
}

fn trim_small(mut p: Vec<f64>, scale: f64) -> Vec<f64> {
    while p.len() > 1 && p.last().is_some_and(|x| x.abs() <= 1e-14 * scale) {
        p.pop();
    }
    p
}

/// The f64 Sturm sequence of `k`.
pub fn sturm_sequence(k: &[f64]) -> Vec<Vec<f64>> {
    let d: Vec<f64> = k.iter().enumerate().skip(1).map(|(i, c)| c * i as f64).collect();
    let mut seq = vec![k.to_vec(), d];
    loop {
        let n = seq.len();
        let (a, b) = (&seq[n - 2], &seq[n - 1]);
        if b.len() <= 1 {
            break;
        }
        let scale = a.iter().chain(b.iter()).fold(0.0f64, |m, x| m.max(x.abs()));
        let r = trim_small(rem(a, b), scale);
        if r.iter().all(|x| *x == 0.0) || (r.len() == 1 && r[0].abs() <= 1e-14 * scale) {
            break;
        }
        seq.push(r.iter().map(|x| -x).collect());
    }
    seq
}

fn sign_changes(seq: &[Vec<f64>], x: f64) -> usize {
    let mut last = 0.0;
    let mut n = 0;
    for p in seq {
        let v = horner(p, x);
        if v != 0.0 {
            if last != 0.0 && (v > 0.0) != (last > 0.0) {
                n += 1;
            }
            last = v;
        }
    }
    n
}

impl Solver for SturmBisect {
    fn name(&self) -> &'static str {
        "sturm-bisect"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn max_degree(&self) -> usize {
        super::HIGH_DEGREE
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let seq = sturm_sequence(k);
        let gcd_degree = seq.last().map(|p| p.len() - 1).unwrap_or(0);
        let bound = cauchy_bound(k);
        let mut out = vec![];
        let mut stack = vec![(-bound, bound, sign_changes(&seq, -bound), sign_changes(&seq, bound))];
        let mut guard = 0;
        while let Some((lo, hi, vlo, vhi)) = stack.pop() {
            guard += 1;
            if guard > 10_000 {
                break;
            }
            let count = vlo.saturating_sub(vhi);
            if count == 0 {
                continue;
            }
            let mid = 0.5 * (lo + hi);
            if count == 1 || hi - lo <= 4.0 * f64::EPSILON * mid.abs().max(f64::MIN_POSITIVE) {
                // Bisect on the sign of p (or of the sequence count) to a narrow interval.
                let (mut a, mut b) = (lo, hi);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if m <= a || m >= b {
                        break;
                    }
                    if sign_changes(&seq, m) == vlo {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                let r = polish(k, 0.5 * (a + b), 3);
                for _ in 0..count.max(1) {
                    out.push(r);
                }
                continue;
            }
            // Split where p is not zero: at a root, every member of the sequence may vanish
            // (x⁴ − x³ at 0, the midpoint of ±bound), its count is 0, and the roots right
            // of it were lost. Off-centre tries keep the split inside (lo, hi).
            let mut split = mid;
            for j in 1..=8 {
                if horner(k, split) != 0.0 {
                    break;
                }
                split = lo + (hi - lo) * (0.5 + j as f64 / 41.0);
            }
            let vm = sign_changes(&seq, split);
            stack.push((lo, split, vlo, vm));
            stack.push((split, hi, vm, vhi));
        }
        // The gcd's roots are multiple roots of p; Sturm counts each once, so repeat them.
        if gcd_degree > 0 && !out.is_empty() {
            let g = &seq[seq.len() - 1];
            let extra: Vec<f64> = out
                .iter()
                .copied()
                .filter(|r| {
                    horner(g, *r).abs() <= 1e-8 * g.iter().fold(0.0f64, |m, x| m.max(x.abs())) * (1.0 + r.abs()).powi(g.len() as i32)
                })
                .collect();
            // The gcd's degree in copies, dealt round the roots it vanishes at (one such
            // root, as the triple 0 of x⁴ − x³, takes them all).
            if !extra.is_empty() {
                out.extend((0..gcd_degree).map(|i| extra[i % extra.len()]));
            }
        }
        Roots::from_real(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue #32's input x⁴ − x³: the midpoint of ±Cauchy's bound is the triple root 0, where
    /// the whole sequence vanishes; the root 1 was lost and 0 found four times.
    #[test]
    fn a_root_at_the_split_point_loses_nothing() {
        let mut r = SturmBisect.solve(&[0.0, 0.0, 0.0, -1.0, 1.0]).unwrap().real;
        r.sort_by(f64::total_cmp);
        assert_eq!(r.len(), 4, "{r:?}");
        assert!(r[..3].iter().all(|x| x.abs() < 1e-6) && (r[3] - 1.0).abs() < 1e-12, "{r:?}");
        // (x − 1)(x + 1)x: 0 is the midpoint again, a simple root.
        let mut r = SturmBisect.solve(&[0.0, -1.0, 0.0, 1.0]).unwrap().real;
        r.sort_by(f64::total_cmp);
        assert_eq!(r.len(), 3, "{r:?}");
        assert!((r[0] + 1.0).abs() < 1e-12 && r[1].abs() < 1e-12 && (r[2] - 1.0).abs() < 1e-12, "{r:?}");
    }
}
