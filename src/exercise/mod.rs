//! The exercise checker for the lecture's exercises 1–6: a student's answer is evaluated at
//! seeded random points and instances and compared with the reference under the right
//! equivalence (WeBWorK-style). Answers are untrusted: see `expr` for the limits.

pub mod expr;

use crate::geom::curvature::{
    h_42a_printed, h_42b_divergence_autodiff, h_44, h_implicit_std, k_41a_printed, k_41b_printed,
    k_43, k_implicit_std,
};
use crate::geom::derivative::{implicit_autodiff, parametric_autodiff};
use crate::geom::implicit::Implicit;
use crate::geom::parametric::Parametric;
use crate::tolerance;
use expr::{eval, names, parse, parse_assignments, Env, ExprError, Node, Value};
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Random instances per check (see `tolerance::EXERCISE_INSTANCES`).
pub const INSTANCES: usize = tolerance::EXERCISE_INSTANCES.value as usize;
/// Sample points per instance (see `tolerance::EXERCISE_POINTS`).
pub const POINTS: usize = tolerance::EXERCISE_POINTS.value as usize;

/// (id, one-line summary).
pub const EXERCISES: &[(&str, &str)] = &[
    ("1a", "an example u, v, M with (u×v)·M ≠ (u·M)×(v·M); answer `u=[..]; v=[..]; M=[[..],[..],[..]]`"),
    ("1b", "show that (u×v)·M = (u·M*)×(v·M*): checks the identity as printed on random instances"),
    ("2", "normal N(s,t) of the generalized cylinder C(s,t) = D(s) + t·v; names s, t, D(s), dD(s), v"),
    ("3", "normal N(s,t) of the generalized cone C(s,t) = (1−t)·D(s) + t·Q; names s, t, D(s), dD(s), Q"),
    ("4", "normal N(s,t) of the ruled surface R(s,t) = (1−t)·U1(s) + t·U2(s); names s, t, U1, U2, dU1, dU2"),
    ("5a", "the normal to xyz − 1 = 0 at (2, 1, 0.5), as a vector of numbers"),
    ("5b", "the implicit equation of xyz − 1 = 0 rotated by π/6 about z, then translated by (1, 3, 2); names x, y, z"),
    ("6", "derive H = 1/R and K = 1/R² for the sphere: checks every curvature formula of §4, implicit and parametric"),
];

/// The checker's verdict.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    Correct,
    /// With one counterexample.
    Incorrect {
        point: String,
        expected: String,
        got: String,
    },
    /// For the "show that" exercises: whether the statement holds as printed, and the report.
    Statement {
        holds: bool,
        report: String,
    },
}

/// An answer that cannot be checked (exit status 2).
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerError {
    pub msg: String,
    pub allowed: Vec<String>,
}

impl std::fmt::Display for AnswerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}\nallowed names: {}",
            self.msg,
            self.allowed.join(", ")
        )
    }
}

fn allowed(id: &str) -> (Vec<&'static str>, Vec<&'static str>) {
    // (variables, symbolic functions)
    match id {
        "2" => (vec!["s", "t", "v"], vec!["D", "dD"]),
        "3" => (vec!["s", "t", "Q"], vec!["D", "dD"]),
        "4" => (vec!["s", "t"], vec!["U1", "U2", "dU1", "dU2"]),
        "5b" => (vec!["x", "y", "z"], vec![]),
        "1a" => (vec!["u", "v", "M"], vec![]),
        _ => (vec![], vec![]),
    }
}

fn allowed_list(id: &str) -> Vec<String> {
    let (v, f) = allowed(id);
    let mut out: Vec<String> = v.iter().map(|s| s.to_string()).collect();
    out.extend(f.iter().map(|s| format!("{s}(s)")));
    out.extend(expr::FUNCTIONS.iter().map(|s| format!("{s}(...)")));
    out.extend(expr::CONSTANTS.iter().map(|s| s.to_string()));
    out
}

fn answer_err(id: &str, e: ExprError) -> AnswerError {
    AnswerError {
        msg: e.to_string(),
        allowed: allowed_list(id),
    }
}

