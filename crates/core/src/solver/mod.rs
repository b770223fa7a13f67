//! Univariate polynomial root solvers for F(L(t)) = 0 (§3.1, step 1), behind one
//! interface and one registry. The CLI, the runner, the benches and the tests all iterate
//! [`registry`].
//!
//! Coefficients are passed lowest power first, `c[0] + c[1] t + … + c[n] tⁿ`; the CLI
//! takes them highest first, as people write polynomials.

mod aberth;
mod companion;
mod cubic;
mod interval;
mod peers;
mod quadratic;
mod quartic;
mod quartic_certify;
mod quartic_fast;
mod quartic_lanes;
mod quartic_wide;
pub mod reference;
mod scaling;
mod sturm;

pub use aberth::Aberth;
pub use companion::CompanionEigen;
pub use cubic::{CubicBlinn, CubicCardano};
pub use interval::{real_roots_in, Interval, MAX_INTERVAL_DEGREE};
pub use peers::{RootsCrate, RootsSturm};
pub use quadratic::{discriminant_fma, QuadraticNaive, QuadraticStable};
pub use quartic::{QuarticFerrari, QuarticOdm};
pub use quartic_certify::PROVED_FLOORS as QUARTIC_FAST_PROVED_FLOORS;
pub use quartic_fast::{
    certainly_no_real_root as quartic_certainly_complex, fallbacks_on_this_thread as quartic_fallbacks_on_this_thread,
    real_roots as quartic_real_roots, real_roots_unproved as quartic_real_roots_unproved, QuarticFast, RealRoots4,
};
pub use quartic_lanes::real_roots_x2 as quartic_real_roots_x2;
pub(crate) use scaling::scales_losslessly;
pub use scaling::{scale_for_solving, with_root_scaling};
pub use sturm::SturmBisect;

/// Two quartics solved at once, one per lane ([`quartic_real_roots_x2`]'s contract: four
/// slots per lane, NaN where there is no root, and the lanes answered).
pub type QuarticLanes =
    fn(&[crate::numeric::lanes::F2; 5], crate::numeric::lanes::M2) -> ([crate::numeric::lanes::F2; 4], crate::numeric::lanes::M2);

/// The roots a solver found. Real roots are sorted ascending; complex roots are listed
/// once per conjugate pair member (both members), where the method yields them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Roots {
    /// The real roots, ascending.
    pub real: Vec<f64>,
    /// (re, im) with im ≠ 0.
    pub complex: Vec<(f64, f64)>,
}

impl Roots {
    /// Every root times 2^e (exact unless it leaves the f64 range).
    pub fn scaled(&self, e: i32) -> Roots {
        Roots {
            real: self.real.iter().map(|x| pow2(*x, e)).collect(),
            complex: self.complex.iter().map(|(re, im)| (pow2(*re, e), pow2(*im, e))).collect(),
        }
    }

    /// Real roots only, sorted ascending.
    pub fn from_real(mut r: Vec<f64>) -> Roots {
        r.sort_by(f64::total_cmp);
        Roots { real: r, complex: vec![] }
    }

    /// The roots of the ABI's (re, im) arrays: im = 0 is real, else complex (both of a pair).
    pub fn from_parts(re: &[f64], im: &[f64]) -> Roots {
        Roots::split(re.iter().copied().zip(im.iter().copied()))
    }

    /// Split complex values into real (im == 0 exactly) and complex ones.
    pub fn from_complex(z: &[(f64, f64)]) -> Roots {
        Roots::split(z.iter().copied())
    }

    fn split(z: impl Iterator<Item = (f64, f64)>) -> Roots {
        let mut real = vec![];
        let mut complex = vec![];
        for (re, im) in z {
            if im == 0.0 {
                real.push(re);
            } else {
                complex.push((re, im));
            }
        }
        real.sort_by(f64::total_cmp);
        Roots { real, complex }
    }
}

/// The polynomial degrees a solver accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Degrees {
    /// Exactly this degree.
    Exactly(usize),
    /// From the first to the second, inclusive.
    Range(usize, usize),
    /// This degree or higher.
    AtLeast(usize),
}

impl Degrees {
    /// Does the solver accept degree n?
    pub fn contains(self, n: usize) -> bool {
        match self {
            Degrees::Exactly(d) => n == d,
            Degrees::Range(a, b) => (a..=b).contains(&n),
            Degrees::AtLeast(a) => n >= a,
        }
    }
}

