//! Independent closed-form answers, evaluated in double-double (twofloat, ~32 digits)
//! from the exact f64 inputs, so that errors near 1e-16 can be measured.
//!
//! Every function is generic over [`Real`]; `surfbench` calls it with [`Dd`]
//! (double-double) for references and the tests also call it with f64.
//!
//! H is given together with the unit normal it refers to (κ = x″·n, see `curvature`).

use crate::numeric::dd::{Dd, Real};
use nalgebra::Vector3;

/// A closed-form reference surface.
#[derive(Debug, Clone, PartialEq)]
pub enum ClosedForm {
    /// K = 1/r², H = 1/r for the inward normal.
    Sphere {
        /// The centre.
        center: [f64; 3],
        /// The radius.
        r: f64,
    },
    /// With ρ = √(x² + y²) = R + r cos v: K = cos v / (r(R + r cos v)) = (ρ − R)/(r² ρ),
    /// H = (R + 2r cos v)/(2r(R + r cos v)) = (2ρ − R)/(2rρ), for the normal towards the tube's centre line.
    Torus {
        /// R, the distance from the axis to the tube's centre circle.
        major: f64,
        /// r, the tube's radius.
        minor: f64,
    },
    /// x²/a² + y²/b² + z²/c² = 1, with h² = x²/a⁴ + y²/b⁴ + z²/c⁴:
    /// K = 1/(a²b²c² h⁴), H = (a² + b² + c² − x² − y² − z²)/(2a²b²c² h³), inward normal.
    Ellipsoid {
        /// The semi-axis along x.
        a: f64,
        /// The semi-axis along y.
        b: f64,
        /// The semi-axis along z.
        c: f64,
    },
    /// x² + y² = r²: K = 0, H = 1/(2r), inward normal.
    Cylinder {
        /// The radius.
        r: f64,
    },
    /// x² + y² = k² z²: K = 0, H = 1/(2ρ√(1 + k²)) with ρ = √(x² + y²), normal towards the axis.
    Cone {
        /// The slope k of x² + y² = k²z².
        k: f64,
    },
    /// K = H = 0; normal n.
    Plane {
        /// The unit normal.
        n: [f64; 3],
    },
    /// xyz = 1 as the graph z = f(x, y) = 1/(xy) (Monge form):
    /// K = (f_xx f_yy − f_xy²)/W⁴, H = ((1 + f_x²) f_yy − 2 f_x f_y f_xy + (1 + f_y²) f_xx)/(2W³),
    /// W = √(1 + f_x² + f_y²), for the normal (−f_x, −f_y, 1)/W.
    CubicXyz,
}

/// A reference value: K, H for the unit normal `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// The Gaussian curvature K.
    pub k: f64,
    /// The mean curvature H.
    pub h: f64,
    /// Unit normal (rounded from double-double); H refers to it.
    pub n: Vector3<f64>,
}

impl Reference {
    /// The principal-curvature scale κ_max = |H| + √max(H² − K, 0) = max(|κ₁|, |κ₂|).
    pub fn kmax(&self) -> f64 {
        self.h.abs() + (self.h * self.h - self.k).max(0.0).sqrt()
    }

    /// H for the unit normal `m` instead: H changes sign with the normal.
    pub fn h_for(&self, m: &Vector3<f64>) -> f64 {
        if self.n.dot(m) < 0.0 {
            -self.h
        } else {
            self.h
        }
    }
}

fn c<F: Real>(x: f64) -> F {
    F::of(x)
}

fn unit<F: Real>(v: [F; 3]) -> Vector3<f64> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    Vector3::new((v[0] / n).to_f64(), (v[1] / n).to_f64(), (v[2] / n).to_f64())
}

