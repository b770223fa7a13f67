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
    /// The ABI version `surfbench_abi_version` returned.
    pub abi: i32,
    /// It exports `surfbench_solve`.
    pub solve: bool,
    /// It exports `surfbench_intersect`.
    pub intersect: bool,
    /// Degrees 1–10 its `surfbench_solve` accepts (it returned ≥ 0 on a test polynomial).
    pub degrees: Vec<usize>,
    /// Kinds 1–4 its `surfbench_intersect` accepts.
    pub kinds: Vec<i32>,
    /// The degrees and kinds on which the probe crashed or hung (each also in `degrees` or
    /// `kinds`: the plugin runs where a case asks, and those items fail naming the signal).
    #[serde(default)]
    pub crashed: Vec<String>,
}

/// A loaded library and its entry points.
pub struct Loaded {
    /// The library (None for surfbench's own [`empty_solver`], linked in).
    _lib: Option<libloading::Library>,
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
            Ok(Loaded { _lib: Some(lib), solve, intersect, abi })
        }
    }

    /// `surfbench_solve` on coefficients highest power first, writing (re, im) of every root
    /// into `re` and `im` (each at least the degree long); the number of roots.
    pub fn solve(&self, high_first: &[f64], re: &mut [f64], im: &mut [f64]) -> Option<Result<usize, i32>> {
        let f = self.solve?;
        let n = high_first.len() - 1;
        assert!(re.len() >= n.max(1) && im.len() >= n.max(1), "root buffers shorter than the degree");
        re.fill(f64::NAN);
        im.fill(f64::NAN);
        // SAFETY: c has n + 1 entries, re and im at least n each, as the header says.
        let k = super::fpenv::guarded(|| unsafe { f(high_first.as_ptr(), n as i32, re.as_mut_ptr(), im.as_mut_ptr()) });
        if k < 0 || k as usize > n {
            return Some(Err(k));
        }
        Some(Ok(k as usize))
    }

    /// `surfbench_intersect`; Err(count) when it returned −1 or more than `max` hits.
    /// The arguments are the C function's (plugins/surfbench_plugin.h).
    #[allow(clippy::too_many_arguments)]
    pub fn intersect(
        &self,
        kind: i32,
        params: &[f64],
        o: [f64; 3],
        d: [f64; 3],
        t_min: f64,
        t_max: f64,
        max: usize,
    ) -> Option<Result<Vec<f64>, i32>> {
        let f = self.intersect?;
        // On the stack up to MAX_HITS (no allocation per ray; a Vec only for the hits found).
        let mut stack = [f64::NAN; MAX_HITS];
        let mut heap = vec![];
        let t: &mut [f64] = if max <= MAX_HITS {
            &mut stack[..max]
        } else {
            heap.resize(max, f64::NAN);
            &mut heap
        };
        // SAFETY: params holds the kind's parameters, t has max_hits entries.
        let k =
            super::fpenv::guarded(|| unsafe { f(kind, params.as_ptr(), o.as_ptr(), d.as_ptr(), t_min, t_max, t.as_mut_ptr(), max as i32) });
        if k < 0 || k as usize > max {
            return Some(Err(k));
        }
        Some(Ok(t[..k as usize].to_vec()))
    }
}

/// The degrees the probe tries.
pub const PROBE_DEGREES: std::ops::RangeInclusive<usize> = 1..=10;

/// The kinds the probe tries.
pub const PROBE_KINDS: [i32; 4] = [1, 2, 3, 4];

/// Π (x − k/2), k = 1..n, highest power first: distinct real roots 1/2, 1, …, n/2.
fn probe_poly(n: usize) -> Vec<f64> {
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
    c
}

/// The shape of a kind the probe tries, met by the probe ray (0, 0, 5) + t (0, 0, −1).
fn probe_shape(kind: i32) -> Option<Shape> {
    Some(match kind {
        1 => Shape::Sphere { center: [0.0; 3], r: 1.0 },
        2 => Shape::Torus { major: 1.0, minor: 0.25 },
        3 => Shape::Ellipsoid { a: 1.0, b: 1.0, c: 1.0 },
        4 => Shape::Quadric { k: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0] },
        _ => return None,
    })
}

/// One probe call as the plugin answered it: the count it returned and the values it wrote
/// (as bits, so that a NaN crosses the JSON of a probe child).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProbeCall {
    /// The count the call returned.
    pub count: i32,
    /// The values it wrote, as bits.
    pub values: Vec<(u64, u64)>,
}