/// Parse an answer and check that it names only allowed names (before any evaluation).
fn parse_answer(id: &str, text: &str) -> Result<Node, AnswerError> {
    let n = parse(text).map_err(|e| answer_err(id, e))?;
    let (vars, funcs) = allowed(id);
    let mut used = vec![];
    names(&n, &mut used);
    for (name, pos, call) in used {
        let ok = if call {
            funcs.contains(&name.as_str()) || expr::FUNCTIONS.contains(&name.as_str())
        } else {
            vars.contains(&name.as_str()) || name == "pi"
        };
        if !ok {
            return Err(answer_err(
                id,
                ExprError {
                    pos,
                    msg: format!("unknown name `{name}`"),
                },
            ));
        }
    }
    Ok(n)
}

/// A random curve with its derivative, planar (in the plane spanned by a, b) or not.
#[derive(Debug, Clone)]
struct Curve {
    c: [Vector3<f64>; 4],
    wave: Vector3<f64>,
    omega: f64,
}

impl Curve {
    fn random(rng: &mut ChaCha8Rng, plane: Option<(Vector3<f64>, Vector3<f64>)>) -> Curve {
        let mut r3 = || {
            Vector3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            )
        };
        let (a, b) = (r3(), r3());
        let c0 = r3();
        let inplane = |x: f64, y: f64| match plane {
            Some((p, q)) => p * x + q * y,
            None => Vector3::new(x, y, x * y - 0.5 * x),
        };
        let _ = (a, b);
        let mut k = || rng.gen_range(-1.0..1.0);
        let c = [c0, inplane(k(), k()), inplane(k(), k()), inplane(k(), k())];
        let wave = inplane(k(), k());
        Curve {
            c,
            wave,
            omega: 0.5 + k().abs() * 1.5,
        }
    }
    fn at(&self, s: f64) -> Vector3<f64> {
        self.c[0]
            + self.c[1] * s
            + self.c[2] * (s * s)
            + self.c[3] * (s * s * s)
            + self.wave * (self.omega * s).sin()
    }
    fn d(&self, s: f64) -> Vector3<f64> {
        self.c[1]
            + self.c[2] * (2.0 * s)
            + self.c[3] * (3.0 * s * s)
            + self.wave * (self.omega * (self.omega * s).cos())
    }
}

fn fmt3(v: &Vector3<f64>) -> String {
    format!("[{:.6e}, {:.6e}, {:.6e}]", v[0], v[1], v[2])
}

/// Is `got` a non-zero multiple of `want` (within the parallelism tolerance)?
fn parallel(got: &Vector3<f64>, want: &Vector3<f64>) -> bool {
    let (g, w) = (got.norm(), want.norm());
    got.iter().all(|x| x.is_finite())
        && g > tolerance::EXERCISE_ZERO.value * w
        && got.cross(want).norm() <= tolerance::EXERCISE_PARALLEL.value * g * w
}

