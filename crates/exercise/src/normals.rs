//! Exercises 2–4 (normals of generalized cylinders, cones and ruled surfaces) and 5a
//! (the normal to xyz − 1 at a point): answers accepted up to a non-zero factor.

use super::expr::{eval, Env, Value};
use super::{allowed, answer_err, parse_answer, plain_err, AnswerError, Id, Verdict, INSTANCES, POINTS};
use crate::tolerance;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

/// The exercises on the normal of a swept surface: 2 (generalized cylinder), 3 (generalized
/// cone) and 4 (ruled surface).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Swept {
    Cylinder,
    Cone,
    Ruled,
}

impl Swept {
    /// The swept-surface exercise `id` is, if it is one.
    pub fn of(id: Id) -> Option<Swept> {
        match id {
            Id::E2 => Some(Swept::Cylinder),
            Id::E3 => Some(Swept::Cone),
            Id::E4 => Some(Swept::Ruled),
            Id::E1a | Id::E1b | Id::E5a | Id::E5b | Id::E6 => None,
        }
    }

    /// Its exercise.
    pub fn id(self) -> Id {
        match self {
            Swept::Cylinder => Id::E2,
            Swept::Cone => Id::E3,
            Swept::Ruled => Id::E4,
        }
    }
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
        let mut r3 = || Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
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
        Curve { c, wave, omega: 0.5 + k().abs() * 1.5 }
    }
    fn at(&self, s: f64) -> Vector3<f64> {
        self.c[0] + self.c[1] * s + self.c[2] * (s * s) + self.c[3] * (s * s * s) + self.wave * (self.omega * s).sin()
    }
    fn d(&self, s: f64) -> Vector3<f64> {
        self.c[1] + self.c[2] * (2.0 * s) + self.c[3] * (3.0 * s * s) + self.wave * (self.omega * (self.omega * s).cos())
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
pub(super) fn judgeable(id: Id, v: &Vector3<f64>) -> Result<(), AnswerError> {
    let why = if !v.iter().all(|x| x.is_finite()) {
        Some(format!("the answer evaluates to {}, which overflows f64", fmt3(v)))
    } else if v.amax() != 0.0 && v.amax() < crate::numeric::pow2(1.0, -1040) {
        Some(format!("the answer evaluates to {}, so small that its evaluation lost the digits of its direction", fmt3(v)))
    } else {
        None
    };
    match why {
        Some(w) => Err(plain_err(id, format!("{w}; it cannot be checked: remove the constant factor"))),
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

/// One sample point of exercises 2–4: an instance (random curves, v or Q), (s, t), the
/// reference normal there, and the values of the answer's names.
#[derive(Debug, Clone)]
pub(super) struct Sample {
    pub inst: usize,
    pub s: f64,
    pub t: f64,
    pub want: Vector3<f64>,
    pub vars: BTreeMap<&'static str, Value>,
    d: Curve,
    d2: Curve,
    off: Vector3<f64>,
}

impl Sample {
    /// The answer's names at this sample: the curves and their derivatives.
    fn func(&self, name: &str, x: f64) -> Option<Vector3<f64>> {
        match name {
            "D" | "U1" => Some(self.d.at(x)),
            "dD" | "dU1" => Some(self.d.d(x)),
            "U2" => Some(self.d2.at(x)),
            "dU2" => Some(self.d2.d(x)),
            _ => None,
        }
    }

    /// The instance, for a counterexample.
    fn describe(&self, ex: Swept) -> String {
        let (d, d2, s) = (&self.d, &self.d2, self.s);
        let inst = match ex {
            Swept::Cylinder => format!("D(s) = {}, dD(s) = {}, v = {}", fmt3(&d.at(s)), fmt3(&d.d(s)), fmt3(&self.off)),
            Swept::Cone => format!("D(s) = {}, dD(s) = {}, Q = {}", fmt3(&d.at(s)), fmt3(&d.d(s)), fmt3(&self.off)),
            Swept::Ruled => {
                format!("U1(s) = {}, dU1(s) = {}, U2(s) = {}, dU2(s) = {}", fmt3(&d.at(s)), fmt3(&d.d(s)), fmt3(&d2.at(s)), fmt3(&d2.d(s)))
            }
        };
        format!("instance {}, s = {s:.6}, t = {:.6}; {inst}", self.inst, self.t)
    }

    /// The same sample at another t (the reference normal recomputed).
    pub fn at_t(&self, ex: Swept, t: f64) -> Sample {
        let mut x = self.clone();
        x.t = t;
        x.vars.insert("t", Value::S(t));
        x.want = reference(ex, &x.d, &x.d2, &x.off, x.s, t);
        x
    }
}

/// The reference normal C_s × C_t of exercises 2–4.
fn reference(ex: Swept, d: &Curve, d2: &Curve, off: &Vector3<f64>, s: f64, t: f64) -> Vector3<f64> {
    match ex {
        Swept::Cylinder => d.d(s).cross(off),
        Swept::Cone => (d.d(s) * (1.0 - t)).cross(&(off - d.at(s))),
        Swept::Ruled => (d.d(s) * (1.0 - t) + d2.d(s) * t).cross(&(d2.at(s) - d.at(s))),
    }
}

/// The seeded sample points of exercises 2–4 (points where the reference is near zero are
/// skipped).
pub(super) fn samples(ex: Swept, seed: u64) -> Vec<Sample> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![];
    for inst in 0..INSTANCES {
        let e1 = Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)).normalize();
        let e2 = e1.cross(&Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0))).normalize();
        let planar = Some((e1, e2));
        let d = Curve::random(&mut rng, if ex == Swept::Ruled { None } else { planar });
        let d2 = Curve::random(&mut rng, None);
        // v (exercise 2) and Q (exercise 3) off the curve's plane.
        let off = e1.cross(&e2) * rng.gen_range(0.5..1.5) + e1 * rng.gen_range(-0.5..0.5);
        for _ in 0..POINTS {
            let s: f64 = rng.gen_range(-1.0..1.0);
            let t: f64 = match ex {
                Swept::Cone => rng.gen_range(0.0..0.9),
                Swept::Ruled => rng.gen_range(0.0..1.0),
                Swept::Cylinder => rng.gen_range(-1.0..1.0),
            };
            let want = reference(ex, &d, &d2, &off, s, t);
            if want.norm() < 1e-6 {
                continue;
            }
            let mut vars: BTreeMap<&'static str, Value> = [("s", Value::S(s)), ("t", Value::S(t))].into_iter().collect();
            match ex {
                Swept::Cylinder => vars.insert("v", Value::V(off)),
                Swept::Cone => vars.insert("Q", Value::V(off)),
                Swept::Ruled => None,
            };
            out.push(Sample { inst, s, t, want, vars, d: d.clone(), d2: d2.clone(), off });
        }
    }
    out
}