/// Call `surfbench_solve` on the probe polynomial of degree n.
pub fn probe_solve(l: &Loaded, n: usize) -> Option<ProbeCall> {
    let f = l.solve?;
    let c = probe_poly(n);
    let (mut re, mut im) = (vec![f64::NAN; n], vec![f64::NAN; n]);
    // SAFETY: c has n + 1 entries, re and im n each, as the header says.
    let count = super::fpenv::guarded(|| unsafe { f(c.as_ptr(), n as i32, re.as_mut_ptr(), im.as_mut_ptr()) });
    let k = (count.max(0) as usize).min(n);
    Some(ProbeCall { count, values: (0..k).map(|i| (re[i].to_bits(), im[i].to_bits())).collect() })
}

/// Hits the probe allows (the run's own limit).
const PROBE_MAX_HITS: usize = MAX_HITS;

/// Call `surfbench_intersect` on the probe shape of `kind` and the probe ray.
pub fn probe_intersect(l: &Loaded, kind: i32) -> Option<ProbeCall> {
    let f = l.intersect?;
    let s = probe_shape(kind)?;
    let mut t = vec![f64::NAN; PROBE_MAX_HITS];
    let (o, d) = ([0.0, 0.0, 5.0], [0.0, 0.0, -1.0]);
    // SAFETY: params holds the kind's parameters, t has max_hits entries.
    let count = super::fpenv::guarded(|| unsafe {
        f(kind, s.params().0.as_ptr(), o.as_ptr(), d.as_ptr(), 0.0, f64::INFINITY, t.as_mut_ptr(), PROBE_MAX_HITS as i32)
    });
    let k = (count.max(0) as usize).min(PROBE_MAX_HITS);
    Some(ProbeCall { count, values: t[..k].iter().map(|x| (x.to_bits(), 0)).collect() })
}

/// What a probe call says of a degree: Ok(true) answered, Ok(false) not supported (−1),
/// Err naming what broke the header's contract.
pub fn judge_solve(n: usize, c: &ProbeCall) -> Result<bool, String> {
    match c.count {
        -1 => Ok(false),
        k if k < -1 || k as usize > n => Err(format!("returned {k} for degree {n} (accepted: -1, or 0 to {n} roots)")),
        _ => match c.values.iter().map(|(r, i)| (f64::from_bits(*r), f64::from_bits(*i))).find(|(r, i)| !r.is_finite() || !i.is_finite()) {
            Some((r, i)) => Err(format!("wrote the root {r}{i:+}i for degree {n} (accepted: finite values)")),
            None => Ok(true),
        },
    }
}

/// What a probe call says of a kind (the ray's range is [0, ∞)).
pub fn judge_intersect(kind: i32, c: &ProbeCall) -> Result<bool, String> {
    let t: Vec<f64> = c.values.iter().map(|(b, _)| f64::from_bits(*b)).collect();
    match c.count {
        -1 => Ok(false),
        k if k < -1 || k as usize > PROBE_MAX_HITS => {
            Err(format!("returned {k} hits for kind {kind} (accepted: -1, or 0 to max_hits = {PROBE_MAX_HITS})"))
        }
        _ if t.iter().any(|x| !(*x >= 0.0 && x.is_finite())) => Err(format!(
            "returned the hits {t:?} for kind {kind} on a ray with t_min = 0, t_max = inf (accepted: finite t in [t_min, t_max])"
        )),
        _ if t.windows(2).any(|w| w[0] > w[1]) => Err(format!("returned the hits {t:?} for kind {kind}, not ascending")),
        _ => Ok(true),
    }
}

/// Probe in this process: load, read the ABI version, and try each degree and kind once.
/// A broken answer refuses the library.
pub fn probe_here(path: &Path) -> Result<Exports, String> {
    let l = Loaded::open(path)?;
    let mut ex = exports_of(&l);
    if ex.abi != super::ABI_VERSION {
        return Ok(ex);
    }
    for n in PROBE_DEGREES {
        if let Some(c) = probe_solve(&l, n) {
            if judge_solve(n, &c).map_err(|e| format!("surfbench_solve {e}"))? {
                ex.degrees.push(n);
            }
        }
    }
    for k in PROBE_KINDS {
        if let Some(c) = probe_intersect(&l, k) {
            if judge_intersect(k, &c).map_err(|e| format!("surfbench_intersect {e}"))? {
                ex.kinds.push(k);
            }
        }
    }
    Ok(ex)
}

/// Load a library and read its ABI version and entry points; nothing else is called.
pub fn probe_load(path: &Path) -> Result<Exports, String> {
    Ok(exports_of(&Loaded::open(path)?))
}

