//! The lecture suite: every formula of §1–§4 checked on one case surface, producing
//! `checks.csv` rows. The references are chosen independent of the formula under test:
//! a closed form (double-double) when the surface has one, else the *other*
//! representation (implicit ↔ parametric), else the eigenvalues of the shape operator.

use crate::spec::Case;
use crate::rows::check::{hex, hex3, num, num3, rel_error, ulp_error, Check};
use crate::geom::curvature::*;
use crate::geom::derivative::{
    implicit_autodiff, implicit_derivs, parametric_autodiff, parametric_derivs, Method,
};
use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::geom::normal::*;
use crate::geom::closed::Reference;
use crate::inputs::samples::{rng_for, samples, Sample};
use crate::tolerance::{self, Tolerance};
use nalgebra::Vector3;

struct Out<'a> {
    case: &'a Case,
    model: &'a Model,
    rows: Vec<Check>,
}

/// One value checked against a reference.
struct Row<'s> {
    formula: &'s str,
    method: String,
    oracle: &'s str,
    sample: usize,
    metric: &'s str,
    error: f64,
    tol: Tolerance,
    value: String,
    reference: String,
    input: &'s str,
}

impl Out<'_> {
    fn push(&mut self, r: Row) {
        if !self.case.wants(r.formula) {
            return;
        }
        let r = Row {
            tol: self.case.tol(r.tol),
            ..r
        };
        let pass = match r.metric {
            "nonzero" => r.error > r.tol.value,
            _ => r.error <= r.tol.value,
        };
        self.rows.push(Check {
            case: self.case.name.clone(),
            surface: self.model.name.clone(),
            formula: r.formula.into(),
            method: r.method,
            oracle: r.oracle.into(),
            sample: r.sample,
            metric: r.metric.into(),
            error: r.error,
            tolerance: r.tol.value,
            pass,
            value: r.value,
            reference: r.reference,
            input: r.input.into(),
        });
    }

    /// A relative curvature check, with the floor scaled to K (power 2) or H (power 1)
    /// by the reference's principal-curvature scale `kmax` (see `tolerance::CURVATURE_FLOOR`).
    #[allow(clippy::too_many_arguments)]
    fn curv(
        &mut self,
        formula: &str,
        method: String,
        oracle: &str,
        i: usize,
        v: f64,
        r: f64,
        kmax: f64,
        power: i32,
        tol: Tolerance,
        input: &str,
    ) {
        let error = rel_error(v, r, self.floor(kmax, power));
        self.push(Row {
            formula,
            method,
            oracle,
            sample: i,
            metric: "rel",
            error,
            tol,
            value: num(v),
            reference: num(r),
            input,
        });
    }

    fn floor(&self, kmax: f64, power: i32) -> f64 {
        let scale = if kmax > 0.0 {
            kmax
        } else {
            1.0 / self.model.scale
        };
        tolerance::CURVATURE_FLOOR.value * scale.powi(power)
    }

    #[allow(clippy::too_many_arguments)]
    fn angle(
        &mut self,
        formula: &str,
        method: String,
        oracle: &str,
        i: usize,
        v: &Vector3<f64>,
        r: &Vector3<f64>,
        tol: Tolerance,
        input: &str,
    ) {
        let a = line_angle(v, r);
        let error = if a.is_finite() { a } else { f64::INFINITY };
        self.push(Row {
            formula,
            method,
            oracle,
            sample: i,
            metric: "angle",
            error,
            tol,
            value: num3(v),
            reference: num3(r),
            input,
        });
    }
}

fn input_text(s: &Sample) -> String {
    match s.st {
        Some([a, b]) => format!("p={};st={},{}", hex3(&s.p), hex(a), hex(b)),
        None => format!("p={}", hex3(&s.p)),
    }
}

/// Curvature and normal references for the implicit formulas at a sample.
fn implicit_reference(
    m: &Model,
    imp: &Implicit,
    s: &Sample,
) -> (Reference, Vector3<f64>, &'static str) {
    if let Some(r) = m.closed_reference(&s.p) {
        return (r, r.n, "closed-form");
    }
    if let (Some(par), Some(st)) = (&m.parametric, s.st) {
        let j = parametric_autodiff(par, st);
        let n = j.ps.cross(&j.pt).normalize();
        let kh = KH::from_principal(parametric_principal(&j));
        let k = if m.developable { 0.0 } else { kh.k };
        return (Reference { k, h: kh.h, n }, n, "parametric");
    }
    let (_, g, h) = implicit_autodiff(imp, &s.p);
    let kh = KH::from_principal(implicit_principal(&g, &h));
    let n = -g.normalize();
    (
        Reference {
            k: kh.k,
            h: kh.h,
            n,
        },
        n,
        "shape-operator",
    )
}

