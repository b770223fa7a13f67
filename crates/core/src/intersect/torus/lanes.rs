//! The torus's first hits of many rays, two at a time: [`super::first_culled_root`]'s steps
//! (cull, shift, compose, solve, keep the first root in range) over the two lanes of [`F2`],
//! with a solver that solves two quartics at once ([`Solver::quartic_lanes`]). Each ray's
//! result is [`super::first_culled_root`]'s; a lane the lanes cannot answer (an unscaled
//! cull's special cases, coefficients that are not plain, or a quartic its solver leaves
//! alone) takes the scalar path.

use super::{first_culled_root, slab_and_cylinder_lanes, PAD};
use crate::intersect::{closest_approach, torus_quartic_lanes, IntersectError, Ray};
use crate::numeric::lanes::{Lane, Mask, F2, M2};
use crate::solver::{plain, QuarticLanes, Solver};

/// out\[i\] = [`first_culled_root`]`(major, minor, &rays[i], solver)` for every ray, two rays at a
/// time where the solver has a two-lane path, one at a time otherwise.
pub fn first_hits(major: f64, minor: f64, rays: &[Ray], solver: &dyn Solver, out: &mut [Result<Option<f64>, IntersectError>]) {
    assert_eq!(rays.len(), out.len(), "one result per ray");
    let Some(lanes) = solver.quartic_lanes() else {
        for (r, o) in rays.iter().zip(out.iter_mut()) {
            *o = first_culled_root(major, minor, r, solver);
        }
        return;
    };
    let mut pairs = rays.chunks_exact(2);
    let mut slots = out.chunks_exact_mut(2);
    for (pair, slot) in (&mut pairs).zip(&mut slots) {
        let (t, answered) = first_hit_x2(major, minor, [&pair[0], &pair[1]], lanes);
        for l in 0..2 {
            slot[l] = if answered.lane(l) {
                let t = t.lane(l);
                Ok((!t.is_nan()).then_some(t))
            } else {
                first_culled_root(major, minor, &pair[l], solver)
            };
        }
    }
    for (r, o) in pairs.remainder().iter().zip(slots.into_remainder()) {
        *o = first_culled_root(major, minor, r, solver);
    }
}