impl std::fmt::Display for Degrees {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Degrees::Exactly(d) => write!(f, "degree {d}"),
            Degrees::Range(a, b) => write!(f, "degrees {a} to {b}"),
            Degrees::AtLeast(a) => write!(f, "any degree ≥ {a}"),
        }
    }
}

/// Why a solver did not solve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error("solver `{solver}` does not support degree {degree}; it supports {supported}")]
    /// The degree is not one the solver accepts.
    Degree {
        /// The solver's name.
        solver: &'static str,
        /// The polynomial's degree.
        degree: usize,
        /// The degrees it accepts.
        supported: Degrees,
    },
    #[error("the polynomial is identically zero (all coefficients are 0)")]
    /// Every coefficient is 0.
    Zero,
    #[error("coefficient {index} is not finite ({value})")]
    /// A coefficient is NaN or infinite.
    NonFinite {
        /// Its power.
        index: usize,
        /// Its value.
        value: f64,
    },
    #[error("degree {degree} is past this solver's limit of {max} (the O(n²)-per-sweep solvers aberth and sturm-bisect take up to 1000)")]
    /// The degree is past the solver's limit.
    TooHigh {
        /// The polynomial's degree.
        degree: usize,
        /// The limit.
        max: usize,
    },
    #[error("solver `{solver}` did not converge: {why}")]
    /// An iteration did not converge.
    NoConvergence {
        /// The solver's name.
        solver: String,
        /// What did not converge.
        why: String,
    },
    /// The solver failed as a program (a batch peer that could not start, exited, printed
    /// garbage or too much, was killed): a broken contract, never a declined input.
    #[error("solver `{solver}` failed: {why}")]
    Failed {
        /// The solver's name.
        solver: String,
        /// How it failed.
        why: String,
    },
    #[error("solver `{solver}` gave a root that is not finite ({value}): a root outside the f64 range, or a failure; no root is reported")]
    /// A root is not finite.
    NonFiniteRoot {
        /// The solver's name.
        solver: String,
        /// The root as the solver gave it.
        value: String,
    },
}

impl SolveError {
    /// The input is refused (degree, zero or non-finite coefficients): no solver would
    /// solve it. Otherwise this solver gave up on an input others may solve.
    pub fn is_input_error(&self) -> bool {
        matches!(self, SolveError::Degree { .. } | SolveError::Zero | SolveError::NonFinite { .. } | SolveError::TooHigh { .. })
    }
}

/// Highest degree `solve` accepts for a solver that says nothing else
/// ([`Solver::max_degree`]): the companion matrix's QR iteration is O(n³), the peers' and
/// the bracketing solvers' costs are unmeasured beyond it.
pub const MAX_DEGREE: usize = 100;

/// The cap of the solvers that are O(n²) per sweep (Aberth–Ehrlich, Sturm bisection):
/// degree 1000 takes well under a second.
pub const HIGH_DEGREE: usize = 1000;

/// A root solver.
pub trait Solver: Sync {
    /// The CLI name, e.g. `quartic-odm`.
    fn name(&self) -> &'static str;
    /// The degrees it accepts.
    fn degrees(&self) -> Degrees;
    /// Which degrees it accepts, as text for messages.
    fn supported(&self) -> String {
        self.degrees().to_string()
    }
    /// The highest degree it accepts ([`MAX_DEGREE`] unless its cost allows more).
    fn max_degree(&self) -> usize {
        MAX_DEGREE
    }
    /// Does it accept degree `n`?
    fn supports(&self, n: usize) -> bool {
        self.degrees().contains(n) && n <= self.max_degree()
    }
    /// Solve for a polynomial of exact degree `c.len() − 1` (leading coefficient ≠ 0).
    fn solve_exact_degree(&self, c: &[f64]) -> Roots;

    /// The same, for solvers that can fail (an iteration that does not converge): they
    /// override this one.
    fn try_solve_exact_degree(&self, c: &[f64]) -> Result<Roots, SolveError> {
        Ok(self.solve_exact_degree(c))
    }

    /// The roots with their real ones restricted to [lo, hi]: solvers that can search a
    /// range only (`interval`) override this; the others solve and drop the rest.
    fn solve_in_exact_degree(&self, c: &[f64], lo: f64, hi: f64) -> Result<Roots, SolveError> {
        let mut r = self.try_solve_exact_degree(c)?;
        r.real.retain(|t| (lo..=hi).contains(t));
        Ok(r)
    }

