//! `quartic-fast`: the real roots of a quartic (§3.1 on the torus, degree 4) on the stack —
//! an early out, with an error bound, when there is no real root; otherwise Ferrari's
//! factorisation and one Newton step on each real root, kept only when an a-posteriori test
//! proves every root at the conditioning floor and none missing; the rest go to a robust
//! path ([`super::quartic_certify`]).
//!
//! Real roots only, as `roots-crate`: the early out decides that all four are complex
//! without computing them.

use super::quartic_certify::{alternates_sorted, polish_certified};
use super::{Degrees, Roots, Solver};
use crate::numeric::lanes::{Lane, Mask, F1, F2};

/// Ferrari's factorisation, then Newton, for the real roots of k₀ + k₁x + … + k₄x⁴:
///
/// 1. Monic and shifted, x = y − a/4: y⁴ + py² + qy + r ([`Depressed`]).
/// 2. No real root when the discriminant Δ(p, q, r) > 0 and (p > 0 or 64r − 16p² > 0),
///    each decided only beyond its rounding error ([`Depressed::has_no_real_root`]).
/// 3. Otherwise (y² + sy + u)(y² − sy + v) with s = √(2m) from the largest real root m of the
///    resolvent m³ + pm² + (p²/4 − r)m − q²/8 ([`resolvent_root`]), u, v = p/2 + m ∓ q/(2s),
///    each quadratic solved in its cancellation-free form. When q² ≤ ε²(|p|³ + |r|^{3/2})
///    (the biquadratic: s → 0 and q/(2s) would be 0/0), y² solves w² + pw + r = 0.
/// 4. Each real root x: one Newton step on the original coefficients, with its
///    Newton–Kantorovich certificate ([`super::quartic_certify`]): a real root of its own
///    within the floor. With the count (four roots, or two and Δ < 0, p′ alternating in sign),
///    the roots are returned; otherwise the quartic is solved by the robust path
///    (Aberth–Ehrlich, counted per thread: [`fallbacks_on_this_thread`]).
///
/// Steps 1–4 are written once over [`Lane`]: on `f64` here, and on two quartics at once in
/// [`super::quartic_lanes`], with the same bits in each lane.
pub struct QuarticFast;

/// At most four real roots, ascending, without a heap allocation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RealRoots4 {
    t: [f64; 4],
    n: usize,
}

impl RealRoots4 {
    /// The real roots found.
    pub fn as_slice(&self) -> &[f64] {
        &self.t[..self.n]
    }

    /// At most four roots, already ascending (the rest dropped).
    pub(super) fn from_sorted(t: &[f64]) -> RealRoots4 {
        let mut out = RealRoots4::default();
        for &x in t.iter().take(4) {
            out.t[out.n] = x;
            out.n += 1;
        }
        out
    }
}

/// y⁴ + py² + qy + r, the monic quartic shifted by x = y − shift, and the monic coefficients
/// it came from (the magnitudes of the terms each of p, q, r sums bound their rounding).
pub(super) struct Depressed<T> {
    pub(super) shift: T,
    pub(super) p: T,
    pub(super) q: T,
    pub(super) r: T,
    /// The monic coefficients of x³, x², x, 1, for the magnitudes ([`Depressed::mags`]).
    monic: [T; 4],
}

impl<T: Lane> Depressed<T> {
    #[inline(always)]
    pub(super) fn of(k: &[T; 5]) -> Depressed<T> {
        let s = T::splat;
        let inv = s(1.0) / k[4];
        let (a, b, c, d) = (k[3] * inv, k[2] * inv, k[1] * inv, k[0] * inv);
        let aa = a * a;
        Depressed {
            shift: s(0.25) * a,
            p: b - s(0.375) * aa,
            q: c - s(0.5) * a * b + s(0.125) * aa * a,
            r: d - s(0.25) * a * c + s(0.0625) * aa * b - s(3.0 / 256.0) * aa * aa,
            monic: [a, b, c, d],
        }
    }

    /// The magnitudes of the terms each of p, q, r sums (computed only when the early out
    /// needs them).
    #[inline(always)]
    fn mags(&self) -> (T, T, T) {
        let s = T::splat;
        let [a, b, c, d] = self.monic;
        let aa = a * a;
        (
            b.abs() + s(0.375) * aa,
            c.abs() + (s(0.5) * a * b).abs() + s(0.125) * aa * a.abs(),
            d.abs() + (s(0.25) * a * c).abs() + s(0.0625) * aa * b.abs() + s(3.0 / 256.0) * aa * aa,
        )
    }

