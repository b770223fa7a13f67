//! Exercise 5b: the implicit equation of a rotated and translated xyz − 1 = 0, accepted
//! up to a non-zero factor (it must vanish on the moved surface and not off it).

use super::expr::{eval, Env, Value};
use super::normals::fmt3;
use super::{answer_err, parse_answer, plain_err, AnswerError, Id, Verdict, INSTANCES, POINTS};
use crate::tolerance;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// The transformed surface of 5b: P_new = P_old·R + v (row vectors), R the rotation by π/6
/// about z, v = (1, 3, 2). F_new(P) = F_old((P − v)·Rᵀ).
pub fn f5b(p: &Vector3<f64>) -> f64 {
    let (c, s) = ((PI / 6.0).cos(), (PI / 6.0).sin());
    let (x, y, z) = (p[0] - 1.0, p[1] - 3.0, p[2] - 2.0);
    (x * c + y * s) * (-x * s + y * c) * z - 1.0
}

fn map5b(q: &Vector3<f64>) -> Vector3<f64> {
    let (c, s) = ((PI / 6.0).cos(), (PI / 6.0).sin());
    Vector3::new(q[0] * c - q[1] * s + 1.0, q[0] * s + q[1] * c + 3.0, q[2] + 2.0)
}

/// G(P) of a 5b answer.
pub(super) fn eval_g(node: &super::expr::Node, p: &Vector3<f64>) -> Result<f64, AnswerError> {
    let vars: BTreeMap<&str, Value> = [("x", Value::S(p[0])), ("y", Value::S(p[1])), ("z", Value::S(p[2]))].into_iter().collect();
    let f = |_: &str, _: f64| None;
    match eval(node, &Env { vars: &vars, funcs: &f, func_names: &[] }).map_err(|e| answer_err(Id::E5b, e))? {
        Value::S(x) => Ok(x),
        _ => Err(plain_err(Id::E5b, "the answer must be a scalar expression in x, y, z")),
    }
}

/// Seeded points in the box [−3, 5]³ about the moved surface, where 5b answers are compared
/// with each other (equal up to a constant factor).
pub(super) fn box_points(seed: u64) -> Vec<Vector3<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5b);
    (0..64).map(|_| Vector3::new(rng.gen_range(-3.0..5.0), rng.gen_range(-3.0..5.0), rng.gen_range(-3.0..5.0))).collect()
}

pub(super) fn check_5b(text: &str, seed: u64) -> Result<Verdict, AnswerError> {
    let node = parse_answer(Id::E5b, text)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let g = |p: &Vector3<f64>| -> Result<f64, AnswerError> {
        let vars: BTreeMap<&str, Value> = [("x", Value::S(p[0])), ("y", Value::S(p[1])), ("z", Value::S(p[2]))].into_iter().collect();
        let f = |_: &str, _: f64| None;
        match eval(&node, &Env { vars: &vars, funcs: &f, func_names: &[] }).map_err(|e| answer_err(Id::E5b, e))? {
            Value::S(x) => Ok(x),
            _ => Err(plain_err(Id::E5b, "the answer must be a scalar expression in x, y, z")),
        }
    };
    let mut on = vec![];
    let mut off = vec![];
    for _ in 0..INSTANCES * POINTS {
        let (a, b): (f64, f64) = (rng.gen_range(0.5..2.0) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 }, rng.gen_range(0.5..2.0));
        let q = Vector3::new(a, b, 1.0 / (a * b));
        let n = Vector3::new(q[1] * q[2], q[0] * q[2], q[0] * q[1]).normalize();
        on.push(map5b(&q));
        off.push(map5b(&(q + n * rng.gen_range(0.05..0.3))));
    }
    let off_vals: Vec<f64> = off.iter().map(&g).collect::<Result<_, _>>()?;
    let scale = off_vals.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Values near the ends of the f64 range have lost their digits (a right answer times
    // 1e-320 rounds to a few subnormal bits): such an answer cannot be judged.
    if scale.is_finite() && scale != 0.0 && !(1e-280..=1e280).contains(&scale) {
        return Err(plain_err(Id::E5b, format!("the answer's values off the surface are of size {scale:.1e}, too close to the ends of the f64 range to tell zero from non-zero; remove the constant factor")));
    }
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