/// The answer's vector at one sample.
pub(super) fn eval_at(ex: Swept, node: &super::expr::Node, x: &Sample) -> Result<Vector3<f64>, AnswerError> {
    let id = ex.id();
    let f = |name: &str, v: f64| x.func(name, v);
    let funcs = allowed(id).1;
    let env = Env { vars: &x.vars, funcs: &f, func_names: &funcs };
    match eval(node, &env).map_err(|e| answer_err(id, e))? {
        Value::V(v) => Ok(v),
        Value::S(v) => Err(plain_err(
            id,
            format!("the answer is a number ({v}), but a normal vector is asked for; write a vector, e.g. cross(a, b) or [a, b, c]"),
        )),
        Value::M(_) => Err(plain_err(id, "the answer is a matrix, but a normal vector is asked for")),
    }
}

/// Check a normal-vector answer for exercises 2–4.
pub(super) fn check_normal(ex: Swept, text: &str, seed: u64) -> Result<Verdict, AnswerError> {
    let id = ex.id();
    let node = parse_answer(id, text)?;
    for x in samples(ex, seed) {
        let got = eval_at(ex, &node, &x)?;
        judgeable(id, &got)?;
        if !parallel(&got, &x.want) {
            return Ok(Verdict::Incorrect {
                point: x.describe(ex),
                expected: format!("a non-zero multiple of {}", fmt3(&x.want)),
                got: fmt3(&got),
            });
        }
    }
    Ok(Verdict::Correct)
}

/// The vector of a 5a answer.
pub(super) fn eval_5a(text: &str) -> Result<Vector3<f64>, AnswerError> {
    let node = parse_answer(Id::E5a, text)?;
    let vars = BTreeMap::new();
    let f = |_: &str, _: f64| None;
    match eval(&node, &Env { vars: &vars, funcs: &f, func_names: &[] }).map_err(|e| answer_err(Id::E5a, e))? {
        Value::V(v) => Ok(v),
        _ => Err(plain_err(Id::E5a, "the answer must be a vector [a, b, c]")),
    }
}

pub(super) fn check_5a(text: &str) -> Result<Verdict, AnswerError> {
    let node = parse_answer(Id::E5a, text)?;
    let vars = BTreeMap::new();
    let f = |_: &str, _: f64| None;
    let env = Env { vars: &vars, funcs: &f, func_names: &[] };
    let want = Vector3::new(0.5, 1.0, 2.0); // ∇(xyz − 1) = (yz, xz, xy) at (2, 1, 0.5)
    let value = eval(&node, &env).map_err(|e| answer_err(Id::E5a, e))?;
    if let Value::V(v) = &value {
        judgeable(Id::E5a, v)?;
    }
    match value {
        Value::V(v) if parallel(&v, &want) => Ok(Verdict::Correct),
        Value::V(v) => Ok(Verdict::Incorrect {
            point: "P = (2, 1, 0.5)".into(),
            expected: format!("a non-zero multiple of {}", fmt3(&want)),
            got: fmt3(&v),
        }),
        _ => Err(plain_err(Id::E5a, "the answer must be a vector [a, b, c]")),
    }
}