    /// All four roots are complex: Δ = 256r³ − 128p²r² + 144pq²r − 27q⁴ + 16p⁴r − 4p³q² > 0
    /// (four distinct roots, all real or all complex) and p > 0 or 64r − 16p² > 0 (not all
    /// real) — each beyond its error bound; in doubt, false.
    #[inline(always)]
    pub(super) fn has_no_real_root(&self) -> T::Mask {
        self.real_count().0
    }

    /// What the discriminant proves about the real roots: (none — [`Depressed::has_no_real_root`];
    /// exactly two, both simple — Δ < 0 beyond its bound). Both false in doubt.
    ///
    /// The bound: a, b, c, d carry two roundings each, so to first order p, q, r are off by
    /// at most δp = 4ε·p_mag, δq = 8ε·q_mag, δr = 10ε·r_mag, and Δ by Σ |∂Δ/∂x|·δx (the
    /// partials bounded by the absolute values of their terms), plus 16ε times the
    /// magnitude of Δ's terms for its own evaluation; the sum is doubled twice for the
    /// second-order terms. The same for p and 64r − 16p². Where p, q, r are so uncertain
    /// that second order matters, the first-order bound is already of Δ's size, and the
    /// test falls through to Ferrari, which decides the count itself.
    #[inline(always)]
    pub(super) fn real_count(&self) -> (T::Mask, T::Mask) {
        let s = T::splat;
        let (p, q, r) = (self.p, self.q, self.r);
        let (pp, qq, rr) = (p * p, q * q, r * r);
        let disc = s(256.0) * rr * r - s(128.0) * pp * rr + s(144.0) * p * qq * r - s(27.0) * qq * qq + s(16.0) * pp * pp * r
            - s(4.0) * pp * p * qq;
        let mags = self.mags();
        // Most often |Δ| clears a cheaper bound that is never below the margin
        // ([`Depressed::margin_cap`]); the margin itself is computed only where it does not.
        let size = disc.abs();
        let clear = size.gt(Self::margin_cap(mags));
        let doubt = !clear & size.gt(s(0.0));
        let beyond = if doubt.any() { clear | (doubt & size.gt(self.margin(mags))) } else { clear };
        let positive = beyond & disc.gt(s(0.0));
        let two = beyond & disc.lt(s(0.0));
        if !positive.any() {
            return (positive, two);
        }
        let eps = f64::EPSILON;
        let (p_mag, r_mag) = (mags.0, mags.2);
        let (dp, dr) = (s(4.0 * eps) * p_mag, s(10.0 * eps) * r_mag);
        let ap = p.abs();
        let dd = s(64.0) * r - s(16.0) * pp;
        let dd_margin = s(4.0) * (s(64.0) * dr + s(32.0) * ap * dp) + s(16.0 * eps) * (s(64.0) * r.abs() + s(16.0) * pp);
        (positive & (p.gt(s(4.0) * dp) | dd.gt(dd_margin)), two)
    }

    /// Δ's error bound (see [`Depressed::has_no_real_root`]) from the magnitudes of p, q, r.
    #[inline(always)]
    fn margin(&self, (p_mag, q_mag, r_mag): (T, T, T)) -> T {
        let s = T::splat;
        let eps = f64::EPSILON;
        let (p, q, r) = (self.p, self.q, self.r);
        let (pp, qq, rr) = (p * p, q * q, r * r);
        let (dp, dq, dr) = (s(4.0 * eps) * p_mag, s(8.0 * eps) * q_mag, s(10.0 * eps) * r_mag);
        let (ap, aq, ar) = (p.abs(), q.abs(), r.abs());
        let gp = s(256.0) * ap * rr + s(144.0) * qq * ar + s(64.0) * pp * ap * ar + s(12.0) * pp * qq;
        let gq = aq * (s(288.0) * ap * ar + s(108.0) * qq + s(8.0) * pp * ap);
        let gr = s(768.0) * rr + s(256.0) * pp * ar + s(144.0) * ap * qq + s(16.0) * pp * pp;
        let terms = delta_terms(ap, ar, (pp, qq, rr));
        s(4.0) * (gp * dp + gq * dq + gr * dr) + s(16.0 * eps) * terms
    }

