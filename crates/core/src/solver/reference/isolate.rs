//! Isolating and rounding the real roots once their number is known.
//!
//! **Isolation.** Break points split the line into pieces: approximate real roots of p′
//! (Rolle: between two roots of p lies a root of p′), found by the f64 solver of degree
//! n − 1 on the scaled coefficients. The signs of p at the break points (certified,
//! [`super::sign`]) and at ±∞ (the leading coefficient's) show which pieces hold an odd
//! number of roots. When exactly as many pieces change sign as p has distinct real roots,
//! each holds exactly one, simple: every piece that changes sign holds at least one, and
//! there are no others. The break points need not be accurate: the count is the proof.
//!
//! **Rounding.** In a piece (l, r) with a sign change, from a guess (the f64 solver's root
//! in the piece, else the middle), a gallop of 1, 2, 4, … ulps and a bisection over the f64
//! lattice find adjacent f64 a < b with a sign change between them (or an f64 where p is
//! exactly zero: the root itself); the sign at their midpoint says which of a, b the root
//! rounds to, and on which side of it the root lies (for a root that rounds to an end of
//! the range). A root exactly at a midpoint (a tie) is left to the exact path.

use super::sign::Scaled;
use super::Undecided;
use crate::numeric::certified::{next_down, next_up};

/// A correctly rounded root and where the exact root lies against it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rounded {
    /// The f64 nearest the root.
    pub t: f64,
    /// −1: the exact root is below t, 0: it is t, 1: above.
    pub side: i8,
}

/// A monotone key of an f64 (−0 and +0 both 0): adjacent f64 differ by 1.
fn key(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    if b < 0 {
        -(b & i64::MAX)
    } else {
        b
    }
}

fn from_key(k: i64) -> f64 {
    if k < 0 {
        -f64::from_bits((-k) as u64)
    } else {
        f64::from_bits(k as u64)
    }
}

/// The break points: approximate real roots of p′ in t, sorted, finite.
pub fn break_points(sc: &Scaled) -> Vec<f64> {
    break_points_u(sc).into_iter().map(|u| sc.to_t(u)).filter(|t| t.is_finite()).collect()
}

/// The break points and the guesses of p from p shifted to c, p(t) ∝ q(2^K·(t − c)) for
/// c = M/2^K: a far ray's roots are a tight cluster relative to their size (1.2·10⁶ ± 0.3),
/// where the f64 solvers on p′'s rounded coefficients cannot separate them; around c they
/// are far apart. The shift is exact (integers); the break points and guesses map back to
/// t rounded, which only moves them by an ulp of t.
pub fn shifted(p: &crate::numeric::exact::IPoly, c: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    use num_bigint::BigInt;
    let d = crate::numeric::exact::Dyadic::from_f64(c);
    let n = crate::numeric::exact::degree(p);
    let k = usize::try_from(d.k).ok().filter(|k| *k <= 4000)?;
    // r(σ) = Σ pᵢ 2^{K(n−i)} σⁱ = 2^{Kn} p(σ/2^K), then q(σ) = r(σ + M) (Taylor shift).
    let mut q: Vec<BigInt> = (0..=n).map(|i| &p[i] << (k * (n - i))).collect();
    for i in 0..n {
        for j in (i..n).rev() {
            let t = &q[j + 1] * &d.m;
            q[j] += t;
        }
    }
    let q = crate::numeric::exact::trim(q);
    let sq = Scaled::new(&q)?;
    let back = |sigma: f64| c + super::sign::pow2(sigma, -(k as i64));
    let breaks: Vec<f64> = break_points_u(&sq).into_iter().map(|u| back(sq.to_t(u))).filter(|t| t.is_finite()).collect();
    let guesses: Vec<f64> = super::guesses_u(&sq).into_iter().map(|u| back(sq.to_t(u))).filter(|t| t.is_finite()).collect();
    let mut breaks = breaks;
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    Some((breaks, guesses))
}

/// The break points in u (p's scaled variable), unsorted.
fn break_points_u(sc: &Scaled) -> Vec<f64> {
    let n = sc.n;
    if n < 2 {
        return vec![];
    }
    // p′'s coefficients as double-doubles: i·hiᵢ and its rounding error, plus i·loᵢ.
    let d: Vec<f64> = (1..=n).map(|i| i as f64 * sc.hi[i]).collect();
    let dl: Vec<f64> = (1..=n).map(|i| crate::numeric::eft::two_prod(i as f64, sc.hi[i]).1 + i as f64 * sc.lo[i]).collect();
    let roots = match n - 1 {
        1 => vec![-d[0] / d[1]],
        m => {
            use crate::solver::builtin::{CUBIC_BLINN, QUADRATIC_STABLE};
            let solver = if m == 2 { QUADRATIC_STABLE } else { CUBIC_BLINN };
            solver.try_solve_exact_degree(&d).map(|r| r.real).unwrap_or_default()
        }
    };
    let mut u: Vec<f64> = roots.into_iter().map(|u| polish(&d, &dl, u)).filter(|u| u.is_finite()).collect();
    u.sort_by(f64::total_cmp);
    u.dedup();
    u
}