/// Check a normal-vector answer for exercises 2–4.
fn check_normal(id: &str, text: &str, seed: u64) -> Result<Verdict, AnswerError> {
    let node = parse_answer(id, text)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for inst in 0..INSTANCES {
        let e1 = Vector3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        )
        .normalize();
        let e2 = e1
            .cross(&Vector3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            ))
            .normalize();
        let planar = Some((e1, e2));
        let d = Curve::random(&mut rng, if id == "4" { None } else { planar });
        let d2 = Curve::random(&mut rng, None);
        // v (exercise 2) and Q (exercise 3) off the curve's plane.
        let off = e1.cross(&e2) * rng.gen_range(0.5..1.5) + e1 * rng.gen_range(-0.5..0.5);
        for _ in 0..POINTS {
            let s: f64 = rng.gen_range(-1.0..1.0);
            let t: f64 = match id {
                "3" => rng.gen_range(0.0..0.9),
                "4" => rng.gen_range(0.0..1.0),
                _ => rng.gen_range(-1.0..1.0),
            };
            let (want, vars): (Vector3<f64>, BTreeMap<&str, Value>) = match id {
                "2" => (
                    d.d(s).cross(&off),
                    [("s", Value::S(s)), ("t", Value::S(t)), ("v", Value::V(off))]
                        .into_iter()
                        .collect(),
                ),
                "3" => (
                    (d.d(s) * (1.0 - t)).cross(&(off - d.at(s))),
                    [("s", Value::S(s)), ("t", Value::S(t)), ("Q", Value::V(off))]
                        .into_iter()
                        .collect(),
                ),
                _ => (
                    (d.d(s) * (1.0 - t) + d2.d(s) * t).cross(&(d2.at(s) - d.at(s))),
                    [("s", Value::S(s)), ("t", Value::S(t))]
                        .into_iter()
                        .collect(),
                ),
            };
            if want.norm() < 1e-6 {
                continue;
            }
            let f = |name: &str, x: f64| match name {
                "D" | "U1" => Some(d.at(x)),
                "dD" | "dU1" => Some(d.d(x)),
                "U2" => Some(d2.at(x)),
                "dU2" => Some(d2.d(x)),
                _ => None,
            };
            let funcs = allowed(id).1;
            let env = Env {
                vars: &vars,
                funcs: &f,
                func_names: &funcs,
            };
            let got = match eval(&node, &env).map_err(|e| answer_err(id, e))? {
                Value::V(v) => v,
                Value::S(x) => return Err(AnswerError { msg: format!("the answer is a number ({x}), but a normal vector is asked for; write a vector, e.g. cross(a, b) or [a, b, c]"), allowed: allowed_list(id) }),
                Value::M(_) => return Err(AnswerError { msg: "the answer is a matrix, but a normal vector is asked for".into(), allowed: allowed_list(id) }),
            };
            if !parallel(&got, &want) {
                let inst_text = match id {
                    "2" => format!(
                        "D(s) = {}, dD(s) = {}, v = {}",
                        fmt3(&d.at(s)),
                        fmt3(&d.d(s)),
                        fmt3(&off)
                    ),
                    "3" => format!(
                        "D(s) = {}, dD(s) = {}, Q = {}",
                        fmt3(&d.at(s)),
                        fmt3(&d.d(s)),
                        fmt3(&off)
                    ),
                    _ => format!(
                        "U1(s) = {}, dU1(s) = {}, U2(s) = {}, dU2(s) = {}",
                        fmt3(&d.at(s)),
                        fmt3(&d.d(s)),
                        fmt3(&d2.at(s)),
                        fmt3(&d2.d(s))
                    ),
                };
                return Ok(Verdict::Incorrect {
                    point: format!("instance {inst}, s = {s:.6}, t = {t:.6}; {inst_text}"),
                    expected: format!("a non-zero multiple of {}", fmt3(&want)),
                    got: fmt3(&got),
                });
            }
        }
    }
    Ok(Verdict::Correct)
}

fn check_5a(text: &str) -> Result<Verdict, AnswerError> {
    let node = parse_answer("5a", text)?;
    let vars = BTreeMap::new();
    let f = |_: &str, _: f64| None;
    let env = Env {
        vars: &vars,
        funcs: &f,
        func_names: &[],
    };
    let want = Vector3::new(0.5, 1.0, 2.0); // ∇(xyz − 1) = (yz, xz, xy) at (2, 1, 0.5)
    match eval(&node, &env).map_err(|e| answer_err("5a", e))? {
        Value::V(v) if parallel(&v, &want) => Ok(Verdict::Correct),
        Value::V(v) => Ok(Verdict::Incorrect {
            point: "P = (2, 1, 0.5)".into(),
            expected: format!("a non-zero multiple of {}", fmt3(&want)),
            got: fmt3(&v),
        }),
        _ => Err(AnswerError {
            msg: "the answer must be a vector [a, b, c]".into(),
            allowed: allowed_list("5a"),
        }),
    }
}

/// The transformed surface of 5b: P_new = P_old·R + v (row vectors), R the rotation by π/6
/// about z, v = (1, 3, 2). F_new(P) = F_old((P − v)·Rᵀ).
pub fn f5b(p: &Vector3<f64>) -> f64 {
    let (c, s) = ((PI / 6.0).cos(), (PI / 6.0).sin());
    let (x, y, z) = (p[0] - 1.0, p[1] - 3.0, p[2] - 2.0);
    (x * c + y * s) * (-x * s + y * c) * z - 1.0
}

