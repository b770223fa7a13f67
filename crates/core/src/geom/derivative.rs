//! The three ways surfbench differentiates a surface: hand-derived (`analytic`), automatic
//! differentiation with num-dual (`autodiff`), and central finite differences with step h
//! (`fd`). They feed the normal formulas (2.1), (2.2), (2.3) and the curvature formulas (§4).

use crate::geom::implicit::Implicit;
pub use crate::geom::parametric::Jet2;
use crate::geom::parametric::Parametric;
use nalgebra::{Matrix3, SVector, Vector3};
use num_dual::{hessian, Dual2SVec64};

/// How derivatives are obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Hand-derived closed forms.
    Analytic,
    /// Exact to rounding, by forward-mode automatic differentiation (num-dual).
    Autodiff,
    /// Central finite differences with relative step h (scaled by the surface's length scale).
    Fd(f64),
}

impl Method {
    /// The name used in `checks.csv`, e.g. `analytic`, `autodiff`, `fd-h1e-5`.
    pub fn name(&self) -> String {
        match self {
            Method::Analytic => "analytic".into(),
            Method::Autodiff => "autodiff".into(),
            Method::Fd(h) => format!("fd-h{h:e}"),
        }
    }

    /// Parse a CLI / case-file name.
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "analytic" => Some(Method::Analytic),
            "autodiff" => Some(Method::Autodiff),
            _ => {
                let h: f64 = s.strip_prefix("fd-h")?.parse().ok()?;
                (h > 0.0 && h.is_finite()).then_some(Method::Fd(h))
            }
        }
    }
}

/// F, ∇F and hess F at `p` by automatic differentiation.
pub fn implicit_autodiff(s: &Implicit, p: &Vector3<f64>) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let (f, g, h) = hessian(|v: SVector<Dual2SVec64<3>, 3>| s.eval([v[0], v[1], v[2]]), p);
    (f, g, h)
}

/// ∇F and hess F at `p` by central differences with step `h` (absolute).
/// Gradient: (F(p+he) − F(p−he))/2h, error O(h²) + O(ε/h).
/// Hessian: the standard 4-point (mixed) and 3-point (diagonal) stencils, error O(h²) + O(ε/h²).
pub fn implicit_fd(s: &Implicit, p: &Vector3<f64>, h: f64) -> (Vector3<f64>, Matrix3<f64>) {
    let f = |q: Vector3<f64>| s.value(&q);
    let e = |i: usize| Vector3::from_fn(|k, _| if k == i { h } else { 0.0 });
    let g = Vector3::from_fn(|i, _| (f(p + e(i)) - f(p - e(i))) / (2.0 * h));
    let f0 = f(*p);
    let mut hess = Matrix3::zeros();
    for i in 0..3 {
        hess[(i, i)] = (f(p + e(i)) - 2.0 * f0 + f(p - e(i))) / (h * h);
        for j in 0..i {
            let v = (f(p + e(i) + e(j)) - f(p + e(i) - e(j)) - f(p - e(i) + e(j)) + f(p - e(i) - e(j))) / (4.0 * h * h);
            hess[(i, j)] = v;
            hess[(j, i)] = v;
        }
    }
    (g, hess)
}

/// ∇F and hess F by `method`; `scale` is the surface's length scale, multiplying the FD step.
pub fn implicit_derivs(s: &Implicit, p: &Vector3<f64>, method: Method, scale: f64) -> (Vector3<f64>, Matrix3<f64>) {
    match method {
        Method::Analytic => (s.grad_analytic(p), s.hess_analytic(p)),
        Method::Autodiff => {
            let (_, g, h) = implicit_autodiff(s, p);
            (g, h)
        }
        Method::Fd(h) => implicit_fd(s, p, h * scale),
    }
}

/// P(s,t) and its first and second partials by automatic differentiation, one Hessian
/// per coordinate.
pub fn parametric_autodiff(s: &Parametric, st: [f64; 2]) -> Jet2 {
    let x = SVector::<f64, 2>::from(st);
    let mut out = [(0.0, SVector::<f64, 2>::zeros(), nalgebra::Matrix2::<f64>::zeros()); 3];
    for (k, o) in out.iter_mut().enumerate() {
        *o = hessian(|v: SVector<Dual2SVec64<2>, 2>| s.eval(v[0], v[1])[k], &x);
    }
    type Second = (f64, SVector<f64, 2>, nalgebra::Matrix2<f64>);
    let col = |f: &dyn Fn(&Second) -> f64| Vector3::new(f(&out[0]), f(&out[1]), f(&out[2]));
    Jet2 {
        p: col(&|o| o.0),
        ps: col(&|o| o.1[0]),
        pt: col(&|o| o.1[1]),
        pss: col(&|o| o.2[(0, 0)]),
        pst: col(&|o| o.2[(0, 1)]),
        ptt: col(&|o| o.2[(1, 1)]),
    }
}

/// The same partials by central differences with absolute step `h` in s and t.
pub fn parametric_fd(s: &Parametric, st: [f64; 2], h: f64) -> Jet2 {
    let p = |a: f64, b: f64| s.point(a, b);
    let (u, v) = (st[0], st[1]);
    let p0 = p(u, v);
    Jet2 {
        p: p0,
        ps: (p(u + h, v) - p(u - h, v)) / (2.0 * h),
        pt: (p(u, v + h) - p(u, v - h)) / (2.0 * h),
        pss: (p(u + h, v) - 2.0 * p0 + p(u - h, v)) / (h * h),
        ptt: (p(u, v + h) - 2.0 * p0 + p(u, v - h)) / (h * h),
        pst: (p(u + h, v + h) - p(u + h, v - h) - p(u - h, v + h) + p(u - h, v - h)) / (4.0 * h * h),
    }
}

/// The partials by `method`. FD steps are relative to 1 in parameter space.
pub fn parametric_derivs(s: &Parametric, st: [f64; 2], method: Method) -> Jet2 {
    match method {
        Method::Analytic => s.jet_analytic(st[0], st[1]),
        Method::Autodiff => parametric_autodiff(s, st),
        Method::Fd(h) => parametric_fd(s, st, h),
    }
}
