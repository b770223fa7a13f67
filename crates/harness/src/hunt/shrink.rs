//! Shrinking a failing ray, the way proptest shrinks: each of its eight numbers in turn is
//! made simpler while the ray still fails (ratio > 1): first 0 (t_max: ∞), then its
//! significand cut to the fewest bits that keep the failure (1, 2, 4, … 32 bits kept,
//! rounded to nearest), then its exponent brought toward 1 (|x| ≥ 1 halved, < 1 doubled)
//! while it fails. Passes repeat until nothing changes (at most 4). A direction cut to few
//! bits is dyadic. The result fails by construction: every accepted step was evaluated.

use super::{Evaluator, RayInput};

/// x with only its `bits` leading significand bits (rounded to nearest; 0 stays 0).
pub fn cut_bits(x: f64, bits: u32) -> f64 {
    if x == 0.0 || !x.is_finite() || bits >= 52 {
        return x;
    }
    let drop = 52 - bits;
    let b = x.to_bits();
    let half = 1u64 << (drop - 1);
    let r = (b + half) & !((1u64 << drop) - 1);
    f64::from_bits(r)
}

/// The simplest failing ray found from `r` (which fails), and the evaluations it took.
pub fn shrink(ev: &Evaluator, r: &RayInput) -> (RayInput, usize) {
    let mut cur = *r;
    let mut evals = 0;
    let fails = |x: &RayInput, evals: &mut usize| -> bool {
        *evals += 1;
        ev.score(x).is_some_and(|s| s.ratio > 1.0)
    };
    for _ in 0..4 {
        let before = cur;
        for i in 0..8 {
            let x = cur.numbers()[i];
            let simple = if i == 7 { f64::INFINITY } else { 0.0 };
            if x.to_bits() != simple.to_bits() && fails(&cur.with(i, simple), &mut evals) {
                cur = cur.with(i, simple);
                continue;
            }
            for bits in [0, 1, 2, 4, 8, 16, 32] {
                let y = cut_bits(x, bits);
                if y.to_bits() == x.to_bits() {
                    break;
                }
                if fails(&cur.with(i, y), &mut evals) {
                    cur = cur.with(i, y);
                    break;
                }
            }
            for _ in 0..64 {
                let x = cur.numbers()[i];
                if x == 0.0 || !x.is_finite() || x.abs() == 1.0 {
                    break;
                }
                let y = if x.abs() > 1.0 { x * 0.5 } else { x * 2.0 };
                if !fails(&cur.with(i, y), &mut evals) {
                    break;
                }
                cur = cur.with(i, y);
            }
        }
        if cur == before {
            break;
        }
    }
    (cur, evals)
}

#[cfg(test)]
mod tests {
    use super::cut_bits;

    #[test]
    fn cutting_bits_keeps_the_leading_ones_rounded() {
        assert_eq!(cut_bits(1.75, 0), 2.0);
        assert_eq!(cut_bits(1.75, 1), 2.0);
        assert_eq!(cut_bits(1.625, 2), 1.75);
        assert_eq!(cut_bits(-3.0, 0), -4.0);
        assert_eq!(cut_bits(0.1, 52), 0.1);
        assert_eq!(cut_bits(0.0, 3), 0.0);
    }
}
