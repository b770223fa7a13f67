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
    /// The point P.
    pub p: Vector3<f64>,
    /// Its parameters (s, t), when it came from P(s, t).
    pub st: Option<[f64; 2]>,
}

/// Where the sample search of an implicit-only surface starts: uniform points in the cube
/// `centre ± half`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartBox {
    /// The cube's centre.
    pub centre: Vector3<f64>,
    /// Its half side.
    pub half: f64,
}

impl StartBox {
    /// The case's `sample_box` (a cube about the origin), or else the surface's bounding
    /// sphere doubled: the cube about its centre with half-width twice its radius (±2 for
    /// the unit surfaces; a sphere of radius 10 is found without a `sample_box`).
    pub fn for_model(model: &Model, sample_box: Option<f64>) -> StartBox {
        match sample_box {
            Some(half) => StartBox { centre: Vector3::zeros(), half },
            None => StartBox { centre: Vector3::from(model.bound.0), half: 2.0 * model.bound.1 },
        }
    }
}

impl std::fmt::Display for StartBox {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        if self.centre == Vector3::zeros() {
            write!(f, "±{:e}", self.half)
        } else {
            write!(f, "({:e}, {:e}, {:e}) ± {:e}", self.centre.x, self.centre.y, self.centre.z, self.half)
        }
    }
}

/// Most start points tried for `n` samples on an implicit-only surface: 20 per sample plus
/// 2000 (a surface the box barely meets gives up instead of searching for minutes).
pub fn max_attempts(n: usize) -> usize {
    20 * n + 2000
}

/// Why start points of the implicit sample search were dropped.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Dropped {
    /// Newton did not converge in 60 steps (or ∇F vanished).
    pub no_convergence: usize,
    /// ∇F, F/|∇F| or hess F left the f64 range at the point.
    pub out_of_range: usize,
    /// Converged outside 4× the start box.
    pub outside: usize,
    /// |hess F|·L/|∇F| above [`MAX_POINT_CONDITION`] (near a singular point).
    pub irregular: usize,
}

/// `n` samples, or why fewer were found (the search is bounded by [`max_attempts`], and
/// gives up after 2000 fruitless starts).
pub fn samples_or_why(model: &Model, n: usize, rng: &mut ChaCha8Rng, bbox: &StartBox) -> (Vec<Sample>, Option<String>) {
    let (out, d) = samples_counted(model, n, rng, bbox);
    if out.len() >= n || model.implicit.is_none() {
        return (out, None);
    }
    let hint = if d.out_of_range >= d.no_convergence.max(d.outside).max(d.irregular) {
        "F's derivatives leave the f64 range at this scale; give `points` or a parametric form"
    } else {
        "the surface may not meet the box; give `points`, or another `sample_box`"
    };
    let why = format!(
        "the sample search found {} of {n} points on F = 0 (Newton projection from at most {} random starts in the box {bbox}, keeping regular points; dropped: {} did not converge, {} left the f64 range, {} ended outside the box, {} irregular): {hint}",
        out.len(),
        max_attempts(n),
        d.no_convergence,
        d.out_of_range,
        d.outside,
        d.irregular,
    );
    (out, Some(why))
}

/// `n` samples on `model`, reproducible from `rng` (implicit-only surfaces: from starts in
/// `bbox`, at most [`max_attempts`]).
pub fn samples(model: &Model, n: usize, rng: &mut ChaCha8Rng, bbox: &StartBox) -> Vec<Sample> {
    samples_counted(model, n, rng, bbox).0
}

/// The same, with the count of dropped starts by reason. The Newton step is F/|∇F| along
/// ∇F/|∇F| (|∇F| by a scaled norm), so a surface at 1e±300 does not overflow |∇F|²; it has
/// converged when the step is below 1e-15·(|P| + L).
pub fn samples_counted(model: &Model, n: usize, rng: &mut ChaCha8Rng, bbox: &StartBox) -> (Vec<Sample>, Dropped) {
    use crate::numeric::norm3;
    let mut out = Vec::with_capacity(n);
    let mut dropped = Dropped::default();
    if let Some(par) = &model.parametric {
        let [[s0, s1], [t0, t1]] = par.domain();
        let (ms, mt) = (0.02 * (s1 - s0), 0.02 * (t1 - t0));
        while out.len() < n {
            let s = rng.gen_range(s0 + ms..s1 - ms);
            let t = rng.gen_range(t0 + mt..t1 - mt);
            out.push(Sample { p: par.point(s, t), st: Some([s, t]) });
        }
        return (out, dropped);
    }
    let Some(imp) = &model.implicit else {
        return (out, dropped);
    };
    let mut attempts = 0;
    while out.len() < n && attempts < max_attempts(n) && !(attempts >= 2000 && out.is_empty()) {
        attempts += 1;
        let mut p = bbox.centre + Vector3::from_fn(|_, _| rng.gen_range(-bbox.half..bbox.half));
        let mut ok = false;
        let mut range = true;
        for _ in 0..60 {
            let (f, g, _) = implicit_autodiff(imp, &p);
            let gn = norm3(&g);
            if !(gn > 0.0) || !gn.is_finite() || !f.is_finite() {
                range = gn.is_finite() && f.is_finite();
                break;
            }
            let g2 = g.norm_squared();
            // In range, the plain step (bit for bit the earlier one); else the scaled one.
            let step = if g2.is_finite() && g2 > 1e-290 { g * (f / g2) } else { (g / gn) * (f / gn) };
            if !step.iter().all(|x| x.is_finite()) {
                range = false;
                break;
            }
            p -= step;
            if norm3(&step) <= 1e-15 * (norm3(&p) + model.scale) {
                ok = true;
                break;
            }
        }
        if !ok {
            if range {
                dropped.no_convergence += 1;
            } else {
                dropped.out_of_range += 1;
            }
            continue;
        }
        if !p.iter().all(|x| x.is_finite()) || norm3(&(p - bbox.centre)) > 4.0 * bbox.half {
            dropped.outside += 1;
            continue;
        }
        // Keep regular points only: reject where the local condition |hess F|·L/|∇F| exceeds
        // MAX_POINT_CONDITION (near a singular point, where normals and curvatures are
        // undefined or arbitrarily sensitive). The extremes are a separate sweep family.
        let (_, g, h) = implicit_autodiff(imp, &p);
        let (gn, hn) = (norm3(&g), crate::numeric::norm_fro(&h));
        if !(gn.is_finite() && hn.is_finite()) {
            dropped.out_of_range += 1;
            continue;
        }
        if !(gn * MAX_POINT_CONDITION > hn * model.scale) {
            dropped.irregular += 1;
            continue;
        }
        out.push(Sample { p, st: None });
    }
    (out, dropped)
}