/// Curvature and normal references for the parametric formulas at a sample.
fn parametric_reference(
    m: &Model,
    s: &Sample,
    st: [f64; 2],
) -> (Reference, Vector3<f64>, &'static str) {
    if let Some(r) = m.closed_reference(&s.p) {
        return (r, r.n, "closed-form");
    }
    if let Some(imp) = &m.implicit {
        let (_, g, h) = implicit_autodiff(imp, &s.p);
        let kh = KH::from_principal(implicit_principal(&g, &h));
        let n = -g.normalize();
        let k = if m.developable { 0.0 } else { kh.k };
        return (Reference { k, h: kh.h, n }, n, "implicit");
    }
    let par = m.parametric.as_ref().expect("parametric model");
    let j = parametric_autodiff(par, st);
    let n = j.ps.cross(&j.pt).normalize();
    let kh = KH::from_principal(parametric_principal(&j));
    if m.developable {
        return (
            Reference { k: 0.0, h: kh.h, n },
            n,
            "developable+weingarten",
        );
    }
    (
        Reference {
            k: kh.k,
            h: kh.h,
            n,
        },
        n,
        "weingarten",
    )
}

fn implicit_checks(o: &mut Out, imp: &Implicit, i: usize, s: &Sample, input: &str) {
    let (r, n_ref, oracle) = implicit_reference(o.model, imp, s);
    let scale = o.model.scale;
    for &method in &o.case.methods.clone() {
        let (g, h) = implicit_derivs(imp, &s.p, method, scale);
        let name = method.name();
        o.angle(
            "2.1",
            name.clone(),
            oracle,
            i,
            &g,
            &n_ref,
            tolerance::normal(method),
            input,
        );
        let ct = tolerance::curvature(method);
        let n_f = -g / g.norm();
        let h_ref = r.h_for(&n_f);
        o.curv(
            "4.1a",
            name.clone(),
            oracle,
            i,
            k_41a_printed(&g, &h),
            r.k,
            r.kmax(),
            2,
            ct,
            input,
        );
        o.curv(
            "4.1b",
            name.clone(),
            oracle,
            i,
            k_41b_printed(&g, &h),
            r.k,
            r.kmax(),
            2,
            ct,
            input,
        );
        o.curv(
            "4.1-std",
            name.clone(),
            oracle,
            i,
            k_implicit_std(&g, &h),
            r.k,
            r.kmax(),
            2,
            ct,
            input,
        );
        o.curv(
            "4.2a",
            name.clone(),
            oracle,
            i,
            h_42a_printed(&g, &h),
            h_ref,
            r.kmax(),
            1,
            ct,
            input,
        );
        let div = match method {
            Method::Analytic => h_42b_divergence_expanded(&g, &h),
            Method::Autodiff => h_42b_divergence_autodiff(imp, &s.p),
            Method::Fd(step) => h_42b_divergence_fd(|q| imp.grad_analytic(q), &s.p, step * scale),
        };
        o.curv(
            "4.2b",
            name.clone(),
            oracle,
            i,
            div,
            h_ref,
            r.kmax(),
            1,
            ct,
            input,
        );
        o.curv(
            "4.2-std",
            name.clone(),
            oracle,
            i,
            h_implicit_std(&g, &h),
            h_ref,
            r.kmax(),
            1,
            ct,
            input,
        );
        if method == Method::Autodiff && oracle == "closed-form" {
            let cands = [
                ("4.1-std", k_implicit_std(&g, &h), r.k, 2),
                ("4.2-std", h_implicit_std(&g, &h), h_ref, 1),
            ];
            // ULPs only where the reference is not near 0 (an ulp of 0 is meaningless).
            let keep: Vec<_> = cands
                .into_iter()
                .filter(|c| c.2.abs() >= o.floor(r.kmax(), c.3))
                .collect();
            for (f, v, rv, _) in keep {
                let error = ulp_error(v, rv);
                o.push(Row {
                    formula: f,
                    method: name.clone(),
                    oracle,
                    sample: i,
                    metric: "ulp",
                    error,
                    tol: tolerance::ULP_STD,
                    value: num(v),
                    reference: num(rv),
                    input,
                });
            }
        }
    }
}

