//! Implicit surfaces F(P) = 0 (§1.1), each written once, generic over the number type.
//!
//! `eval` is generic over `D: DualNum<Primitive = f64> + Copy`, so automatic
//! differentiation gives the exact gradient (2.1) and Hessian (§4.1). Hand-derived
//! closed forms of ∇F and hess F sit beside it (`grad_analytic`, `hess_analytic`) and are
//! tested against the autodiff result. Polynomial surfaces also carry their exact
//! trivariate polynomial (`poly`).

use crate::geom::affine::{apply_point_generic, Affine};
use crate::geom::procedural::Blend;
use crate::numeric::poly::{exact_affine_inverse, Poly1, Poly3};
use nalgebra::{Matrix3, Matrix4, Vector3};
use num_dual::DualNum;
use num_rational::BigRational;
use num_traits::Zero;

/// An implicit surface F(x, y, z) = 0 (§1.1). F < 0 is the inside for closed surfaces.
#[derive(Debug, Clone, PartialEq)]
pub enum Implicit {
    /// F = n·P − d.
    Plane {
        /// The normal n of n·P = d.
        n: [f64; 3],
        /// The offset d of n·P = d.
        d: f64,
    },
    /// F = |P − c|² − r².
    Sphere {
        /// The centre.
        center: [f64; 3],
        /// The radius.
        r: f64,
    },
    /// Infinite cylinder about the z axis: F = x² + y² − r².
    Cylinder {
        /// The radius of x² + y² = r².
        r: f64,
    },
    /// Double cone about the z axis with slope k = tan(half-angle): F = x² + y² − k² z².
    Cone {
        /// The slope k of x² + y² = k²z².
        k: f64,
    },
    /// Torus about the z axis: F = (|P|² + R² − r²)² − 4R²(x² + y²).
    Torus {
        /// R, the distance from the axis to the tube's centre circle.
        major: f64,
        /// r, the tube's radius.
        minor: f64,
    },
    /// General quadric F = (P,1) Q (P,1)ᵀ with Q symmetric 4×4.
    Quadric {
        /// The symmetric 4×4 matrix Q of P·Q·Pᵀ = 0 (homogeneous row vector P).
        q: Matrix4<f64>,
    },
    /// The cubic of exercise 5: F = xyz − 1.
    CubicXyz,
    /// A degree-6 algebraic surface (Taubin's heart):
    /// F = (x² + 9/4 y² + z² − 1)³ − x² z³ − 9/80 y² z³.
    Heart,
    /// A deformed surface, F_new(P) = F_old(P·M⁻¹) (1.1).
    Deformed {
        /// The original surface F_old.
        base: Box<Implicit>,
        /// The map M: F_new(P) = F_old(P·M⁻¹) (1.1).
        map: Affine,
    },
    /// A procedural blend (§1.4), not polynomial.
    Blend(Blend),
}

impl Implicit {
    /// F(P), for any dual number type (§1.1; (1.1) for `Deformed`).
    pub fn eval<D: DualNum<Primitive = f64> + Copy>(&self, p: [D; 3]) -> D {
        let [x, y, z] = p;
        match self {
            Implicit::Plane { n, d } => x * n[0] + y * n[1] + z * n[2] - *d,
            Implicit::Sphere { center: c, r } => {
                let (dx, dy, dz) = (x - c[0], y - c[1], z - c[2]);
                dx * dx + dy * dy + dz * dz - r * r
            }
            Implicit::Cylinder { r } => x * x + y * y - r * r,
            Implicit::Cone { k } => x * x + y * y - z * z * (k * k),
            Implicit::Torus { major, minor } => {
                let s = x * x + y * y + z * z + (major * major - minor * minor);
                s * s - (x * x + y * y) * (4.0 * major * major)
            }
            Implicit::Quadric { q } => {
                let v = [x, y, z, D::from(1.0)];
                let mut acc = D::from(0.0);
                for i in 0..4 {
                    for j in 0..4 {
                        if q[(i, j)] != 0.0 {
                            acc += v[i] * v[j] * q[(i, j)];
                        }
                    }
                }
                acc
            }
            Implicit::CubicXyz => x * y * z - 1.0,
            Implicit::Heart => {
                let a = x * x + y * y * 2.25 + z * z - 1.0;
                let z3 = z * z * z;
                a * a * a - x * x * z3 - y * y * z3 * (9.0 / 80.0)
            }
            Implicit::Deformed { base, map } => base.eval(apply_point_generic(&map.inv, p)),
            Implicit::Blend(b) => b.eval(p),
        }
    }

