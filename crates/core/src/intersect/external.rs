//! Intersectors from outside surfbench (§3): a renderer's own ray–surface routine, as a
//! plugin library (`plugin:NAME`, the C ABI of `plugins/surfbench_plugin.h`) or a Rust type
//! registered before `run`. They see the surface as one of the four shapes of the ABI and
//! return t values only; surfbench adds the point L(t) and the normal ∇F (2.1) itself.

use crate::geom::implicit::Implicit;
use crate::intersect::Ray;

/// A surface as the ABI passes it (`kind`, `params`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// kind 1: |P − c|² = R².
    Sphere {
        /// The centre.
        center: [f64; 3],
        /// The radius.
        r: f64,
    },
    /// kind 2: the torus about z at the origin, (|P|² + R² − r²)² = 4R²(x² + y²).
    Torus {
        /// R, the distance from the axis to the tube's centre circle.
        major: f64,
        /// r, the tube's radius.
        minor: f64,
    },
    /// kind 3: (x/a)² + (y/b)² + (z/c)² = 1.
    Ellipsoid {
        /// The semi-axis along x.
        a: f64,
        /// The semi-axis along y.
        b: f64,
        /// The semi-axis along z.
        c: f64,
    },
    /// kind 4: Ax² + By² + Cz² + Dxy + Eyz + Fxz + Gx + Hy + Iz + J = 0.
    Quadric {
        /// The ten coefficients A, B, …, J, in that order.
        k: [f64; 10],
    },
}

impl Shape {
    /// The ABI's kind number.
    pub fn kind(&self) -> i32 {
        match self {
            Shape::Sphere { .. } => 1,
            Shape::Torus { .. } => 2,
            Shape::Ellipsoid { .. } => 3,
            Shape::Quadric { .. } => 4,
        }
    }

    /// The ABI's `params`: the first `n` of ten (on the stack: asked on every ray).
    pub fn params(&self) -> ([f64; 10], usize) {
        let mut p = [0.0; 10];
        let n = match *self {
            Shape::Sphere { center: c, r } => {
                p[..4].copy_from_slice(&[c[0], c[1], c[2], r]);
                4
            }
            Shape::Torus { major, minor } => {
                p[..2].copy_from_slice(&[major, minor]);
                2
            }
            Shape::Ellipsoid { a, b, c } => {
                p[..3].copy_from_slice(&[a, b, c]);
                3
            }
            Shape::Quadric { k } => {
                p = k;
                10
            }
        };
        (p, n)
    }

    /// Every shape the ABI can describe for this surface, most specific first: an
    /// axis-aligned ellipsoid is also a quadric, so a plugin that knows only quadrics still
    /// sees it.
    pub fn all_of(s: &Implicit) -> Shapes {
        match s {
            Implicit::Sphere { center, r } => {
                let (c, r2) = (center, r * r);
                Shapes::of(&[
                    Shape::Sphere { center: *center, r: *r },
                    Shape::Quadric {
                        k: [
                            1.0,
                            1.0,
                            1.0,
                            0.0,
                            0.0,
                            0.0,
                            -2.0 * c[0],
                            -2.0 * c[1],
                            -2.0 * c[2],
                            c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - r2,
                        ],
                    },
                ])
            }
            Implicit::Torus { major, minor } => Shapes::of(&[Shape::Torus { major: *major, minor: *minor }]),
            Implicit::Quadric { q } => Shapes::of(&[Shape::Quadric {
                k: [
                    q[(0, 0)],
                    q[(1, 1)],
                    q[(2, 2)],
                    2.0 * q[(0, 1)],
                    2.0 * q[(1, 2)],
                    2.0 * q[(0, 2)],
                    2.0 * q[(0, 3)],
                    2.0 * q[(1, 3)],
                    2.0 * q[(2, 3)],
                    q[(3, 3)],
                ],
            }]),
            Implicit::Deformed { base, map } => {
                // The ellipsoid kind: the unit sphere at the origin under diag(a, b, c).
                let m = &map.m;
                let diagonal = (0..4).all(|i| (0..4).all(|j| i == j || m[(i, j)] == 0.0)) && m[(3, 3)] == 1.0;
                match base.as_ref() {
                    Implicit::Sphere { center, r } if diagonal && *center == [0.0; 3] && *r == 1.0 => {
                        let (a, b, c) = (m[(0, 0)].abs(), m[(1, 1)].abs(), m[(2, 2)].abs());
                        Shapes::of(&[
                            Shape::Ellipsoid { a, b, c },
                            Shape::Quadric { k: [1.0 / (a * a), 1.0 / (b * b), 1.0 / (c * c), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0] },
                        ])
                    }
                    // Any other deformed surface: the ABI has no kind for it.
                    _ => Shapes::of(&[]),
                }
            }
            // Kinds the ABI cannot describe (plugins/surfbench_plugin.h): listed, so a new
            // variant of `Implicit` does not compile until it is placed here.
            Implicit::Plane { .. }
            | Implicit::Cylinder { .. }
            | Implicit::Cone { .. }
            | Implicit::CubicXyz
            | Implicit::Heart
            | Implicit::Blend { .. } => Shapes::of(&[]),
        }
    }
}