/// A loaded library's ABI version and entry points (its degrees and kinds not yet probed).
fn exports_of(l: &Loaded) -> Exports {
    // SAFETY: the ABI function takes nothing and returns an int.
    let abi = super::fpenv::guarded(|| unsafe { (l.abi)() });
    Exports { abi, solve: l.solve.is_some(), intersect: l.intersect.is_some(), degrees: vec![], kinds: vec![], crashed: vec![] }
}

fn load<'a>(cell: &'a OnceLock<Result<Loaded, String>>, lib: &Path) -> Result<&'a Loaded, String> {
    cell.get_or_init(|| Loaded::open(lib)).as_ref().map_err(|e| format!("{}: {e}", lib.display()))
}

/// A plugin's `surfbench_solve` as a solver.
pub struct PluginSolver {
    /// The method's name.
    pub name: &'static str,
    /// The library.
    pub lib: PathBuf,
    /// The degrees it accepts.
    pub degrees: Vec<usize>,
    /// The library once loaded, or why it could not be.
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
    /// The ABI: "writes every root, real (im = 0) and complex (both of a pair)".
    fn all_roots(&self) -> bool {
        true
    }
    fn supported(&self) -> String {
        let d: Vec<String> = self.degrees.iter().map(usize::to_string).collect();
        format!("degrees {} (found by the probe)", d.join(", "))
    }
    fn solve_exact_degree(&self, c: &[f64]) -> Roots {
        self.try_solve_exact_degree(c).unwrap_or_default()
    }
    fn try_solve_exact_degree(&self, c: &[f64]) -> Result<Roots, SolveError> {
        let l = load(self.loaded, &self.lib).map_err(|why| self.fail(why))?;
        // On the stack up to degree STACK_DEGREE (no allocation per call; the probe's
        // degrees are 1 to 10), else on the heap.
        let n = c.len() - 1;
        if n <= 4 {
            // Quartics and below (the rays' polynomials): small buffers, quick to set up
            // (clearing the larger ones cost about 0.5 ns a call).
            self.call(l, c, &mut [0.0; 5], &mut [0.0; 4], &mut [0.0; 4])
        } else if n <= STACK_DEGREE {
            self.call(l, c, &mut [0.0; STACK_DEGREE + 1], &mut [0.0; STACK_DEGREE], &mut [0.0; STACK_DEGREE])
        } else {
            self.call(l, c, &mut vec![0.0; n + 1], &mut vec![0.0; n], &mut vec![0.0; n])
        }
    }
}

impl PluginSolver {
    /// One call with the coefficients, highest first, and the roots in the given buffers (at
    /// least the degree long, the coefficients one more).
    #[inline(always)]
    fn call(&self, l: &Loaded, c: &[f64], high: &mut [f64], re: &mut [f64], im: &mut [f64]) -> Result<Roots, SolveError> {
        let n = c.len() - 1;
        for (h, x) in high.iter_mut().zip(c.iter().rev()) {
            *h = *x;
        }
        let got = l.solve(&high[..=n], &mut re[..n.max(1)], &mut im[..n.max(1)]);
        self.answer(got, n, re, im)
    }

    fn fail(&self, why: String) -> SolveError {
        SolveError::NoConvergence { solver: self.name.into(), why }
    }

    /// The roots of a call's answer, or what broke the contract.
    #[inline]
    fn answer(&self, got: Option<Result<usize, i32>>, n: usize, re: &[f64], im: &[f64]) -> Result<Roots, SolveError> {
        match got {
            Some(Ok(0)) => Ok(Roots::default()),
            Some(Ok(k)) => Ok(Roots::from_parts(&re[..k], &im[..k])),
            None => Err(self.fail("it exports no surfbench_solve".into())),
            Some(Err(-1)) => Err(self.fail("it returned -1 (input not supported)".into())),
            Some(Err(k)) => {
                let why = format!("returned {k} roots for degree {n} (accepted: -1 or 0 to the degree)");
                super::violation(why.clone());
                Err(self.fail(why))
            }
        }
    }
}

/// `plugins/examples/empty.c`'s `surfbench_solve`, linked in: degree 1 to the limit, no root.
unsafe extern "C" fn empty_solve(_c: *const f64, n: i32, _re: *mut f64, _im: *mut f64) -> i32 {
    if n >= 1 && n as usize <= crate::solver::MAX_DEGREE {
        0
    } else {
        -1
    }
}

unsafe extern "C" fn empty_abi() -> i32 {
    super::ABI_VERSION
}