    /// F at an f64 point.
    pub fn value(&self, p: &Vector3<f64>) -> f64 {
        self.eval([p[0], p[1], p[2]])
    }

    /// The trivariate polynomial in f64, for polynomial surfaces (None for the blend).
    /// Its coefficients are rounded where the parameters' products are (e.g. |c|² − R² of a
    /// sphere): it is the fast path's F. For `Deformed` it is the base polynomial composed
    /// with the f64 M⁻¹ (1.1). The exact F is [`Implicit::poly_exact`].
    pub fn poly(&self) -> Option<Poly3<f64>> {
        match self {
            Implicit::Deformed { base, map } => Some(base.poly()?.compose_affine(&map.inv)),
            other => other.poly_in::<f64>(),
        }
    }

    /// F as a polynomial with coefficients in T, built from the f64 parameters by T's own
    /// arithmetic: exact for T = BigRational, rounded for f64. None for `Deformed` (composed
    /// by the callers) and the blend. The heart's 9/80 is the f64 nearest 9/80, as in
    /// [`Implicit::eval`]: the surface is the one F evaluates.
    pub fn poly_in<T: crate::numeric::poly::Coeff>(&self) -> Option<Poly3<T>> {
        let t = Poly3::<T>::from_terms;
        let k = |x: f64| T::from_f64(x);
        Some(match self {
            Implicit::Plane { n, d } => t(&[(n[0], [1, 0, 0]), (n[1], [0, 1, 0]), (n[2], [0, 0, 1]), (-d, [0, 0, 0])]),
            Implicit::Sphere { center: c, r } => {
                let lin = |i: usize| Poly3::var(i) - Poly3::constant(k(c[i]));
                lin(0).pow(2) + lin(1).pow(2) + lin(2).pow(2) - Poly3::constant(k(*r) * k(*r))
            }
            Implicit::Cylinder { r } => t(&[(1.0, [2, 0, 0]), (1.0, [0, 2, 0])]) - Poly3::constant(k(*r) * k(*r)),
            Implicit::Cone { k: kk } => t(&[(1.0, [2, 0, 0]), (1.0, [0, 2, 0])]) - t(&[(1.0, [0, 0, 2])]).scale(&(k(*kk) * k(*kk))),
            Implicit::Torus { major, minor } => {
                let (big, small) = (k(*major), k(*minor));
                let s = t(&[(1.0, [2, 0, 0]), (1.0, [0, 2, 0]), (1.0, [0, 0, 2])])
                    + Poly3::constant(big.clone() * big.clone() - small.clone() * small);
                let rho2 = t(&[(1.0, [2, 0, 0]), (1.0, [0, 2, 0])]).scale(&(k(4.0) * big.clone() * big));
                s.pow(2) - rho2
            }
            Implicit::Quadric { q } => {
                let mut p = Poly3::zero();
                let var = |i: usize| {
                    if i < 3 {
                        Poly3::var(i)
                    } else {
                        Poly3::constant(T::one())
                    }
                };
                for i in 0..4 {
                    for j in 0..4 {
                        if q[(i, j)] != 0.0 {
                            p = p + (var(i) * var(j)).scale(&k(q[(i, j)]));
                        }
                    }
                }
                p
            }
            Implicit::CubicXyz => t(&[(1.0, [1, 1, 1]), (-1.0, [0, 0, 0])]),
            Implicit::Heart => {
                let a = t(&[(1.0, [2, 0, 0]), (2.25, [0, 2, 0]), (1.0, [0, 0, 2]), (-1.0, [0, 0, 0])]);
                a.pow(3) - t(&[(1.0, [2, 0, 3]), (9.0 / 80.0, [0, 2, 3])])
            }
            Implicit::Deformed { .. } | Implicit::Blend(_) => return None,
        })
    }

