//! The moves of the hunt: one to three per step, each on one of a ray's eight numbers or on
//! its geometry. Number moves: ulp steps of 2^k ulps, exponent moves (×2^±k), a flipped
//! significand bit, special values (0, −0, the smallest subnormal, the smallest normal, the
//! domain's edges). Geometric moves, from the ray's certified hits: toward the surface (the
//! origin 10^−k of the way from a hit), farther away (back along the ray by 10^k), toward
//! tangency (the direction's normal part at a hit shrunk by 10^−k), along an axis (a
//! direction component set to 0 or −0, or the direction an axis), the direction's length
//! (×2^±k), inside (the origin at the midpoint of two hits), and t windows at a hit
//! (t_min or t_max at t·(1 ± 10^−k)).

use super::{Evaluator, RayInput};
use crate::geom::surface::Model;
use rand::Rng;

/// A mutated copy of `r` (one to three moves).
pub fn mutate(r: &RayInput, m: &Model, ev: &Evaluator, rng: &mut impl Rng) -> RayInput {
    let mut x = *r;
    for _ in 0..rng.gen_range(1..=3) {
        x = if rng.gen_bool(0.55) { number_move(&x, ev, rng) } else { geometric_move(&x, m, rng) };
    }
    x
}

/// x moved by k ulps (k may be negative; ±0 counts once), staying finite.
pub fn ulps(x: f64, k: i64) -> f64 {
    if !x.is_finite() {
        return x;
    }
    let b = x.to_bits() as i64;
    let key = if b < 0 { -(b & i64::MAX) } else { b };
    let lim = 0x7fef_ffff_ffff_ffff_i64;
    let n = key.saturating_add(k).clamp(-lim, lim);
    if n < 0 {
        -f64::from_bits((-n) as u64)
    } else {
        f64::from_bits(n as u64)
    }
}

/// x with one random mantissa bit flipped (a non-finite x unchanged).
pub fn flip_bit(x: f64, rng: &mut impl Rng) -> f64 {
    if x.is_finite() {
        f64::from_bits(x.to_bits() ^ (1u64 << rng.gen_range(0..52)))
    } else {
        x
    }
}

fn number_move(r: &RayInput, ev: &Evaluator, rng: &mut impl Rng) -> RayInput {
    let i = rng.gen_range(0..8);
    let x = r.numbers()[i];
    let d = &ev.domain;
    let y = match rng.gen_range(0..4) {
        0 => {
            let k = 1i64 << rng.gen_range(0..40);
            ulps(x, if rng.gen_bool(0.5) { k } else { -k })
        }
        1 => x * 2f64.powi(rng.gen_range(1..12) * if rng.gen_bool(0.5) { 1 } else { -1 }),
        2 => flip_bit(x, rng),
        _ => {
            let edge = if i < 3 {
                d.center[i] + d.max_distance
            } else if i < 6 {
                d.dir_max
            } else {
                d.scale
            };
            [0.0, -0.0, 5e-324, f64::MIN_POSITIVE, edge, -edge, 1.0, -1.0][rng.gen_range(0..8)]
        }
    };
    // t_max may be ∞; every other number stays finite.
    let y = if i == 7 && rng.gen_bool(0.1) { f64::INFINITY } else { y };
    r.with(i, y)
}

fn scale3(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn add3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn geometric_move(r: &RayInput, m: &Model, rng: &mut impl Rng) -> RayInput {
    let ray = r.ray();
    // The line's certified hits (t of every real root), for the moves that need one.
    let hits: Vec<f64> = match crate::checks::ray_reference::reference_in(m, &ray, (f64::NEG_INFINITY, f64::INFINITY)) {
        Some(Ok(h)) => h.roots.into_iter().filter(|t| t.is_finite()).collect(),
        _ => vec![],
    };
    let mut x = *r;
    let k = rng.gen_range(1..16);
    let tenth = 10f64.powi(-k);
    let hit = (!hits.is_empty()).then(|| hits[rng.gen_range(0..hits.len())]);
    match (rng.gen_range(0..8), hit) {
        (0, Some(t)) => {
            // Toward the surface: the origin 10^−k of the way from the hit point.
            let p = add3(r.origin, scale3(r.dir, t));
            x.origin = add3(p, scale3(sub3(r.origin, p), tenth));
            x.t_min = 0.0;
        }
        (1, _) => {
            // Farther away: back along the ray by a factor 10^j.
            let far = 10f64.powi(rng.gen_range(1..8));
            let t = hit.unwrap_or(0.0);
            let p = add3(r.origin, scale3(r.dir, t));
            x.origin = sub3(p, scale3(r.dir, far * (t.abs() + 1.0)));
        }
        (2, Some(t)) => {
            // Toward tangency: the direction's normal part at the hit shrunk by 10^−k.
            let p = add3(r.origin, scale3(r.dir, t));
            if let Some(imp) = &m.implicit {
                let g: [f64; 3] = imp.grad_analytic(&p.into()).into();
                let gg = dot3(g, g);
                if gg > 0.0 && gg.is_finite() {
                    let dn = dot3(r.dir, g) / gg;
                    x.dir = sub3(r.dir, scale3(g, dn * (1.0 - tenth)));
                    // Keep the hit point on the ray: the origin moves with the direction.
                    x.origin = sub3(p, scale3(x.dir, t));
                }
            }
        }
        (3, _) => {
            let j = rng.gen_range(0..3);
            if rng.gen_bool(0.5) {
                x.dir[j] = if rng.gen_bool(0.5) { 0.0 } else { -0.0 };
            } else {
                let len = dot3(r.dir, r.dir).sqrt();
                x.dir = [0.0; 3];
                x.dir[j] = if rng.gen_bool(0.5) { len } else { -len };
            }
        }
        (4, _) => x.dir = scale3(r.dir, 2f64.powi(rng.gen_range(-20..=20))),
        (5, Some(_)) if hits.len() >= 2 => {
            let i = rng.gen_range(0..hits.len() - 1);
            x.origin = add3(r.origin, scale3(r.dir, 0.5 * (hits[i] + hits[i + 1])));
            x.t_min = 0.0;
        }
        (6, Some(t)) if t > 0.0 => x.t_min = t * (1.0 + if rng.gen_bool(0.5) { tenth } else { -tenth }),
        (7, Some(t)) if t > 0.0 => x.t_max = t * (1.0 + if rng.gen_bool(0.5) { tenth } else { -tenth }),
        _ => x.origin = add3(r.origin, scale3(r.dir, rng.gen_range(-1.0..1.0))),
    }
    x
}
