//! Seeded, reproducible sample points on a surface.
//!
//! A parametric surface is sampled uniformly in its parameter domain (2% margin); an
//! implicit-only surface by Newton projection P ← P − F∇F/|∇F|² of seeded random points
//! in a box. The RNG comes from [`crate::inputs::seed::rng_for`].

use crate::geom::derivative::implicit_autodiff;
use crate::geom::surface::Model;
use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Largest accepted |hess F|·L/|∇F| at an implicit-only sample point (see `samples`).
pub const MAX_POINT_CONDITION: f64 = 100.0;

/// One sample point: P on the surface, with its parameters when it came from P(s, t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub p: Vector3<f64>,
    pub st: Option<[f64; 2]>,
}

/// `n` samples on `model`, reproducible from `rng`. `bbox` is the half-width of the
/// start box for implicit-only surfaces (centred at the origin).
/// Most start points tried for `n` samples on an implicit-only surface: 20 per sample plus
/// 2000 (a surface the box barely meets gives up instead of searching for minutes).
pub fn max_attempts(n: usize) -> usize {
    20 * n + 2000
}

/// `n` samples, or why fewer were found (the search is bounded by [`max_attempts`], and
/// gives up after 2000 fruitless starts).
pub fn samples_or_why(model: &Model, n: usize, rng: &mut ChaCha8Rng, bbox: f64) -> (Vec<Sample>, Option<String>) {
    let out = samples(model, n, rng, bbox);
    if out.len() >= n || model.implicit.is_none() {
        return (out, None);
    }
    let why = format!(
        "the sample search found {} of {n} points on F = 0 (Newton projection from at most {} random starts in the box ±{bbox:e}, keeping regular points): the surface may not meet the box; give `points`, or another `sample_box`",
        out.len(),
        max_attempts(n)
    );
    (out, Some(why))
}

pub fn samples(model: &Model, n: usize, rng: &mut ChaCha8Rng, bbox: f64) -> Vec<Sample> {
    let mut out = Vec::with_capacity(n);
    if let Some(par) = &model.parametric {
        let [[s0, s1], [t0, t1]] = par.domain();
        let (ms, mt) = (0.02 * (s1 - s0), 0.02 * (t1 - t0));
        while out.len() < n {
            let s = rng.gen_range(s0 + ms..s1 - ms);
            let t = rng.gen_range(t0 + mt..t1 - mt);
            out.push(Sample {
                p: par.point(s, t),
                st: Some([s, t]),
            });
        }
        return out;
    }
    let Some(imp) = &model.implicit else {
        return out;
    };
    let mut attempts = 0;
    while out.len() < n && attempts < max_attempts(n) && !(attempts >= 2000 && out.is_empty()) {
        attempts += 1;
        let mut p = Vector3::from_fn(|_, _| rng.gen_range(-bbox..bbox));
        let mut ok = false;
        for _ in 0..60 {
            let (f, g, _) = implicit_autodiff(imp, &p);
            let g2 = g.norm_squared();
            if !(g2 > 0.0) || !g2.is_finite() {
                break;
            }
            let step = g * (f / g2);
            p -= step;
            if step.norm() <= 1e-15 * (1.0 + p.norm()) {
                ok = true;
                break;
            }
        }
        if !ok || !p.iter().all(|x| x.is_finite()) || p.norm() > 4.0 * bbox {
            continue;
        }
        // Keep regular points only: reject where the local condition |hess F|·L/|∇F| exceeds
        // MAX_POINT_CONDITION (near a singular point, where normals and curvatures are
        // undefined or arbitrarily sensitive). The extremes are a separate sweep family.
        let (_, g, h) = implicit_autodiff(imp, &p);
        if !(g.norm() * MAX_POINT_CONDITION > h.norm() * model.scale) {
            continue;
        }
        out.push(Sample { p, st: None });
    }
    out
}
