//! `[rays]`: which rays to trace and by which methods (§3).

use crate::intersect::{Method, Ray};
use crate::numeric::hexfloat::Num;
use crate::numeric::shown;
use crate::spec::names::{RayClass, RaySweep, SweepTarget};
use crate::spec::schema::RaysFile;
use nalgebra::Vector3;

/// Largest `[rays] random` a case may ask for (a 10⁶-ray sweep takes ~2 minutes on 2 cores).
pub const MAX_RAYS: usize = 1_000_000;

/// A sweep family of rays (`[[rays.sweep]]`), relative to the surface's bounding sphere
/// (centre c, radius R) and a fixed unit direction u (with w ⟂ u).
#[derive(Debug, Clone, PartialEq)]
pub struct RaySweepSpec {
    /// `distance`: origin c + R·10^k·u aimed at the centre (`Centre`) or at the edge
    /// c + R(1 − 10⁻³)·w (`Edge`); `grazing`: origin c − 3R·u + b·w along u, with impact
    /// parameter b = R(1 − 10^−k), plus the exactly tangent ray b = R and one just outside,
    /// b = R(1 + 10⁻¹²).
    pub kind: RaySweep,
    /// What the rays aim at.
    pub target: SweepTarget,
    /// The exponents k, from the first to the second, step 1.
    pub exponents: [i32; 2],
}

/// The `[rays]` section.
#[derive(Debug, Clone)]
pub struct RaySpec {
    /// Seeded random rays, drawn from `classes` in turn.
    pub random: usize,
    /// The classes of the random rays (every class unless the case lists some).
    pub classes: Vec<RayClass>,
    /// `explicit` rays.
    pub explicit: Vec<Ray>,
    /// Intersection methods; empty means each surface's defaults.
    pub methods: Vec<Method>,
    /// t range of the random rays.
    pub t_min: f64,
    /// The end of the t range.
    pub t_max: f64,
    /// `[[rays.sweep]]`.
    pub sweeps: Vec<RaySweepSpec>,
}

/// Validate `[rays]`; the error names the field (a path below `rays`) and what is accepted.
pub fn rays(r: &RaysFile) -> Result<RaySpec, (String, String)> {
    if r.random > MAX_RAYS {
        return Err(("random".into(), format!("field `random` = {}: accepted is 0 to {MAX_RAYS}", r.random)));
    }
    let classes = match &r.classes {
        None => RayClass::ALL.to_vec(),
        Some(v) if v.is_empty() => {
            return Err((
                "classes".into(),
                format!("field `classes` is empty; accepted: a list of one or more of {}", RayClass::accepted()),
            ))
        }
        Some(v) => {
            let mut out = vec![];
            for (i, c) in v.iter().enumerate() {
                let k = RayClass::parse(c).ok_or_else(|| {
                    (format!("classes[{i}]"), format!("field `classes`: unknown ray class `{c}`; accepted: {}", RayClass::accepted()))
                })?;
                if out.contains(&k) {
                    return Err((
                        format!("classes[{i}]"),
                        format!("field `classes`: the class `{c}` is listed twice; accepted: each class once"),
                    ));
                }
                out.push(k);
            }
            out
        }
    };
    let mut methods = vec![];
    for (i, m) in r.methods.iter().enumerate() {
        methods.push(Method::parse(m).ok_or_else(|| {
            (format!("methods[{i}]"), format!("field `methods`: unknown intersection method `{m}`; accepted: {}", Method::accepted()))
        })?);
    }
    let t_min = r.t_min.map_or(0.0, Num::get);
    let t_max = r.t_max.map_or(f64::INFINITY, Num::get);
    if t_min.is_nan() || t_max.is_nan() || t_min > t_max {
        return Err(("t_min".into(), format!("t_min = {} > t_max = {}; accepted is t_min ≤ t_max", shown(t_min), shown(t_max))));
    }
    let mut explicit = vec![];
    for (i, e) in r.explicit.iter().enumerate() {
        for (field, v) in [("origin", e.origin), ("dir", e.dir)] {
            if let Some(x) = v.iter().map(|x| x.0).find(|x| !x.is_finite()) {
                return Err((
                    format!("explicit[{i}].{field}"),
                    format!("explicit ray #{}: field `{field}` has the entry {x}: accepted are finite numbers", i + 1),
                ));
            }
        }
        let ray = Ray::new(
            Vector3::from(e.origin.map(Num::get)),
            Vector3::from(e.dir.map(Num::get)),
            e.t_min.map_or(0.0, Num::get),
            e.t_max.map_or(f64::INFINITY, Num::get),
        )
        .map_err(|er| (format!("explicit[{i}]"), format!("explicit ray #{}: {er}", i + 1)))?;
        if ray.dir.amax() < f64::MIN_POSITIVE {
            return Err((format!("explicit[{i}].dir"), format!("explicit ray #{}: field `dir` has only subnormal entries; accepted is a direction with a component of at least 2.2e-308 in magnitude", i + 1)));
        }
        explicit.push(ray);
    }
    let mut sweeps = vec![];
    for (i, sw) in r.sweep.iter().enumerate() {
        let here = |f: &str| format!("sweep[{i}].{f}");
        let kind = RaySweep::parse(&sw.kind)
            .ok_or_else(|| (here("kind"), format!("sweep #{}: field `kind` = `{}`; accepted: {}", i + 1, sw.kind, RaySweep::accepted())))?;
        let target = SweepTarget::parse(&sw.target).ok_or_else(|| {
            (here("target"), format!("sweep #{}: field `target` = `{}`; accepted: {}", i + 1, sw.target, SweepTarget::accepted()))
        })?;
        let [a, b] = sw.exponents;
        if a > b || a < -300 || b > 300 {
            return Err((
                here("exponents"),
                format!("sweep #{}: field `exponents` = [{a}, {b}]: accepted is an increasing range within [-300, 300]", i + 1),
            ));
        }
        sweeps.push(RaySweepSpec { kind, target, exponents: sw.exponents });
    }
    Ok(RaySpec { random: r.random, classes, explicit, methods, t_min, t_max, sweeps })
}