    /// A cap on [`Depressed::margin`] in a third of its operations: 256ε·T, T the absolute
    /// values of Δ's terms at the magnitudes (p_mag, q_mag, r_mag) ≥ (|p|, |q|, |r|). Each
    /// gₓ·δx in the margin is, term by term, (weight of x: 4, 8, 10)·ε·(its degree in x) times
    /// a term of T, and 4·Σ weight·degree ≤ 4·32 over Δ's terms (q⁴: 8·4); with the 16ε of
    /// the evaluation, 144ε·T; 256ε leaves room for the rounding of both bounds. Test:
    /// `the_margin_cap_is_never_below_the_margin`.
    #[inline(always)]
    fn margin_cap((pm, qm, rm): (T, T, T)) -> T {
        let s = T::splat;
        s(256.0 * f64::EPSILON) * delta_terms(pm, rm, (pm * pm, qm * qm, rm * rm))
    }
}

/// The absolute values of Δ's six terms, summed, at |p|, |r| (and p², q², r²): the
/// magnitude of Δ's evaluation.
#[inline(always)]
fn delta_terms<T: Lane>(ap: T, ar: T, (pp, qq, rr): (T, T, T)) -> T {
    let s = T::splat;
    s(256.0) * rr * ar + s(128.0) * pp * rr + s(144.0) * ap * qq * ar + s(27.0) * qq * qq + s(16.0) * pp * pp * ar + s(4.0) * pp * ap * qq
}

/// The depressed form m = t − a/3, t³ + Pt + Q = 0 of m³ + am² + bm + c, and Cardano's
/// discriminant Q²/4 + P³/27 (> 0: one real root).
#[inline(always)]
pub(super) fn resolvent_depressed<T: Lane>(a: T, b: T, c: T) -> (T, T, T) {
    let s = T::splat;
    let p = b - a * a * s(1.0 / 3.0);
    let q = s(2.0) * a * a * a * s(1.0 / 27.0) - a * b * s(1.0 / 3.0) + c;
    (p, q, s(0.25) * q * q + p * p * p * s(1.0 / 27.0))
}

/// Cardano's root m of m³ + am² + bm + c from its depressed form (P, Q, disc > 0), without
/// cancellation: u = ∛(−Q/2 − sgn(Q)√disc) and v = −P/(3u) give t = u + v, which cancels
/// only when P > 0 (u, v of opposite signs); there t = −Q/(t² + P) = −Q/(u² + v² + P/3),
/// a sum of positive terms. m = t − a/3 cancels only when |m| ≪ |a|/3; there m is the
/// product of the roots −c over the complex pair's |m₂|² = (t/2 + a/3)² + ¾(u − v)², which
/// does not cancel either (t ≈ a/3 there). So no Newton step is needed.
#[inline(always)]
pub(super) fn cardano<T: Lane>(a: T, c: T, p: T, q: T, disc: T) -> T {
    let s = T::splat;
    let u = cbrt(s(-0.5) * q - disc.sqrt().copysign(q));
    let v = T::select(u.eq(s(0.0)), s(0.0), -(p / (s(3.0) * u)));
    let t = u + v;
    let t_cancels = t.abs().lt(s(0.25) * u.abs());
    let t = if t_cancels.any() { T::select(t_cancels, -q / (u * u + v * v + p * s(1.0 / 3.0)), t) } else { t };
    let a3 = a * s(1.0 / 3.0);
    let m = t - a3;
    let m_cancels = m.abs().lt(s(0.25) * a3.abs());
    if !m_cancels.any() {
        return m;
    }
    let (re, im) = (s(0.5) * t + a3, u - v);
    T::select(m_cancels, -c / (re * re + s(0.75) * im * im), m)
}

/// The largest real root of m³ + am² + bm + c. With one real root (a positive Cardano
/// discriminant), [`cardano`]. With three, Viète's 2ρ·cos(θ/3), refined by Newton (θ near
/// π loses half the digits).
#[inline]
fn resolvent_root<T: Lane<Mask = bool>>(a: T, b: T, c: T) -> T {
    let (p, q, disc) = resolvent_depressed(a, b, c);
    if disc.gt(T::splat(0.0)) {
        return cardano(a, c, p, q, disc);
    }
    newton3(a, b, c, viete(a, p, q), true)
}