fn map5b(q: &Vector3<f64>) -> Vector3<f64> {
    let (c, s) = ((PI / 6.0).cos(), (PI / 6.0).sin());
    Vector3::new(
        q[0] * c - q[1] * s + 1.0,
        q[0] * s + q[1] * c + 3.0,
        q[2] + 2.0,
    )
}

fn check_5b(text: &str, seed: u64) -> Result<Verdict, AnswerError> {
    let node = parse_answer("5b", text)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let g = |p: &Vector3<f64>| -> Result<f64, AnswerError> {
        let vars: BTreeMap<&str, Value> = [
            ("x", Value::S(p[0])),
            ("y", Value::S(p[1])),
            ("z", Value::S(p[2])),
        ]
        .into_iter()
        .collect();
        let f = |_: &str, _: f64| None;
        match eval(
            &node,
            &Env {
                vars: &vars,
                funcs: &f,
                func_names: &[],
            },
        )
        .map_err(|e| answer_err("5b", e))?
        {
            Value::S(x) => Ok(x),
            _ => Err(AnswerError {
                msg: "the answer must be a scalar expression in x, y, z".into(),
                allowed: allowed_list("5b"),
            }),
        }
    };
    let mut on = vec![];
    let mut off = vec![];
    for _ in 0..INSTANCES * POINTS {
        let (a, b): (f64, f64) = (
            rng.gen_range(0.5..2.0) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 },
            rng.gen_range(0.5..2.0),
        );
        let q = Vector3::new(a, b, 1.0 / (a * b));
        let n = Vector3::new(q[1] * q[2], q[0] * q[2], q[0] * q[1]).normalize();
        on.push(map5b(&q));
        off.push(map5b(&(q + n * rng.gen_range(0.05..0.3))));
    }
    let off_vals: Vec<f64> = off.iter().map(&g).collect::<Result<_, _>>()?;
    let scale = off_vals.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (p, v) in off.iter().zip(&off_vals) {
        if !v.is_finite() || v.abs() <= tolerance::EXERCISE_ZERO.value * scale || scale == 0.0 {
            return Ok(Verdict::Incorrect {
                point: format!("P = {} (off the surface)", fmt3(p)),
                expected: format!("a non-zero value (the reference gives {:.6e})", f5b(p)),
                got: format!("{v:.6e}"),
            });
        }
    }
    for p in &on {
        let v = g(p)?;
        if !v.is_finite() || v.abs() > tolerance::EXERCISE_PARALLEL.value * scale {
            return Ok(Verdict::Incorrect {
                point: format!("P = {} (on the transformed surface)", fmt3(p)),
                expected: "0".into(),
                got: format!("{v:.6e}"),
            });
        }
    }
    Ok(Verdict::Correct)
}

fn rowmul(v: &Vector3<f64>, m: &Matrix3<f64>) -> Vector3<f64> {
    (v.transpose() * m).transpose()
}

