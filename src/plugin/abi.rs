//! The C ABI of `plugins/surfbench_plugin.h`, version 1: loading a library, probing what it
//! exports, and calling it as a [`Solver`] and an [`Intersector`].

use crate::intersect::external::{ExternalError, Intersector, Shape};
use crate::intersect::Ray;
use crate::solver::{Degrees, Roots, SolveError, Solver};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The ABI version surfbench speaks.
pub const ABI_VERSION: i32 = 1;

type AbiFn = unsafe extern "C" fn() -> i32;
type SolveFn = unsafe extern "C" fn(*const f64, i32, *mut f64, *mut f64) -> i32;
type IntersectFn = unsafe extern "C" fn(i32, *const f64, *const f64, *const f64, f64, f64, *mut f64, i32) -> i32;

/// What a library exports, found by the probe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Exports {
    pub abi: i32,
    pub solve: bool,
    pub intersect: bool,
    /// Degrees 1–10 its `surfbench_solve` accepts (it returned ≥ 0 on a test polynomial).
    pub degrees: Vec<usize>,
    /// Kinds 1–4 its `surfbench_intersect` accepts.
    pub kinds: Vec<i32>,
}

/// A loaded library and its entry points.
pub struct Loaded {
    _lib: libloading::Library,
    solve: Option<SolveFn>,
    intersect: Option<IntersectFn>,
    abi: AbiFn,
}

impl Loaded {
    /// Load a library and look its symbols up. `surfbench_abi_version` is required.
    pub fn open(path: &Path) -> Result<Loaded, String> {
        // SAFETY: loading runs the library's initialisers: that is what a plugin is. In the
        // CLI it happens only in a worker process (see `plugin::set_worker`).
        let lib = unsafe { libloading::Library::new(path) }.map_err(|e| format!("cannot load: {e}"))?;
        // SAFETY: the symbol types are those of the header, ABI version 1.
        unsafe {
            let abi = *lib
                .get::<AbiFn>(b"surfbench_abi_version\0")
                .map_err(|_| "the symbol `surfbench_abi_version` is missing; every plugin exports it".to_string())?;
            let solve = lib.get::<SolveFn>(b"surfbench_solve\0").ok().map(|s| *s);
            let intersect = lib.get::<IntersectFn>(b"surfbench_intersect\0").ok().map(|s| *s);
            Ok(Loaded { _lib: lib, solve, intersect, abi })
        }
    }

    /// `surfbench_solve` on coefficients highest power first; (re, im) of every root.
    pub fn solve(&self, high_first: &[f64]) -> Option<Result<Vec<(f64, f64)>, i32>> {
        let f = self.solve?;
        let n = high_first.len() - 1;
        let (mut re, mut im) = (vec![f64::NAN; n.max(1)], vec![f64::NAN; n.max(1)]);
        // SAFETY: c has n + 1 entries, re and im n each, as the header says.
        let k = super::fpenv::guarded(|| unsafe { f(high_first.as_ptr(), n as i32, re.as_mut_ptr(), im.as_mut_ptr()) });
        if k < 0 || k as usize > n {
            return Some(Err(k));
        }
        Some(Ok((0..k as usize).map(|i| (re[i], im[i])).collect()))
    }

    /// `surfbench_intersect`; Err(count) when it returned −1 or more than `max` hits.
    pub fn intersect(&self, kind: i32, params: &[f64], o: [f64; 3], d: [f64; 3], t_min: f64, t_max: f64, max: usize) -> Option<Result<Vec<f64>, i32>> {
        let f = self.intersect?;
        let mut t = vec![f64::NAN; max];
        // SAFETY: params holds the kind's parameters, t has max_hits entries.
        let k = super::fpenv::guarded(|| unsafe { f(kind, params.as_ptr(), o.as_ptr(), d.as_ptr(), t_min, t_max, t.as_mut_ptr(), max as i32) });
        if k < 0 || k as usize > max {
            return Some(Err(k));
        }
        t.truncate(k as usize);
        Some(Ok(t))
    }
}