impl ClosedForm {
    /// The reference at point `p` (assumed on the surface), in the number type `F`.
    pub fn eval<F: Real>(&self, p: &Vector3<f64>) -> (F, F, Vector3<f64>) {
        let (x, y, z) = (c::<F>(p[0]), c::<F>(p[1]), c::<F>(p[2]));
        let one = F::of(1.0);
        let zero = F::of(0.0);
        let two = c::<F>(2.0);
        match self {
            ClosedForm::Sphere { center, r } => {
                let r = c::<F>(*r);
                let d = [c::<F>(center[0]) - x, c::<F>(center[1]) - y, c::<F>(center[2]) - z];
                (one / (r * r), one / r, unit(d))
            }
            ClosedForm::Torus { major, minor } => {
                let (big, r) = (c::<F>(*major), c::<F>(*minor));
                let rho = (x * x + y * y).sqrt();
                let k = (rho - big) / (r * r * rho);
                let h = (two * rho - big) / (two * r * rho);
                // Tube centre line point nearest p: (R x/ρ, R y/ρ, 0).
                let d = [big * x / rho - x, big * y / rho - y, -z];
                (k, h, unit(d))
            }
            ClosedForm::Ellipsoid { a, b, c: cc } => {
                let (a2, b2, c2) = (c::<F>(a * a), c::<F>(b * b), c::<F>(cc * cc));
                let h2 = x * x / (a2 * a2) + y * y / (b2 * b2) + z * z / (c2 * c2);
                let abc2 = a2 * b2 * c2;
                let k = one / (abc2 * h2 * h2);
                let h = (a2 + b2 + c2 - x * x - y * y - z * z) / (two * abc2 * h2 * h2.sqrt());
                (k, h, unit([-x / a2, -y / b2, -z / c2]))
            }
            ClosedForm::Cylinder { r } => (zero, one / (two * c::<F>(*r)), unit([-x, -y, zero])),
            ClosedForm::Cone { k } => {
                let k = c::<F>(*k);
                let rho = (x * x + y * y).sqrt();
                (zero, one / (two * rho * (one + k * k).sqrt()), unit([-x, -y, k * k * z]))
            }
            ClosedForm::Plane { n } => (zero, zero, unit([c::<F>(n[0]), c::<F>(n[1]), c::<F>(n[2])])),
            ClosedForm::CubicXyz => {
                let fx = -one / (x * x * y);
                let fy = -one / (x * y * y);
                let fxx = two / (x * x * x * y);
                let fyy = two / (x * y * y * y);
                let fxy = one / (x * x * y * y);
                let w2 = one + fx * fx + fy * fy;
                let w = w2.sqrt();
                let k = (fxx * fyy - fxy * fxy) / (w2 * w2);
                let h = ((one + fx * fx) * fyy - two * fx * fy * fxy + (one + fy * fy) * fxx) / (two * w2 * w);
                (k, h, unit([-fx, -fy, one]))
            }
        }
    }

    /// The double-double reference, rounded to f64.
    pub fn reference(&self, p: &Vector3<f64>) -> Reference {
        let (k, h, n) = self.eval::<Dd>(p);
        Reference { k: k.to_f64(), h: h.to_f64(), n }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipsoid_reduces_to_sphere() {
        let p = Vector3::new(0.6, 0.0, 0.8) * 2.0;
        let e = ClosedForm::Ellipsoid { a: 2.0, b: 2.0, c: 2.0 }.reference(&p);
        let s = ClosedForm::Sphere { center: [0.0; 3], r: 2.0 }.reference(&p);
        assert!((e.k - s.k).abs() < 1e-16 && (e.h - s.h).abs() < 1e-16);
        assert!((e.n - s.n).norm() < 1e-16);
    }

    #[test]
    fn torus_outer_equator() {
        // v = 0: K = 1/(r(R + r)), H = (R + 2r)/(2r(R + r)).
        let (big, r) = (3.0, 1.0);
        let t = ClosedForm::Torus { major: big, minor: r }.reference(&Vector3::new(4.0, 0.0, 0.0));
        assert_eq!(t.k, 1.0 / 4.0);
        assert_eq!(t.h, 5.0 / 8.0);
        assert_eq!(t.n, Vector3::new(-1.0, 0.0, 0.0));
    }

    #[test]
    fn double_double_is_more_accurate_than_f64() {
        let p = Vector3::new(0.1, 0.2, 0.3);
        let s = ClosedForm::Sphere { center: [0.0; 3], r: 3.0 };
        let (k, _, _) = s.eval::<Dd>(&p);
        assert!(k.lo() != 0.0, "1/9 is not a dyadic rational, so the low word is non-zero");
        let (kf, _, _) = s.eval::<f64>(&p);
        assert_eq!(kf, k.to_f64());
    }
}