/// Viète's largest root 2ρ·cos(θ/3) − a/3 of m³ + am² + bm + c from its depressed form
/// (P, Q, Cardano's discriminant ≤ 0: three real roots), ρ = √(−P/3), cos θ = −Q/(2ρ³).
/// At ρ = 0 (P = 0, so Q = 0 too up to rounding: a triple root, as for the resolvent of
/// x⁴ − x³, whose roots 0, 0, 0, 1 pair alike) cos θ would be 0/0; there t = ∛(−Q).
#[inline(always)]
pub(super) fn viete<T: Lane>(a: T, p: T, q: T) -> T {
    let s = T::splat;
    let rho = (-p * s(1.0 / 3.0)).sqrt();
    let rho3 = rho * rho * rho;
    let cos = s(-0.5) * q / rho3;
    // f64::clamp(−1, 1): a NaN stays NaN.
    let cos = T::select(cos.lt(s(-1.0)), s(-1.0), T::select(cos.gt(s(1.0)), s(1.0), cos));
    let t = s(2.0) * rho * cos.map(|c| (c.acos() * (1.0 / 3.0)).cos());
    let triple = rho3.eq(s(0.0));
    let t = if triple.any() { T::select(triple, cbrt(-q), t) } else { t };
    t - a * s(1.0 / 3.0)
}

/// Two Newton steps on m³ + am² + bm + c from m in the lanes of `active` (each lane stops at
/// a zero value or derivative, or a step that leaves the finite numbers).
#[inline(always)]
pub(super) fn newton3<T: Lane>(a: T, b: T, c: T, mut m: T, active: T::Mask) -> T {
    let s = T::splat;
    let mut go = active;
    for _ in 0..2 {
        if !go.any() {
            break;
        }
        let f = ((m + a) * m + b) * m + c;
        let df = (s(3.0) * m + s(2.0) * a) * m + b;
        go = go & !(df.eq(s(0.0)) | f.eq(s(0.0)));
        let next = m - f / df;
        go = go & next.is_finite();
        m = T::select(go, next, m);
    }
    m
}

/// ∛x: the binary exponent divided by three on the bits (Kahan's constant, within 3.2 %),
/// then two Halley steps (cubic convergence: 3e-2 → 3e-5 → 3e-14, below the 1e-13 the
/// resolvent needs before the Newton steps on the roots). Zero, subnormals and infinities
/// go to the library's cbrt.
#[inline(always)]
fn cbrt<T: Lane>(x: T) -> T {
    let s = T::splat;
    let ax = x.abs();
    let mut y = ax.map(|v| f64::from_bits(v.to_bits() / 3 + 0x2A9F_7893_782D_A1CE));
    for _ in 0..2 {
        let y3 = y * y * y;
        y = y * ((y3 + s(2.0) * ax) / (s(2.0) * y3 + ax));
    }
    let normal = ax.ge(s(f64::MIN_POSITIVE)) & ax.lt(s(f64::INFINITY));
    let y = y.copysign(x);
    if normal.all() {
        return y;
    }
    // The library only in the lanes that need it (a NaN stays a NaN either way).
    T::from_fn(|i| {
        let (x, y) = (x.lane(i), y.lane(i));
        if normal.lane(i) || x.is_nan() {
            y
        } else {
            x.cbrt()
        }
    })
}

/// The discriminant b² − 4c of y² + by + c.
#[inline(always)]
pub(super) fn quadratic_disc<T: Lane>(b: T, c: T) -> T {
    b * b - T::splat(4.0) * c
}

/// The roots of y² + by + c from its discriminant d (real where d ≥ 0): the larger in
/// magnitude by the formula, the other from the product c.
#[inline(always)]
pub(super) fn quadratic_roots<T: Lane>(b: T, c: T, d: T) -> (T, T) {
    let s = T::splat;
    let h = s(-0.5) * (b + d.sqrt().copysign(b));
    let zero = h.eq(s(0.0));
    (T::select(zero, s(0.0), h), T::select(zero, s(0.0), c / h))
}

/// The real roots of y² + by + c, appended (the square root only where d ≥ 0).
#[inline]
fn quadratic(b: f64, c: f64, out: &mut RealRoots4) {
    let d = quadratic_disc(b, c);
    if d >= 0.0 {
        let (x1, x2) = quadratic_roots(b, c, d);
        out.t[out.n] = x1;
        out.t[out.n + 1] = x2;
        out.n += 2;
    }
}