    /// The exact polynomial in rationals, for polynomial surfaces. For `Deformed` the base
    /// is composed with the exact rational inverse of M (1.1), so nothing is rounded: the
    /// zero set is exactly that of F_old(P·M⁻¹) for the given f64 matrix M.
    pub fn poly_exact(&self) -> Option<Poly3<BigRational>> {
        match self {
            Implicit::Deformed { base, map } => Some(base.poly_exact()?.compose_affine_with(&exact_affine_inverse(&map.m)?)),
            other => other.poly_in::<BigRational>(),
        }
    }

    /// F(L(t)) for the line L(t) = P + t v, exactly, as an integer polynomial P(t) and a
    /// positive rational K with F(L(t)) = P(t)/K (§3.1, step 1). A deformed surface maps
    /// the line exactly by M⁻¹ (in rationals) and composes the original F. None for
    /// non-polynomial surfaces.
    pub fn line_poly_int(&self, p: [f64; 3], v: [f64; 3]) -> Option<(crate::numeric::exact::IPoly, BigRational)> {
        use num_bigint::BigInt;
        if p.iter().chain(v.iter()).any(|x| !x.is_finite()) {
            return None;
        }
        let form = exact_line_form(self)?;
        // The six coordinates as integers over one power of two, 2^E.
        let parts: Vec<(BigInt, i64)> = p.iter().chain(v.iter()).map(|x| crate::numeric::exact::decompose(*x)).collect();
        let big_e = parts.iter().map(|(_, e)| -e).max().unwrap_or(0).max(0);
        let int = |i: usize| &parts[i].0 << ((parts[i].1 + big_e) as usize);
        let (o, d): ([BigInt; 3], [BigInt; 3]) = (std::array::from_fn(int), std::array::from_fn(|j| int(j + 3)));
        let (oi, vi, den) = form.map_line(o, d, big_e as usize);
        Some(crate::numeric::exact::compose_line_int(&form.terms, BigRational::from_integer(form.k0.clone()), &oi, &vi, &den))
    }

    /// [`Implicit::line_poly_int`] as it was first written: rationals all the way, the
    /// polynomial rebuilt for every line (kept to test the fast form against, and timed
    /// beside it in `benches/reference.rs`).
    pub fn line_poly_int_rational(&self, p: [f64; 3], v: [f64; 3]) -> Option<(crate::numeric::exact::IPoly, BigRational)> {
        use crate::numeric::poly::Coeff;
        use num_integer::Integer;
        let mut o: [BigRational; 3] = p.map(BigRational::from_f64);
        let mut d: [BigRational; 3] = v.map(BigRational::from_f64);
        let mut s = self;
        while let Implicit::Deformed { base, map } = s {
            let inv = &map.exact_inv;
            let o2: [BigRational; 3] =
                std::array::from_fn(|j| (0..3).fold(inv[3][j].clone(), |acc, i| acc + o[i].clone() * inv[i][j].clone()));
            let d2: [BigRational; 3] =
                std::array::from_fn(|j| (0..3).fold(BigRational::from_f64(0.0), |acc, i| acc + d[i].clone() * inv[i][j].clone()));
            o = o2;
            d = d2;
            s = base;
        }
        let poly = s.poly_in::<BigRational>()?;
        let mut den = num_bigint::BigInt::from(1);
        for x in o.iter().chain(d.iter()) {
            den = den.lcm(x.denom());
        }
        let dq = BigRational::from_integer(den.clone());
        let oi: [num_bigint::BigInt; 3] = std::array::from_fn(|j| (o[j].clone() * dq.clone()).to_integer());
        let vi: [num_bigint::BigInt; 3] = std::array::from_fn(|j| (d[j].clone() * dq.clone()).to_integer());
        Some(crate::numeric::exact::compose_line_exact(&poly, &oi, &vi, &den))
    }