fn parametric_checks(o: &mut Out, i: usize, s: &Sample, st: [f64; 2], input: &str) {
    let par = o.model.parametric.clone().expect("parametric");
    let (r, n_ref, oracle) = parametric_reference(o.model, s, st);
    for &method in &o.case.methods.clone() {
        let j = parametric_derivs(&par, st, method);
        let name = method.name();
        let n = j.ps.cross(&j.pt);
        o.angle(
            "2.2",
            name.clone(),
            oracle,
            i,
            &n,
            &n_ref,
            tolerance::normal(method),
            input,
        );
        let ct = tolerance::curvature(method);
        o.curv(
            "4.3",
            name.clone(),
            oracle,
            i,
            k_43(&j),
            r.k,
            r.kmax(),
            2,
            ct,
            input,
        );
        o.curv(
            "4.4",
            name.clone(),
            oracle,
            i,
            h_44(&j),
            r.h_for(&n.normalize()),
            r.kmax(),
            1,
            ct,
            input,
        );
    }
}

/// Implicit and parametric forms at the same point agree (standard forms, exact derivatives).
fn agreement_checks(o: &mut Out, imp: &Implicit, i: usize, s: &Sample, st: [f64; 2], input: &str) {
    let par = o.model.parametric.clone().expect("parametric");
    let (_, g, h) = implicit_autodiff(imp, &s.p);
    let j = parametric_autodiff(&par, st);
    let np = j.ps.cross(&j.pt).normalize();
    let ni = -g.normalize();
    let hi = h_implicit_std(&g, &h);
    let hp_as_implicit = if np.dot(&ni) < 0.0 {
        -h_44(&j)
    } else {
        h_44(&j)
    };
    let ct = tolerance::CURVATURE_EXACT;
    let kmax = Reference {
        k: k_43(&j),
        h: h_44(&j),
        n: np,
    }
    .kmax();
    o.curv(
        "agree",
        "K:implicit-vs-parametric".into(),
        "parametric",
        i,
        k_implicit_std(&g, &h),
        k_43(&j),
        kmax,
        2,
        ct,
        input,
    );
    o.curv(
        "agree",
        "H:implicit-vs-parametric".into(),
        "parametric",
        i,
        hi,
        hp_as_implicit,
        kmax,
        1,
        ct,
        input,
    );
}

