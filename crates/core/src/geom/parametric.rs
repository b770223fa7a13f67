//! Parametric surfaces P(s, t) (§1.2), each written once, generic over the number type,
//! with hand-derived partials P_s, P_t, P_ss, P_st, P_tt beside them (`jet_analytic`),
//! tested against automatic differentiation.

use crate::geom::affine::Affine;
use nalgebra::Vector3;
use num_dual::DualNum;
use std::f64::consts::TAU;

/// P and its partial derivatives: P_s, P_t, P_ss, P_st, P_tt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet2 {
    /// P(s, t).
    pub p: Vector3<f64>,
    /// ∂P/∂s.
    pub ps: Vector3<f64>,
    /// ∂P/∂t.
    pub pt: Vector3<f64>,
    /// ∂²P/∂s².
    pub pss: Vector3<f64>,
    /// ∂²P/∂s∂t.
    pub pst: Vector3<f64>,
    /// ∂²P/∂t².
    pub ptt: Vector3<f64>,
}

/// A space curve D(s), for the generalized cylinder, cone and ruled surface (exercises 2–4).
#[derive(Debug, Clone, PartialEq)]
pub enum Curve {
    /// D(s) = c + a cos s + b sin s, s in [0, 2π]: a planar ellipse (a circle when a ⟂ b, |a| = |b|).
    Ellipse {
        /// The centre.
        center: [f64; 3],
        /// The first semi-axis vector (the point at s = 0, from the centre).
        a: [f64; 3],
        /// The second semi-axis vector (the point at s = π/2, from the centre).
        b: [f64; 3],
    },
    /// D(s) = Σ c_k s^k, s in [−1, 1]. Planar when the c_k (k ≥ 1) span at most a plane.
    Poly {
        /// The coefficients of D(s) = Σ cᵢ sⁱ, lowest power first.
        coeffs: Vec<[f64; 3]>,
    },
    /// D(s) = (r cos s, r sin s, pitch·s), s in [0, 2π]: not planar.
    Helix {
        /// The radius.
        r: f64,
        /// The rise per turn along z.
        pitch: f64,
    },
}

impl Curve {
    /// D(s), generic over the number type (dual numbers give D′ and D″).
    pub fn eval<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> [D; 3] {
        match self {
            Curve::Ellipse { center, a, b } => {
                let (c, sn) = (s.cos(), s.sin());
                std::array::from_fn(|i| c * a[i] + sn * b[i] + center[i])
            }
            Curve::Poly { coeffs } => std::array::from_fn(|i| {
                let mut acc = D::from(0.0);
                for c in coeffs.iter().rev() {
                    acc = acc * s + c[i];
                }
                acc
            }),
            Curve::Helix { r, pitch } => [s.cos() * *r, s.sin() * *r, s * *pitch],
        }
    }

    /// D(s), D′(s), D″(s), hand-derived.
    pub fn jet(&self, s: f64) -> [Vector3<f64>; 3] {
        match self {
            Curve::Ellipse { center, a, b } => {
                let (a, b) = (Vector3::from(*a), Vector3::from(*b));
                let (c, sn) = (s.cos(), s.sin());
                [Vector3::from(*center) + a * c + b * sn, -a * sn + b * c, -a * c - b * sn]
            }
            Curve::Poly { coeffs } => {
                let mut out = [Vector3::zeros(); 3];
                for (k, c) in coeffs.iter().enumerate() {
                    let c = Vector3::from(*c);
                    let k = k as i32;
                    out[0] += c * s.powi(k);
                    if k >= 1 {
                        out[1] += c * (k as f64) * s.powi(k - 1);
                    }
                    if k >= 2 {
                        out[2] += c * ((k * (k - 1)) as f64) * s.powi(k - 2);
                    }
                }
                out
            }
            Curve::Helix { r, pitch } => [
                Vector3::new(r * s.cos(), r * s.sin(), pitch * s),
                Vector3::new(-r * s.sin(), r * s.cos(), *pitch),
                Vector3::new(-r * s.cos(), -r * s.sin(), 0.0),
            ],
        }
    }

    /// The parameter interval.
    pub fn domain(&self) -> [f64; 2] {
        match self {
            Curve::Poly { .. } => [-1.0, 1.0],
            _ => [0.0, TAU],
        }
    }
}