    /// F(L(t)) exactly, as a univariate polynomial in rationals (§3.1, step 1).
    pub fn line_poly_exact(&self, p: [f64; 3], v: [f64; 3]) -> Option<Poly1<BigRational>> {
        let (ip, k) = self.line_poly_int(p, v)?;
        Some(Poly1::new(ip.into_iter().map(|c| BigRational::from_integer(c) / k.clone()).collect()))
    }

    /// F(L(t)) composed exactly and rounded once to f64 (each coefficient correctly rounded).
    pub fn line_poly_rounded(&self, p: [f64; 3], v: [f64; 3]) -> Option<Vec<f64>> {
        let (ip, k) = self.line_poly_int(p, v)?;
        let (kn, kd) = (k.numer().clone(), k.denom().clone());
        // c / (kn/kd) = c·kd / kn, kn > 0.
        Some(ip.into_iter().map(|c| crate::numeric::exact::div_to_f64(&(c * &kd), &kn)).collect())
    }

    /// Hand-derived ∇F (2.1). For `Deformed`, the chain rule gives ∇F_new(P) = M_u⁻¹ ∇F_old(P·M⁻¹),
    /// i.e. the row N_old·M_u⁻ᵀ of §2.3.
    pub fn grad_analytic(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (x, y, z) = (p[0], p[1], p[2]);
        match self {
            Implicit::Plane { n, .. } => Vector3::from(*n),
            Implicit::Sphere { center: c, .. } => 2.0 * (p - Vector3::from(*c)),
            Implicit::Cylinder { .. } => Vector3::new(2.0 * x, 2.0 * y, 0.0),
            Implicit::Cone { k } => Vector3::new(2.0 * x, 2.0 * y, -2.0 * k * k * z),
            Implicit::Torus { major, minor } => {
                let s = p.norm_squared() + major * major - minor * minor;
                let r2 = 8.0 * major * major;
                Vector3::new(4.0 * s * x - r2 * x, 4.0 * s * y - r2 * y, 4.0 * s * z)
            }
            Implicit::Quadric { q } => {
                let q3: Matrix3<f64> = q.fixed_view::<3, 3>(0, 0).into_owned();
                let b = Vector3::new(q[(0, 3)] + q[(3, 0)], q[(1, 3)] + q[(3, 1)], q[(2, 3)] + q[(3, 2)]);
                (q3 + q3.transpose()) * p + b
            }
            Implicit::CubicXyz => Vector3::new(y * z, x * z, x * y),
            Implicit::Heart => {
                let a = x * x + 2.25 * y * y + z * z - 1.0;
                let a2 = a * a;
                Vector3::new(
                    6.0 * a2 * x - 2.0 * x * z * z * z,
                    13.5 * a2 * y - 0.225 * y * z * z * z,
                    6.0 * a2 * z - 3.0 * x * x * z * z - 0.3375 * y * y * z * z,
                )
            }
            Implicit::Deformed { base, map } => {
                let g_old = base.grad_analytic(&map.point_inv(p));
                map.normal(&g_old)
            }
            Implicit::Blend(b) => b.grad_analytic(p),
        }
    }

