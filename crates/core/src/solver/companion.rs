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
            if !(c.is_finite() && r.is_finite()) {
                continue; // an overflowed row or column: nothing to balance against
            }
            let (mut g, mut f, s) = (r / radix, 1.0, c + r);
            // Each loop moves c by a factor 4 towards r; 1100 steps span the f64 range.
            let mut steps = 0;
            while c < g && steps < 1100 {
                f *= radix;
                c *= radix * radix;
                steps += 1;
            }
            g = r * radix;
            while c > g && steps < 2200 {
                f /= radix;
                c /= radix * radix;
                steps += 1;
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

/// H·M·H with H = I − 2vvᵀ/vᵀv the reflection along a fixed pseudo-random v (seed `k`):
/// an orthogonal similarity, so the eigenvalues are M's.
fn reflected(m: &DMatrix<f64>, k: u64) -> DMatrix<f64> {
    let n = m.nrows();
    let mut state = 0x9e37_79b9_7f4a_7c15u64.wrapping_mul(k);
    let v = nalgebra::DVector::from_fn(n, |_, _| {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    });
    let h = DMatrix::identity(n, n) - (&v * v.transpose()) * (2.0 / v.dot(&v));
    &h * m * &h
}

impl Solver for CompanionEigen {
    /// Every root, a complex pair as both members.
    fn all_roots(&self) -> bool {
        true
    }
    fn name(&self) -> &'static str {
        "companion-eigen"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        self.try_solve_exact_degree(k).unwrap_or_default()
    }
    /// nalgebra's Schur iteration has no cap of its own (x⁸ + x⁴ + 1 loops forever): at
    /// most 100·n QR sweeps, else "did not converge".
    fn try_solve_exact_degree(&self, k: &[f64]) -> Result<Roots, super::SolveError> {
        if k.len() == 2 {
            return Ok(Roots::from_real(vec![-k[0] / k[1]]));
        }
        let n = k.len() - 1;
        let mut m = companion(k);
        if m.iter().any(|x| !x.is_finite()) {
            return Err(super::SolveError::NoConvergence {
                solver: self.name().into(),
                why: "the companion matrix has non-finite entries (coefficients ratios overflow)".into(),
            });
        }
        balance(&mut m);
        // nalgebra's shifts have no exceptional ones (LAPACK's): on a companion matrix whose
        // roots have equal modulus (x⁴ + x² + 1, x²⁰ − 1) the iteration cycles. Then the
        // matrix is rotated by an orthogonal similarity (a Householder reflection from a
        // fixed vector): the same eigenvalues (backward-stable, an error of order ε‖M‖), a
        // matrix whose Hessenberg form no longer cycles. Up to three reflections are tried.
        let mut tried = m.clone();
        for attempt in 0..4 {
            if let Some(schur) = nalgebra::linalg::Schur::try_new(tried.clone(), f64::EPSILON, 100 * n) {
                let z: Vec<(f64, f64)> = schur.complex_eigenvalues().iter().map(|c| (c.re, c.im)).collect();
                return Ok(Roots::from_complex(&z));
            }
            tried = reflected(&m, attempt + 1);
        }
        Err(super::SolveError::NoConvergence {
            solver: self.name().into(),
            why: format!("the Schur iteration of the {n}×{n} companion matrix did not converge in {} sweeps, nor after three orthogonal similarities", 100 * n),
        })
    }
}