/// `plugins/examples/empty.c`'s `surfbench_intersect`, linked in: no hit on a sphere (kind 1).
unsafe extern "C" fn empty_intersect(
    kind: i32,
    _p: *const f64,
    _o: *const f64,
    _d: *const f64,
    _lo: f64,
    _hi: f64,
    _t: *mut f64,
    _max: i32,
) -> i32 {
    if kind == 1 {
        0
    } else {
        -1
    }
}

/// The linked-in empty plugin's entry points (no library).
fn empty_loaded() -> &'static OnceLock<Result<Loaded, String>> {
    static LOADED: OnceLock<Result<Loaded, String>> = OnceLock::new();
    let _ = LOADED.set(Ok(Loaded { _lib: None, solve: Some(empty_solve), intersect: Some(empty_intersect), abi: empty_abi }));
    &LOADED
}

/// An empty intersector called directly, as a built-in is: no hit, at once.
struct DirectEmptyIntersector;

impl Intersector for DirectEmptyIntersector {
    fn name(&self) -> &'static str {
        "direct:empty"
    }
    fn intersect(&self, _shape: &Shape, _ray: &Ray) -> Result<Vec<f64>, ExternalError> {
        Ok(vec![])
    }
}

/// The two empty intersectors that measure the ABI path's own cost per ray (benches/abi.rs):
/// `plugins/examples/empty.c`'s code linked in behind the plugin path (the shape's parameters,
/// the hit buffer, the floating-point guard, the call through a pointer), and the same answer
/// from a direct call.
pub fn empty_intersectors() -> [&'static dyn Intersector; 2] {
    static ABI: OnceLock<PluginIntersector> = OnceLock::new();
    let abi = ABI.get_or_init(|| PluginIntersector { name: "abi:empty", lib: PathBuf::new(), kinds: vec![1], loaded: empty_loaded() });
    [abi, &DirectEmptyIntersector]
}

/// An empty solver called directly, as a built-in is: no root, at once.
struct DirectEmpty;

impl Solver for DirectEmpty {
    fn name(&self) -> &'static str {
        "direct:empty"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Range(1, crate::solver::MAX_DEGREE)
    }
    fn solve_exact_degree(&self, _c: &[f64]) -> Roots {
        Roots::default()
    }
}

/// The two empty solvers that measure the ABI path's own cost: [`empty_solver`], and the
/// same no-root answer from a built-in called directly. Timed in the same loop as a family's
/// plugins, the first's time less the second's is the plugin path's share of every plugin's
/// time (`solvers.csv`'s `abi_ns`); `Solver::solve`'s checks, which every solver pays, cancel.
pub fn empty_solvers() -> [&'static dyn Solver; 2] {
    [empty_solver(), &DirectEmpty]
}

/// surfbench's own empty solver (the code of `plugins/examples/empty.c`, which answers no
/// root at once) behind the same ABI path as a plugin's: the buffers, the copy into the
/// header's order, the floating-point guard and the call through a pointer.
pub fn empty_solver() -> &'static dyn Solver {
    static SOLVER: OnceLock<PluginSolver> = OnceLock::new();
    SOLVER.get_or_init(|| PluginSolver {
        name: "abi:empty",
        lib: PathBuf::new(),
        degrees: (1..=crate::solver::MAX_DEGREE).collect(),
        loaded: empty_loaded(),
    })
}

/// A plugin's `surfbench_intersect` as an intersector.
pub struct PluginIntersector {
    /// The method's name.
    pub name: &'static str,
    /// The library.
    pub lib: PathBuf,
    /// The shape kinds it accepts (the ABI's codes).
    pub kinds: Vec<i32>,
    /// The library once loaded, or why it could not be.
    pub loaded: &'static OnceLock<Result<Loaded, String>>,
}

/// Degrees whose coefficients and roots a plugin call keeps on the stack.
const STACK_DEGREE: usize = 16;

/// Most hits a ray may report (a quartic has 4; the rest is room to see a bad plugin).
const MAX_HITS: usize = 16;

impl Intersector for PluginIntersector {
    fn name(&self) -> &'static str {
        self.name
    }
    fn kinds(&self) -> Option<Vec<i32>> {
        Some(self.kinds.clone())
    }
    fn intersect(&self, shape: &Shape, ray: &Ray) -> Result<Vec<f64>, ExternalError> {
        if !self.kinds.contains(&shape.kind()) {
            return Err(ExternalError::Unsupported(shape.kind()));
        }
        let l = load(self.loaded, &self.lib).map_err(ExternalError::Failed)?;
        let (o, d) = (ray.origin.into(), ray.dir.into());
        let (params, n) = shape.params();
        match l.intersect(shape.kind(), &params[..n], o, d, ray.t_min, ray.t_max, MAX_HITS) {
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