/// [`QuarticFast`]'s early out: true when all four roots of k₀ + k₁x + … + k₄x⁴ (k₄ ≠ 0)
/// are complex beyond the rounding of the test; false when not, or in doubt.
#[inline]
pub fn certainly_no_real_root(k: &[f64; 5]) -> bool {
    Depressed::of(k).has_no_real_root()
}

/// The real roots of k₀ + k₁x + … + k₄x⁴ (k₄ ≠ 0), ascending — [`QuarticFast`]'s steps,
/// without the checks and scaling of [`Solver::solve`]: the caller keeps the coefficients in
/// range (as [`super::plain`] does).
#[inline]
pub fn real_roots(k: &[f64; 5]) -> RealRoots4 {
    match certified_roots(k) {
        Some(r) => r,
        None => fallback(k),
    }
}

/// The fast path alone, without its a-posteriori test or the robust path: Ferrari's real
/// roots, each Newton-stepped, ascending. For the tests and the count of what the test catches
/// (`quartic-fast` never returns these unproved).
pub fn real_roots_unproved(k: &[f64; 5]) -> RealRoots4 {
    fast_path::<false>(k).unwrap_or_default()
}

/// Ferrari's real roots, each Newton-stepped, when the a-posteriori test proves them all at
/// the floor and none missing ([`super::quartic_certify`]); None in doubt.
#[inline]
fn certified_roots(k: &[f64; 5]) -> Option<RealRoots4> {
    fast_path::<true>(k)
}

/// [`certified_roots`], or with `PROVE` false the same roots unproved.
#[inline(always)]
fn fast_path<const PROVE: bool>(k: &[f64; 5]) -> Option<RealRoots4> {
    // On [`F1`]: f64's bits, without the vectorizer's shuffles in the chain.
    let dep = Depressed::of(&k.map(F1));
    let mut out = RealRoots4::default();
    let (none, two) = dep.real_count();
    if none {
        return Some(out);
    }
    let (p, q, r) = (dep.p, dep.q, dep.r);
    let m = resolvent_root(p, F1(0.25) * p * p - r, F1(-0.125) * q * q);
    let s = (F1(2.0) * m).sqrt();
    let biquadratic = biquadratic(p, q, r, s);
    let (p, q, r, m, s) = (p.0, q.0, r.0, m.0, s.0);
    if biquadratic {
        // Biquadratic: y² = w, w² + pw + r = 0; the real roots ±√w of each w ≥ 0.
        let mut w = RealRoots4::default();
        quadratic(p, r, &mut w);
        for &w in w.as_slice().iter().filter(|w| **w >= 0.0) {
            let y = w.sqrt();
            out.t[out.n] = -y;
            out.t[out.n + 1] = y;
            out.n += 2;
        }
    } else {
        // Both quadratics in one pair of lanes: y² ± sy + (p/2 + m ∓ q/(2s)).
        let h = 0.5 * q / s;
        let b = F2::from_fn(|i| if i == 0 { s } else { -s });
        let c = F2::splat(0.5 * p + m) + F2::from_fn(|i| if i == 0 { -h } else { h });
        let d = quadratic_disc(b, c);
        let (x1, x2) = quadratic_roots(b, c, d);
        for i in 0..2 {
            if d.lane(i) >= 0.0 {
                out.t[out.n] = x1.lane(i);
                out.t[out.n + 1] = x2.lane(i);
                out.n += 2;
            }
        }
    }
    // Four real roots are all there are; two only when Δ < 0 proves the others complex.
    if PROVE && !(out.n == 4 || (out.n == 2 && two)) {
        return None;
    }
    step_and_prove::<PROVE>(k, &mut out, dep.shift.0).then_some(out)
}

/// One Newton step on each root of `out` (given as x + shift), in pairs, one pair per [`F2`]
/// (the same bits as one at a time), then ascending; with `PROVE`, whether the test proves
/// them all ([`super::quartic_certify`]: each root's certificate, p′ alternating).
#[inline(always)]
fn step_and_prove<const PROVE: bool>(k: &[f64; 5], out: &mut RealRoots4, shift: f64) -> bool {
    let kk = k.map(F2::splat);
    let shift = F2::splat(shift);
    let mut slope = [0.0; 4];
    for (pair, d) in out.t[..out.n].chunks_exact_mut(2).zip(slope.chunks_exact_mut(2)) {
        let (x, ok, dx) = polish_certified(&kk, F2::from_fn(|i| pair[i]) - shift);
        if PROVE && !ok.all() {
            return false;
        }
        pair.copy_from_slice(&[x.lane(0), x.lane(1)]);
        d.copy_from_slice(&[dx.lane(0), dx.lane(1)]);
    }
    // Ascending, the slopes alike: a compare-and-swap network for two or four.
    let t = &mut out.t;
    let mut cs = |i: usize, j: usize| {
        if t[j] < t[i] {
            t.swap(i, j);
            slope.swap(i, j);
        }
    };
    match out.n {
        2 => cs(0, 1),
        4 => [(0, 1), (2, 3), (0, 2), (1, 3), (1, 2)].into_iter().for_each(|(i, j)| cs(i, j)),
        _ => {}
    }
    !PROVE || alternates_sorted(&out.t[..out.n], &slope[..out.n], k[4])
}