/// The pieces (l, r) that change sign, with the sign at l: ±∞ ends as ∓f64::MAX checked
/// (a root beyond the f64 range is undecided).
pub fn pieces(sc: &Scaled, breaks: &[f64]) -> Result<Vec<(f64, f64, i8)>, Undecided> {
    let lead = if sc.hi[sc.n] > 0.0 { 1 } else { -1 };
    let at_minus_inf = if sc.n.is_multiple_of(2) { lead } else { -lead };
    let mut pts = Vec::with_capacity(breaks.len() + 2);
    pts.push((-f64::MAX, at_minus_inf));
    for &b in breaks {
        if b > -f64::MAX && b < f64::MAX {
            pts.push((b, sc.sign(b)));
        }
    }
    pts.push((f64::MAX, lead));
    // The signs at ∓MAX must be those at ∓∞, or a root lies beyond.
    if sc.sign(-f64::MAX) != at_minus_inf || sc.sign(f64::MAX) != lead {
        return Err(Undecided::Certify);
    }
    if pts.iter().any(|(_, s)| *s == 0) {
        return Err(Undecided::Certify);
    }
    Ok(pts.windows(2).filter(|w| w[0].1 != w[1].1).map(|w| (w[0].0, w[1].0, w[0].1)).collect())
}

/// The correctly rounded root in (l, r), sign sl at l and −sl at r, starting from `guess`.
pub fn round_in(sc: &Scaled, mut lo: f64, mut hi: f64, sl: i8, guess: Option<f64>) -> Result<Rounded, Undecided> {
    let mid = |a: i64, b: i64| ((a as i128 + b as i128) / 2) as i64;
    let g = guess.filter(|g| *g > lo && *g < hi).unwrap_or_else(|| from_key(mid(key(lo), key(hi))));
    // Probe g, then gallop away from it toward the root, then bisect.
    let probe = |x: f64| -> i8 { sc.sign(x) };
    let at = |x: f64, lo: &mut f64, hi: &mut f64| -> Option<Rounded> {
        let s = probe(x);
        if s == 0 {
            return Some(Rounded { t: x, side: 0 });
        }
        if s == sl {
            *lo = x;
        } else {
            *hi = x;
        }
        None
    };
    if g > lo && g < hi {
        if let Some(r) = at(g, &mut lo, &mut hi) {
            return Ok(r);
        }
        let kg = key(g);
        let up = lo == g; // the root is above g
        let mut step = 1i64;
        while step < (1 << 60) {
            let k = if up { kg.saturating_add(step) } else { kg.saturating_sub(step) };
            if k <= key(lo) || k >= key(hi) {
                break;
            }
            if let Some(r) = at(from_key(k), &mut lo, &mut hi) {
                return Ok(r);
            }
            if (up && hi == from_key(k)) || (!up && lo == from_key(k)) {
                break;
            }
            step *= 2;
        }
    }
    loop {
        let (klo, khi) = (key(lo), key(hi));
        if khi as i128 - klo as i128 <= 1 {
            break;
        }
        let m = from_key(mid(klo, khi));
        if let Some(r) = at(m, &mut lo, &mut hi) {
            return Ok(r);
        }
    }
    // Adjacent a = lo < b = hi, the root between: the midpoint decides the rounding.
    debug_assert!(next_up(lo) == hi || (lo == 0.0 && hi == next_up(0.0)) || next_down(hi) == lo);
    match sc.sign_mid(lo, hi) {
        0 => Err(Undecided::Certify),
        s if s == sl => Ok(Rounded { t: hi, side: -1 }),
        _ => Ok(Rounded { t: lo, side: 1 }),
    }
}

/// The f64 the exact path writes for a root that rounds to `r.t`: a zero carries the sign
/// of the exact root (−0 for a tiny negative root, +0 for zero itself or a tiny positive one).
pub fn signed_zero(r: Rounded) -> f64 {
    if r.t == 0.0 {
        if r.side < 0 {
            -0.0
        } else {
            0.0
        }
    } else {
        r.t
    }
}

/// Newton on double-double coefficients (c + lo), p by compensated Horner: a guess moves
/// to within an ulp or so of a simple root (a starting point only: nothing trusts it).
pub fn polish(c: &[f64], lo: &[f64], mut x: f64) -> f64 {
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
