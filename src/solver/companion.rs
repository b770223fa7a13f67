//! Eigenvalues of the balanced companion matrix (any degree).

use super::{Degrees, Roots, Solver};
use nalgebra::DMatrix;

/// The roots of a monic p are the eigenvalues of its companion matrix. The matrix is first
/// balanced (Parlett–Reinsch: diagonal similarity by powers of two until row and column
/// norms agree), which for the torus quartic cut the error from ~1e-9 to ~1e-12; then
/// nalgebra's real Schur form gives the (complex) eigenvalues.
pub struct CompanionEigen;

/// The companion matrix of the monic polynomial with lowest-first coefficients `k`.
pub fn companion(k: &[f64]) -> DMatrix<f64> {
    let n = k.len() - 1;
    let mut m = DMatrix::zeros(n, n);
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    for i in 0..n {
        m[(i, n - 1)] = -k[i] / k[n];
    }
    m
}

/// Parlett–Reinsch balancing in place, with radix 2 (exact scalings).
pub fn balance(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    let radix = 2.0f64;
    let mut done = false;
    let mut sweeps = 0;
    while !done && sweeps < 100 {
        done = true;
        sweeps += 1;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut g, mut f, s) = (r / radix, 1.0, c + r);
            while c < g {
                f *= radix;
                c *= radix * radix;
            }
            g = r * radix;
            while c > g {
                f /= radix;
                c /= radix * radix;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                for j in 0..n {
                    m[(i, j)] /= f;
                }
                for j in 0..n {
                    m[(j, i)] *= f;
                }
            }
        }
    }
}

impl Solver for CompanionEigen {
    fn name(&self) -> &'static str {
        "companion-eigen"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        if k.len() == 2 {
            return Roots::from_real(vec![-k[0] / k[1]]);
        }
        let mut m = companion(k);
        balance(&mut m);
        let ev = m.complex_eigenvalues();
        let z: Vec<(f64, f64)> = ev.iter().map(|c| (c.re, c.im)).collect();
        Roots::from_complex(&z)
    }
}
