//! The certified reference, filtered (issue #30): the same answer as the exact path
//! ([`crate::numeric::certified::real_roots_int`]), the correctly rounded value of every
//! real root of the exactly composed F(L(t)) in [t_min, t_max] with its multiplicity, found
//! without its remainder sequences whenever a cheap certificate decides.
//!
//! Every decision is a certified sign ([`sign`]: double-double evaluation with a rigorous
//! error bound, the exact integer one where the bound does not decide); floating point only
//! proposes:
//! 1. **How many distinct real roots** (degree ≤ 4, [`classify`]): the signs of the
//!    discriminant and, for a quartic with Δ > 0, of P = 8ac − 3b² and D. Δ = 0 (a multiple
//!    root: tangent rays) decides nothing.
//! 2. **Isolation** ([`isolate`]): break points at the f64 roots of p′ split the line; when
//!    as many pieces change sign as there are real roots, each holds exactly one, simple.
//! 3. **Rounding**: in each piece, from the f64 solver's root polished on double-double
//!    coefficients, a gallop and a bisection over the f64 lattice reach the two adjacent f64
//!    around the root; the sign at their midpoint rounds it, and says on which side of the
//!    rounded value the root lies.
//! 4. **In range**: a rounded value strictly inside (t_min, t_max) puts the root inside, one
//!    outside puts it outside; one equal to an end is decided by the root's side.
//!
//! Anything undecided goes to the exact path, so the answer is always the exact path's
//! (tested bit for bit). `--reference exact` skips the filter.

pub mod classify;
pub mod isolate;
pub mod sign;

use crate::numeric::certified::{self, CertifiedRoot, CertifyError};
use crate::numeric::exact::{degree, IPoly};
use num_bigint::BigInt;
use num_traits::Zero;
use std::sync::atomic::{AtomicBool, Ordering};

static EXACT_ONLY: AtomicBool = AtomicBool::new(false);
/// This process's calls so far, all threads.
static TOTAL: std::sync::Mutex<Tally> = std::sync::Mutex::new(Tally::ZERO);

thread_local! {
    /// This thread's calls so far (for [`traced`]).
    static LOCAL: std::cell::Cell<Tally> = const { std::cell::Cell::new(Tally::ZERO) };
}

/// What the certified reference did on a set of calls: how many polynomials the filter
/// decided and how many went to the exact path, the wall time of each (nanoseconds, summed
/// over calls), and why the filter left each of the others.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// Inputs the filter decided.
    pub decided: u64,
    /// Inputs that went to the exact path.
    pub exact: u64,
    /// Wall time of the decided ones, ns.
    pub decided_ns: u64,
    /// Wall time of the exact ones, ns.
    pub exact_ns: u64,
    /// Inputs left to the exact path, by [`Undecided`] reason (index `reason as usize`).
    pub why: [u64; Undecided::ALL.len()],
}

impl Tally {
    /// No inputs.
    pub const ZERO: Tally = Tally { decided: 0, exact: 0, decided_ns: 0, exact_ns: 0, why: [0; Undecided::ALL.len()] };

    /// Calls in all.
    pub fn calls(&self) -> u64 {
        self.decided + self.exact
    }

    /// The calls counted in `self` and not in `before` (`before` an earlier total).
    pub fn since(&self, before: &Tally) -> Tally {
        Tally {
            decided: self.decided - before.decided,
            exact: self.exact - before.exact,
            decided_ns: self.decided_ns - before.decided_ns,
            exact_ns: self.exact_ns - before.exact_ns,
            why: std::array::from_fn(|i| self.why[i] - before.why[i]),
        }
    }
}

impl std::ops::AddAssign for Tally {
    fn add_assign(&mut self, o: Tally) {
        self.decided += o.decided;
        self.exact += o.exact;
        self.decided_ns += o.decided_ns;
        self.exact_ns += o.exact_ns;
        for (a, b) in self.why.iter_mut().zip(o.why) {
            *a += b;
        }
    }
}

fn record(one: Tally) {
    LOCAL.with(|l| {
        let mut v = l.get();
        v += one;
        l.set(v);
    });
    if let Ok(mut t) = TOTAL.lock() {
        *t += one;
    }
}

