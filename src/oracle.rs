//! The Embree triangle-mesh oracle (feature `embree`, on by default): an independent
//! intersection answer from Embree 3 on a tessellated surface.
//!
//! A mesh is a list of f32 vertices (stored in Embree's 16-byte Vector4 stride, the
//! padding Embree requires) and triangles. Scenes are committed with the ROBUST flag,
//! which the crate does not wrap, so it is set through `embree::sys::rtcSetSceneFlags`.

use crate::parametric::Parametric;
use cgmath::{Vector3 as V3, Vector4 as V4};
use embree::{Device, Geometry, IntersectContext, Ray, RayHit, Scene, TriangleMesh};

/// A triangle mesh in f32, the form Embree takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<[f32; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Tessellate a parametric surface over an `n × m` grid of its (s, t) domain (§1.2:
    /// points are easy to generate on a parametric surface). `closed_s`/`closed_t` weld the
    /// last column/row to the first, so a closed surface (torus) has no seam.
    pub fn grid(p: &Parametric, n: usize, m: usize, closed_s: bool, closed_t: bool) -> Mesh {
        let [[s0, s1], [t0, t1]] = p.domain();
        let (ns, nt) = (
            if closed_s { n } else { n + 1 },
            if closed_t { m } else { m + 1 },
        );
        let mut vertices = Vec::with_capacity(ns * nt);
        for i in 0..ns {
            for j in 0..nt {
                let s = s0 + (s1 - s0) * i as f64 / n as f64;
                let t = t0 + (t1 - t0) * j as f64 / m as f64;
                let q = p.point(s, t);
                vertices.push([q[0] as f32, q[1] as f32, q[2] as f32]);
            }
        }
        let idx = |i: usize, j: usize| ((i % ns) * nt + (j % nt)) as u32;
        let mut triangles = Vec::with_capacity(2 * n * m);
        for i in 0..n {
            for j in 0..m {
                let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
        Mesh {
            vertices,
            triangles,
        }
    }
}

/// First-hit distance of each ray (origin, unit direction) against the mesh, from Embree
/// with a ROBUST scene; `None` for a miss.
pub fn first_hits(mesh: &Mesh, rays: &[([f32; 3], [f32; 3])]) -> Vec<Option<f32>> {
    let device = Device::new();
    let mut tm = TriangleMesh::unanimated(&device, mesh.triangles.len(), mesh.vertices.len());
    {
        let mut vb = tm.vertex_buffer.map();
        for (i, v) in mesh.vertices.iter().enumerate() {
            vb[i] = V4::new(v[0], v[1], v[2], 0.0);
        }
        let mut ib = tm.index_buffer.map();
        for (i, t) in mesh.triangles.iter().enumerate() {
            ib[i] = V3::new(t[0], t[1], t[2]);
        }
    }
    let mut geom = Geometry::Triangle(tm);
    geom.commit();
    let mut scene = Scene::new(&device);
    scene.attach_geometry(geom);
    // SAFETY: the handle is the live scene's own, and flags are set before commit.
    unsafe { embree::sys::rtcSetSceneFlags(scene.handle(), embree::sys::RTCSceneFlags::ROBUST) };
    let committed = scene.commit();
    let mut ctx = IntersectContext::coherent();
    rays.iter()
        .map(|(o, d)| {
            let mut rh = RayHit::new(Ray::new(
                V3::new(o[0], o[1], o[2]),
                V3::new(d[0], d[1], d[2]),
            ));
            committed.intersect(&mut ctx, &mut rh);
            rh.hit.hit().then_some(rh.ray.tfar)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embree_hits_the_tessellated_torus_within_the_chordal_bound() {
        // Torus R = 1, r = 0.25; a ray down the z axis at x = 1 hits the tube top at z = r.
        let p = Parametric::Torus {
            major: 1.0,
            minor: 0.25,
        };
        let mesh = Mesh::grid(&p, 128, 64, true, true);
        let hits = first_hits(
            &mesh,
            &[
                ([1.0, 0.0, 3.0], [0.0, 0.0, -1.0]),
                ([0.0, 0.0, 3.0], [0.0, 0.0, -1.0]),
            ],
        );
        let t = hits[0].expect("hits the tube");
        // Sagitta of a chord of angle 2π/64 on radius r: r(1 − cos(π/64)).
        let sag = 0.25 * (1.0 - (std::f64::consts::PI / 64.0).cos());
        assert!(((t as f64) - 2.75).abs() <= sag + 1e-6, "t = {t}");
        assert_eq!(hits[1], None, "the ray through the hole misses");
    }
}
