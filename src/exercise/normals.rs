//! Exercises 2–4 (normals of generalized cylinders, cones and ruled surfaces) and 5a
//! (the normal to xyz − 1 at a point): answers accepted up to a non-zero factor.

use super::expr::{eval, Env, Value};
use super::{allowed, allowed_list, answer_err, parse_answer, AnswerError, Verdict, INSTANCES, POINTS};
use crate::tolerance;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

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

pub(super) fn fmt3(v: &Vector3<f64>) -> String {
    format!("[{:.6e}, {:.6e}, {:.6e}]", v[0], v[1], v[2])
}

/// Is `got` a non-zero multiple of `want` (within the parallelism tolerance)?
pub(super) fn parallel(got: &Vector3<f64>, want: &Vector3<f64>) -> bool {
    // Each vector is first scaled by the power of two that brings its largest component
    // to [1, 2): exact, so the products below can neither overflow (an answer of size 1e200
    // made |got × want| ≤ tol·|got||want| read ∞ ≤ ∞) nor underflow (a right answer times
    // 1e-320 is still a non-zero multiple). Only an exact zero counts as zero.
    let (Some(g), Some(w)) = (unit_scale(got), unit_scale(want)) else {
        return false;
    };
    let (gn, wn) = (g.norm(), w.norm());
    gn > 0.0 && wn > 0.0 && g.cross(&w).norm() <= tolerance::EXERCISE_PARALLEL.value * gn * wn
}

/// A vector answer whose digits survived its evaluation: no ∞ or NaN (an overflow), and not
/// so deep in the subnormal range that its granularity 2^-1074 exceeds the parallelism
/// tolerance (largest component below 2^-1040: `cross(v, dD(s))*1e-320` keeps ~9 bits). Such an answer cannot be
/// judged either way; the student is told to drop the constant factor.
pub(super) fn judgeable(id: &str, v: &Vector3<f64>) -> Result<(), AnswerError> {
    let why = if !v.iter().all(|x| x.is_finite()) {
        Some(format!("the answer evaluates to {}, which overflows f64", fmt3(v)))
    } else if v.amax() != 0.0 && v.amax() < crate::numeric::pow2(1.0, -1040) {
        Some(format!("the answer evaluates to {}, so small that its evaluation lost the digits of its direction", fmt3(v)))
    } else {
        None
    };
    match why {
        Some(w) => Err(AnswerError { msg: format!("{w}; it cannot be checked: remove the constant factor"), allowed: allowed_list(id) }),
        None => Ok(()),
    }
}

/// `v` times the power of two that puts its largest |component| in [1, 2); None if not finite.
pub(super) fn unit_scale(v: &Vector3<f64>) -> Option<Vector3<f64>> {
    if !v.iter().all(|x| x.is_finite()) {
        return None;
    }
    let m = v.amax();
    if m == 0.0 {
        return Some(*v);
    }
    let e = crate::numeric::exponent(m);
    Some(v.map(|x| crate::numeric::pow2(x, -e)))
}

/// Check a normal-vector answer for exercises 2–4.
pub(super) fn check_normal(id: &str, text: &str, seed: u64) -> Result<Verdict, AnswerError> {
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
            judgeable(id, &got)?;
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

pub(super) fn check_5a(text: &str) -> Result<Verdict, AnswerError> {
    let node = parse_answer("5a", text)?;
    let vars = BTreeMap::new();
    let f = |_: &str, _: f64| None;
    let env = Env {
        vars: &vars,
        funcs: &f,
        func_names: &[],
    };
    let want = Vector3::new(0.5, 1.0, 2.0); // ∇(xyz − 1) = (yz, xz, xy) at (2, 1, 0.5)
    let value = eval(&node, &env).map_err(|e| answer_err("5a", e))?;
    if let Value::V(v) = &value {
        judgeable("5a", v)?;
    }
    match value {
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

