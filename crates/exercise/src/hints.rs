//! What an answer computes: its profile at the checker's seeded sample points (for grouping
//! wrong answers into equivalence classes) and hints for the common mistakes, each a known
//! wrong answer written in the checker's own language and compared the same way.

use super::equations::box_points;
use super::normals::{eval_at, parallel, samples, Swept};
use super::{parse_answer, Id, Verdict};
use nalgebra::Vector3;

/// The values of an answer at the sample points of its exercise.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// A vector per sample point (exercises 2–4, 5a): equal when parallel at every point.
    Vectors(Vec<Vector3<f64>>),
    /// G at seeded points of a box (5b): equal when proportional (a constant factor).
    Scalars(Vec<f64>),
    /// Anything else (1a): equal when the text is, blanks removed.
    Text(String),
}

/// The profile of `text` for exercise `id`, or None when it cannot be evaluated.
pub fn profile(id: Id, text: &str, seed: u64) -> Option<Profile> {
    match id {
        Id::E2 | Id::E3 | Id::E4 => {
            let ex = Swept::of(id)?;
            let node = parse_answer(id, text).ok()?;
            let v: Result<Vec<_>, _> = samples(ex, seed).iter().map(|x| eval_at(ex, &node, x)).collect();
            v.ok().map(Profile::Vectors)
        }
        Id::E5a => match super::normals::eval_5a(text) {
            Ok(v) => Some(Profile::Vectors(vec![v])),
            Err(_) => None,
        },
        Id::E5b => {
            let node = parse_answer(id, text).ok()?;
            let v: Option<Vec<f64>> = box_points(seed).iter().map(|p| super::equations::eval_g(&node, p).ok()).collect();
            v.map(Profile::Scalars)
        }
        Id::E1a | Id::E1b | Id::E6 => Some(Profile::Text(text.chars().filter(|c| !c.is_whitespace()).collect())),
    }
}

/// The hash bucket of a profile: its canonical form (each vector scaled to unit length with
/// its largest component positive; the scalars divided by their largest), rounded to four
/// decimals. Profiles that [`same`] calls equal land in one bucket unless a coordinate
/// straddles a rounding edge (then they form two classes: a split, never a wrong merge).
/// None: a profile that agrees with nothing (non-finite values).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Bucket {
    /// The profile's values, rounded.
    Rounded(Vec<i64>),
    /// A profile that is not numbers (an error's text).
    Text(String),
}

pub(crate) fn bucket(p: &Profile) -> Option<Bucket> {
    let round = |v: f64| (v * 1e4).round() as i64;
    match p {
        Profile::Vectors(vs) => {
            let mut key = Vec::with_capacity(3 * vs.len());
            for v in vs {
                if v.iter().any(|c| !c.is_finite()) {
                    return None;
                }
                let m = v.amax();
                if m == 0.0 {
                    key.extend([0, 0, 0]);
                    continue;
                }
                // Divided by its largest component first (each |w_i| ≤ 1), so the norm can
                // neither overflow nor underflow.
                let w = v / m;
                let big = (0..3).max_by(|&i, &j| w[i].abs().total_cmp(&w[j].abs())).unwrap_or(0);
                let u = w.normalize() * w[big].signum();
                key.extend(u.iter().map(|&c| round(c)));
            }
            Some(Bucket::Rounded(key))
        }
        Profile::Scalars(x) => {
            if x.iter().any(|v| !v.is_finite()) {
                return None;
            }
            let Some(i) = (0..x.len()).max_by(|&i, &j| x[i].abs().total_cmp(&x[j].abs())) else {
                return Some(Bucket::Rounded(vec![]));
            };
            if x[i] == 0.0 {
                return Some(Bucket::Rounded(vec![0; x.len()]));
            }
            Some(Bucket::Rounded(x.iter().map(|v| round(v / x[i])).collect()))
        }
        Profile::Text(t) => Some(Bucket::Text(t.clone())),
    }
}

/// Do two profiles agree (the same answer up to the exercise's equivalence)?
pub fn same(a: &Profile, b: &Profile) -> bool {
    match (a, b) {
        (Profile::Vectors(x), Profile::Vectors(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| (p.amax() == 0.0 && q.amax() == 0.0) || parallel(p, q))
        }
        (Profile::Scalars(x), Profile::Scalars(y)) => proportional(x, y),
        (Profile::Text(x), Profile::Text(y)) => x == y,
        _ => false,
    }
}

fn proportional(x: &[f64], y: &[f64]) -> bool {
    if x.len() != y.len() || x.iter().chain(y).any(|v| !v.is_finite()) {
        return false;
    }
    let Some(i) = (0..y.len()).max_by(|&i, &j| y[i].abs().total_cmp(&y[j].abs())) else {
        return true;
    };
    if y[i] == 0.0 {
        return x.iter().all(|v| *v == 0.0);
    }
    let k = x[i] / y[i];
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    k != 0.0 && x.iter().zip(y).all(|(a, b)| (a - k * b).abs() <= 1e-9 * scale)
}

