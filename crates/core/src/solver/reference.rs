//! The certified reference, filtered (issue #30): the same answer as the exact path
//! ([`crate::numeric::certified::real_roots_int`]), the correctly rounded value of every
//! real root of the exactly composed F(L(t)) in [t_min, t_max] with its multiplicity, found
//! without its remainder sequences whenever a cheap certificate decides.
//!
//! Every decision is an exact integer sign; floating point only proposes:
//! 1. **How many distinct real roots** (degree ≤ 4): the sign of the discriminant and, for a
//!    quartic with Δ > 0, of P = 8ac − 3b² and D (the classical classification), all in
//!    exact integers. Δ = 0 (a multiple root: tangent rays) decides nothing.
//! 2. **Candidates**: the f64 solver of the degree on the coefficients rounded once.
//! 3. **Each candidate certified**: F changes sign between the midpoints next to the f64
//!    x (two exact signs, [`certified::certify_rounding`]); a candidate a few ulps off is
//!    walked to the certified neighbour.
//! 4. **Complete**: as many certified, distinct f64 values as there are real roots. Each
//!    interval holds an odd number of roots and together they hold all of them, so exactly
//!    one each, simple, and its rounding is x.
//! 5. **In range**: x strictly inside (t_min, t_max) puts the exact root inside, x outside
//!    puts it outside; x equal to an end decides nothing.
//!
//! Anything undecided goes to the exact path, so the answer is always the exact path's
//! (tested bit for bit). `--reference exact` skips the filter.

use crate::numeric::certified::{self, certify_rounding, next_down, next_up, CertifiedRoot, CertifyError};
use crate::numeric::exact::{degree, dyadic_to_f64, IPoly};
use num_bigint::BigInt;
use num_traits::{Signed, Zero};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

static EXACT_ONLY: AtomicBool = AtomicBool::new(false);
static DECIDED: AtomicU64 = AtomicU64::new(0);
static FELL_BACK: AtomicU64 = AtomicU64::new(0);
/// Nanoseconds spent in the filter for the inputs it decided, and in the filter and the
/// exact path for the others (each call's wall time, summed over threads).
static DECIDED_NS: AtomicU64 = AtomicU64::new(0);
static FELL_BACK_NS: AtomicU64 = AtomicU64::new(0);

/// The path of the certified reference: `Filtered` (the default) or `Exact` only.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    Filtered,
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

/// (decided by the filter, answered by the exact path) in this process so far.
pub fn counts() -> (u64, u64) {
    (DECIDED.load(Ordering::Relaxed), FELL_BACK.load(Ordering::Relaxed))
}

/// Nanoseconds (in the inputs the filter decided, in the others) in this process so far:
/// with [`counts`], the reference's cost per polynomial on each path.
pub fn nanos() -> (u64, u64) {
    (DECIDED_NS.load(Ordering::Relaxed), FELL_BACK_NS.load(Ordering::Relaxed))
}

/// Every real root of p in [t_min, t_max], as [`certified::real_roots_int`] gives them.
pub fn real_roots(p: &IPoly, t_min: f64, t_max: f64) -> Result<Vec<CertifiedRoot>, CertifyError> {
    let t0 = std::time::Instant::now();
    let ns = |t0: std::time::Instant| u64::try_from(t0.elapsed().as_nanos()).unwrap_or(u64::MAX);
    if path() == Path::Filtered {
        if let Some(r) = filtered(p, t_min, t_max) {
            DECIDED.fetch_add(1, Ordering::Relaxed);
            DECIDED_NS.fetch_add(ns(t0), Ordering::Relaxed);
            return Ok(r);
        }
    }
    FELL_BACK.fetch_add(1, Ordering::Relaxed);
    let r = certified::real_roots_int(p, t_min, t_max);
    FELL_BACK_NS.fetch_add(ns(t0), Ordering::Relaxed);
    r
}

/// Why the filter left an input to the exact path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Undecided {
    /// An empty or single-point range, or no polynomial: the exact path's own cases.
    Range,
    /// Degree 0 or above 4.
    Degree,
    /// The discriminant is zero: a multiple root (a tangent ray), or the classification is open.
    Multiple,
    /// The coefficients rounded once are not finite, or the leading one vanished.
    Coefficients,
    /// The f64 solver failed or found another number of real roots.
    Candidates,
    /// A candidate's rounding could not be certified within a few ulps.
    Certify,
    /// Two candidates rounded to the same f64.
    Duplicate,
    /// A root rounds to t_min or t_max: inside or outside is not decided.
    AtEnd,
}

