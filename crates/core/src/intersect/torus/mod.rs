//! The torus ray's fast path (§3.1 on the torus (x² + y² + z² + R² − r²)² = 4R²(x² + y²)):
//! cull against the bounding slab |z| ≤ r and the cylinder x² + y² ≤ (R + r)² before the
//! quartic is composed, then solve the origin-shifted quartic near the range the cull left.
//!
//! Every point of the torus lies in the slab and in the cylinder, so the cull loses no hit
//! when its range is computed exactly; it is computed with the cylinder's radius and the
//! slab's half-height enlarged by [`PAD`] (relative) and the cylinder's chord by the
//! cancellation-free distance of the axis to the line (as the Hearn–Baker sphere test), so
//! rounding does not cut a grazing hit off either.

use super::{torus_quartic, Ray};
use crate::numeric::lanes::Lane;
use crate::solver::Solver;
use nalgebra::Vector3;

mod lanes;
pub use lanes::first_hits;

/// Relative enlargement of the bounding slab and cylinder: 1e-9, far above the few ulps of
/// rounding in the range computation, far below anything that would change what is culled.
pub const PAD: f64 = 1e-9;

/// The part [lo, hi] of the ray's [t_min, t_max] inside the torus's slab and cylinder, or
/// None when the ray misses them. Between 1e±90 nothing squared here leaves the range, and
/// the range is computed as it is (the common case, by [`slab_and_cylinder_lanes`], which
/// the two-ray path shares); otherwise lengths and the direction
/// are first scaled by powers of two (exact), and the chord's discriminant by a second one,
/// as in [`super::sphere_geometric`], so no square over- or underflows at any scene scale.
#[inline]
pub fn bounding_range(major: f64, minor: f64, ray: &Ray) -> Option<(f64, f64)> {
    use crate::numeric::{exponent, pow2};
    let (size, dm) = (ray.origin.amax().max(major + minor), ray.dir.amax());
    let safe = |x: f64| (1e-90..=1e90).contains(&x);
    if safe(size) && safe(dm) && safe(major + minor) {
        let (h, rho) = (minor * (1.0 + PAD), (major + minor) * (1.0 + PAD));
        let (o, d) = (ray.origin.into(), ray.dir.into());
        let (lo, hi, hit, special) = slab_and_cylinder_lanes(&o, &d, (ray.t_min, ray.t_max), (h, rho));
        if !special {
            return hit.then_some((lo, hi));
        }
        return slab_and_cylinder(&ray.origin, &ray.dir, (ray.t_min, ray.t_max), (h, rho), false);
    }
    let (p, q) = (exponent(size), if dm > 0.0 { exponent(dm) } else { 0 });
    let o = ray.origin.map(|x| pow2(x, -p));
    let d = ray.dir.map(|x| pow2(x, -q));
    // In the scaled units the ray is o + τ d with τ = t·2^(q−p).
    let range = (pow2(ray.t_min, q - p), pow2(ray.t_max, q - p));
    let (h, rho) = (pow2(minor, -p) * (1.0 + PAD), pow2(major + minor, -p) * (1.0 + PAD));
    let (lo, hi) = slab_and_cylinder(&o, &d, range, (h, rho), true)?;
    Some((pow2(lo, p - q), pow2(hi, p - q)))
}