/// The common mistakes of each exercise: (what it is, the wrong answer that makes it).
pub fn mistakes(id: Id) -> &'static [(&'static str, &'static str)] {
    match id {
        Id::E2 => &[
            ("D in place of D′: cross(D(s), v) is not C_s × C_t", "cross(D(s), v)"),
            ("the tangent D′(s) itself, which lies in the surface", "dD(s)"),
            ("the ruling direction v itself, which lies in the surface", "v"),
        ],
        Id::E3 => &[
            ("D in place of D′: cross(D(s), Q − D(s)) is not C_s × C_t", "cross(D(s), Q - D(s))"),
            ("Q in place of Q − D(s) in C_t", "cross(dD(s), Q)"),
            ("the ruling Q − D(s) itself, which lies in the surface", "Q - D(s)"),
        ],
        Id::E4 => &[
            ("U in place of U′: the curves where their derivatives belong", "cross((1-t)*U1(s) + t*U2(s), U2(s) - U1(s))"),
            ("only U1′ in C_s: its dependence on t dropped", "cross(dU1(s), U2(s) - U1(s))"),
            ("the ruling U2 − U1 itself, which lies in the surface", "U2(s) - U1(s)"),
        ],
        Id::E5a => &[("the point (x, y, z) itself, not the gradient (yz, xz, xy)", "[2, 1, 0.5]")],
        Id::E5b => &[
            ("a rotation by −θ instead of θ", "((x-1)*cos(pi/6) - (y-3)*sin(pi/6))*((x-1)*sin(pi/6) + (y-3)*cos(pi/6))*(z-2) - 1"),
            (
                "the translation applied before the rotation",
                "((x*cos(pi/6) + y*sin(pi/6)) - 1)*((-x*sin(pi/6) + y*cos(pi/6)) - 3)*(z - 2) - 1",
            ),
            (
                "the translation with the wrong sign (P + v instead of P − v)",
                "((x+1)*cos(pi/6) + (y+3)*sin(pi/6))*(-(x+1)*sin(pi/6) + (y+3)*cos(pi/6))*(z+2) - 1",
            ),
            ("the surface not moved at all (F_old itself)", "x*y*z - 1"),
        ],
        Id::E1a | Id::E1b | Id::E6 => &[],
    }
}

/// What a wrong answer computes, when it is a known mistake.
pub fn diagnose(id: Id, p: &Profile, seed: u64) -> Option<String> {
    if let Profile::Vectors(v) = p {
        if !v.is_empty() && v.iter().all(|x| x.amax() == 0.0) {
            return Some("the zero vector at every point; a normal is never zero".into());
        }
    }
    mistakes(id).iter().find(|(_, m)| profile(id, m, seed).is_some_and(|q| same(p, &q))).map(|(what, _)| what.to_string())
}

/// Feedback for an answer beyond its verdict: the mistake a wrong answer makes, and notes on
/// a right one (orientation, a factor that vanishes somewhere).
pub fn hint(id: Id, text: &str, verdict: &Verdict, seed: u64) -> Option<String> {
    let p = profile(id, text, seed)?;
    match verdict {
        Verdict::Incorrect { .. } => diagnose(id, &p, seed).map(|what| format!("it looks like {what}")),
        Verdict::Correct => correct_note(id, text, &p, seed),
        Verdict::Statement { .. } => None,
    }
}

/// Notes on a correct normal: −N (accepted: no exercise asks for an outward normal), and for
/// the cone a normal without the factor (1 − t), which vanishes at the apex t = 1.
fn correct_note(id: Id, text: &str, p: &Profile, seed: u64) -> Option<String> {
    let Profile::Vectors(got) = p else { return None };
    let pts = Swept::of(id).map_or(vec![], |ex| samples(ex, seed));
    let want: Vec<Vector3<f64>> = match id {
        Id::E2 | Id::E3 | Id::E4 => pts.iter().map(|x| x.want).collect(),
        Id::E5a => vec![Vector3::new(0.5, 1.0, 2.0)],
        Id::E1a | Id::E1b | Id::E5b | Id::E6 => return None,
    };
    let mut notes = vec![];
    if got.iter().zip(&want).all(|(g, w)| g.dot(w) < 0.0) {
        notes.push("accepted with the opposite orientation: the exercise does not ask for an outward normal, so −N is as right as N (yours points the other way)".to_string());
    }
    if id == Id::E3 {
        let node = parse_answer(id, text).ok()?;
        let x = pts.first()?.at_t(Swept::Cone, 1.0);
        if eval_at(Swept::Cone, &node, &x).is_ok_and(|v| v.amax() > 0.0) {
            notes.push("your normal omits the factor (1 − t), which vanishes at the apex t = 1: there C_s = 0 and the cone has no normal, but yours is not zero".into());
        }
    }
    (!notes.is_empty()).then(|| notes.join("; "))
}
