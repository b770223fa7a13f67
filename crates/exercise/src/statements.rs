//! The "give an example" and "show that" exercises: 1a (a counterexample), 1b (the
//! adjoint identity, tested as printed) and 6 (the sphere's curvatures by every formula).

use super::expr::{eval, parse_assignments, Env, Value};
use super::normals::fmt3;
use super::{answer_err, plain_err, AnswerError, Id, Verdict, INSTANCES, POINTS};
use crate::geom::curvature::{
    h_42a_printed, h_42b_divergence_autodiff, h_44, h_implicit_std, k_41a_printed, k_41b_printed, k_43, k_implicit_std,
};
use crate::geom::derivative::{implicit_autodiff, parametric_autodiff};
use crate::geom::implicit::Implicit;
use crate::geom::parametric::Parametric;
use crate::tolerance;
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::fmt::Write as _;

fn rowmul(v: &Vector3<f64>, m: &Matrix3<f64>) -> Vector3<f64> {
    (v.transpose() * m).transpose()
}

pub(super) fn check_1a(text: &str) -> Result<Verdict, AnswerError> {
    let a = parse_assignments(text, &["u", "v", "M"]).map_err(|e| answer_err(Id::E1a, e))?;
    let vars = BTreeMap::new();
    let f = |_: &str, _: f64| None;
    let env = Env { vars: &vars, funcs: &f, func_names: &[] };
    let get = |n: &str| a.get(n).ok_or_else(|| plain_err(Id::E1a, format!("missing `{n} = ...`")));
    let (u, v, m) = match (eval(get("u")?, &env), eval(get("v")?, &env), eval(get("M")?, &env)) {
        (Ok(Value::V(u)), Ok(Value::V(v)), Ok(Value::M(m))) => (u, v, m),
        (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => return Err(answer_err(Id::E1a, e)),
        _ => return Err(plain_err(Id::E1a, "u and v must be vectors [a, b, c] and M a matrix [[..],[..],[..]]")),
    };
    let lhs = rowmul(&u.cross(&v), &m);
    let point = format!(
        "u = {}, v = {}, M rows = {}, {}, {}",
        fmt3(&u),
        fmt3(&v),
        fmt3(&m.row(0).transpose()),
        fmt3(&m.row(1).transpose()),
        fmt3(&m.row(2).transpose())
    );
    let differ = sides_differ(&u, &v, &m).ok_or_else(|| {
        plain_err(Id::E1a, "u, v or M holds a non-finite value (an overflow in its evaluation); it cannot be judged: use smaller numbers")
    })?;
    if differ {
        Ok(Verdict::Correct)
    } else {
        Ok(Verdict::Incorrect { point, expected: "(u×v)·M ≠ (u·M)×(v·M)".into(), got: format!("both sides equal {}", fmt3(&lhs)) })
    }
}

/// Whether (u×v)·M ≠ (u·M)×(v·M), judged after exact power-of-two scaling (1a's guard,
/// like the normals' `parallel`): both sides are linear in u and in v, so u and v are
/// brought to a largest component in [1, 2) exactly; the left side is linear in M and the
/// right quadratic, so with M = 2^e·M₀ the sides are L·2^e and R·2^2e for the scaled
/// L, R, compared with the common power of two taken out. Tiny or huge vectors can no
/// longer underflow both sides to 0 (a true counterexample judged incorrect) or overflow.
/// None: a non-finite input.
fn sides_differ(u: &Vector3<f64>, v: &Vector3<f64>, m: &Matrix3<f64>) -> Option<bool> {
    use crate::numeric::{exponent, pow2};
    let (us, vs) = (super::normals::unit_scale(u)?, super::normals::unit_scale(v)?);
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let mmax = m.amax();
    if us.amax() == 0.0 || vs.amax() == 0.0 || mmax == 0.0 {
        return Some(false); // both sides are exactly zero
    }
    let e = exponent(mmax);
    let ms = m.map(|x| pow2(x, -e));
    let l = rowmul(&us.cross(&vs), &ms);
    let r = rowmul(&us, &ms).cross(&rowmul(&vs, &ms));
    // The true sides are 2^k·l·2^e and 2^k·r·2^2e (k from u and v): compare l with r·2^e.
    let (ln, rn) = (l.amax(), r.amax());
    if ln == 0.0 || rn == 0.0 {
        return Some(ln != rn);
    }
    let top = exponent(ln).max(exponent(rn).saturating_add(e));
    let (l, r) = (l.map(|x| pow2(x, -top)), r.map(|x| pow2(x, e - top)));
    Some((l - r).norm() > tolerance::EXERCISE_PARALLEL.value * (l.norm() + r.norm()))
}

fn cof(m: &Matrix3<f64>) -> Matrix3<f64> {
    crate::geom::curvature::cofactor3(m)
}

pub(super) fn check_1b(seed: u64) -> Verdict {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = String::new();
    let mut counter = None;
    let (mut adj_ok, mut cof_ok, mut std_ok, mut det_ok) = (true, true, true, true);
    let n = INSTANCES * POINTS * 4;
    for _ in 0..n {
        let mut r = || rng.gen_range(-2.0..2.0);
        let (u, v) = (Vector3::new(r(), r(), r()), Vector3::new(r(), r(), r()));
        let m = Matrix3::new(r(), r(), r(), r(), r(), r(), r(), r(), r());
        let lhs = rowmul(&u.cross(&v), &m);
        let tol = |a: &Vector3<f64>, b: &Vector3<f64>| (a - b).norm() <= 1e-10 * (a.norm() + b.norm() + 1.0);
        let c = cof(&m);
        let printed_cof = rowmul(&u, &c).cross(&rowmul(&v, &c));
        let printed_adj = rowmul(&u, &c.transpose()).cross(&rowmul(&v, &c.transpose()));
        if !tol(&lhs, &printed_cof) && counter.is_none() {
            counter = Some(format!(
                "u = {}, v = {}, det M = {:.4}: (u×v)·M = {}, (u·M*)×(v·M*) = {} (M* the cofactor matrix)",
                fmt3(&u),
                fmt3(&v),
                m.determinant(),
                fmt3(&lhs),
                fmt3(&printed_cof)
            ));
        }
        cof_ok &= tol(&lhs, &printed_cof);
        adj_ok &= tol(&lhs, &printed_adj);
        std_ok &= tol(&rowmul(&u, &m).cross(&rowmul(&v, &m)), &rowmul(&u.cross(&v), &c));
        det_ok &= tol(&printed_cof, &(lhs * m.determinant()));
    }
    let holds = cof_ok || adj_ok;
    let _ = writeln!(report, "The identity as printed, (u×v)·M = (u·M*)×(v·M*), on {n} random instances:");
    let _ =
        writeln!(report, "  with M* the cofactor matrix (the lecture's adjoint, as for hess*): {}", if cof_ok { "holds" } else { "fails" });
    let _ = writeln!(report, "  with M* the adjugate (transposed cofactors): {}", if adj_ok { "holds" } else { "fails" });
    if let Some(c) = counter {
        let _ = writeln!(report, "counterexample: {c}");
    }
    let _ = writeln!(report, "Nearest correct identities, confirmed on the same instances:");
    let _ = writeln!(report, "  (u·M)×(v·M) = (u×v)·M*  (M* cofactor matrix): {}", if std_ok { "holds" } else { "fails" });
    let _ = writeln!(
        report,
        "  (u·M*)×(v·M*) = det(M)·(u×v)·M: {}, so the printed identity holds exactly when det M = 1",
        if det_ok { "holds" } else { "fails" }
    );
    Verdict::Statement { holds, report }
}

pub(super) fn check_6(seed: u64) -> Verdict {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst: BTreeMap<&str, (f64, f64, f64)> = BTreeMap::new(); // formula → (rel err, value, expected)
    let mut note = |k: &'static str, v: f64, want: f64| {
        let e = ((v - want) / want).abs();
        let w = worst.entry(k).or_insert((0.0, v, want));
        if e >= w.0 {
            *w = (e, v, want);
        }
    };
    for _ in 0..INSTANCES * POINTS {
        let r = 10f64.powf(rng.gen_range(-1.0..1.0));
        let imp = Implicit::Sphere { center: [0.0; 3], r };
        let par = Parametric::RationalSphere { r };
        let (s, t) = (rng.gen_range(-1.5..1.5), rng.gen_range(-1.5..1.5));
        let p = par.point(s, t);
        let (_, g, h) = implicit_autodiff(&imp, &p);
        note("(4.1) first form, implicit", k_41a_printed(&g, &h), 1.0 / (r * r));
        note("(4.1) second form, implicit", k_41b_printed(&g, &h), 1.0 / (r * r));
        note("standard K, implicit", k_implicit_std(&g, &h), 1.0 / (r * r));
        note("(4.2) quotient, implicit", h_42a_printed(&g, &h), 1.0 / r);
        note("(4.2) divergence, implicit", h_42b_divergence_autodiff(&imp, &p), 1.0 / r);
        note("standard H, implicit", h_implicit_std(&g, &h), 1.0 / r);
        let j = parametric_autodiff(&par, [s, t]);
        note("(4.3) K, parametric (ii)", k_43(&j), 1.0 / (r * r));
        note("(4.4) |H|, parametric (ii)", h_44(&j).abs(), 1.0 / r);
    }
    let mut report = String::from(
        "Sphere of radius R (R log-uniform in [0.1, 10]); H for the inward normal (implicit), |H| for P_s×P_t (parametric):\n",
    );
    let tol = tolerance::CURVATURE_EXACT.value;
    let mut std_ok = true;
    for (k, (e, v, want)) in &worst {
        let ok = *e <= tol;
        if k.starts_with("standard") || k.starts_with("(4.3)") || k.starts_with("(4.4)") || k.starts_with("(4.1) second") {
            std_ok &= ok;
        }
        let _ = writeln!(
            report,
            "  {k}: {} (worst relative error {e:.2e}; e.g. {v:.6} where the exercise says {want:.6})",
            if ok { "confirms" } else { "disagrees" }
        );
    }
    let _ = writeln!(report, "The statement H = 1/R, K = 1/R² {} by (4.1) second form, (4.3), (4.4) and the standard implicit forms; the printed (4.1) first form and both forms of (4.2) disagree (factor |∇F| = 2R and 2).", if std_ok { "is confirmed" } else { "is NOT confirmed" });
    Verdict::Statement { holds: std_ok, report }
}