    /// [`Solver::solve`] for the real roots in [lo, hi] only (a ray's t range).
    fn solve_in(&self, c: &[f64], lo: f64, hi: f64) -> Result<Roots, SolveError> {
        solve_checked(self, c, Some((lo, hi)))
    }

    /// Validate, drop zero leading coefficients, check the degree (at most [`Solver::max_degree`]),
    /// scale the polynomial exactly when its roots or coefficients lie far from 1
    /// ([`scale_for_solving`]), solve, scale the roots back, and refuse non-finite roots.
    fn solve(&self, c: &[f64]) -> Result<Roots, SolveError> {
        solve_checked(self, c, None)
    }

    /// The real roots of a quartic, ascending and without a heap allocation, for solvers that
    /// have such a path (`quartic-fast`) and coefficients that are [`plain`]; `None` for the
    /// others. Where it answers, it equals [`Solver::solve`]'s real roots bit for bit (plain
    /// coefficients are neither trimmed nor scaled). The torus's first hit uses it
    /// ([`crate::intersect::torus::first_culled_root`]).
    fn quartic_real_roots(&self, _k: &[f64; 5]) -> Option<RealRoots4> {
        None
    }

    /// Two quartics at once, for solvers with such a path (`quartic-fast`): where a lane is
    /// answered and its coefficients are [`plain`], its roots are [`Solver::quartic_real_roots`]'s
    /// bit for bit. The torus's first hits of many rays use it
    /// ([`crate::intersect::torus::first_hits`]).
    fn quartic_lanes(&self) -> Option<QuarticLanes> {
        None
    }

    /// [`Solver::solve`] for many polynomials at once. Solvers in another process (the batch
    /// peers of `[[plugin]] command`) override it to pay their start-up once.
    fn solve_batch(&self, polys: &[&[f64]]) -> Vec<Result<Roots, SolveError>> {
        polys.iter().map(|c| self.solve(c)).collect()
    }

    /// How its time is measured: `None` in this process, in the same loop as every solver;
    /// otherwise why it is not comparable (a batch peer's time includes its process).
    fn timing_note(&self) -> Option<&'static str> {
        None
    }
    /// Does it return every root, complex ones as both members of each pair (so that a
    /// missing member is an error)? Real-root solvers do not.
    fn all_roots(&self) -> bool {
        false
    }

    /// For a solver with its own path for polynomials that one exact scaling cannot hold
    /// (roots spread so far that [`scale_for_solving`] would push coefficients into the
    /// subnormals): their roots, from the trimmed, checked coefficients as given; `None` to
    /// be scaled and solved as usual. [`Solver::solve`] asks only for coefficients that are not
    /// [`plain`].
    fn solve_as_given(&self, _c: &[f64]) -> Option<Roots> {
        None
    }

    /// How many inputs it has sent to its robust fallback path on the calling thread so far
    /// (the harness reads it before and after a batch: `solvers.csv`'s `fallbacks`); `None`
    /// when it has no such path.
    fn fallbacks_so_far(&self) -> Option<u64> {
        None
    }
}

/// The checks and scaling of [`Solver::solve`], for the whole real line or a range.
fn solve_checked<S: Solver + ?Sized>(s: &S, c: &[f64], range: Option<(f64, f64)>) -> Result<Roots, SolveError> {
    let plain = plain(c);
    let c = if plain { c } else { trim(c)? };
    let n = c.len() - 1;
    if n == 0 {
        return Ok(Roots::default());
    }
    if n > s.max_degree() {
        return Err(SolveError::TooHigh { degree: n, max: s.max_degree() });
    }
    if !s.supports(n) {
        return Err(SolveError::Degree { solver: s.name(), degree: n, supported: s.degrees() });
    }
    // A polynomial one exact scaling cannot hold goes to the solver's own path, where it has one.
    let given = if plain { None } else { s.solve_as_given(c) };
    let (scaled, e) = if plain || given.is_some() { (None, 0) } else { scale_for_solving(c) };
    let k = scaled.as_deref().unwrap_or(c);
    let r = match (given, range) {
        (Some(mut r), range) => {
            if let Some((lo, hi)) = range {
                r.real.retain(|t| (lo..=hi).contains(t));
            }
            r
        }
        (None, None) => s.try_solve_exact_degree(k)?,
        // t = 2^e·u: the range in u is [lo, hi]/2^e (exact, or ±0/±∞ at the extremes).
        (None, Some((lo, hi))) => s.solve_in_exact_degree(k, pow2(lo, -e), pow2(hi, -e))?,
    };
    let r = if e == 0 { r } else { r.scaled(e) };
    // One predictable branch in the common case (all finite), not one per root.
    let finite =
        r.real.iter().fold(true, |ok, x| ok & x.is_finite()) & r.complex.iter().fold(true, |ok, z| ok & z.0.is_finite() & z.1.is_finite());
    if finite {
        return Ok(r);
    }
    if let Some(v) = r
        .real
        .iter()
        .find(|x| !x.is_finite())
        .map(|x| x.to_string())
        .or_else(|| r.complex.iter().find(|z| !(z.0.is_finite() && z.1.is_finite())).map(|z| format!("{}{:+}i", z.0, z.1)))
    {
        return Err(SolveError::NonFiniteRoot { solver: s.name().into(), value: v });
    }
    Ok(r)
}

