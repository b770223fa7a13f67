//! The Embree triangle-mesh oracle (feature `embree`, on by default): an independent
//! intersection answer from Embree 3 on a tessellated surface.
//!
//! A mesh is a list of f32 vertices (stored in Embree's 16-byte Vector4 stride, the
//! padding Embree requires) and triangles. Scenes are committed with the ROBUST flag,
//! which the crate does not wrap, so it is set through `embree::sys::rtcSetSceneFlags`.

use crate::geom::parametric::Parametric;
use cgmath::{Vector3 as V3, Vector4 as V4};
use embree::{Device, Geometry, IntersectContext, Ray, RayHit, Scene, TriangleMesh};

/// A triangle mesh in f32, the form Embree takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// The vertices.
    pub vertices: Vec<[f32; 3]>,
    /// The triangles, as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Tessellate a parametric surface over an `n × m` grid of its (s, t) domain (§1.2:
    /// points are easy to generate on a parametric surface). `closed_s`/`closed_t` weld the
    /// last column/row to the first, so a closed surface (torus) has no seam.
    pub fn grid(p: &Parametric, n: usize, m: usize, closed_s: bool, closed_t: bool) -> Mesh {
        let [[s0, s1], [t0, t1]] = p.domain();
        let (ns, nt) = (if closed_s { n } else { n + 1 }, if closed_t { m } else { m + 1 });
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
        Mesh { vertices, triangles }
    }
}

impl Mesh {
    /// Marching tetrahedra on an n³ grid over the cube centre ± half: each cube is cut into six
    /// tetrahedra sharing the main diagonal, and F = 0 is linearly interpolated on their edges.
    /// Shared edges give shared vertices positions, so the mesh has no cracks (watertight up to
    /// f32 rounding). For implicit-only surfaces (§1.1): quadrics, xyz − 1, the heart, the blend.
    pub fn isosurface(f: &dyn Fn(&nalgebra::Vector3<f64>) -> f64, center: [f64; 3], half: f64, n: usize) -> Mesh {
        use nalgebra::Vector3;
        let c = Vector3::from(center);
        let h = 2.0 * half / n as f64;
        let at = |i: usize, j: usize, k: usize| c + Vector3::new(i as f64, j as f64, k as f64) * h - Vector3::repeat(half);
        let mut vals = vec![0.0; (n + 1) * (n + 1) * (n + 1)];
        let idx = |i: usize, j: usize, k: usize| (i * (n + 1) + j) * (n + 1) + k;
        for i in 0..=n {
            for j in 0..=n {
                for k in 0..=n {
                    vals[idx(i, j, k)] = f(&at(i, j, k));
                }
            }
        }
        const CORNER: [[usize; 3]; 8] = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]];
        const TETS: [[usize; 4]; 6] = [[0, 6, 1, 2], [0, 6, 2, 3], [0, 6, 3, 7], [0, 6, 7, 4], [0, 6, 4, 5], [0, 6, 5, 1]];
        let mut vertices = vec![];
        let mut triangles = vec![];
        let push = |p: Vector3<f64>, vertices: &mut Vec<[f32; 3]>| {
            vertices.push([p[0] as f32, p[1] as f32, p[2] as f32]);
            (vertices.len() - 1) as u32
        };
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let pos: Vec<Vector3<f64>> = CORNER.iter().map(|d| at(i + d[0], j + d[1], k + d[2])).collect();
                    let v: Vec<f64> = CORNER.iter().map(|d| vals[idx(i + d[0], j + d[1], k + d[2])]).collect();
                    for t in TETS {
                        let inside: Vec<usize> = t.iter().copied().filter(|&a| v[a] < 0.0).collect();
                        let outside: Vec<usize> = t.iter().copied().filter(|&a| v[a] >= 0.0).collect();
                        // Order the edge's ends canonically, so the cube on either side of a
                        // shared edge computes the bit-identical point (no cracks).
                        let cut = |a: usize, b: usize| {
                            let key = |p: &Vector3<f64>| (p[0], p[1], p[2]);
                            let (a, b) =
                                if key(&pos[a]).partial_cmp(&key(&pos[b])) == Some(std::cmp::Ordering::Greater) { (b, a) } else { (a, b) };
                            let s = v[a] / (v[a] - v[b]);
                            pos[a] + (pos[b] - pos[a]) * s
                        };
                        match inside.len() {
                            1 | 3 => {
                                let (one, three) = if inside.len() == 1 { (inside[0], &outside) } else { (outside[0], &inside) };
                                let a = push(cut(one, three[0]), &mut vertices);
                                let b = push(cut(one, three[1]), &mut vertices);
                                let cc = push(cut(one, three[2]), &mut vertices);
                                triangles.push([a, b, cc]);
                            }
                            2 => {
                                let (p, q) = (inside[0], inside[1]);
                                let (r, s) = (outside[0], outside[1]);
                                let a = push(cut(p, r), &mut vertices);
                                let b = push(cut(p, s), &mut vertices);
                                let cc = push(cut(q, s), &mut vertices);
                                let d = push(cut(q, r), &mut vertices);
                                triangles.push([a, b, cc]);
                                triangles.push([a, cc, d]);
                            }
                            _ => {}
                        }
                    }
                }
            }
        }
        Mesh { vertices, triangles }
    }

    /// The longest edge, in f64.
    pub fn max_edge(&self) -> f64 {
        let p = |i: u32| nalgebra::Vector3::from(self.vertices[i as usize].map(|x| x as f64));
        self.triangles
            .iter()
            .map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])].iter().map(|(a, b)| (p(*a) - p(*b)).norm()).fold(0.0, f64::max))
            .fold(0.0, f64::max)
    }
}

