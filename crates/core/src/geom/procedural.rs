//! Procedural surfaces (§1.4): a blend, the smooth union of two spheres.
//!
//! F(P) = −k ln(e^{−d₁/k} + e^{−d₂/k}), with dᵢ = |P − cᵢ| − rᵢ the signed distance to
//! sphere i. F is smooth for k > 0, tends to min(d₁, d₂) as k → 0, and is 1-Lipschitz:
//! ∇F = w₁∇d₁ + w₂∇d₂ with weights wᵢ ≥ 0 summing to 1 and |∇dᵢ| = 1. So F can be
//! sphere traced: stepping by F(P)/LIPSCHITZ never crosses the surface.

use nalgebra::{Matrix3, Vector3};
use num_dual::DualNum;

/// The smooth union of two spheres (§1.4).
#[derive(Debug, Clone, PartialEq)]
pub struct Blend {
    /// The first sphere's centre.
    pub c1: [f64; 3],
    /// The first sphere's radius.
    pub r1: f64,
    /// The second sphere's centre.
    pub c2: [f64; 3],
    /// The second sphere's radius.
    pub r2: f64,
    /// Blend radius k > 0.
    pub k: f64,
}

impl Blend {
    /// |∇F| ≤ 1 everywhere (see module docs).
    pub const LIPSCHITZ: f64 = 1.0;

    /// The smooth union of the spheres (c1, r1) and (c2, r2) with blend radius k.
    pub fn two_spheres(c1: [f64; 3], r1: f64, c2: [f64; 3], r2: f64, k: f64) -> Self {
        Blend { c1, r1, c2, r2, k }
    }

    fn dist<D: DualNum<Primitive = f64> + Copy>(p: [D; 3], c: [f64; 3], r: f64) -> D {
        let (dx, dy, dz) = (p[0] - c[0], p[1] - c[1], p[2] - c[2]);
        (dx * dx + dy * dy + dz * dz).sqrt() - r
    }

    /// F(P), evaluated as m − k ln(e^{−(d₁−m)/k} + e^{−(d₂−m)/k}) with m = min(d₁, d₂)
    /// so that the exponentials never overflow; mathematically the same F.
    pub fn eval<D: DualNum<Primitive = f64> + Copy>(&self, p: [D; 3]) -> D {
        let d1 = Self::dist(p, self.c1, self.r1);
        let d2 = Self::dist(p, self.c2, self.r2);
        let m = if d1.re() <= d2.re() { d1 } else { d2 };
        let e1 = (-(d1 - m) / self.k).exp();
        let e2 = (-(d2 - m) / self.k).exp();
        m - (e1 + e2).ln() * self.k
    }

    fn parts(&self, p: &Vector3<f64>) -> [(f64, Vector3<f64>, f64); 2] {
        [(self.c1, self.r1), (self.c2, self.r2)].map(|(c, r)| {
            let d = p - Vector3::from(c);
            let n = d.norm();
            (n - r, d / n, n)
        })
    }

    fn weights(&self, d: [f64; 2]) -> [f64; 2] {
        let m = d[0].min(d[1]);
        let e = [(-(d[0] - m) / self.k).exp(), (-(d[1] - m) / self.k).exp()];
        let s = e[0] + e[1];
        [e[0] / s, e[1] / s]
    }

    /// Hand-derived ∇F = Σ wᵢ uᵢ with uᵢ = (P − cᵢ)/|P − cᵢ| (2.1).
    pub fn grad_analytic(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let parts = self.parts(p);
        let w = self.weights([parts[0].0, parts[1].0]);
        parts[0].1 * w[0] + parts[1].1 * w[1]
    }

    /// Hand-derived hess F = Σ wᵢ (I − uᵢuᵢᵀ)/|P − cᵢ| − (Σ wᵢ uᵢuᵢᵀ − ∇F∇Fᵀ)/k.
    pub fn hess_analytic(&self, p: &Vector3<f64>) -> Matrix3<f64> {
        let parts = self.parts(p);
        let w = self.weights([parts[0].0, parts[1].0]);
        let g = self.grad_analytic(p);
        let mut h = Matrix3::zeros();
        let mut uu = Matrix3::zeros();
        for (wi, (_, u, n)) in w.iter().zip(parts.iter()) {
            h += (Matrix3::identity() - u * u.transpose()) * (wi / n);
            uu += u * u.transpose() * *wi;
        }
        h - (uu - g * g.transpose()) / self.k
    }
}
