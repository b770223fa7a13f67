//! The formula checks (§2, §4) on one surface: every normal and curvature formula of
//! [`Formula::ALL`], printed and standard, by every derivative method of the case, at every
//! sample, against an independent reference ([`crate::checks::references`]); then the
//! implicit–parametric agreement and the deformation checks ([`crate::checks::deformed`]).

use crate::checks::ctx::CheckCtx;
use crate::checks::measure::{floor, At};
use crate::checks::references::{implicit_reference, parametric_reference};
use crate::geom::closed::Reference;
use crate::geom::curvature::{h_44, h_implicit_std, k_43, k_implicit_std};
use crate::geom::derivative::{implicit_autodiff, implicit_derivs, parametric_autodiff, parametric_derivs, Method};
use crate::geom::formula::{Formula, FormulaValue, ImplicitPoint, Quantity};
use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::inputs::samples::{samples_or_why, Sample};
use crate::rows::check::ulp_error;
use crate::rows::{Input, MethodId, Metric, Oracle, Tag, Value};
use crate::spec::{Case, CaseSurface};
use crate::tolerance;
use nalgebra::Vector3;

fn implicit_checks(ctx: &mut CheckCtx, methods: &[Method], m: &Model, imp: &Implicit, at: &At, s: &Sample) {
    let (r, n_ref, oracle) = implicit_reference(m, imp, s);
    for &method in methods {
        let (g, h) = implicit_derivs(imp, &s.p, method, m.scale);
        let point = ImplicitPoint { surface: imp, p: s.p, g, h, method, scale: m.scale };
        let h_ref = r.h_for(&(-g / g.norm()));
        let id = MethodId::Derivative(method);
        let mut standard = vec![];
        for f in Formula::implicit() {
            if !ctx.wants(f) {
                continue;
            }
            let Some(v) = f.implicit_value(&point) else { continue };
            match (f.quantity(), v) {
                (Some(Quantity::Normal), FormulaValue::Vector(n)) => {
                    ctx.angle_row(at, f, id.clone(), oracle, &n, &n_ref, tolerance::normal(method))
                }
                (Some(q), FormulaValue::Scalar(x)) => {
                    let (rv, power) = match q {
                        Quantity::Gaussian => (r.k, 2),
                        Quantity::Mean => (h_ref, 1),
                        Quantity::Normal => unreachable!("a normal formula's value is a vector"),
                    };
                    ctx.curvature_row(at, f, id.clone(), oracle, x, rv, r.kmax(), power, tolerance::curvature(method));
                    if f.is_standard() {
                        standard.push((f, x, rv, power));
                    }
                }
                // A formula with no quantity is not evaluated at a point (intersections,
                // `agree`); a value of the wrong shape is a bug in the formula table.
                (None, _) => {}
                (Some(q), v) => unreachable!("formula {} of quantity {q:?} gave {v:?}", f.label()),
            }
        }
        // The standard forms in ulps against the double-double closed form, where the
        // reference is not near 0 (an ulp of 0 is meaningless).
        if method == Method::Autodiff && oracle == Oracle::ClosedForm {
            for (f, v, rv, power) in standard {
                if rv.abs() >= floor(r.kmax(), power, m.scale) {
                    let e = ulp_error(v, rv);
                    ctx.formula_row(at, f, id.clone(), oracle, Metric::Ulp, e, tolerance::ULP_STD, Value::Num(v), Value::Num(rv));
                }
            }
        }
    }
}

fn parametric_checks(ctx: &mut CheckCtx, methods: &[Method], m: &Model, at: &At, s: &Sample, st: [f64; 2]) {
    let par = m.parametric.as_ref().expect("parametric");
    let (r, n_ref, oracle) = parametric_reference(m, s, st);
    for &method in methods {
        let j = parametric_derivs(par, st, method);
        let n = j.ps.cross(&j.pt);
        let id = MethodId::Derivative(method);
        for f in Formula::parametric() {
            match (f.quantity(), f.parametric_value(&j)) {
                (Some(Quantity::Normal), Some(FormulaValue::Vector(v))) => {
                    ctx.angle_row(at, f, id.clone(), oracle, &v, &n_ref, tolerance::normal(method))
                }
                (Some(q), Some(FormulaValue::Scalar(x))) => {
                    let (rv, power) = match q {
                        Quantity::Gaussian => (r.k, 2),
                        Quantity::Mean => (r.h_for(&n.normalize()), 1),
                        Quantity::Normal => unreachable!("a normal formula's value is a vector"),
                    };
                    ctx.curvature_row(at, f, id.clone(), oracle, x, rv, r.kmax(), power, tolerance::curvature(method));
                }
                // No value on this surface, or a formula with no quantity at a point; a
                // value of the wrong shape is a bug in the formula table.
                (_, None) | (None, _) => {}
                (Some(q), Some(v)) => unreachable!("formula {} of quantity {q:?} gave {v:?}", f.label()),
            }
        }
    }
}