/// [`bounding_range`] in units where o and d need no scaling: the slab |z| ≤ h, then the
/// cylinder x² + y² ≤ ρ². With a = |d_xy|², b′ = −o_xy·d_xy, the cylinder's chord is
/// b′/a ± √((ρ² − |perp|²)/a), perp = o_xy + d_xy b′/a (no cancellation); `rescale` scales
/// perp and ρ by a power of two before they are squared (needed only for scaled rays).
/// One reciprocal for the plane pair and one for a ([`Reciprocal`]; the rounding it adds is
/// far below [`PAD`]).
#[inline(always)]
fn slab_and_cylinder(
    o: &Vector3<f64>,
    d: &Vector3<f64>,
    (mut lo, mut hi): (f64, f64),
    (h, rho): (f64, f64),
    rescale: bool,
) -> Option<(f64, f64)> {
    use crate::numeric::{exponent, pow2};
    let sq = |x: f64, y: f64, r: f64| {
        let s = if rescale { exponent(x.abs().max(y.abs()).max(r)) } else { 0 };
        let (x, y, r) = if rescale { (pow2(x, -s), pow2(y, -s), pow2(r, -s)) } else { (x, y, r) };
        (r * r - (x * x + y * y), s)
    };
    if d.z == 0.0 {
        if o.z.abs() > h {
            return None;
        }
    } else {
        let inv = Reciprocal::of(d.z);
        let (a, b) = (inv.times(-h - o.z), inv.times(h - o.z));
        lo = lo.max(a.min(b));
        hi = hi.min(a.max(b));
        if !(lo <= hi) {
            return None;
        }
    }
    let a = d.x * d.x + d.y * d.y;
    if a == 0.0 {
        return (!(sq(o.x, o.y, rho).0 < 0.0) && lo <= hi).then_some((lo, hi));
    }
    let inv_a = Reciprocal::of(a);
    let mid = inv_a.times(-(o.x * d.x + o.y * d.y));
    let (disc, s) = sq(o.x + d.x * mid, o.y + d.y * mid, rho);
    if disc < 0.0 {
        return None;
    }
    let half = inv_a.times(disc).sqrt();
    let half = if rescale { pow2(half, s) } else { half };
    lo = lo.max(mid - half);
    hi = hi.min(mid + half);
    (lo <= hi).then_some((lo, hi))
}

/// [`slab_and_cylinder`] unscaled, over lanes, without its special cases: the range, where
/// the ray meets both the slab and the cylinder, and where a lane needs the special cases
/// (d_z = 0, |d_xy| = 0, or a reciprocal that overflows). Elsewhere it is
/// [`slab_and_cylinder`]'s arithmetic, step for step (the scalar path calls it too).
#[inline(always)]
pub(super) fn slab_and_cylinder_lanes<T: Lane>(o: &[T; 3], d: &[T; 3], (lo, hi): (T, T), (h, rho): (T, T)) -> (T, T, T::Mask, T::Mask) {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    let inv_z = one / d[2];
    let (a, b) = ((-h - o[2]) * inv_z, (h - o[2]) * inv_z);
    let (lo, hi) = (lo.max(a.min(b)), hi.min(a.max(b)));
    let slab = lo.le(hi);
    let aa = d[0] * d[0] + d[1] * d[1];
    let inv_a = one / aa;
    let mid = -(o[0] * d[0] + o[1] * d[1]) * inv_a;
    let (px, py) = (o[0] + d[0] * mid, o[1] + d[1] * mid);
    let disc = rho * rho - (px * px + py * py);
    let half = (disc * inv_a).sqrt();
    let (lo, hi) = (lo.max(mid - half), hi.min(mid + half));
    let hit = slab & !disc.lt(zero) & lo.le(hi);
    let special = d[2].eq(zero) | aa.eq(zero) | !inv_z.is_finite() | !inv_a.is_finite();
    (lo, hi, hit, special)
}

/// n/d as n·(1/d) when 1/d is finite (one division serves two quotients), as n/d when d is
/// so small that 1/d overflows (then n·(1/d) would be 0·∞ = NaN, or ∞ for a finite n/d).
#[derive(Clone, Copy)]
struct Reciprocal {
    d: f64,
    inv: f64,
}

impl Reciprocal {
    #[inline(always)]
    fn of(d: f64) -> Reciprocal {
        Reciprocal { d, inv: 1.0 / d }
    }
    #[inline(always)]
    fn times(self, n: f64) -> f64 {
        if self.inv.is_finite() {
            n * self.inv
        } else {
            n / self.d
        }
    }
}

