//! The references of the formula checks, chosen independent of the formula under test: a
//! closed form (double-double) when the surface has one, else the *other* representation
//! (implicit ↔ parametric), else the eigenvalues of the shape operator.

use crate::geom::closed::Reference;
use crate::geom::curvature::{implicit_principal, parametric_principal, KH};
use crate::geom::derivative::{implicit_autodiff, parametric_autodiff};
use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::inputs::samples::Sample;
use crate::rows::Oracle;
use nalgebra::Vector3;

/// Curvature and normal references for the implicit formulas at a sample.
pub fn implicit_reference(m: &Model, imp: &Implicit, s: &Sample) -> (Reference, Vector3<f64>, Oracle) {
    if let Some(r) = m.closed_reference(&s.p) {
        return (r, r.n, Oracle::ClosedForm);
    }
    if let (Some(par), Some(st)) = (&m.parametric, s.st) {
        let j = parametric_autodiff(par, st);
        let n = j.ps.cross(&j.pt).normalize();
        let kh = KH::from_principal(parametric_principal(&j));
        let k = if m.developable { 0.0 } else { kh.k };
        return (Reference { k, h: kh.h, n }, n, Oracle::Parametric);
    }
    let (_, g, h) = implicit_autodiff(imp, &s.p);
    let kh = KH::from_principal(implicit_principal(&g, &h));
    let n = -g.normalize();
    (Reference { k: kh.k, h: kh.h, n }, n, Oracle::ShapeOperator)
}

/// Curvature and normal references for the parametric formulas at a sample.
pub fn parametric_reference(m: &Model, s: &Sample, st: [f64; 2]) -> (Reference, Vector3<f64>, Oracle) {
    if let Some(r) = m.closed_reference(&s.p) {
        return (r, r.n, Oracle::ClosedForm);
    }
    if let Some(imp) = &m.implicit {
        let (_, g, h) = implicit_autodiff(imp, &s.p);
        let kh = KH::from_principal(implicit_principal(&g, &h));
        let n = -g.normalize();
        let k = if m.developable { 0.0 } else { kh.k };
        return (Reference { k, h: kh.h, n }, n, Oracle::Implicit);
    }
    let par = m.parametric.as_ref().expect("parametric model");
    let j = parametric_autodiff(par, st);
    let n = j.ps.cross(&j.pt).normalize();
    let kh = KH::from_principal(parametric_principal(&j));
    if m.developable {
        return (Reference { k: 0.0, h: kh.h, n }, n, Oracle::DevelopableWeingarten);
    }
    (Reference { k: kh.k, h: kh.h, n }, n, Oracle::Weingarten)
}