fn check_1a(text: &str) -> Result<Verdict, AnswerError> {
    let a = parse_assignments(text, &["u", "v", "M"]).map_err(|e| answer_err("1a", e))?;
    let vars = BTreeMap::new();
    let f = |_: &str, _: f64| None;
    let env = Env {
        vars: &vars,
        funcs: &f,
        func_names: &[],
    };
    let get = |n: &str| {
        a.get(n).ok_or_else(|| AnswerError {
            msg: format!("missing `{n} = ...`"),
            allowed: allowed_list("1a"),
        })
    };
    let (u, v, m) = match (
        eval(get("u")?, &env),
        eval(get("v")?, &env),
        eval(get("M")?, &env),
    ) {
        (Ok(Value::V(u)), Ok(Value::V(v)), Ok(Value::M(m))) => (u, v, m),
        (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => return Err(answer_err("1a", e)),
        _ => {
            return Err(AnswerError {
                msg: "u and v must be vectors [a, b, c] and M a matrix [[..],[..],[..]]".into(),
                allowed: allowed_list("1a"),
            })
        }
    };
    let lhs = rowmul(&u.cross(&v), &m);
    let rhs = rowmul(&u, &m).cross(&rowmul(&v, &m));
    let point = format!(
        "u = {}, v = {}, M rows = {}, {}, {}",
        fmt3(&u),
        fmt3(&v),
        fmt3(&m.row(0).transpose()),
        fmt3(&m.row(1).transpose()),
        fmt3(&m.row(2).transpose())
    );
    if (lhs - rhs).norm() > tolerance::EXERCISE_PARALLEL.value * (lhs.norm() + rhs.norm()) {
        Ok(Verdict::Correct)
    } else {
        Ok(Verdict::Incorrect {
            point,
            expected: "(u×v)·M ≠ (u·M)×(v·M)".into(),
            got: format!("both sides equal {}", fmt3(&lhs)),
        })
    }
}

fn cof(m: &Matrix3<f64>) -> Matrix3<f64> {
    crate::geom::curvature::cofactor3(m)
}

fn check_1b(seed: u64) -> Verdict {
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
        let tol = |a: &Vector3<f64>, b: &Vector3<f64>| {
            (a - b).norm() <= 1e-10 * (a.norm() + b.norm() + 1.0)
        };
        let c = cof(&m);
        let printed_cof = rowmul(&u, &c).cross(&rowmul(&v, &c));
        let printed_adj = rowmul(&u, &c.transpose()).cross(&rowmul(&v, &c.transpose()));
        if !tol(&lhs, &printed_cof) && counter.is_none() {
            counter = Some(format!("u = {}, v = {}, det M = {:.4}: (u×v)·M = {}, (u·M*)×(v·M*) = {} (M* the cofactor matrix)", fmt3(&u), fmt3(&v), m.determinant(), fmt3(&lhs), fmt3(&printed_cof)));
        }
        cof_ok &= tol(&lhs, &printed_cof);
        adj_ok &= tol(&lhs, &printed_adj);
        std_ok &= tol(
            &rowmul(&u, &m).cross(&rowmul(&v, &m)),
            &rowmul(&u.cross(&v), &c),
        );
        det_ok &= tol(&printed_cof, &(lhs * m.determinant()));
    }
    let holds = cof_ok || adj_ok;
    let _ = writeln!(
        report,
        "The identity as printed, (u×v)·M = (u·M*)×(v·M*), on {n} random instances:"
    );
    let _ = writeln!(
        report,
        "  with M* the cofactor matrix (the lecture's adjoint, as for hess*): {}",
        if cof_ok { "holds" } else { "fails" }
    );
    let _ = writeln!(
        report,
        "  with M* the adjugate (transposed cofactors): {}",
        if adj_ok { "holds" } else { "fails" }
    );
    if let Some(c) = counter {
        let _ = writeln!(report, "counterexample: {c}");
    }
    let _ = writeln!(
        report,
        "Nearest correct identities, confirmed on the same instances:"
    );
    let _ = writeln!(
        report,
        "  (u·M)×(v·M) = (u×v)·M*  (M* cofactor matrix): {}",
        if std_ok { "holds" } else { "fails" }
    );
    let _ = writeln!(report, "  (u·M*)×(v·M*) = det(M)·(u×v)·M: {}, so the printed identity holds exactly when det M = 1", if det_ok { "holds" } else { "fails" });
    Verdict::Statement { holds, report }
}

