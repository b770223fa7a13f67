//! §3.2: intersecting a parametric surface S(u,v) with L(t) = P + t v through the two
//! equations (S(u,v) − P)·N₁ = 0, (S(u,v) − P)·N₂ = 0, with N₁, N₂ ⟂ v.

use super::{Hit, Ray};
use crate::geom::parametric::Parametric;
use nalgebra::{Matrix2, Vector2, Vector3};

/// Two unit vectors perpendicular to v and to each other.
pub fn perpendiculars(v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let vn = v.normalize();
    let a = if vn.x.abs() < 0.6 { Vector3::x() } else { Vector3::y() };
    let n1 = vn.cross(&a).normalize();
    let n2 = vn.cross(&n1);
    (n1, n2)
}

fn in_domain(p: &Parametric, u: f64, v: f64) -> bool {
    let [[s0, s1], [t0, t1]] = p.domain();
    let eps = 1e-12;
    u >= s0 - eps * (s1 - s0).abs() && u <= s1 + eps * (s1 - s0).abs() && v >= t0 - eps * (t1 - t0).abs() && v <= t1 + eps * (t1 - t0).abs()
}

/// Wrap periodic parameters back into the domain.
fn wrap(p: &Parametric, mut u: f64, mut v: f64) -> (f64, f64) {
    let [[s0, s1], [t0, t1]] = p.domain();
    let [ps, pt] = p.periodic();
    if ps {
        u = s0 + (u - s0).rem_euclid(s1 - s0);
    }
    if pt {
        v = t0 + (v - t0).rem_euclid(t1 - t0);
    }
    (u, v)
}

/// 2-D Newton from (u, v); returns the converged (u, v) or None.
fn newton(p: &Parametric, ray: &Ray, n1: &Vector3<f64>, n2: &Vector3<f64>, mut u: f64, mut v: f64, scale: f64) -> Option<(f64, f64)> {
    for _ in 0..40 {
        let j = p.jet_analytic(u, v);
        let d = j.p - ray.origin;
        let g = Vector2::new(d.dot(n1), d.dot(n2));
        let m = Matrix2::new(j.ps.dot(n1), j.pt.dot(n1), j.ps.dot(n2), j.pt.dot(n2));
        let step = m.lu().solve(&g)?;
        u -= step[0];
        v -= step[1];
        if !u.is_finite() || !v.is_finite() {
            return None;
        }
        (u, v) = wrap(p, u, v);
        if step.norm() <= 1e-15 * (1.0 + u.abs() + v.abs()) || g.norm() <= 1e-15 * scale {
            let j = p.jet_analytic(u, v);
            let d = j.p - ray.origin;
            let res = Vector2::new(d.dot(n1), d.dot(n2)).norm();
            return (res <= 1e-10 * scale && in_domain(p, u, v)).then_some((u, v));
        }
    }
    None
}

fn collect(p: &Parametric, ray: &Ray, sols: Vec<(f64, f64)>, scale: f64) -> Vec<Hit> {
    let vv = ray.dir.norm_squared();
    let mut hits: Vec<Hit> = vec![];
    for (u, v) in sols {
        let j = p.jet_analytic(u, v);
        let t = (j.p - ray.origin).dot(&ray.dir) / vv;
        if t < ray.t_min || t > ray.t_max {
            continue;
        }
        if hits.iter().any(|h| (h.t - t).abs() <= 1e-9 * (scale + t.abs())) {
            continue;
        }
        hits.push(Hit { t, point: ray.at(t), normal: j.ps.cross(&j.pt) });
    }
    hits.sort_by(|a, b| a.t.total_cmp(&b.t));
    hits
}