/// The hits' t values in the ray's range, ascending: cull, shift the origin to the point of
/// closest approach to the torus centre, compose the quartic, solve near the culled range,
/// shift back.
pub fn culled_roots(major: f64, minor: f64, ray: &Ray, solver: &dyn Solver) -> Result<Vec<f64>, super::IntersectError> {
    Ok(match culled(major, minor, ray, solver)? {
        None => vec![],
        Some(c) => c.roots().collect(),
    })
}

/// The first hit's t in the ray's range: [`culled_roots`]'s first, without a heap
/// allocation when the solver solves quartics on the stack
/// ([`Solver::quartic_real_roots`]) and the quartic's coefficients are plain.
pub fn first_culled_root(major: f64, minor: f64, ray: &Ray, solver: &dyn Solver) -> Result<Option<f64>, super::IntersectError> {
    Ok(culled(major, minor, ray, solver)?.and_then(|c| c.roots().next()))
}

/// The roots a culled ray's quartic gave, before the shift back and the ray's range.
struct Culled<'a> {
    found: Found,
    /// The search range in the shifted parameter u = t − ts.
    lo: f64,
    hi: f64,
    ts: f64,
    ray: &'a Ray,
}

enum Found {
    Stack(crate::solver::RealRoots4),
    Heap(Vec<f64>),
}

impl Culled<'_> {
    /// t = u + ts for each root u in the search range, then in [t_min, t_max], ascending.
    fn roots(&self) -> impl Iterator<Item = f64> + '_ {
        let u = match &self.found {
            Found::Stack(r) => r.as_slice(),
            Found::Heap(v) => v.as_slice(),
        };
        u.iter().filter(|u| (self.lo..=self.hi).contains(*u)).map(|u| u + self.ts).filter(|t| *t >= self.ray.t_min && *t <= self.ray.t_max)
    }
}

