//! The sphere intersection (3.1) written once over the number type ([`Real`]) and run in
//! f32, f64 and double-double: the precision family of the extremes sweeps.
//!
//! With f = P − C, a = v·v, b = 2 v·f, c = f·f − R², the quadratic a t² + b t + c = 0 of
//! (3.1) for the sphere |X − C|² − R² = 0 is solved three ways:
//! - `naive`: t = (−b ± √(b² − 4ac)) / 2a;
//! - `stable`: q = −½(b + sign(b)√D), t = q/a and c/q, D = b² − 4ac by Kahan's FMA form
//!   (no power-of-two prescaling here: the generic form shows the overflow the f64
//!   `quadratic-stable` solver avoids);
//! - `geometric` (Hearn–Baker): D from the squared distance of C to the line.
//!
//! Inputs are rounded to the number type first, so f32 sees f32 inputs.

use crate::numeric::dd::{Dd, Real};
use nalgebra::Vector3;

crate::named! {
    /// One of the three sphere forms.
    pub enum Form {
        /// The textbook quadratic formula of (3.1).
        Naive => "naive",
        /// The quadratic formula with the cancellation-free root (Vieta).
        Stable => "stable",
        /// The geometric form: the closest approach first, then the half chord.
        Geometric => "geometric",
    }
}

crate::named! {
    /// The number type a form runs in.
    pub enum Precision {
        /// IEEE single precision.
        F32 => "f32",
        /// IEEE double precision.
        F64 => "f64",
        /// Double-double (about 106 bits).
        Dd => "dd",
    }
}

/// Parse `sphere-<form>@<precision>`, e.g. `sphere-naive@f32`.
pub fn parse(s: &str) -> Option<(Form, Precision)> {
    let (form, prec) = s.strip_prefix("sphere-")?.split_once('@')?;
    let f = Form::parse(form)?;
    let p = Precision::parse(prec)?;
    Some((f, p))
}

fn dot<T: Real>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn lift<T: Real>(v: &Vector3<f64>) -> [T; 3] {
    [T::of(v.x), T::of(v.y), T::of(v.z)]
}

fn sign<T: Real>(x: T) -> T {
    if x < T::of(0.0) {
        T::of(-1.0)
    } else {
        T::of(1.0)
    }
}

/// The real roots t (sorted, possibly empty) of the sphere quadratic by `form` in T.
pub fn roots<T: Real>(form: Form, center: &Vector3<f64>, r: f64, o: &Vector3<f64>, v: &Vector3<f64>) -> Vec<f64> {
    let (c0, o, v, r) = (lift::<T>(center), lift::<T>(o), lift::<T>(v), T::of(r));
    let f = [o[0] - c0[0], o[1] - c0[1], o[2] - c0[2]];
    let a = dot(&v, &v);
    let zero = T::of(0.0);
    let two = T::of(2.0);
    let mut out = match form {
        Form::Naive => {
            let b = two * dot(&v, &f);
            let c = dot(&f, &f) - r * r;
            let d = b * b - T::of(4.0) * a * c;
            if d < zero {
                return vec![];
            }
            let s = d.sqrt();
            vec![(-b - s) / (two * a), (-b + s) / (two * a)]
        }
        Form::Stable => {
            let b = two * dot(&v, &f);
            let c = dot(&f, &f) - r * r;
            let d = crate::solver::discriminant_fma(a, b, c);
            if d < zero {
                return vec![];
            }
            let q = T::of(-0.5) * (b + sign(b) * d.sqrt());
            if q == zero {
                return vec![0.0, 0.0];
            }
            vec![q / a, c / q]
        }
        Form::Geometric => {
            let bp = -dot(&f, &v);
            let k = bp / a;
            let perp = [f[0] + v[0] * k, f[1] + v[1] * k, f[2] + v[2] * k];
            let d = r * r - dot(&perp, &perp);
            if d < zero {
                return vec![];
            }
            let c = dot(&f, &f) - r * r;
            let q = bp + sign(bp) * (a * d).sqrt();
            if q == zero {
                return vec![0.0, 0.0];
            }
            vec![c / q, q / a]
        }
    }
    .into_iter()
    .map(T::to_f64)
    .collect::<Vec<f64>>();
    out.sort_by(f64::total_cmp);
    out
}

/// [`roots`] at the run-time precision.
pub fn roots_at(form: Form, p: Precision, center: &Vector3<f64>, r: f64, o: &Vector3<f64>, v: &Vector3<f64>) -> Vec<f64> {
    match p {
        Precision::F32 => roots::<f32>(form, center, r, o, v),
        Precision::F64 => roots::<f64>(form, center, r, o, v),
        Precision::Dd => roots::<Dd>(form, center, r, o, v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::intersect::{sphere_geometric, Ray};

    #[test]
    fn names_round_trip() {
        for f in Form::ALL {
            for p in Precision::ALL {
                let n = format!("sphere-{}@{}", f.name(), p.name());
                assert_eq!(parse(&n), Some((f, p)), "{n}");
            }
        }
        assert_eq!(parse("sphere-naive@f16"), None);
        assert_eq!(parse("sphere-exact@f64"), None);
    }

    #[test]
    fn generic_f64_geometric_is_the_f64_method_bit_for_bit() {
        let c = Vector3::new(0.1, -0.2, 0.3);
        for (o, v) in [
            (Vector3::new(5.0, 0.5, 0.25), Vector3::new(-1.0, 0.0, 0.0)),
            (Vector3::new(1e6, 2.0, -3.0), Vector3::new(-1.0, 1e-6, 0.0)),
            (Vector3::new(0.0, 0.0, 9.0), Vector3::new(0.1, 0.2, -1.0)),
        ] {
            let ray = Ray { origin: o, dir: v, t_min: f64::NEG_INFINITY, t_max: f64::INFINITY };
            assert_eq!(roots::<f64>(Form::Geometric, &c, 1.3, &o, &v), sphere_geometric(&c, 1.3, &ray));
        }
    }

    #[test]
    fn precision_orders_the_far_error() {
        // Unit sphere seen from d radii along x: true roots d ∓ 1, exact in f64.
        let err = |p, d: f64| {
            let (c, o, v) = (Vector3::zeros(), Vector3::new(d, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0));
            let t = roots_at(Form::Naive, p, &c, 1.0, &o, &v);
            ((t[0] - (d - 1.0)).abs() / (d - 1.0)).max((t[1] - (d + 1.0)).abs() / (d + 1.0))
        };
        // At 1e4 f32 rounds c = d² − 1 to d²: a double root, error ~1e-4; f64 is exact.
        assert!(err(Precision::F32, 1e4) > 1e-6, "{:e}", err(Precision::F32, 1e4));
        assert!(err(Precision::F64, 1e4) < 1e-15);
        // At 1e9 f64 does the same (c rounds to 1e18); double-double does not.
        assert!(err(Precision::F64, 1e9) > 1e-12, "{:e}", err(Precision::F64, 1e9));
        assert!(err(Precision::Dd, 1e9) <= 1e-16, "{:e}", err(Precision::Dd, 1e9));
    }
}