/// Implicit and parametric forms at the same point agree (standard forms, exact derivatives).
fn agreement_checks(ctx: &mut CheckCtx, m: &Model, imp: &Implicit, at: &At, s: &Sample, st: [f64; 2]) {
    let par = m.parametric.as_ref().expect("parametric");
    let (_, g, h) = implicit_autodiff(imp, &s.p);
    let j = parametric_autodiff(par, st);
    let np = j.ps.cross(&j.pt).normalize();
    let ni = -g.normalize();
    let hp_as_implicit = if np.dot(&ni) < 0.0 { -h_44(&j) } else { h_44(&j) };
    let kmax = Reference { k: k_43(&j), h: h_44(&j), n: np }.kmax();
    let ct = tolerance::CURVATURE_EXACT;
    let (f, o) = (Formula::Agree, Oracle::Parametric);
    ctx.curvature_row(at, f, MethodId::Tag(Tag::KImplicitVsParametric), o, k_implicit_std(&g, &h), k_43(&j), kmax, 2, ct);
    ctx.curvature_row(at, f, MethodId::Tag(Tag::HImplicitVsParametric), o, h_implicit_std(&g, &h), hp_as_implicit, kmax, 1, ct);
}

/// The samples of a surface: its explicit parameters, its explicit points (located in the
/// parametric form when it has one), then `case.samples` seeded random ones.
pub fn sample_points(ctx: &CheckCtx, case: &Case, s: &CaseSurface) -> (Vec<Sample>, Option<String>) {
    let m = &s.model;
    let mut pts: Vec<Sample> =
        s.params.iter().map(|st| Sample { p: m.parametric.as_ref().expect("validated").point(st[0], st[1]), st: Some(*st) }).collect();
    for q in &s.points {
        let p = Vector3::from(*q);
        let st = m.parametric.as_ref().and_then(|par| crate::intersect::locate(par, &p, m.scale)).map(|(a, b)| [a, b]);
        pts.push(Sample { p, st });
    }
    let mut rng = ctx.rng("");
    let start = crate::inputs::samples::StartBox::for_model(m, case.sample_box);
    let (found, why) = samples_or_why(m, case.samples, &mut rng, &start);
    pts.extend(found);
    (pts, why)
}

/// Every formula check (§1, §2, §4) on one surface (none when the case lists only
/// intersection or oracle labels: then no sample is searched for).
pub fn formula_checks(ctx: &mut CheckCtx, case: &Case, s: &CaseSurface) {
    let m = &s.model;
    if !case.formulas.is_empty() && case.formulas.iter().all(|f| f.is_intersection() || *f == crate::geom::formula::Formula::OracleEmbree) {
        return;
    }
    let (points, why) = sample_points(ctx, case, s);
    if let Some(why) = why {
        ctx.gave_up(crate::rows::Label::Run, why);
    }
    for (i, smp) in points.iter().enumerate() {
        let input = Input::Point { p: smp.p, st: smp.st };
        let at = At { sample: i, input: &input, scale: m.scale };
        if let Some(imp) = &m.implicit {
            implicit_checks(ctx, &case.methods, m, imp, &at, smp);
        }
        if let Some(st) = smp.st {
            parametric_checks(ctx, &case.methods, m, &at, smp, st);
            if let Some(imp) = &m.implicit {
                agreement_checks(ctx, m, imp, &at, smp, st);
            }
        }
        crate::checks::deformed::deformed_checks(ctx, m, &at, smp);
    }
}