/// A parametric surface P(s, t) (§1.2).
#[derive(Debug, Clone, PartialEq)]
pub enum Parametric {
    /// The lecture's rational sphere of radius r (§1.2, exercise 6ii):
    /// P = (2rs, 2rt, r(1 − s² − t²)) / (1 + s² + t²). P_s × P_t points outward.
    RationalSphere {
        /// The radius.
        r: f64,
    },
    /// P = ((R + r cos t) cos s, (R + r cos t) sin s, r sin t). P_s × P_t points outward.
    Torus {
        /// R, the distance from the axis to the tube's centre circle.
        major: f64,
        /// r, the tube's radius.
        minor: f64,
    },
    /// Generalized cylinder C(s,t) = D(s) + t v (exercise 2), t in [−1, 1].
    Cylinder {
        /// The directrix D(s).
        curve: Curve,
        /// The direction v of C(s, t) = D(s) + t·v.
        v: [f64; 3],
    },
    /// Generalized cone C(s,t) = (1 − t) D(s) + t Q (exercise 3), t in [0, 0.9] (the apex t = 1 is singular).
    Cone {
        /// The directrix D(s).
        curve: Curve,
        /// The apex Q of C(s, t) = (1 − t)·D(s) + t·Q.
        apex: [f64; 3],
    },
    /// Ruled surface R(s,t) = (1 − t) U₁(s) + t U₂(s) (exercise 4), t in [0, 1].
    Ruled {
        /// The curve U1(s) at t = 0.
        u1: Curve,
        /// The curve U2(s) at t = 1.
        u2: Curve,
    },
    /// Bicubic Bézier patch Σ Bᵢ(s) Bⱼ(t) P_ij on [0, 1]², control points `ctrl[i][j]`.
    Bezier {
        /// The 4 × 4 control points of the bicubic patch.
        ctrl: [[[f64; 3]; 4]; 4],
    },
    /// A deformed surface S_new(s,t) = S_old(s,t)·M (1.2).
    Deformed {
        /// The original surface S_old.
        base: Box<Parametric>,
        /// The map M: S_new = S_old·M (1.2).
        map: Affine,
    },
}

fn bernstein<D: DualNum<Primitive = f64> + Copy>(u: D) -> [D; 4] {
    let v = D::from(1.0) - u;
    [v * v * v, u * v * v * 3.0, u * u * v * 3.0, u * u * u]
}

/// Cubic Bernstein basis and its first two derivatives.
fn bernstein_jet(u: f64) -> [[f64; 4]; 3] {
    let v = 1.0 - u;
    [
        [v * v * v, 3.0 * u * v * v, 3.0 * u * u * v, u * u * u],
        [-3.0 * v * v, 3.0 * v * v - 6.0 * u * v, 6.0 * u * v - 3.0 * u * u, 3.0 * u * u],
        [6.0 * v, -12.0 * v + 6.0 * u, 6.0 * v - 12.0 * u, 6.0 * u],
    ]
}

impl Parametric {
    /// P(s, t) for any dual number type ((1.2) for `Deformed`).
    pub fn eval<D: DualNum<Primitive = f64> + Copy>(&self, s: D, t: D) -> [D; 3] {
        match self {
            Parametric::RationalSphere { r } => {
                let w = s * s + t * t + 1.0;
                [s * (2.0 * r) / w, t * (2.0 * r) / w, (D::from(1.0) - s * s - t * t) * *r / w]
            }
            Parametric::Torus { major, minor } => {
                let rho = t.cos() * *minor + *major;
                [rho * s.cos(), rho * s.sin(), t.sin() * *minor]
            }
            Parametric::Cylinder { curve, v } => {
                let d = curve.eval(s);
                std::array::from_fn(|i| d[i] + t * v[i])
            }
            Parametric::Cone { curve, apex } => {
                let d = curve.eval(s);
                std::array::from_fn(|i| d[i] * (D::from(1.0) - t) + t * apex[i])
            }
            Parametric::Ruled { u1, u2 } => {
                let (a, b) = (u1.eval(s), u2.eval(s));
                std::array::from_fn(|i| a[i] * (D::from(1.0) - t) + b[i] * t)
            }
            Parametric::Bezier { ctrl } => {
                let (bs, bt) = (bernstein(s), bernstein(t));
                std::array::from_fn(|k| {
                    let mut acc = D::from(0.0);
                    for i in 0..4 {
                        for j in 0..4 {
                            acc += bs[i] * bt[j] * ctrl[i][j][k];
                        }
                    }
                    acc
                })
            }
            Parametric::Deformed { base, map } => {
                let p = base.eval(s, t);
                std::array::from_fn(|j| p[0] * map.m[(0, j)] + p[1] * map.m[(1, j)] + p[2] * map.m[(2, j)] + map.m[(3, j)])
            }
        }
    }

    /// P(s, t) at f64 parameters.
    pub fn point(&self, s: f64, t: f64) -> Vector3<f64> {
        Vector3::from(self.eval(s, t))
    }