/// Run `f` and return what the certified reference did in it on this thread. `f` must not
/// hand reference calls to other threads (a rayon iterator inside would lose them, and a
/// thread waiting on one may run other work): wrap the sequential part that calls it.
pub fn traced<R>(f: impl FnOnce() -> R) -> (R, Tally) {
    let before = LOCAL.with(|l| l.get());
    let r = f();
    (r, LOCAL.with(|l| l.get()).since(&before))
}

/// This process's calls so far, all threads.
pub fn total() -> Tally {
    TOTAL.lock().map(|t| *t).unwrap_or_default()
}

/// The path of the certified reference: `Filtered` (the default) or `Exact` only.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    /// The float filter first, the exact path where it cannot decide (the default).
    Filtered,
    /// The exact path only.
    Exact,
}

/// The environment variable that selects the exact path (`exact`) in this process and the
/// worker processes it starts (`surfbench run --reference exact` sets it).
pub const REFERENCE_ENV: &str = "SURFBENCH_REFERENCE";

/// Choose the path for this process (`surfbench run --reference exact`).
pub fn set_path(p: Path) {
    EXACT_ONLY.store(p == Path::Exact, Ordering::Relaxed);
}

/// The path in use: [`set_path`]'s, else `exact` when [`REFERENCE_ENV`] says so.
pub fn path() -> Path {
    static FROM_ENV: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let env = *FROM_ENV.get_or_init(|| std::env::var(REFERENCE_ENV).is_ok_and(|v| v == "exact"));
    if env || EXACT_ONLY.load(Ordering::Relaxed) {
        Path::Exact
    } else {
        Path::Filtered
    }
}

/// Every real root of p in [t_min, t_max], as [`certified::real_roots_int`] gives them.
pub fn real_roots(p: &IPoly, t_min: f64, t_max: f64) -> Result<Vec<CertifiedRoot>, CertifyError> {
    let t0 = std::time::Instant::now();
    let ns = |t0: std::time::Instant| u64::try_from(t0.elapsed().as_nanos()).unwrap_or(u64::MAX);
    let mut one = Tally::ZERO;
    if path() == Path::Filtered {
        match decide(p, t_min, t_max) {
            Ok(r) => {
                one.decided = 1;
                one.decided_ns = ns(t0);
                record(one);
                return Ok(r);
            }
            Err(why) => one.why[why as usize] = 1,
        }
    }
    let r = certified::real_roots_int(p, t_min, t_max);
    one.exact = 1;
    one.exact_ns = ns(t0);
    record(one);
    r
}

crate::named! {
    /// Why the filter left an input to the exact path (its index in `ALL` is
    /// `reason as usize`).
    #[derive(PartialOrd, Ord)]
    pub enum Undecided {
        /// An empty or single-point range, or no polynomial: the exact path's own cases.
        Range => "range",
        /// Degree 0 or above 4.
        Degree => "degree",
        /// The discriminant is zero: a multiple root (a tangent ray), or the classification is open.
        Multiple => "multiple",
        /// The coefficients scaled and rounded once are not finite, or the leading one vanished.
        Coefficients => "coefficients",
        /// The break points did not split the real roots one per piece (a tight cluster).
        Isolate => "isolate",
        /// A root beyond the f64 range, an exact zero at a break point, or a root exactly at a
        /// midpoint between two f64 (a tie).
        Certify => "certify",
    }
}

/// The filter alone: None when it cannot decide.
pub fn filtered(p: &IPoly, t_min: f64, t_max: f64) -> Option<Vec<CertifiedRoot>> {
    decide(p, t_min, t_max).ok()
}

/// The filter, with the reason when it cannot decide. A multiple root (Δ = 0: a tangent
/// ray) is split by Yun's square-free decomposition, the exact path's own first step, and
/// each square-free part filtered with its multiplicity.
pub fn decide(p: &IPoly, t_min: f64, t_max: f64) -> Result<Vec<CertifiedRoot>, Undecided> {
    use Undecided::*;
    if p.is_empty() || t_min.is_nan() || t_max.is_nan() || t_min >= t_max {
        return Err(Range);
    }
    let n = degree(p);
    if n == 0 || n > 4 {
        return Err(Degree);
    }
    let mut out = Vec::with_capacity(n);
    match square_free_roots(p, 1, t_min, t_max, &mut out) {
        Err(Multiple) => {
            let parts = certified::square_free(p);
            if parts.len() == 1 && parts[0].0 == 1 {
                return Err(Multiple); // square-free, but the classification is open
            }
            out.clear();
            for (m, f) in parts {
                square_free_roots(&f, m, t_min, t_max, &mut out)?;
            }
            out.sort_by(|x, y| x.t.total_cmp(&y.t));
        }
        r => r?,
    }
    Ok(out)
}