/// Newton from a g × g grid of seeds over the domain (local: may miss roots).
pub fn newton_hits(p: &Parametric, ray: &Ray, scale: f64, g: usize) -> Vec<Hit> {
    let (n1, n2) = perpendiculars(&ray.dir);
    let [[s0, s1], [t0, t1]] = p.domain();
    let mut sols = vec![];
    for i in 0..g {
        for k in 0..g {
            let u = s0 + (s1 - s0) * (i as f64 + 0.5) / g as f64;
            let v = t0 + (t1 - t0) * (k as f64 + 0.5) / g as f64;
            if let Some(s) = newton(p, ray, &n1, &n2, u, v, scale) {
                sols.push(s);
            }
        }
    }
    collect(p, ray, sols, scale)
}

/// Global search: subdivide the domain, keep cells whose sampled bounding sphere (1.5 × the
/// largest distance from the cell centre's point to a 3×3 grid of the cell's points) meets
/// the line, down to cells smaller than 2% of the scale or depth 14, then Newton from each
/// surviving cell centre. The bound is sampled, not rigorous; its misses are measured
/// against the certified reference where the surface also has an implicit form.
pub fn subdivision_hits(p: &Parametric, ray: &Ray, scale: f64) -> Vec<Hit> {
    let (n1, n2) = perpendiculars(&ray.dir);
    let dn = ray.dir.normalize();
    let [[s0, s1], [t0, t1]] = p.domain();
    let mut stack = vec![(s0, s1, t0, t1, 0u32)];
    let mut sols = vec![];
    let mut visited = 0usize;
    while let Some((a, b, c, d, depth)) = stack.pop() {
        visited += 1;
        if visited > 200_000 {
            break;
        }
        let (uc, vc) = (0.5 * (a + b), 0.5 * (c + d));
        let pc = p.point(uc, vc);
        let mut rad: f64 = 0.0;
        for i in 0..3 {
            for k in 0..3 {
                let q = p.point(a + (b - a) * i as f64 / 2.0, c + (d - c) * k as f64 / 2.0);
                rad = rad.max((q - pc).norm());
            }
        }
        let rad = 1.5 * rad + 1e-12 * scale;
        // Distance from the cell centre to the line.
        let w = pc - ray.origin;
        let dist = (w - dn * w.dot(&dn)).norm();
        if dist > rad {
            continue;
        }
        if rad < 0.02 * scale || depth >= 14 {
            if let Some(s) = newton(p, ray, &n1, &n2, uc, vc, scale) {
                sols.push(s);
            }
            continue;
        }
        stack.push((a, uc, c, vc, depth + 1));
        stack.push((uc, b, c, vc, depth + 1));
        stack.push((a, uc, vc, d, depth + 1));
        stack.push((uc, b, vc, d, depth + 1));
    }
    collect(p, ray, sols, scale)
}

/// Find (u, v) in the domain with S(u, v) = `q` (within 1e-9·scale), by Gauss–Newton from
/// the nearest point of a 24 × 24 grid. None when the patch does not reach `q`.
pub fn locate(p: &Parametric, q: &Vector3<f64>, scale: f64) -> Option<(f64, f64)> {
    let [[s0, s1], [t0, t1]] = p.domain();
    let g = 24;
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..=g {
        for k in 0..=g {
            let u = s0 + (s1 - s0) * i as f64 / g as f64;
            let v = t0 + (t1 - t0) * k as f64 / g as f64;
            let d = (p.point(u, v) - q).norm();
            if d < best.0 {
                best = (d, u, v);
            }
        }
    }
    let (_, mut u, mut v) = best;
    for _ in 0..50 {
        let j = p.jet_analytic(u, v);
        let r = j.p - q;
        let jt = Matrix2::new(j.ps.dot(&j.ps), j.ps.dot(&j.pt), j.pt.dot(&j.ps), j.pt.dot(&j.pt));
        let step = jt.lu().solve(&Vector2::new(j.ps.dot(&r), j.pt.dot(&r)))?;
        u -= step[0];
        v -= step[1];
        (u, v) = wrap(p, u, v);
        if step.norm() <= 1e-15 * (1.0 + u.abs() + v.abs()) {
            break;
        }
    }
    ((p.point(u, v) - q).norm() <= 1e-9 * scale && in_domain(p, u, v)).then_some((u, v))
}