/// First hits and throughput of one mesh: single-ray API on one thread, the stream API on one
/// thread, and single rays on all threads (rayon).
pub struct Traced {
    /// Each ray's first hit t, if any.
    pub hits: Vec<Option<f32>>,
    /// ns per ray, single-ray API, one thread.
    pub ns_single: f64,
    /// ns per ray, stream API, one thread.
    pub ns_stream: f64,
    /// ns per ray, single-ray API, all threads.
    pub ns_all_threads: f64,
}

/// Build the Embree scene of `mesh` (f32 vertices in the 16-byte Vector4 stride, ROBUST flag
/// set before commit) and hand the committed scene to `f`.
pub fn with_scene<R>(mesh: &Mesh, f: impl FnOnce(&embree::CommittedScene) -> R) -> R {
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
    f(&committed)
}

/// First hit of one ray in a committed scene.
pub fn first_hit(scene: &embree::CommittedScene, ctx: &mut IntersectContext, o: [f32; 3], d: [f32; 3]) -> Option<f32> {
    let mut rh = RayHit::new(Ray::new(V3::new(o[0], o[1], o[2]), V3::new(d[0], d[1], d[2])));
    scene.intersect(ctx, &mut rh);
    rh.hit.hit().then_some(rh.ray.tfar)
}

/// Trace every ray against the mesh with Embree (ROBUST scene), timing the three ways.
pub fn trace(mesh: &Mesh, rays: &[([f32; 3], [f32; 3])]) -> Traced {
    with_scene(mesh, |committed| trace_in(committed, rays))
}

/// An Embree ray (origin, direction) with an empty hit record.
fn ray_hit((o, d): &([f32; 3], [f32; 3])) -> RayHit {
    RayHit::new(Ray::new(V3::new(o[0], o[1], o[2]), V3::new(d[0], d[1], d[2])))
}

/// The rays as one stream of Embree ray-hit records, for [`trace_stream`].
pub fn stream_of(rays: &[([f32; 3], [f32; 3])]) -> Vec<RayHit> {
    rays.iter().map(ray_hit).collect()
}