/// The roots in range of a polynomial taken as square-free, each with multiplicity `m`,
/// appended to `out` in increasing order; Err(Multiple) when its discriminant vanishes.
fn square_free_roots(p: &IPoly, m: usize, t_min: f64, t_max: f64, out: &mut Vec<CertifiedRoot>) -> Result<(), Undecided> {
    use Undecided::*;
    let sc = sign::Scaled::new(p).ok_or(Coefficients)?;
    let real = classify::distinct_real_roots(p, Some(&sc.hi)).ok_or(Multiple)?;
    if real == 0 {
        return Ok(());
    }
    let mut pieces = isolate::pieces(&sc, &isolate::break_points(&sc))?;
    let mut guesses = vec![];
    if pieces.len() != real {
        // A tight cluster far from 0: shift to the roots' centroid, −p_{n−1}/(n·p_n).
        let c = sc.to_t(-sc.hi[sc.n - 1] / (sc.n as f64 * sc.hi[sc.n]));
        let (b, g) = isolate::shifted(p, c).ok_or(Isolate)?;
        pieces = isolate::pieces(&sc, &b)?;
        if pieces.len() != real {
            return Err(Isolate);
        }
        guesses = g;
    }
    if guesses.is_empty() {
        guesses = guesses_u(&sc).into_iter().map(|u| sc.to_t(u)).filter(|t| t.is_finite()).collect();
    }
    for (l, r, sl) in pieces {
        let guess = guesses.iter().copied().find(|g| *g > l && *g < r);
        let x = isolate::round_in(&sc, l, r, sl, guess)?;
        let keep = if x.t > t_min && x.t < t_max {
            true
        } else if x.t == t_min {
            x.side >= 0
        } else if x.t == t_max {
            x.side <= 0
        } else {
            false
        };
        if keep {
            out.push(CertifiedRoot { t: isolate::signed_zero(x), multiplicity: m });
        }
    }
    Ok(())
}

/// The f64 solver's real roots of the scaled polynomial, polished by Newton on its
/// double-double coefficients, in u: starting points only.
fn guesses_u(sc: &sign::Scaled) -> Vec<f64> {
    let c = &sc.hi;
    let found = match sc.n {
        1 => vec![-c[0] / c[1]],
        n => {
            use crate::solver::builtin::{CUBIC_BLINN, QUADRATIC_STABLE, QUARTIC_FAST};
            let solver = [QUADRATIC_STABLE, CUBIC_BLINN, QUARTIC_FAST][n - 2];
            solver.try_solve_exact_degree(c).map(|r| r.real).unwrap_or_default()
        }
    };
    found.into_iter().map(|u| isolate::polish(c, &sc.lo, u)).filter(|u| u.is_finite()).collect()
}

/// The number of distinct real roots of p (degree 1 to 4) from exact signs only (the
/// filtered count is [`classify::distinct_real_roots`]); None when a root is multiple (Δ = 0)
/// or the classification is not decided.
pub fn distinct_real_roots(p: &IPoly) -> Option<usize> {
    classify::distinct_real_roots(p, None)
}

/// The discriminant of a t⁴ + b t³ + c t² + d t + e, exactly.
pub fn quartic_discriminant(a: &BigInt, b: &BigInt, c: &BigInt, d: &BigInt, e: &BigInt) -> BigInt {
    classify::quartic_discriminant(&vec![e.clone(), d.clone(), c.clone(), b.clone(), a.clone()])
}

/// [`real_roots`] of a rational polynomial (the solver families), as
/// [`certified::real_roots`] gives them.
pub fn real_roots_rational(
    p: &crate::numeric::poly::Poly1<num_rational::BigRational>,
    t_min: f64,
    t_max: f64,
) -> Result<Vec<CertifiedRoot>, CertifyError> {
    if p.c.iter().all(|c| c.is_zero()) {
        return Err(CertifyError::IdenticallyZero);
    }
    real_roots(&crate::numeric::exact::from_rational(&p.c), t_min, t_max)
}

#[cfg(test)]
mod tests;