fn deformed_checks(o: &mut Out, i: usize, s: &Sample, input: &str) {
    let m = o.model;
    let Some(d) = m.deformation.clone() else {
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
    if let (Some(imp), Some(old)) = (&m.implicit, &d.old_implicit) {
        let (f, g, _) = implicit_autodiff(imp, &p_fwd);
        let res = (f / (g.norm() * l)).abs();
        let val = format!("F_new(Q*M)={}", num(f));
        o.push(Row {
            formula: "1.1",
            method: "generic".into(),
            oracle: "forward-map",
            sample: i,
            metric: "residual",
            error: if res.is_finite() { res } else { f64::INFINITY },
            tol: tolerance::RESIDUAL,
            value: val,
            reference: "0".into(),
            input,
        });
        if let Some(poly) = imp.poly() {
            let fp = poly.eval([p_fwd[0], p_fwd[1], p_fwd[2]]);
            let res = (fp / (g.norm() * l)).abs();
            o.push(Row {
                formula: "1.1",
                method: "poly".into(),
                oracle: "forward-map",
                sample: i,
                metric: "residual",
                error: if res.is_finite() { res } else { f64::INFINITY },
                tol: tolerance::RESIDUAL,
                value: num(fp),
                reference: "0".into(),
                input,
            });
        }
        // §2.3: N_new = N_old·M_u⁻ᵀ against a reference that does not use the rule.
        let (_, n_old, _) = implicit_autodiff(old, &q);
        let (n_ref, oracle) = if let Some(r) = m.closed_reference(&s.p) {
            (r.n, "closed-form")
        } else if let (Some(par), Some(st)) = (&m.parametric, s.st) {
            let j = parametric_autodiff(par, st);
            (j.ps.cross(&j.pt), "parametric-1.2")
        } else {
            (g, "autodiff-1.1")
        };
        let nt = tolerance::NORMAL_EXACT;
        o.angle(
            "2.3",
            "exact".into(),
            oracle,
            i,
            &deformed_normal(map, &n_old),
            &n_ref,
            nt,
            input,
        );
        let conf = if map.is_conformal(1e-12) {
            "conformal"
        } else {
            "non-conformal"
        };
        o.angle(
            "2.3-tangent-rule",
            conf.into(),
            oracle,
            i,
            &tangent_rule_normal(map, &n_old),
            &n_ref,
            nt,
            input,
        );
        let winv = Vector3::new(map.inv[(3, 0)], map.inv[(3, 1)], map.inv[(3, 2)]);
        if winv.norm() > 0.0 {
            let row = normal_as_affine_vector(map, &n_old);
            let mag = row[3].abs() / (n_old.norm() * winv.norm());
            o.push(Row {
                formula: "2.3-w",
                method: "exact".into(),
                oracle: "definition",
                sample: i,
                metric: "nonzero",
                error: mag,
                tol: tolerance::NONZERO,
                value: num(row[3]),
                reference: "!=0".into(),
                input,
            });
        }
    }
    if let (Some(par), Some(st), Some(imp)) = (&m.parametric, s.st, &m.implicit) {
        // (1.2): S_new(s,t) = S_old(s,t)·M must satisfy F_new = 0 (1.1).
        let pn = par.point(st[0], st[1]);
        let (f, g, _) = implicit_autodiff(imp, &pn);
        let res = (f / (g.norm() * l)).abs();
        o.push(Row {
            formula: "1.2",
            method: "generic".into(),
            oracle: "implicit-1.1",
            sample: i,
            metric: "residual",
            error: if res.is_finite() { res } else { f64::INFINITY },
            tol: tolerance::RESIDUAL,
            value: format!("F_new(S_new)={}", num(f)),
            reference: "0".into(),
            input,
        });
        // §4.3: curvature of the deformed surface through F_new and through S_new.
        let (r, _, oracle) = implicit_reference(m, imp, s);
        let (_, gg, hh) = implicit_autodiff(imp, &s.p);
        let j = parametric_autodiff(par, st);
        let ct = tolerance::CURVATURE_EXACT;
        let ni = -gg.normalize();
        let np = j.ps.cross(&j.pt).normalize();
        o.curv(
            "S4.3",
            "F_new:K".into(),
            oracle,
            i,
            k_implicit_std(&gg, &hh),
            r.k,
            r.kmax(),
            2,
            ct,
            input,
        );
        o.curv(
            "S4.3",
            "F_new:H".into(),
            oracle,
            i,
            h_implicit_std(&gg, &hh),
            r.h_for(&ni),
            r.kmax(),
            1,
            ct,
            input,
        );
        let (r2, _, oracle2) = parametric_reference(m, s, st);
        o.curv(
            "S4.3",
            "S_new:K".into(),
            oracle2,
            i,
            k_43(&j),
            r2.k,
            r2.kmax(),
            2,
            ct,
            input,
        );
        o.curv(
            "S4.3",
            "S_new:H".into(),
            oracle2,
            i,
            h_44(&j),
            r2.h_for(&np),
            r2.kmax(),
            1,
            ct,
            input,
        );
    }
}

/// Run every applicable check on one surface of a case: the formula checks, and the
/// intersection checks when the case has `[rays]`. Returns the rows and the timings.
pub fn run_surface(
    case: &Case,
    model: &Model,
    seed: u64,
) -> (Vec<Check>, Vec<crate::checks::rays::Timing>) {
    let mut rows = formula_checks(case, model, seed);
    let mut times = vec![];
    if let Some(spec) = &case.rays {
        let (r, t) = crate::checks::rays::run_rays(case, model, seed, spec);
        rows.extend(r);
        times = t;
    }
    (rows, times)
}

/// The formula checks (§1, §2, §4) on one surface of a case.
pub fn formula_checks(case: &Case, model: &Model, seed: u64) -> Vec<Check> {
    let mut rng = rng_for(seed ^ case.seed, &case.name, &model.name);
    let mut pts: Vec<Sample> = model
        .params
        .iter()
        .map(|st| Sample {
            p: model
                .parametric
                .as_ref()
                .expect("validated")
                .point(st[0], st[1]),
            st: Some(*st),
        })
        .collect();
    for q in &model.points {
        let p = nalgebra::Vector3::from(*q);
        let st = model
            .parametric
            .as_ref()
            .and_then(|par| crate::intersect::locate(par, &p, model.scale))
            .map(|(a, b)| [a, b]);
        pts.push(Sample { p, st });
    }
    pts.extend(samples(model, case.samples, &mut rng, case.sample_box));
    let mut o = Out {
        case,
        model,
        rows: vec![],
    };
    for (i, s) in pts.iter().enumerate() {
        let input = input_text(s);
        if let Some(imp) = &model.implicit {
            implicit_checks(&mut o, imp, i, s, &input);
        }
        if let Some(st) = s.st {
            parametric_checks(&mut o, i, s, st, &input);
            if let Some(imp) = &model.implicit {
                agreement_checks(&mut o, imp, i, s, st, &input);
            }
        }
        deformed_checks(&mut o, i, s, &input);
    }
    o.rows
}
