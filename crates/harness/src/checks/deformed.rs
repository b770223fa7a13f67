//! The checks of deformed surfaces (§1.3, §2.3, §4.3): (1.1) and (1.2) as residuals,
//! N_new = N_old·M_u⁻ᵀ, the tangent rule's conformal-only claim, the non-zero fourth
//! coordinate of (N, 0)·M⁻ᵀ, and the curvature through F_new and through S_new.

use crate::checks::ctx::CheckCtx;
use crate::checks::measure::At;
use crate::checks::references::{implicit_reference, parametric_reference};
use crate::geom::curvature::{h_44, h_implicit_std, k_43, k_implicit_std};
use crate::geom::derivative::{implicit_autodiff, parametric_autodiff};
use crate::geom::formula::Formula;
use crate::geom::normal::{deformed_normal, normal_as_affine_vector, tangent_rule_normal};
use crate::geom::surface::Model;
use crate::inputs::samples::Sample;
use crate::rows::fields::num;
use crate::rows::{MethodId, Metric, Oracle, Tag, Value};
use crate::tolerance;
use nalgebra::Vector3;

fn finite_or_inf(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        f64::INFINITY
    }
}

/// The deformation checks at one sample (none when the surface is not deformed).
pub fn deformed_checks(ctx: &mut CheckCtx, m: &Model, at: &At, s: &Sample) {
    let Some(d) = &m.deformation else {
        return;
    };
    let map = &d.map;
    // Q on the original surface, P = Q·M on the deformed one.
    let q = match (&d.old_parametric, s.st) {
        (Some(op), Some([a, b])) => op.point(a, b),
        _ => map.point_inv(&s.p),
    };
    let p_fwd = map.point(&q);
    let l = m.scale;
    let zero = || Value::text("0");
    if let (Some(imp), Some(old)) = (&m.implicit, &d.old_implicit) {
        let (f, g, _) = implicit_autodiff(imp, &p_fwd);
        let res = finite_or_inf((f / (g.norm() * l)).abs());
        ctx.formula_row(
            at,
            Formula::DeformedImplicit,
            MethodId::Tag(Tag::Generic),
            Oracle::ForwardMap,
            Metric::Residual,
            res,
            tolerance::RESIDUAL,
            Value::Text(format!("F_new(Q*M)={}", num(f))),
            zero(),
        );
        if let Some(poly) = imp.poly() {
            let fp = poly.eval([p_fwd[0], p_fwd[1], p_fwd[2]]);
            let res = finite_or_inf((fp / (g.norm() * l)).abs());
            ctx.formula_row(
                at,
                Formula::DeformedImplicit,
                MethodId::Tag(Tag::Poly),
                Oracle::ForwardMap,
                Metric::Residual,
                res,
                tolerance::RESIDUAL,
                Value::Num(fp),
                zero(),
            );
        }
        // §2.3: N_new = N_old·M_u⁻ᵀ against a reference that does not use the rule.
        let (_, n_old, _) = implicit_autodiff(old, &q);
        let (n_ref, oracle) = if let Some(r) = m.closed_reference(&s.p) {
            (r.n, Oracle::ClosedForm)
        } else if let (Some(par), Some(st)) = (&m.parametric, s.st) {
            let j = parametric_autodiff(par, st);
            (j.ps.cross(&j.pt), Oracle::Parametric12)
        } else {
            (g, Oracle::Autodiff11)
        };
        let nt = tolerance::NORMAL_EXACT;
        ctx.angle_row(at, Formula::DeformedNormal, MethodId::Tag(Tag::Exact), oracle, &deformed_normal(map, &n_old), &n_ref, nt);
        let conf = if map.is_conformal(1e-12) { Tag::Conformal } else { Tag::NonConformal };
        ctx.angle_row(at, Formula::TangentRule, MethodId::Tag(conf), oracle, &tangent_rule_normal(map, &n_old), &n_ref, nt);
        let winv = Vector3::new(map.inv[(3, 0)], map.inv[(3, 1)], map.inv[(3, 2)]);
        if winv.norm() > 0.0 {
            let row = normal_as_affine_vector(map, &n_old);
            let mag = row[3].abs() / (n_old.norm() * winv.norm());
            ctx.formula_row(
                at,
                Formula::AffineW,
                MethodId::Tag(Tag::Exact),
                Oracle::Definition,
                Metric::Nonzero,
                mag,
                tolerance::NONZERO,
                Value::Num(row[3]),
                Value::text("!=0"),
            );
        }
    }
    if let (Some(par), Some(st), Some(imp)) = (&m.parametric, s.st, &m.implicit) {
        // (1.2): S_new(s,t) = S_old(s,t)·M must satisfy F_new = 0 (1.1).
        let pn = par.point(st[0], st[1]);
        let (f, g, _) = implicit_autodiff(imp, &pn);
        let res = finite_or_inf((f / (g.norm() * l)).abs());
        ctx.formula_row(
            at,
            Formula::DeformedParametric,
            MethodId::Tag(Tag::Generic),
            Oracle::Implicit11,
            Metric::Residual,
            res,
            tolerance::RESIDUAL,
            Value::Text(format!("F_new(S_new)={}", num(f))),
            zero(),
        );
        // §4.3: curvature of the deformed surface through F_new and through S_new.
        let (r, _, oracle) = implicit_reference(m, imp, s);
        let (_, gg, hh) = implicit_autodiff(imp, &s.p);
        let j = parametric_autodiff(par, st);
        let ct = tolerance::CURVATURE_EXACT;
        let ni = -gg.normalize();
        let np = j.ps.cross(&j.pt).normalize();
        let f = Formula::DeformedCurvature;
        ctx.curvature_row(at, f, MethodId::Tag(Tag::FNewK), oracle, k_implicit_std(&gg, &hh), r.k, r.kmax(), 2, ct);
        ctx.curvature_row(at, f, MethodId::Tag(Tag::FNewH), oracle, h_implicit_std(&gg, &hh), r.h_for(&ni), r.kmax(), 1, ct);
        let (r2, _, oracle2) = parametric_reference(m, s, st);
        ctx.curvature_row(at, f, MethodId::Tag(Tag::SNewK), oracle2, k_43(&j), r2.k, r2.kmax(), 2, ct);
        ctx.curvature_row(at, f, MethodId::Tag(Tag::SNewH), oracle2, h_44(&j), r2.h_for(&np), r2.kmax(), 1, ct);
    }
}