/// The stream traced at once (Embree's `rtcIntersect1M`, incoherent) on this thread; the
/// number of hits.
pub fn trace_stream(committed: &embree::CommittedScene, stream: &mut Vec<RayHit>) -> usize {
    let mut ctx = IntersectContext::incoherent();
    committed.intersect_stream_aos(&mut ctx, stream);
    stream.iter().filter(|h| h.hit.hit()).count()
}

fn trace_in(committed: &embree::CommittedScene, rays: &[([f32; 3], [f32; 3])]) -> Traced {
    use rayon::prelude::*;
    let t0 = std::time::Instant::now();
    let mut ctx = IntersectContext::coherent();
    let hits: Vec<Option<f32>> = rays
        .iter()
        .map(|r| {
            let mut rh = ray_hit(r);
            committed.intersect(&mut ctx, &mut rh);
            rh.hit.hit().then_some(rh.ray.tfar)
        })
        .collect();
    let ns_single = t0.elapsed().as_nanos() as f64 / rays.len().max(1) as f64;
    let mut stream = stream_of(rays);
    let t0 = std::time::Instant::now();
    std::hint::black_box(trace_stream(committed, &mut stream));
    let ns_stream = t0.elapsed().as_nanos() as f64 / rays.len().max(1) as f64;
    let t0 = std::time::Instant::now();
    let n_hit: usize = rays
        .par_chunks(4096)
        .map(|chunk| {
            let mut ctx = IntersectContext::coherent();
            chunk
                .iter()
                .filter(|r| {
                    let mut rh = ray_hit(r);
                    committed.intersect(&mut ctx, &mut rh);
                    rh.hit.hit()
                })
                .count()
        })
        .sum();
    let ns_all_threads = t0.elapsed().as_nanos() as f64 / rays.len().max(1) as f64;
    std::hint::black_box(n_hit);
    Traced { hits, ns_single, ns_stream, ns_all_threads }
}

/// First-hit distance of each ray (origin, unit direction) against the mesh, from Embree
/// with a ROBUST scene; `None` for a miss.
pub fn first_hits(mesh: &Mesh, rays: &[([f32; 3], [f32; 3])]) -> Vec<Option<f32>> {
    trace(mesh, rays).hits
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embree_hits_the_tessellated_torus_within_the_chordal_bound() {
        // Torus R = 1, r = 0.25; a ray down the z axis at x = 1 hits the tube top at z = r.
        let p = Parametric::Torus { major: 1.0, minor: 0.25 };
        let mesh = Mesh::grid(&p, 128, 64, true, true);
        let hits = first_hits(&mesh, &[([1.0, 0.0, 3.0], [0.0, 0.0, -1.0]), ([0.0, 0.0, 3.0], [0.0, 0.0, -1.0])]);
        let t = hits[0].expect("hits the tube");
        // Sagitta of a chord of angle 2π/64 on radius r: r(1 − cos(π/64)).
        let sag = 0.25 * (1.0 - (std::f64::consts::PI / 64.0).cos());
        assert!(((t as f64) - 2.75).abs() <= sag + 1e-6, "t = {t}");
        assert_eq!(hits[1], None, "the ray through the hole misses");
    }

    #[test]
    fn isosurface_of_a_sphere_is_hit_within_the_cell_size() {
        let f = |p: &nalgebra::Vector3<f64>| p.norm_squared() - 1.0;
        let mesh = Mesh::isosurface(&f, [0.0; 3], 1.25, 40);
        assert!(mesh.triangles.len() > 1000);
        let tr = trace(&mesh, &[([0.0, 0.0, -3.0], [0.0, 0.0, 1.0]), ([0.3, 0.2, 3.0], [0.0, 0.0, -1.0])]);
        let h = 2.5 / 40.0;
        let t0 = tr.hits[0].expect("hit") as f64;
        assert!((t0 - 2.0).abs() < h, "{t0}");
        let z = (1.0f64 - 0.13).sqrt();
        assert!((tr.hits[1].expect("hit") as f64 - (3.0 - z)).abs() < h);
        assert!(tr.ns_single > 0.0 && tr.ns_all_threads > 0.0);
    }
}