/// Two rays' first hits (NaN: none) and the lanes answered.
#[inline(always)]
fn first_hit_x2(major: f64, minor: f64, rays: [&Ray; 2], solve: QuarticLanes) -> (F2, M2) {
    let s = F2::splat;
    let v = |f: fn(&Ray) -> [f64; 3]| -> [F2; 3] { std::array::from_fn(|i| F2::from_fn(|l| f(rays[l])[i])) };
    let (o, d) = (v(|r| r.origin.into()), v(|r| r.dir.into()));
    let (t_min, t_max) = (F2::from_fn(|l| rays[l].t_min), F2::from_fn(|l| rays[l].t_max));
    // bounding_range's common case: every component finite, sizes within 1e±90.
    let amax = |x: &[F2; 3]| x[0].abs().max(x[1].abs()).max(x[2].abs());
    let safe = |x: F2| s(1e-90).le(x) & x.le(s(1e90));
    let finite = o.iter().chain(&d).fold(s(0.0).eq(s(0.0)), |m, x| m & x.is_finite());
    let common = finite & safe(amax(&o).max(s(major + minor))) & safe(amax(&d)) & safe(s(major + minor));
    let (h, rho) = (s(minor * (1.0 + PAD)), s((major + minor) * (1.0 + PAD)));
    let (lo, hi, hit, special) = slab_and_cylinder_lanes(&o, &d, (t_min, t_max), (h, rho));
    let common = common & !special;
    let mut live = common & hit;
    let none = s(f64::NAN);
    if !live.any() {
        return (none, common);
    }
    let ts = closest_approach(&o, &d);
    let shifted: [F2; 3] = std::array::from_fn(|i| o[i] + d[i] * ts);
    let k = torus_quartic_lanes(major, minor, &shifted, &d);
    let plain_lanes = F2::from_fn(|l| if plain(&k.map(|c| c.lane(l))) { 1.0 } else { 0.0 }).eq(s(1.0));
    let unplain = live & !plain_lanes;
    live = live & plain_lanes;
    let w = (hi - lo) + s(f64::EPSILON) * ts.abs();
    let (lo, hi) = (lo - ts - w, hi - ts + w);
    let (roots, answered) = solve(&k, live);
    // The first root u in [lo, hi] with u + ts in [t_min, t_max]: the smallest that passes.
    let mut best = s(f64::INFINITY);
    for u in roots {
        let t = u + ts;
        let keep = lo.le(u) & u.le(hi) & t_min.le(t) & t.le(t_max) & u.lt(best);
        best = F2::select(keep, u, best);
    }
    let t = F2::select(best.lt(s(f64::INFINITY)), best + ts, none);
    (F2::select(live, t, none), common & !unplain & !(live & !answered))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::by_name;
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};

    fn ray(o: [f64; 3], d: [f64; 3], t_min: f64) -> Ray {
        Ray { origin: o.into(), dir: d.into(), t_min, t_max: f64::INFINITY }
    }

    /// first_hits against first_culled_root ray by ray: equal (==, so ±0 alike).
    fn check(major: f64, minor: f64, rays: &[Ray], solver: &dyn Solver) -> usize {
        let mut out = vec![Ok(None); rays.len()];
        first_hits(major, minor, rays, solver, &mut out);
        let mut hits = 0;
        for (r, got) in rays.iter().zip(&out) {
            let want = first_culled_root(major, minor, r, solver);
            match (got, &want) {
                // An error's value may be NaN (≠ itself): compared as printed.
                (Err(a), Err(b)) => assert_eq!(format!("{a:?}"), format!("{b:?}"), "{r:?}"),
                _ => assert_eq!(got, &want, "{r:?}"),
            }
            hits += usize::from(matches!(want, Ok(Some(_))));
        }
        hits
    }

    #[test]
    fn two_at_a_time_gives_each_rays_first_hit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let fast = by_name("quartic-fast").unwrap();
        let mut rays = vec![];
        for _ in 0..6001 {
            let o = Vector3::from_fn(|_, _| rng.gen_range(-3.0..3.0));
            let aim = Vector3::from_fn(|_, _| rng.gen_range(-1.3..1.3));
            let mut r = ray(o.into(), ((aim - o) * rng.gen_range(0.1..10.0)).into(), rng.gen_range(0.0..0.5));
            if rng.gen_bool(0.1) {
                r.t_max = rng.gen_range(0.5..4.0);
            }
            rays.push(r);
        }
        let hits = check(1.0, 0.25, &rays, fast);
        assert!(hits > 1000, "{hits} hits");
        // The lanes answer most rays themselves (the rest: the cull's special cases).
        let lanes = fast.quartic_lanes().unwrap();
        let answered: usize = rays
            .chunks_exact(2)
            .map(|p| {
                let (_, a) = first_hit_x2(1.0, 0.25, [&p[0], &p[1]], lanes);
                usize::from(a.lane(0)) + usize::from(a.lane(1))
            })
            .sum();
        assert!(answered * 10 > rays.len() * 9, "{answered} of {} answered in lanes", rays.len());
        // Without a two-lane path (roots-crate), the same function, ray by ray.
        check(1.0, 0.25, &rays[..500], by_name("roots-crate").unwrap());
    }

    #[test]
    fn special_rays_beside_ordinary_ones_take_the_scalar_path() {
        let fast = by_name("quartic-fast").unwrap();
        let ordinary = ray([-3.0, 0.1, 0.05], [1.0, 0.02, -0.01], 0.0);
        let specials = [
            ray([-3.0, 0.0, 0.1], [1.0, 0.0, 0.0], 0.0),                    // d_z = 0
            ray([1.0, 0.0, 3.0], [0.0, 0.0, -1.0], 0.0),                    // |d_xy| = 0, down the tube
            ray([-3.0, 0.0, -0.25 * (1.0 + PAD)], [1.0, 0.0, 1e-320], 0.0), // 1/d_z overflows
            ray([-3e95, 1.0, 0.1], [1.0, 0.0, 0.0], 0.0),                   // beyond 1e90: scaled
            ray([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0),                // not finite
            ray([0.0, 0.0, 0.25], [0.0, 0.6, -0.8], 0.0),                   // starts on the surface
            ray([-0.5, -0.5, 3.0], [0.2, 0.2, -1.0], 0.0),                  // through the hole
            ray([-3.0, 0.0, 0.25], [1.0, 0.0, 0.0], 0.0),                   // tangent to the top
            ray([-3.0, 0.0, 0.0], [1.0, 0.0, 1e-3], 0.0),                   // four hits (Viète)
        ];
        for s in &specials {
            check(1.0, 0.25, &[ordinary, *s], fast);
            check(1.0, 0.25, &[*s, ordinary, *s], fast);
        }
        // Scaled scenes: a torus of radius 2^±40 and 1e5.
        for scale in [2f64.powi(40), 2f64.powi(-40), 1e5] {
            let rs: Vec<Ray> = [ordinary, specials[5], specials[8]].iter().map(|r| Ray { origin: r.origin * scale, ..*r }).collect();
            check(scale, 0.25 * scale, &rs, fast);
        }
    }
}