fn check_6(seed: u64) -> Verdict {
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
        let imp = Implicit::Sphere {
            center: [0.0; 3],
            r,
        };
        let par = Parametric::RationalSphere { r };
        let (s, t) = (rng.gen_range(-1.5..1.5), rng.gen_range(-1.5..1.5));
        let p = par.point(s, t);
        let (_, g, h) = implicit_autodiff(&imp, &p);
        note(
            "(4.1) first form, implicit",
            k_41a_printed(&g, &h),
            1.0 / (r * r),
        );
        note(
            "(4.1) second form, implicit",
            k_41b_printed(&g, &h),
            1.0 / (r * r),
        );
        note(
            "standard K, implicit",
            k_implicit_std(&g, &h),
            1.0 / (r * r),
        );
        note("(4.2) quotient, implicit", h_42a_printed(&g, &h), 1.0 / r);
        note(
            "(4.2) divergence, implicit",
            h_42b_divergence_autodiff(&imp, &p),
            1.0 / r,
        );
        note("standard H, implicit", h_implicit_std(&g, &h), 1.0 / r);
        let j = parametric_autodiff(&par, [s, t]);
        note("(4.3) K, parametric (ii)", k_43(&j), 1.0 / (r * r));
        note("(4.4) |H|, parametric (ii)", h_44(&j).abs(), 1.0 / r);
    }
    let mut report = String::from("Sphere of radius R (R log-uniform in [0.1, 10]); H for the inward normal (implicit), |H| for P_s×P_t (parametric):\n");
    let tol = tolerance::CURVATURE_EXACT.value;
    let mut std_ok = true;
    for (k, (e, v, want)) in &worst {
        let ok = *e <= tol;
        if k.starts_with("standard")
            || k.starts_with("(4.3)")
            || k.starts_with("(4.4)")
            || k.starts_with("(4.1) second")
        {
            std_ok &= ok;
        }
        let _ = writeln!(report, "  {k}: {} (worst relative error {e:.2e}; e.g. {v:.6} where the exercise says {want:.6})", if ok { "confirms" } else { "disagrees" });
    }
    let _ = writeln!(report, "The statement H = 1/R, K = 1/R² {} by (4.1) second form, (4.3), (4.4) and the standard implicit forms; the printed (4.1) first form and both forms of (4.2) disagree (factor |∇F| = 2R and 2).", if std_ok { "is confirmed" } else { "is NOT confirmed" });
    Verdict::Statement {
        holds: std_ok,
        report,
    }
}

/// Check `answer` for exercise `id` (answers are needed for all but 1b and 6).
pub fn check(id: &str, answer: Option<&str>, seed: u64) -> Result<Verdict, AnswerError> {
    fn need<'a>(id: &str, a: Option<&'a str>) -> Result<&'a str, AnswerError> {
        a.ok_or_else(|| AnswerError {
            msg: format!("exercise {id} needs --answer 'EXPR'"),
            allowed: allowed_list(id),
        })
    }
    match id {
        "1a" => check_1a(need(id, answer)?),
        "1b" => Ok(check_1b(seed)),
        "2" | "3" | "4" => check_normal(id, need(id, answer)?, seed),
        "5a" => check_5a(need(id, answer)?),
        "5b" => check_5b(need(id, answer)?, seed),
        "6" => Ok(check_6(seed)),
        _ => Err(AnswerError {
            msg: format!("unknown exercise `{id}`"),
            allowed: EXERCISES.iter().map(|e| e.0.to_string()).collect(),
        }),
    }
}