/// Probe in this process: load, read the ABI version, and try each degree and kind once.
pub fn probe_here(path: &Path) -> Result<Exports, String> {
    let l = Loaded::open(path)?;
    // SAFETY: the ABI function takes nothing and returns an int.
    let abi = unsafe { (l.abi)() };
    let mut ex = Exports {
        abi,
        solve: l.solve.is_some(),
        intersect: l.intersect.is_some(),
        degrees: vec![],
        kinds: vec![],
    };
    if abi != super::ABI_VERSION {
        return Ok(ex);
    }
    for n in 1..=10usize {
        // Π (x − k/2), k = 1..n: distinct real roots.
        let mut c = vec![1.0];
        for k in 1..=n {
            let r = k as f64 / 2.0;
            let mut next = vec![0.0; c.len() + 1];
            for (i, a) in c.iter().enumerate() {
                next[i] += a;
                next[i + 1] -= a * r;
            }
            c = next;
        }
        if let Some(Ok(_)) = l.solve(&c) {
            ex.degrees.push(n);
        }
    }
    let shapes = [
        Shape::Sphere { center: [0.0; 3], r: 1.0 },
        Shape::Torus { major: 1.0, minor: 0.25 },
        Shape::Ellipsoid { a: 1.0, b: 1.0, c: 1.0 },
        Shape::Quadric {
            k: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0],
        },
    ];
    for s in shapes {
        if let Some(Ok(_)) = l.intersect(s.kind(), &s.params(), [0.0, 0.0, 5.0], [0.0, 0.0, -1.0], 0.0, f64::INFINITY, 16) {
            ex.kinds.push(s.kind());
        }
    }
    Ok(ex)
}

fn load<'a>(cell: &'a OnceLock<Result<Loaded, String>>, lib: &Path) -> Result<&'a Loaded, String> {
    cell.get_or_init(|| Loaded::open(lib)).as_ref().map_err(|e| format!("{}: {e}", lib.display()))
}

/// A plugin's `surfbench_solve` as a solver.
pub struct PluginSolver {
    pub name: &'static str,
    pub lib: PathBuf,
    pub degrees: Vec<usize>,
    pub loaded: &'static OnceLock<Result<Loaded, String>>,
}

impl Solver for PluginSolver {
    fn name(&self) -> &'static str {
        self.name
    }
    fn degrees(&self) -> Degrees {
        Degrees::Range(self.degrees.first().copied().unwrap_or(0), self.degrees.last().copied().unwrap_or(0))
    }
    fn supports(&self, n: usize) -> bool {
        self.degrees.contains(&n)
    }
    fn supported(&self) -> String {
        let d: Vec<String> = self.degrees.iter().map(usize::to_string).collect();
        format!("degrees {} (found by the probe)", d.join(", "))
    }
    fn solve_exact_degree(&self, c: &[f64]) -> Roots {
        self.try_solve_exact_degree(c).unwrap_or_default()
    }
    fn try_solve_exact_degree(&self, c: &[f64]) -> Result<Roots, SolveError> {
        let fail = |why: String| SolveError::NoConvergence { solver: self.name.into(), why };
        let l = load(self.loaded, &self.lib).map_err(fail)?;
        let high: Vec<f64> = c.iter().rev().copied().collect();
        match l.solve(&high) {
            None => Err(fail("it exports no surfbench_solve".into())),
            Some(Err(-1)) => Err(fail("it returned -1 (input not supported)".into())),
            Some(Err(k)) => {
                let why = format!("returned {k} roots for degree {} (accepted: -1 or 0 to the degree)", c.len() - 1);
                super::violation(why.clone());
                Err(fail(why))
            }
            Some(Ok(z)) => Ok(Roots::from_complex(&z)),
        }
    }
}

/// A plugin's `surfbench_intersect` as an intersector.
pub struct PluginIntersector {
    pub name: &'static str,
    pub lib: PathBuf,
    pub kinds: Vec<i32>,
    pub loaded: &'static OnceLock<Result<Loaded, String>>,
}

/// Most hits a ray may report (a quartic has 4; the rest is room to see a bad plugin).
const MAX_HITS: usize = 16;

impl Intersector for PluginIntersector {
    fn name(&self) -> &'static str {
        self.name
    }
    fn intersect(&self, shape: &Shape, ray: &Ray) -> Result<Vec<f64>, ExternalError> {
        if !self.kinds.contains(&shape.kind()) {
            return Err(ExternalError::Unsupported(shape.kind()));
        }
        let l = load(self.loaded, &self.lib).map_err(ExternalError::Failed)?;
        let (o, d) = (ray.origin.into(), ray.dir.into());
        match l.intersect(shape.kind(), &shape.params(), o, d, ray.t_min, ray.t_max, MAX_HITS) {
            None => Err(ExternalError::Failed("it exports no surfbench_intersect".into())),
            // The probe saw this kind answered: −1 now is a broken promise, not "unsupported".
            Some(Err(-1)) => {
                let why = format!("returned -1 for kind {}, which it answered when probed", shape.kind());
                super::violation(why.clone());
                Err(ExternalError::Failed(why))
            }
            Some(Err(k)) => {
                let why = format!("returned {k} hits (accepted: -1 or 0 to max_hits = {MAX_HITS})");
                super::violation(why.clone());
                Err(ExternalError::Failed(why))
            }
            // As returned: order, range and NaNs are judged by the checks (contract rows).
            Some(Ok(t)) => Ok(t),
        }
    }
}