/// Cull, shift, compose and solve (None: culled). Solve for the roots near the culled range
/// only (the interval solver searches just there; the others solve and drop the rest). The
/// cull decides only whether the ray can hit: a root is kept wherever the solver puts it in
/// [t_min, t_max], since a computed root may lie outside the exact range by the solver's own
/// error (seen on a tube of radius 1e-5, whose roots ±r came back a few 1e-9 outside
/// ±r(1 + PAD)). The search range is the culled one widened by its own width on each side,
/// plus an ulp of the shift. Inlined: its result is not copied through memory.
#[inline(always)]
fn culled<'a>(major: f64, minor: f64, ray: &'a Ray, solver: &dyn Solver) -> Result<Option<Culled<'a>>, super::IntersectError> {
    let Some((lo, hi)) = bounding_range(major, minor, ray) else {
        return Ok(None);
    };
    let ts = super::closest_approach(&ray.origin.into(), &ray.dir.into());
    let o: Vector3<f64> = ray.at(ts);
    let c = torus_quartic(major, minor, &o, &ray.dir);
    let w = (hi - lo) + f64::EPSILON * ts.abs();
    let (lo, hi) = (lo - ts - w, hi - ts + w);
    // The stack path gives what `solve_in` would (it answers only for plain coefficients,
    // which are not scaled), and `solve_in` keeps the roots in [lo, hi] as `roots` does.
    let found = match solver.quartic_real_roots(&c) {
        Some(r) => Found::Stack(r),
        None => Found::Heap(solver.solve_in(super::in_range(&c)?, lo, hi)?.real),
    };
    Ok(Some(Culled { found, lo, hi, ts, ray }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::by_name;
    use rand::{Rng, SeedableRng};

    /// The roots in [0, ∞) of the shifted quartic without the cull (`torus-shifted`).
    fn unculled(big: f64, small: f64, r: &Ray, solver: &dyn Solver) -> Vec<f64> {
        let ts = -r.origin.dot(&r.dir) / r.dir.norm_squared();
        let c = torus_quartic(big, small, &r.at(ts), &r.dir);
        let roots = solver.solve(&c).unwrap().real;
        roots.iter().map(|t| t + ts).filter(|t| *t >= 0.0).collect()
    }

    fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
        Ray { origin: o.into(), dir: d.into(), t_min: 0.0, t_max: f64::INFINITY }
    }

    #[test]
    fn the_cull_loses_no_hit_of_the_unculled_path() {
        // Random rays through the torus's bounding sphere, and rays grazing its top (z = r,
        // tangent to the circle of radius R there) and its outer equator: every root the
        // shifted quartic finds in [0, ∞) is found after the cull too, bit for bit.
        let odm = by_name("quartic-odm").unwrap();
        let (big, small) = (1.0, 0.25);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut rays: Vec<Ray> = (0..4000)
            .map(|_| {
                // From a box of half-width 3.75 around the torus towards a point of its
                // bounding box (inputs::rays sits above this layer).
                let o = Vector3::from_fn(|_, _| rng.gen_range(-3.75..3.75));
                let aim = Vector3::new(rng.gen_range(-1.25..1.25), rng.gen_range(-1.25..1.25), rng.gen_range(-0.3..0.3));
                Ray { origin: o, dir: (aim - o).normalize(), t_min: 0.0, t_max: f64::INFINITY }
            })
            .collect();
        for k in 0..200 {
            let x: f64 = rng.gen_range(-1.2..1.2);
            rays.push(ray([x, -3.0, small], [0.0, 1.0, 0.0]));
            rays.push(ray([-3.0, 0.0, (k as f64 / 200.0 - 0.5) * 0.5], [1.0, 0.0, 0.0]));
            rays.push(ray([big + small, -3.0, 0.0], [0.0, 1.0, 1e-3 * (k as f64 - 100.0)]));
        }
        let mut hits = 0;
        for r in &rays {
            let want = unculled(big, small, r, odm);
            let got = culled_roots(big, small, r, odm).unwrap();
            assert_eq!(got, want, "ray {:?} + t {:?}", r.origin, r.dir);
            hits += usize::from(!got.is_empty());
        }
        assert!(hits > 1000, "the rays must hit: {hits}");
    }

    #[test]
    fn the_stack_path_gives_what_solve_in_gives() {
        // quartic-fast solves the culled quartic on the stack; the roots, and the first
        // hit, must be solve_in's (the path of every other solver) bit for bit.
        let fast = by_name("quartic-fast").unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let (mut stacked, mut culled, mut hits) = (0, 0, 0);
        for _ in 0..4000 {
            let o = Vector3::from_fn(|_, _| rng.gen_range(-3.0..3.0));
            let aim = Vector3::from_fn(|_, _| rng.gen_range(-1.2..1.2));
            let r = Ray { origin: o, dir: (aim - o) * rng.gen_range(0.1..10.0), t_min: rng.gen_range(0.0..0.5), t_max: f64::INFINITY };
            let want: Vec<f64> = match bounding_range(1.0, 0.25, &r) {
                None => vec![],
                Some((lo, hi)) => {
                    let ts = -r.origin.dot(&r.dir) / r.dir.norm_squared();
                    let c = torus_quartic(1.0, 0.25, &r.at(ts), &r.dir);
                    stacked += usize::from(crate::solver::plain(&c));
                    culled += 1;
                    let w = (hi - lo) + f64::EPSILON * ts.abs();
                    let u = fast.solve_in(&c, lo - ts - w, hi - ts + w).unwrap().real;
                    u.iter().map(|u| u + ts).filter(|t| *t >= r.t_min && *t <= r.t_max).collect()
                }
            };
            assert_eq!(culled_roots(1.0, 0.25, &r, fast).unwrap(), want, "{r:?}");
            assert_eq!(first_culled_root(1.0, 0.25, &r, fast).unwrap(), want.first().copied(), "{r:?}");
            hits += usize::from(!want.is_empty());
        }
        // Most culled rays take the stack path, with directions of lengths 0.1 to 10.
        assert!(stacked * 10 > culled * 9 && hits > 500, "{stacked} of {culled} on the stack, {hits} hits");
    }

    #[test]
    fn rays_outside_the_slab_or_the_cylinder_are_culled() {
        assert_eq!(bounding_range(1.0, 0.25, &ray([0.0, 0.0, 0.3], [1.0, 0.0, 0.0])), None);
        assert_eq!(bounding_range(1.0, 0.25, &ray([1.3, 0.0, 0.0], [0.0, 0.0, 1.0])), None);
        assert_eq!(bounding_range(1.0, 0.25, &ray([-3.0, 1.3, 0.0], [1.0, 0.0, 0.0])), None);
        // Behind the origin: the range ends before t_min.
        assert_eq!(bounding_range(1.0, 0.25, &ray([3.0, 0.0, 0.0], [1.0, 0.0, 0.0])), None);
        // Through the hole along the axis: in the cylinder, in the slab for |t − 3| ≤ r.
        let (lo, hi) = bounding_range(1.0, 0.25, &ray([0.0, 0.0, 3.0], [0.0, 0.0, -1.0])).unwrap();
        assert!((lo - 2.75).abs() < 1e-8 && (hi - 3.25).abs() < 1e-8, "{lo} {hi}");
    }

    #[test]
    fn subnormal_direction_components_keep_the_range() {
        // 1/d overflows for a subnormal d: the quotients fall back to division, or the ray
        // starting on the slab's face (−h − o_z = 0, 0·∞ = NaN) and the ray down a cylinder
        // with |d_xy|² = 1e-320 would be culled.
        let h = 0.25 * (1.0 + PAD);
        let (lo, hi) = bounding_range(1.0, 0.25, &ray([-3.0, 0.0, -h], [1.0, 0.0, 1e-320])).unwrap();
        assert!((lo - 1.75).abs() < 1e-8 && (hi - 4.25).abs() < 1e-8, "{lo} {hi}");
        let (lo, hi) = bounding_range(1.0, 0.25, &ray([1.1, 0.0, 3.0], [1e-160, 0.0, -1.0])).unwrap();
        assert!((lo - 2.75).abs() < 1e-8 && (hi - 3.25).abs() < 1e-8, "{lo} {hi}");
    }

    #[test]
    fn a_thin_tube_keeps_roots_the_solver_puts_just_outside_the_slab() {
        // Down the tube centre of a torus with r = R·1e-5: the hits z = ±r are found with
        // an error far above PAD·r; the unculled path keeps them, so must the culled one.
        let odm = by_name("quartic-odm").unwrap();
        for (big, small, z0) in [(1.0, 1e-5, 3.0000948), (1.0, 10f64.powf(-4.5), 3.0001)] {
            let r = ray([big, 0.0, z0], [0.0, 0.0, -1.0]);
            let want = unculled(big, small, &r, odm);
            assert_eq!(want.len(), 2, "{want:?}");
            assert_eq!(culled_roots(big, small, &r, odm).unwrap(), want);
        }
    }

    #[test]
    fn the_cull_scales_with_the_scene() {
        // The same rays at scales 2^±k (exact): the range scales with them, at 1e±300 too,
        // and with directions of length 1e±150.
        let base = ray([-3.0, 0.4, 0.1], [1.0, 0.05, -0.02]);
        let (lo, hi) = bounding_range(1.0, 0.25, &base).unwrap();
        for k in [-1000, -500, -200, 200, 500, 1000] {
            for dk in [-500, 0, 500] {
                let r = Ray {
                    origin: base.origin.map(|x| crate::numeric::pow2(x, k)),
                    dir: base.dir.map(|x| crate::numeric::pow2(x, dk)),
                    t_min: 0.0,
                    t_max: f64::INFINITY,
                };
                let (big, small) = (crate::numeric::pow2(1.0, k), crate::numeric::pow2(0.25, k));
                let got = bounding_range(big, small, &r).unwrap_or_else(|| panic!("2^{k}, |d| 2^{dk}: culled"));
                let want = (crate::numeric::pow2(lo, k - dk), crate::numeric::pow2(hi, k - dk));
                assert_eq!(got, want, "2^{k}, |d| 2^{dk}");
            }
        }
    }
}
