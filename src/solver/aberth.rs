//! Aberth–Ehrlich simultaneous iteration (any degree).

use super::{Degrees, Roots, Solver};
use nalgebra::Complex;

type C64 = Complex<f64>;

/// All n roots at once: z_k ← z_k − w_k / (1 − w_k Σ_{j≠k} 1/(z_k − z_j)) with
/// w_k = p(z_k)/p′(z_k), from starting points on a circle (radius |c₀/cₙ|^{1/n}, capped
/// by Cauchy's bound, rotated off the real axis). A root stops moving once |p(z_k)| is
/// within the rounding error of evaluating p there (4ε Σ|c_i||z_k|^i, a backward-error
/// test) or its correction is below 4ε|z_k|; at most 500 sweeps. A root is reported real when |im z| ≤ 8ε·|z| (8 ulps), else complex.
pub struct Aberth;

fn eval(k: &[f64], z: C64) -> (C64, C64) {
    let (mut p, mut d) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    for &c in k.iter().rev() {
        d = d * z + p;
        p = p * z + c;
    }
    (p, d)
}

impl Solver for Aberth {
    fn name(&self) -> &'static str {
        "aberth"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let n = k.len() - 1;
        // A radius that adapts to the roots' scale: the geometric mean |c0/cn|^(1/n), capped by Cauchy.
        let cb = super::cauchy_bound(k);
        let gm = if k[0] != 0.0 {
            (k[0] / k[n]).abs().powf(1.0 / n as f64)
        } else {
            cb / 2.0
        };
        let r = gm.min(cb).max(f64::MIN_POSITIVE);
        let mut z: Vec<C64> = (0..n)
            .map(|j| C64::from_polar(r, 2.0 * std::f64::consts::PI * j as f64 / n as f64 + 0.4))
            .collect();
        let mut done = vec![false; n];
        let abs_k: Vec<f64> = k.iter().map(|c| c.abs()).collect();
        for _ in 0..500 {
            let mut converged = true;
            for i in 0..n {
                if done[i] {
                    continue;
                }
                let (p, d) = eval(k, z[i]);
                let bound = 4.0
                    * f64::EPSILON
                    * abs_k.iter().rev().fold(0.0, |acc, c| acc * z[i].norm() + c);
                if p.norm() <= bound {
                    done[i] = true;
                    continue;
                }
                let w = p / d;
                let s: C64 = (0..n)
                    .filter(|&j| j != i)
                    .map(|j| C64::new(1.0, 0.0) / (z[i] - z[j]))
                    .sum();
                let step = w / (C64::new(1.0, 0.0) - w * s);
                if !step.re.is_finite() || !step.im.is_finite() {
                    continue;
                }
                z[i] -= step;
                if step.norm() > 4.0 * f64::EPSILON * z[i].norm() {
                    converged = false;
                } else {
                    done[i] = true;
                }
            }
            if converged {
                break;
            }
        }
        let mut real = vec![];
        let mut complex = vec![];
        for (i, c) in z.iter().enumerate() {
            let partner = (0..n)
                .filter(|&j| j != i)
                .any(|j| (z[j] - c.conj()).norm() < c.im.abs());
            if c.im.abs() <= 8.0 * f64::EPSILON * c.norm() || !partner {
                real.push(c.re);
            } else {
                complex.push((c.re, c.im));
            }
        }
        real.sort_by(f64::total_cmp);
        Roots { real, complex }
    }
}