/// The common case, decided in a few integer comparisons of binary exponents: degree ≥ 1,
/// the leading coefficient's exponent eₙ in [−64, 33], every other coefficient 0 or of an
/// exponent in [eₙ − 928, eₙ + 31] (so finite and normal), and at least one of them within
/// [eₙ − 32, eₙ + 31]. Then [`trim`] changes nothing, and [`scale_for_solving`] scales
/// nothing: the root bound e is at most 31 (no exponent difference above 31) and at least
/// −32 (the one within 32), hence 0; the largest exponent lies in [eₙ, eₙ + 31] ⊂ [−64, 64]
/// and the smallest at most 959 below it (no normalisation). Small coefficients are common
/// — the shifted torus quartic's t³ term is a rounding of 0 — and need no scaling. Test:
/// `plain_polynomials_need_no_scaling`.
pub fn plain(c: &[f64]) -> bool {
    // The biased binary exponent: 0 for 0 and subnormals, 2047 for infinities and NaN.
    let biased = |x: f64| ((x.to_bits() >> 52) & 0x7ff) as i32;
    let Some((&lead, low)) = c.split_last() else {
        return false;
    };
    let en = biased(lead) - 1023;
    if !(-64..=33).contains(&en) {
        return false;
    }
    // Without a branch per coefficient (`&` and `|`, not `&&`): this runs before every solve.
    let (inside, near) = low.iter().fold((true, false), |(ok, near), &x| {
        let d = biased(x) - 1023 - en;
        let nonzero = x != 0.0;
        (ok & (!nonzero | (-928..=31).contains(&d)), near | (nonzero & (-32..=31).contains(&d)))
    });
    inside & near
}

pub use crate::numeric::pow2;

/// Validate coefficients and drop zero leading coefficients (the degree drops).
pub fn trim(c: &[f64]) -> Result<&[f64], SolveError> {
    for (index, &value) in c.iter().enumerate() {
        if !value.is_finite() {
            return Err(SolveError::NonFinite { index, value });
        }
    }
    let n = c.iter().rposition(|x| *x != 0.0).ok_or(SolveError::Zero)?;
    Ok(&c[..=n])
}

static QN: QuadraticNaive = QuadraticNaive;
static QS: QuadraticStable = QuadraticStable;
static CC: CubicCardano = CubicCardano;
static CB: CubicBlinn = CubicBlinn;
static QF: QuarticFerrari = QuarticFerrari;
static QO: QuarticOdm = QuarticOdm;
static QX: QuarticFast = QuarticFast;
static RC: RootsCrate = RootsCrate;
static RS: RootsSturm = RootsSturm;
static CE: CompanionEigen = CompanionEigen;
static SB: SturmBisect = SturmBisect;
static AB: Aberth = Aberth;
static IV: Interval = Interval { fast: false };
static IF: Interval = Interval { fast: true };

/// The built-in solvers, each by its name as a constant: code that picks one (the default
/// methods, the Embree oracle's analytic method) names it here, so a typo does not compile.
pub mod builtin {
    use super::Solver;
    /// `quadratic-naive`.
    pub static QUADRATIC_NAIVE: &dyn Solver = &super::QN;
    /// `quadratic-stable`.
    pub static QUADRATIC_STABLE: &dyn Solver = &super::QS;
    /// `cubic-cardano`.
    pub static CUBIC_CARDANO: &dyn Solver = &super::CC;
    /// `cubic-blinn`.
    pub static CUBIC_BLINN: &dyn Solver = &super::CB;
    /// `quartic-ferrari`.
    pub static QUARTIC_FERRARI: &dyn Solver = &super::QF;
    /// `quartic-odm`.
    pub static QUARTIC_ODM: &dyn Solver = &super::QO;
    /// `quartic-fast`.
    pub static QUARTIC_FAST: &dyn Solver = &super::QX;
    /// `roots-crate`.
    pub static ROOTS_CRATE: &dyn Solver = &super::RC;
    /// `companion-eigen`.
    pub static COMPANION_EIGEN: &dyn Solver = &super::CE;
    /// `sturm-bisect`.
    pub static STURM_BISECT: &dyn Solver = &super::SB;
    /// `aberth`.
    pub static ABERTH: &dyn Solver = &super::AB;
}