/// The filter alone: None when it cannot decide.
pub fn filtered(p: &IPoly, t_min: f64, t_max: f64) -> Option<Vec<CertifiedRoot>> {
    decide(p, t_min, t_max).ok()
}

/// The filter, with the reason when it cannot decide.
pub fn decide(p: &IPoly, t_min: f64, t_max: f64) -> Result<Vec<CertifiedRoot>, Undecided> {
    use Undecided::*;
    if p.is_empty() || t_min.is_nan() || t_max.is_nan() || t_min >= t_max {
        return Err(Range);
    }
    let n = degree(p);
    if n == 0 || n > 4 {
        return Err(Degree);
    }
    let real = distinct_real_roots(p).ok_or(Multiple)?;
    // Candidates come from p(2^s u), its roots u near 1 and its coefficients balanced (s
    // from the Fujiwara bound's exponents), each rounded once from the exact integers.
    let bits = |i: usize| p[i].bits() as i64;
    let s = (0..n).filter(|&i| !p[i].is_zero()).map(|i| (bits(i) - bits(n)).div_euclid((n - i) as i64)).max().unwrap_or(0);
    let top = (0..=n).filter(|&i| !p[i].is_zero()).map(|i| bits(i) + s * i as i64).max().unwrap_or(0);
    let k: Vec<i64> = (0..=n).map(|i| top - s * i as i64).collect();
    let c: Vec<f64> = (0..=n).map(|i| dyadic_to_f64(&p[i], k[i])).collect();
    if c[n] == 0.0 || c.iter().any(|x| !x.is_finite()) {
        return Err(Coefficients);
    }
    let candidates = match n {
        1 => vec![-c[0] / c[1]],
        _ => {
            use crate::solver::builtin::{CUBIC_BLINN, QUADRATIC_STABLE, QUARTIC_FAST};
            let solver = [QUADRATIC_STABLE, CUBIC_BLINN, QUARTIC_FAST][n - 2];
            solver.try_solve_exact_degree(&c).map_err(|_| Candidates)?.real
        }
    };
    if candidates.len() != real {
        return Err(Candidates);
    }
    let lo = low_parts(p, &c, &k);
    let mut roots = Vec::with_capacity(real);
    for u in candidates {
        let u = polish(&c, &lo, u);
        // Downhill on |F|: the sign of F·F′ is the same in u and in t = 2^s u.
        let (f, df) = crate::numeric::poly::horner_d(&c, u);
        let t = u * 2f64.powi(s.clamp(-1074, 1023) as i32);
        if s.abs() > 1023 || !t.is_finite() {
            return Err(Certify);
        }
        roots.push(walk_to_certified(p, f * df, t).ok_or(Certify)?);
    }
    roots.sort_by(f64::total_cmp);
    if roots.windows(2).any(|w| w[0] == w[1]) {
        return Err(Duplicate);
    }
    let mut out = vec![];
    for x in roots {
        if x == t_min || x == t_max {
            return Err(AtEnd);
        }
        if x > t_min && x < t_max {
            out.push(CertifiedRoot { t: x, multiplicity: 1 });
        }
    }
    Ok(out)
}

/// The second words of p's coefficients as double-doubles: c + lo is pᵢ / 2^kᵢ to about
/// 106 bits (0 where c is exact).
fn low_parts(p: &IPoly, c: &[f64], k: &[i64]) -> Vec<f64> {
    p.iter()
        .zip(c)
        .zip(k)
        .map(|((x, hi), k)| {
            let (m, e) = crate::numeric::exact::decompose(*hi);
            if e + k < 0 {
                return 0.0; // hi carries every bit of x / 2^k
            }
            dyadic_to_f64(&(x - (m << ((e + k) as usize))), *k)
        })
        .collect()
}

/// Newton on the double-double coefficients, p by compensated Horner: the candidate moves
/// to within an ulp or so of the root unless the root is ill-conditioned (then the walk or
/// the exact path takes over).
fn polish(c: &[f64], lo: &[f64], mut x: f64) -> f64 {
    for _ in 0..3 {
        let f = crate::numeric::eft::comp_horner(c, x) + crate::numeric::poly::horner(lo, x);
        let (_, df) = crate::numeric::poly::horner_d(c, x);
        let nx = x - f / df;
        if !nx.is_finite() || nx == x {
            break;
        }
        x = nx;
    }
    x
}