thread_local! {
    /// The quartics this thread sent to the robust path ([`fallback`]).
    static FALLBACKS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// How many quartics this thread has sent to the robust path so far.
pub fn fallbacks_on_this_thread() -> u64 {
    FALLBACKS.with(std::cell::Cell::get)
}

/// The robust path for a quartic the test did not pass: Aberth–Ehrlich's real roots (a
/// multiple real root as real roots within its floor), on the quartic scaled exactly once per
/// group of root magnitudes ([`super::quartic_wide`]). Counted per thread
/// ([`fallbacks_on_this_thread`]). (Tried first: `quartic-odm`'s roots, stepped and proved by
/// the same test: on close-pair and clustered they prove no more than Ferrari's, and cost
/// 0.3 µs more each: dropped.)
#[cold]
#[inline(never)]
pub(super) fn fallback(k: &[f64; 5]) -> RealRoots4 {
    FALLBACKS.with(|c| c.set(c.get() + 1));
    RealRoots4::from_sorted(&super::quartic_wide::real_roots_by_magnitude(k))
}

/// Where Ferrari's factors are unusable: q² ≤ ε²(|p|³ + |r|^{3/2}), q below rounding against
/// p and r (no powf), so s → 0 and q/(2s) would be 0/0; or s = √(2m) is not a positive
/// finite number. The first test is a cheaper sufficient one for "not negligible"
/// (|r|^{3/2} ≤ |r| + r²); the answer is the second test's.
#[inline(always)]
pub(super) fn biquadratic<T: Lane>(p: T, q: T, r: T, s: T) -> T::Mask {
    let e2 = T::splat(f64::EPSILON * f64::EPSILON);
    let (p3, ar, qq) = (p * p * p.abs(), r.abs(), q * q);
    let maybe = !qq.gt(e2 * (p3 + ar + ar * ar));
    let negligible = if maybe.any() { maybe & qq.le(e2 * (p3 + ar * ar.sqrt())) } else { maybe };
    negligible | !s.gt(T::splat(0.0)) | !s.is_finite()
}

impl Solver for QuarticFast {
    fn name(&self) -> &'static str {
        "quartic-fast"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(4)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let k: &[f64; 5] = k.try_into().expect("degree 4");
        Roots { real: real_roots(k).as_slice().to_vec(), complex: vec![] }
    }
    /// A quartic that is not plain even after the exact scaling ([`super::scale_for_solving`]:
    /// its coefficients span more than 2^960, roots over ~100 decades), or that the scaling
    /// makes plain only by pushing a coefficient into the subnormals, goes to the robust path
    /// as given: it scales once per group of root magnitudes, since one scaling would put its
    /// smallest roots below the subnormals.
    fn solve_as_given(&self, c: &[f64]) -> Option<Roots> {
        let k = super::quartic_wide::wide_quartic(c)?;
        Some(Roots { real: fallback(&k).as_slice().to_vec(), complex: vec![] })
    }
    fn quartic_lanes(&self) -> Option<super::QuarticLanes> {
        Some(super::quartic_real_roots_x2)
    }
    fn fallbacks_so_far(&self) -> Option<u64> {
        Some(fallbacks_on_this_thread())
    }
    fn quartic_real_roots(&self, k: &[f64; 5]) -> Option<RealRoots4> {
        // Solved first, tested after: `plain` reads the coefficients in vector loads, which
        // stall on the caller's scalar stores just made (the torus path's); by the end of
        // the solve they have landed. Solving coefficients that are not plain does no harm.
        let r = real_roots(k);
        super::plain(k).then_some(r)
    }
}

#[cfg(test)]
#[path = "tests_quartic_fast.rs"]
mod tests;