/// The shapes of a surface: at most two (a sphere is also a quadric), kept on the stack,
/// since a plugin's intersection asks for them on every ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shapes {
    items: [Option<Shape>; 2],
}

impl Shapes {
    /// The shapes of `list` (at most two).
    pub fn of(list: &[Shape]) -> Shapes {
        assert!(list.len() <= 2, "a surface has at most two ABI shapes");
        Shapes { items: [list.first().copied(), list.get(1).copied()] }
    }

    /// The shapes, most specific first.
    pub fn iter(&self) -> impl Iterator<Item = &Shape> {
        self.items.iter().flatten()
    }

    /// No shape: the ABI cannot describe the surface.
    pub fn is_empty(&self) -> bool {
        self.items[0].is_none()
    }
}

impl IntoIterator for Shapes {
    type Item = Shape;
    type IntoIter = std::iter::Flatten<std::array::IntoIter<Option<Shape>, 2>>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.into_iter().flatten()
    }
}

/// Why an external intersector did not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExternalError {
    /// It returned −1 for this kind (the method then does not apply to the surface).
    #[error("kind {0} is not supported")]
    Unsupported(i32),
    #[error("{0}")]
    /// Any other failure, with its message.
    Failed(String),
}

/// A ray–surface intersector of your own. `intersect` returns every t in
/// [ray.t_min, ray.t_max] where the ray meets the shape, ascending.
pub trait Intersector: Sync {
    /// The method name, as cases list it (plugins: `plugin:NAME`).
    fn name(&self) -> &'static str;
    /// The ray parameters t of the hits in [t_min, t_max], ascending.
    fn intersect(&self, shape: &Shape, ray: &Ray) -> Result<Vec<f64>, ExternalError>;
    /// The ABI kinds it answers, when known without calling it (a plugin's, from its probe).
    fn kinds(&self) -> Option<Vec<i32>> {
        None
    }
}

static EXTRA: std::sync::RwLock<Vec<&'static dyn Intersector>> = std::sync::RwLock::new(Vec::new());

/// Register an intersector before `run`. Without a `plugin:` prefix it joins the ray
/// methods of every surface it can describe; a plugin joins the cases that declare it.
pub fn register(x: &'static dyn Intersector) -> Result<(), String> {
    let name = x.name();
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-_:".contains(c)) {
        return Err(format!("intersector name `{name}`: accepted are letters, digits, `-`, `_` and `:`"));
    }
    // Parse first: it reads EXTRA, which the write lock below holds.
    let taken = crate::intersect::Method::parse(name).is_some();
    let mut v = EXTRA.write().unwrap_or_else(|e| e.into_inner());
    if taken || v.iter().any(|y| y.name() == name) {
        return Err(format!("an intersection method named `{name}` already exists"));
    }
    v.push(x);
    Ok(())
}

/// The registered intersectors.
pub fn extras() -> Vec<&'static dyn Intersector> {
    EXTRA.read().unwrap_or_else(|e| e.into_inner()).clone()
}

/// A registered intersector by name.
pub fn by_name(name: &str) -> Option<&'static dyn Intersector> {
    extras().into_iter().find(|x| x.name() == name)
}

/// Intersect by an external intersector: the first shape of the surface it supports.
/// `None`: it supports none of them (not applicable).
pub fn hits(x: &dyn Intersector, s: &Implicit, ray: &Ray) -> Option<Result<Vec<f64>, ExternalError>> {
    for shape in Shape::all_of(s) {
        match x.intersect(&shape, ray) {
            Err(ExternalError::Unsupported(_)) => continue,
            r => return Some(r),
        }
    }
    None
}

/// Could `x` answer for this surface, judged without calling it: one of the surface's
/// shapes is of a kind it answers (unknown kinds: any surface with a shape).
pub fn covers(x: &dyn Intersector, s: &Implicit) -> bool {
    let shapes = Shape::all_of(s);
    match x.kinds() {
        Some(k) => shapes.iter().any(|sh| k.contains(&sh.kind())),
        None => !shapes.is_empty(),
    }
}