/// The f64 within a few ulps of x whose rounding interval holds a root (exact signs at
/// the midpoints), walking from x downhill on |F| (`slope`: the sign of F·F′ at x, from
/// the rounded coefficients, for the direction only), or None.
fn walk_to_certified(p: &IPoly, slope: f64, x: f64) -> Option<f64> {
    if !x.is_finite() {
        return None;
    }
    if certify_rounding(p, x) {
        return Some(x);
    }
    let sign = |t: f64| crate::numeric::exact::sign_at(p, &crate::numeric::exact::Dyadic::from_f64(t));
    let s0 = sign(x);
    if s0 == 0 || !slope.is_finite() || slope == 0.0 {
        return None;
    }
    let step = |t: f64| if slope < 0.0 { next_up(t) } else { next_down(t) };
    let mut prev = x;
    for _ in 0..16 {
        let y = step(prev);
        if !y.is_finite() {
            return None;
        }
        if sign(y) != s0 {
            return [prev, y].into_iter().find(|z| certify_rounding(p, *z));
        }
        prev = y;
    }
    None
}

/// The number of distinct real roots of p (degree 1 to 4), from exact discriminant signs;
/// None when a root is multiple (Δ = 0) or the classification is not decided.
pub fn distinct_real_roots(p: &IPoly) -> Option<usize> {
    let s = |x: &BigInt| {
        if x.is_zero() {
            0
        } else if x.is_positive() {
            1
        } else {
            -1
        }
    };
    let i = |k: i64| BigInt::from(k);
    match degree(p) {
        1 => Some(1),
        2 => {
            let (a, b, c) = (&p[2], &p[1], &p[0]);
            match s(&(b * b - i(4) * a * c)) {
                1 => Some(2),
                -1 => Some(0),
                _ => None,
            }
        }
        3 => {
            let (a, b, c, d) = (&p[3], &p[2], &p[1], &p[0]);
            let disc = i(18) * a * b * c * d - i(4) * b * b * b * d + b * b * c * c - i(4) * a * c * c * c - i(27) * a * a * d * d;
            match s(&disc) {
                1 => Some(3),
                -1 => Some(1),
                _ => None,
            }
        }
        4 => {
            let (a, b, c, d, e) = (&p[4], &p[3], &p[2], &p[1], &p[0]);
            let disc = quartic_discriminant(a, b, c, d, e);
            match s(&disc) {
                -1 => Some(2),
                1 => {
                    let pp = i(8) * a * c - i(3) * b * b;
                    let dd = i(64) * a * a * a * e - i(16) * a * a * c * c + i(16) * a * b * b * c
                        - i(16) * a * a * b * d
                        - i(3) * b * b * b * b;
                    match (s(&pp), s(&dd)) {
                        (-1, -1) => Some(4),
                        (1, _) | (_, 1) => Some(0),
                        _ => None,
                    }
                }
                _ => None,
            }
        }
        _ => None,
    }
}

/// The discriminant of a t⁴ + b t³ + c t² + d t + e.
pub fn quartic_discriminant(a: &BigInt, b: &BigInt, c: &BigInt, d: &BigInt, e: &BigInt) -> BigInt {
    let i = |k: i64| BigInt::from(k);
    let (a2, b2, c2, d2, e2) = (a * a, b * b, c * c, d * d, e * e);
    i(256) * &a2 * a * &e2 * e - i(192) * &a2 * b * d * &e2 - i(128) * &a2 * &c2 * &e2 + i(144) * &a2 * c * &d2 * e
        - i(27) * &a2 * &d2 * &d2
        + i(144) * a * &b2 * c * &e2
        - i(6) * a * &b2 * &d2 * e
        - i(80) * a * b * &c2 * d * e
        + i(18) * a * b * c * &d2 * d
        + i(16) * a * &c2 * &c2 * e
        - i(4) * a * &c2 * c * &d2
        - i(27) * &b2 * &b2 * &e2
        + i(18) * &b2 * b * c * d * e
        - i(4) * &b2 * b * &d2 * d
        - i(4) * &b2 * &c2 * c * e
        + &b2 * &c2 * &d2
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
#[path = "tests_reference.rs"]
mod tests;