    /// Hand-derived P, P_s, P_t, P_ss, P_st, P_tt.
    pub fn jet_analytic(&self, s: f64, t: f64) -> Jet2 {
        let p = self.point(s, t);
        match self {
            Parametric::RationalSphere { r } => {
                let w = 1.0 + s * s + t * t;
                let (w2, w3) = (w * w, w * w * w);
                let k = 2.0 * r;
                Jet2 {
                    p,
                    ps: Vector3::new(k * (1.0 / w - 2.0 * s * s / w2), -2.0 * k * s * t / w2, -4.0 * r * s / w2),
                    pt: Vector3::new(-2.0 * k * s * t / w2, k * (1.0 / w - 2.0 * t * t / w2), -4.0 * r * t / w2),
                    pss: Vector3::new(
                        k * (-6.0 * s / w2 + 8.0 * s * s * s / w3),
                        k * t * (-2.0 / w2 + 8.0 * s * s / w3),
                        r * (-4.0 / w2 + 16.0 * s * s / w3),
                    ),
                    pst: Vector3::new(
                        k * (-2.0 * t / w2 + 8.0 * s * s * t / w3),
                        k * (-2.0 * s / w2 + 8.0 * s * t * t / w3),
                        r * 16.0 * s * t / w3,
                    ),
                    ptt: Vector3::new(
                        k * s * (-2.0 / w2 + 8.0 * t * t / w3),
                        k * (-6.0 * t / w2 + 8.0 * t * t * t / w3),
                        r * (-4.0 / w2 + 16.0 * t * t / w3),
                    ),
                }
            }
            Parametric::Torus { major, minor } => {
                let rho = major + minor * t.cos();
                let (cs, ss, ct, st) = (s.cos(), s.sin(), t.cos(), t.sin());
                Jet2 {
                    p,
                    ps: Vector3::new(-rho * ss, rho * cs, 0.0),
                    pt: Vector3::new(-minor * st * cs, -minor * st * ss, minor * ct),
                    pss: Vector3::new(-rho * cs, -rho * ss, 0.0),
                    pst: Vector3::new(minor * st * ss, -minor * st * cs, 0.0),
                    ptt: Vector3::new(-minor * ct * cs, -minor * ct * ss, -minor * st),
                }
            }
            Parametric::Cylinder { curve, v } => {
                let [_, d1, d2] = curve.jet(s);
                Jet2 { p, ps: d1, pt: Vector3::from(*v), pss: d2, pst: Vector3::zeros(), ptt: Vector3::zeros() }
            }
            Parametric::Cone { curve, apex } => {
                let [d0, d1, d2] = curve.jet(s);
                Jet2 { p, ps: d1 * (1.0 - t), pt: Vector3::from(*apex) - d0, pss: d2 * (1.0 - t), pst: -d1, ptt: Vector3::zeros() }
            }
            Parametric::Ruled { u1, u2 } => {
                let ([a0, a1, a2], [b0, b1, b2]) = (u1.jet(s), u2.jet(s));
                Jet2 { p, ps: a1 * (1.0 - t) + b1 * t, pt: b0 - a0, pss: a2 * (1.0 - t) + b2 * t, pst: b1 - a1, ptt: Vector3::zeros() }
            }
            Parametric::Bezier { ctrl } => {
                let (bs, bt) = (bernstein_jet(s), bernstein_jet(t));
                let sum = |ds: usize, dt: usize| {
                    let mut acc = Vector3::zeros();
                    for i in 0..4 {
                        for j in 0..4 {
                            acc += Vector3::from(ctrl[i][j]) * (bs[ds][i] * bt[dt][j]);
                        }
                    }
                    acc
                };
                Jet2 { p, ps: sum(1, 0), pt: sum(0, 1), pss: sum(2, 0), pst: sum(1, 1), ptt: sum(0, 2) }
            }
            Parametric::Deformed { base, map } => {
                let j = base.jet_analytic(s, t);
                Jet2 {
                    p,
                    ps: map.tangent(&j.ps),
                    pt: map.tangent(&j.pt),
                    pss: map.tangent(&j.pss),
                    pst: map.tangent(&j.pst),
                    ptt: map.tangent(&j.ptt),
                }
            }
        }
    }

    /// The parameter domain `[[s0, s1], [t0, t1]]`.
    pub fn domain(&self) -> [[f64; 2]; 2] {
        match self {
            Parametric::RationalSphere { .. } => [[-2.0, 2.0], [-2.0, 2.0]],
            Parametric::Torus { .. } => [[0.0, TAU], [0.0, TAU]],
            Parametric::Cylinder { curve, .. } => [curve.domain(), [-1.0, 1.0]],
            Parametric::Cone { curve, .. } => [curve.domain(), [0.0, 0.9]],
            Parametric::Ruled { u1, .. } => [u1.domain(), [0.0, 1.0]],
            Parametric::Bezier { .. } => [[0.0, 1.0], [0.0, 1.0]],
            Parametric::Deformed { base, .. } => base.domain(),
        }
    }

    /// Whether s and t wrap around their domain (used by Newton in §3.2).
    pub fn periodic(&self) -> [bool; 2] {
        let closed = |c: &Curve| !matches!(c, Curve::Poly { .. } | Curve::Helix { .. });
        match self {
            Parametric::Torus { .. } => [true, true],
            Parametric::Cylinder { curve, .. } | Parametric::Cone { curve, .. } => [closed(curve), false],
            Parametric::Ruled { u1, u2 } => [closed(u1) && closed(u2), false],
            Parametric::Deformed { base, .. } => base.periodic(),
            _ => [false, false],
        }
    }

    /// Its kind's name, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Parametric::RationalSphere { .. } => "rational-sphere",
            Parametric::Torus { .. } => "torus",
            Parametric::Cylinder { .. } => "generalized-cylinder",
            Parametric::Cone { .. } => "generalized-cone",
            Parametric::Ruled { .. } => "ruled",
            Parametric::Bezier { .. } => "bezier",
            Parametric::Deformed { .. } => "deformed",
        }
    }
}