/// The reference answer, the equivalence and what the checker evaluates.
pub fn explain(id: &str) -> Option<String> {
    let common = format!("{INSTANCES} random instances × {POINTS} points (seeded by --seed); parallelism tolerance {:e} relative, zero threshold {:e} relative", tolerance::EXERCISE_PARALLEL.value, tolerance::EXERCISE_ZERO.value);
    Some(match id {
        "1a" => format!("reference: any u, v, M with (u×v)·M ≠ (u·M)×(v·M), e.g. u=[1,0,0]; v=[0,1,0]; M=[[2,0,0],[0,1,0],[0,0,1]] ((u×v)·M = (0,0,1), (u·M)×(v·M) = (0,0,2)).\nequivalence: the two sides differ by more than {:e} relative.\nevaluates: both sides for the given u, v, M (row vectors times M).", tolerance::EXERCISE_PARALLEL.value),
        "1b" => "reference: the printed identity is false unless det M = 1; the correct forms are (u·M)×(v·M) = (u×v)·M* and (u·M*)×(v·M*) = det(M)·(u×v)·M, M* the cofactor matrix.\nevaluates: both sides on random u, v, M, with M* as the cofactor matrix and as the adjugate.".into(),
        "2" => format!("reference: N(s,t) = C_s × C_t = D′(s) × v, i.e. cross(dD(s), v).\nequivalence: parallel to the reference, with a non-zero factor that may vary with (s, t).\nevaluates: the answer with D a random planar curve (a cubic plus a sine term in a random plane) and v off that plane; {common}."),
        "3" => format!("reference: N(s,t) = C_s × C_t = (1−t) D′(s) × (Q − D(s)), i.e. (1-t)*cross(dD(s), Q - D(s)).\nequivalence: parallel, non-zero factor (t in [0, 0.9], away from the apex).\nevaluates: random planar D, Q off its plane; {common}."),
        "4" => format!("reference: N(s,t) = ((1−t) U1′(s) + t U2′(s)) × (U2(s) − U1(s)).\nequivalence: parallel, non-zero factor.\nevaluates: random non-planar curves U1, U2, t in [0, 1]; {common}."),
        "5a" => format!("reference: ∇(xyz − 1) = (yz, xz, xy) = (0.5, 1, 2) at (2, 1, 0.5).\nequivalence: a non-zero multiple (parallelism tolerance {:e}).", tolerance::EXERCISE_PARALLEL.value),
        "5b" => format!("reference: with P_new = P_old·R + (1, 3, 2), R the rotation by π/6 about z (row vectors), F_new(P) = F_old((P − (1,3,2))·Rᵀ): ((x−1)cos(π/6) + (y−3)sin(π/6))·(−(x−1)sin(π/6) + (y−3)cos(π/6))·(z−2) − 1 = 0.\nequivalence: up to a non-zero factor: the answer must vanish at points of the transformed surface (|G| ≤ {:e}·max|G off|) and must not vanish at points moved off it along the normal.\nevaluates: {} points on and {} off the surface.", tolerance::EXERCISE_PARALLEL.value, INSTANCES * POINTS, INSTANCES * POINTS),
        "6" => "reference: H = 1/R, K = 1/R² (H for the inward normal).\nevaluates: K and H of spheres of random radius from the implicit equation (i) by (4.1) both forms, (4.2) both forms and the standard forms, and from the rational parametrization (ii) by (4.3) and (4.4).".into(),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn verdict(id: &str, a: &str) -> Verdict {
        check(id, Some(a), 1).unwrap()
    }

    #[test]
    fn right_and_wrong_answers() {
        assert_eq!(verdict("2", "cross(dD(s), v)"), Verdict::Correct);
        assert_eq!(verdict("2", "-3*cross(v, dD(s))"), Verdict::Correct);
        assert!(matches!(
            verdict("2", "cross(D(s), v)"),
            Verdict::Incorrect { .. }
        ));
        assert_eq!(
            verdict("3", "(1-t)*cross(dD(s), Q - D(s))"),
            Verdict::Correct
        );
        assert_eq!(
            verdict("3", "cross(dD(s), Q - D(s))"),
            Verdict::Correct,
            "the factor 1 − t > 0 may be dropped"
        );
        assert!(matches!(
            verdict("3", "cross(dD(s), Q)"),
            Verdict::Incorrect { .. }
        ));
        assert_eq!(
            verdict("4", "cross((1-t)*dU1(s) + t*dU2(s), U2(s) - U1(s))"),
            Verdict::Correct
        );
        assert!(matches!(
            verdict("4", "cross(dU1(s), U2(s) - U1(s))"),
            Verdict::Incorrect { .. }
        ));
        assert_eq!(verdict("5a", "[0.5, 1, 2]"), Verdict::Correct);
        assert_eq!(verdict("5a", "[1, 2, 4]"), Verdict::Correct);
        assert!(matches!(
            verdict("5a", "[2, 1, 0.5]"),
            Verdict::Incorrect { .. }
        ));
        let good5b = "((x-1)*cos(pi/6) + (y-3)*sin(pi/6)) * (-(x-1)*sin(pi/6) + (y-3)*cos(pi/6)) * (z-2) - 1";
        assert_eq!(verdict("5b", good5b), Verdict::Correct);
        assert_eq!(verdict("5b", &format!("2*({good5b})")), Verdict::Correct);
        let wrong_dir =
            "((x-1)*cos(pi/6) - (y-3)*sin(pi/6)) * ((x-1)*sin(pi/6) + (y-3)*cos(pi/6)) * (z-2) - 1";
        assert!(
            matches!(verdict("5b", wrong_dir), Verdict::Incorrect { .. }),
            "rotating the wrong way"
        );
        assert!(
            matches!(verdict("5b", "0*x"), Verdict::Incorrect { .. }),
            "zero everywhere"
        );
        assert_eq!(
            verdict("1a", "u=[1,0,0]; v=[0,1,0]; M=[[2,0,0],[0,1,0],[0,0,1]]"),
            Verdict::Correct
        );
        assert!(matches!(
            verdict("1a", "u=[1,0,0]; v=[0,1,0]; M=[[1,0,0],[0,1,0],[0,0,1]]"),
            Verdict::Incorrect { .. }
        ));
    }

    #[test]
    fn show_that_exercises() {
        match check("1b", None, 3).unwrap() {
            Verdict::Statement { holds, report } => {
                assert!(!holds, "{report}");
                assert!(
                    report.contains("counterexample")
                        && report.contains("(u·M)×(v·M) = (u×v)·M*  (M* cofactor matrix): holds"),
                    "{report}"
                );
            }
            v => panic!("{v:?}"),
        }
        match check("6", None, 3).unwrap() {
            Verdict::Statement { holds, report } => {
                assert!(holds, "{report}");
                assert!(
                    report.contains("(4.2) quotient, implicit: disagrees")
                        && report.contains("(4.4) |H|, parametric (ii): confirms"),
                    "{report}"
                );
            }
            v => panic!("{v:?}"),
        }
    }

    #[test]
    fn hostile_answers_are_refused() {
        for a in ["cross(dD(s), w)", "foo(s)", "2^99999", "((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((s))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))", "dD(s) +", "s"] {
            assert!(check("2", Some(a), 1).is_err(), "{a}");
        }
        assert!(check(
            "1a",
            Some("sin=[1,2,3]; v=[0,1,0]; M=[[1,0,0],[0,1,0],[0,0,1]]"),
            1
        )
        .unwrap_err()
        .msg
        .contains("built-in"));
        assert!(check("9", Some("1"), 1).is_err());
    }
}

/// The verdict word for case files and the CLI: `correct`, `incorrect`, `invalid`, `holds`, `fails`.
pub fn verdict_word(r: &Result<Verdict, AnswerError>) -> &'static str {
    match r {
        Ok(Verdict::Correct) => "correct",
        Ok(Verdict::Incorrect { .. }) => "incorrect",
        Ok(Verdict::Statement { holds: true, .. }) => "holds",
        Ok(Verdict::Statement { holds: false, .. }) => "fails",
        Err(_) => "invalid",
    }
}

/// Run a case's sample answers as check rows (formula `ex-<id>`, metric `verdict`).
pub fn answer_checks(case: &crate::spec::Case, seed: u64) -> Vec<crate::rows::check::Check> {
    case.answers
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let r = check(&a.exercise, a.answer.as_deref(), seed ^ case.seed);
            let got = verdict_word(&r);
            let detail = match &r {
                Ok(Verdict::Incorrect {
                    point,
                    expected,
                    got,
                }) => format!(" at {point}: expected {expected}, got {got}"),
                Err(e) => format!(": {}", e.msg),
                _ => String::new(),
            };
            crate::rows::check::Check {
                case: case.name.clone(),
                surface: "[exercises]".into(),
                formula: format!("ex-{}", a.exercise),
                method: format!("answer #{}", k + 1),
                oracle: "reference".into(),
                sample: k,
                metric: "verdict".into(),
                error: if got == a.expect { 0.0 } else { 1.0 },
                tolerance: 0.0,
                pass: got == a.expect,
                value: format!("{got}{detail}"),
                reference: a.expect.clone(),
                input: a.answer.clone().unwrap_or_default(),
            }
        })
        .collect()
}