/// Every solver, once. The order is the order of every table.
///
/// With the environment variable [`INJECT_FAULTS`] set to `1` (a test-only runtime switch,
/// read once per process and inherited by the worker processes) the list ends with the two
/// solvers of [`faults`] that fail on purpose; no build differs.
pub fn registry() -> &'static [&'static dyn Solver] {
    static ALL: [&dyn Solver; 16] = [&QN, &QS, &CC, &CB, &QF, &QO, &QX, &RC, &RS, &CE, &SB, &AB, &IV, &IF, &faults::PANIC, &faults::NAN];
    if faults::injected() {
        &ALL
    } else {
        &ALL[..14]
    }
}

/// The environment variable that adds the [`faults`] solvers to the registry when it is `1`.
pub const INJECT_FAULTS: &str = "SURFBENCH_INJECT_FAULTS";

pub mod faults;

/// Solvers registered at run time: a library user's own (`surfbench::solver::register`,
/// in every case) and the plugins of case files (`plugin:NAME`, in the cases that declare them).
static EXTRA: std::sync::RwLock<Vec<&'static dyn Solver>> = std::sync::RwLock::new(Vec::new());

/// Register a solver of your own before `run`: it joins every case's solver families,
/// cluster sweeps and ray methods (`implicit/NAME`) like a built-in one. Its name must be
/// new, and letters, digits, `-`, `_`, `:` only.
pub fn register(s: &'static dyn Solver) -> Result<(), String> {
    let name = s.name();
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-_:".contains(c)) {
        return Err(format!("solver name `{name}`: accepted are letters, digits, `-`, `_` and `:`"));
    }
    let mut v = EXTRA.write().unwrap_or_else(|e| e.into_inner());
    if registry().iter().chain(v.iter()).any(|x| x.name() == name) {
        return Err(format!("a solver named `{name}` is already registered"));
    }
    v.push(s);
    Ok(())
}

/// The solvers registered at run time, in registration order.
pub fn extras() -> Vec<&'static dyn Solver> {
    EXTRA.read().unwrap_or_else(|e| e.into_inner()).clone()
}

/// The solvers of a case: the built-in ones, the registered ones that are not plugins, and
/// the plugins named in `plugins` (`plugin:NAME`).
pub fn for_case(plugins: &[String]) -> Vec<&'static dyn Solver> {
    let mut v: Vec<&'static dyn Solver> = registry().to_vec();
    v.extend(extras().into_iter().filter(|s| match s.name().strip_prefix("plugin:") {
        Some(p) => plugins.iter().any(|x| x == p),
        None => true,
    }));
    v
}

/// Look a solver up by its CLI name (built-in or registered).
pub fn by_name(name: &str) -> Option<&'static dyn Solver> {
    registry().iter().copied().find(|s| s.name() == name).or_else(|| extras().into_iter().find(|s| s.name() == name))
}

pub use crate::numeric::poly::{horner, horner_d};

/// Cauchy's bound: every root has |x| ≤ 1 + max |c_k / c_n|.
pub fn cauchy_bound(c: &[f64]) -> f64 {
    let n = c.len() - 1;
    1.0 + c[..n].iter().map(|k| (k / c[n]).abs()).fold(0.0, f64::max)
}

/// Newton polish of a real root x of p, at most `iters` steps, keeping the best |p|.
pub fn polish(c: &[f64], mut x: f64, iters: usize) -> f64 {
    let (mut best, mut best_f) = (x, horner(c, x).abs());
    for _ in 0..iters {
        let (p, d) = horner_d(c, x);
        if d == 0.0 || !p.is_finite() {
            break;
        }
        x -= p / d;
        let f = horner(c, x).abs();
        if f < best_f {
            best = x;
            best_f = f;
        } else {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_accuracy;