    /// Hand-derived hess F (§4.1). For `Deformed`, hess F_new = M_u⁻¹ hess F_old M_u⁻ᵀ.
    pub fn hess_analytic(&self, p: &Vector3<f64>) -> Matrix3<f64> {
        let (x, y, z) = (p[0], p[1], p[2]);
        match self {
            Implicit::Plane { .. } => Matrix3::zeros(),
            Implicit::Sphere { .. } => Matrix3::identity() * 2.0,
            Implicit::Cylinder { .. } => Matrix3::from_diagonal(&Vector3::new(2.0, 2.0, 0.0)),
            Implicit::Cone { k } => Matrix3::from_diagonal(&Vector3::new(2.0, 2.0, -2.0 * k * k)),
            Implicit::Torus { major, minor } => {
                let s = p.norm_squared() + major * major - minor * minor;
                let r2 = 8.0 * major * major;
                let mut h = 8.0 * p * p.transpose();
                h += Matrix3::identity() * (4.0 * s);
                h[(0, 0)] -= r2;
                h[(1, 1)] -= r2;
                h
            }
            Implicit::Quadric { q } => {
                let q3: Matrix3<f64> = q.fixed_view::<3, 3>(0, 0).into_owned();
                q3 + q3.transpose()
            }
            Implicit::CubicXyz => Matrix3::new(0.0, z, y, z, 0.0, x, y, x, 0.0),
            Implicit::Heart => {
                let a = x * x + 2.25 * y * y + z * z - 1.0;
                let a2 = a * a;
                let z2 = z * z;
                let z3 = z2 * z;
                let hxx = 6.0 * a2 + 24.0 * x * x * a - 2.0 * z3;
                let hxy = 54.0 * x * y * a;
                let hxz = 24.0 * x * z * a - 6.0 * x * z2;
                let hyy = 13.5 * a2 + 121.5 * y * y * a - 0.225 * z3;
                let hyz = 54.0 * y * z * a - 0.675 * y * z2;
                let hzz = 6.0 * a2 + 24.0 * z2 * a - 6.0 * x * x * z - 0.675 * y * y * z;
                Matrix3::new(hxx, hxy, hxz, hxy, hyy, hyz, hxz, hyz, hzz)
            }
            Implicit::Deformed { base, map } => {
                let h_old = base.hess_analytic(&map.point_inv(p));
                let a = map.mu_inv_t().transpose(); // M_u^{-1}
                a * h_old * a.transpose()
            }
            Implicit::Blend(b) => b.hess_analytic(p),
        }
    }

    /// A short name for tables.
    pub fn kind(&self) -> &'static str {
        match self {
            Implicit::Plane { .. } => "plane",
            Implicit::Sphere { .. } => "sphere",
            Implicit::Cylinder { .. } => "cylinder",
            Implicit::Cone { .. } => "cone",
            Implicit::Torus { .. } => "torus",
            Implicit::Quadric { .. } => "quadric",
            Implicit::CubicXyz => "xyz-1",
            Implicit::Heart => "heart-sextic",
            Implicit::Deformed { .. } => "deformed",
            Implicit::Blend(_) => "blend",
        }
    }
}

thread_local! {
    /// The exact line forms of the last surfaces this thread composed a line on (a ray
    /// check asks for one surface many times in a row).
    static LINE_FORMS: std::cell::RefCell<Vec<(Implicit, std::rc::Rc<crate::geom::line_form::ExactLineForm>)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// The exact line form of `imp` (None: F is not a polynomial), from this thread's cache.
fn exact_line_form(imp: &Implicit) -> Option<std::rc::Rc<crate::geom::line_form::ExactLineForm>> {
    if let Some(f) = LINE_FORMS.with(|c| c.borrow().iter().find(|(k, _)| k == imp).map(|(_, f)| f.clone())) {
        return Some(f);
    }
    let mut inverses = vec![];
    let mut s = imp;
    while let Implicit::Deformed { base, map } = s {
        inverses.push(&*map.exact_inv);
        s = base;
    }
    let form = std::rc::Rc::new(crate::geom::line_form::ExactLineForm::new(&s.poly_in::<BigRational>()?, &inverses));
    LINE_FORMS.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() >= 8 {
            c.remove(0);
        }
        c.push((imp.clone(), form.clone()));
    });
    Some(form)
}
