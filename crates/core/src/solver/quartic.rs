//! Quartics a t⁴ + b t³ + c t² + d t + e.

use super::quadratic::discriminant_fma;
use super::{Degrees, Roots, Solver};
use nalgebra::Complex;
use std::f64::consts::PI;

type C64 = Complex<f64>;

/// The textbook Ferrari method: depress (t = y − b/4a), solve the resolvent cubic
/// 8m³ + 8pm² + (2p² − 8r)m − q² = 0 by Cardano for its largest real root m, and split
/// y⁴ + py² + qy + r into y² ± √(2m) y + p/2 + m ∓ q/(2√(2m)), each solved by the
/// textbook quadratic formula.
pub struct QuarticFerrari;

fn quadratic_textbook(b: f64, c: f64) -> [C64; 2] {
    // y² + b y + c
    let d = b * b - 4.0 * c;
    if d >= 0.0 {
        let s = d.sqrt();
        [C64::new((-b - s) / 2.0, 0.0), C64::new((-b + s) / 2.0, 0.0)]
    } else {
        let s = (-d).sqrt();
        [C64::new(-b / 2.0, s / 2.0), C64::new(-b / 2.0, -s / 2.0)]
    }
}

fn largest_real_cubic_root(a2: f64, a1: f64, a0: f64) -> f64 {
    // m³ + a2 m² + a1 m + a0, by Cardano/Viète.
    let r = super::CubicCardano.solve_exact_degree(&[a0, a1, a2, 1.0]);
    r.real.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// The quartic k (lowest first, degree 4) made monic and shifted, x = y − a/4, to
/// y⁴ + py² + qy + r: (a/4, p, q, r).
pub(super) fn depressed(k: &[f64]) -> (f64, f64, f64, f64) {
    let (a, b, c, d) = (k[3] / k[4], k[2] / k[4], k[1] / k[4], k[0] / k[4]);
    let p = b - 3.0 * a * a / 8.0;
    let q = c - a * b / 2.0 + a * a * a / 8.0;
    let r = d - a * c / 4.0 + a * a * b / 16.0 - 3.0 * a * a * a * a / 256.0;
    (a / 4.0, p, q, r)
}

fn to_roots(z: &[C64]) -> Roots {
    let v: Vec<(f64, f64)> = z.iter().map(|c| (c.re, c.im)).collect();
    Roots::from_complex(&v)
}

impl Solver for QuarticFerrari {
    fn name(&self) -> &'static str {
        "quartic-ferrari"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(4)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let (shift, p, q, r) = depressed(k);
        let ys: Vec<C64> = if q == 0.0 {
            // Biquadratic: y² = z, z² + p z + r = 0.
            quadratic_textbook(p, r).iter().flat_map(|z| [z.sqrt(), -z.sqrt()]).collect()
        } else {
            let m = largest_real_cubic_root(p, p * p / 4.0 - r, -q * q / 8.0);
            let s = (2.0 * m).sqrt();
            let mut v = quadratic_textbook(s, p / 2.0 + m - q / (2.0 * s)).to_vec();
            v.extend(quadratic_textbook(-s, p / 2.0 + m + q / (2.0 * s)));
            v
        };
        let xs: Vec<C64> = ys.iter().map(|y| y - shift).collect();
        to_roots(&xs)
    }
}

/// Orellana & De Michele, ACM TOMS Algorithm 1010 (2020): factor the monic quartic into
/// two quadratics (x² + α₁x + β₁)(x² + α₂x + β₂) through an LDLᵀ decomposition whose free
/// parameter φ₀ is the dominant root of a depressed cubic, choose among the algebraically
/// equivalent expressions for each factor coefficient the one with the smallest backward
/// error, refine (α₁, β₁, α₂, β₂) by Newton–Raphson on the four coefficient equations, and
/// solve the two quadratics stably. Coefficients are rescaled when φ₀ overflows.
pub struct QuarticOdm;

const EPS: f64 = f64::EPSILON;

fn maxf2() -> f64 {
    f64::MAX.sqrt() / 10.0
}
fn maxf3() -> f64 {
    f64::MAX.cbrt() / 10.0
}
fn quartic_rescale() -> f64 {
    f64::MAX.powf(0.25) / 1.618034
}
fn cubic_rescale() -> f64 {
    f64::MAX.cbrt() / 1.618034
}

/// The dominant (largest |x|) real root of x³ + g x + h (TOMS 1010 §2.2).
fn dominant_root(g: f64, h: f64) -> f64 {
    let q = -g / 3.0;
    let r = 0.5 * h;
    if q.abs() > maxf3() || r.abs() > maxf2() {
        return dominant_root_large(g, h);
    }
    let (q3, r2) = (q * q * q, r * r);
    if r2 < q3 {
        let theta = (r / q3.sqrt()).clamp(-1.0, 1.0).acos();
        let s = -2.0 * q.sqrt();
        if theta < PI / 2.0 {
            s * (theta / 3.0).cos()
        } else {
            s * ((theta + 2.0 * PI) / 3.0).cos()
        }
    } else {
        let a = -r.signum() * (r.abs() + (r2 - q3).sqrt()).cbrt();
        let b = if a == 0.0 { 0.0 } else { q / a };
        a + b
    }
}

/// The same for very large g, h, written with ratios so nothing overflows.
fn dominant_root_large(g: f64, h: f64) -> f64 {
    let q = -g / 3.0;
    let r = 0.5 * h;
    if r == 0.0 {
        return if g <= 0.0 { (-g).sqrt() } else { 0.0 };
    }
    let kk = if q.abs() < r.abs() {
        let qr = q / r;
        1.0 - q * qr * qr
    } else {
        let rq = r / q;
        q.signum() * (rq * rq / q - 1.0)
    };
    if kk < 0.0 {
        let sq = q.sqrt();
        let theta = ((r / q.abs()) / sq).clamp(-1.0, 1.0).acos();
        if theta < PI / 2.0 {
            -2.0 * sq * (theta / 3.0).cos()
        } else {
            -2.0 * sq * ((theta + 2.0 * PI) / 3.0).cos()
        }
    } else {
        let a = if q.abs() < r.abs() {
            -r.signum() * (r.abs() * (1.0 + kk.sqrt())).cbrt()
        } else {
            -r.signum() * (r.abs() + q.abs().sqrt() * q.abs() * kk.sqrt()).cbrt()
        };
        let b = if a == 0.0 { 0.0 } else { q / a };
        a + b
    }
}

/// φ₀: the dominant root of the shifted, depressed resolvent cubic, refined by Newton.
fn phi0(a: f64, b: f64, c: f64, d: f64, scaled: bool) -> f64 {
    let disc = 9.0 * a * a - 24.0 * b;
    let s = if disc > 0.0 {
        let dr = disc.sqrt();
        if a > 0.0 {
            -2.0 * b / (3.0 * a + dr)
        } else {
            -2.0 * b / (3.0 * a - dr)
        }
    } else {
        -a / 4.0
    };
    let aq = a + 4.0 * s;
    let bq = b + 3.0 * s * (a + 2.0 * s);
    let cq = c + s * (2.0 * b + s * (3.0 * a + 4.0 * s));
    let dq = d + s * (c + s * (b + s * (a + s)));
    let gg = bq * bq / 9.0;
    let hh = aq * cq;
    let mut g = hh - 4.0 * dq - 3.0 * gg;
    let mut h = (8.0 * dq + hh - 2.0 * gg) * bq / 3.0 - cq * cq - dq * aq * aq;
    let mut x = dominant_root(g, h);
    if !x.is_finite() {
        x = dominant_root_large(g, h);
        if !x.is_finite() && scaled {
            let rf = cubic_rescale();
            let (aqs, bqs, cqs) = (aq / rf, bq / rf, cq / rf);
            let ggs = bqs * bqs / 9.0;
            let hhs = aqs * cqs;
            let dqs = dq / (rf * rf);
            g = hhs - 4.0 * dqs - 3.0 * ggs;
            h = (8.0 * dqs + hhs - 2.0 * ggs) * bqs / 3.0 - cqs * (cqs / rf) - (dq / rf) * aqs * aqs;
            x = dominant_root(g, h);
            if !x.is_finite() {
                x = dominant_root_large(g, h);
            }
            x *= rf;
            return x;
        }
    }
    refine_cubic_root(g, h, x)
}

/// Newton on x³ + g x + h from x, run only when the residual exceeds ε times the size of
/// its terms; a step that does not reduce |residual| is undone (TOMS 1010 §2.2).
fn refine_cubic_root(g: f64, h: f64, mut x: f64) -> f64 {
    let mut f = x * (x * x + g) + h;
    let scale = (x * x * x).abs().max((g * x).abs()).max(h.abs());
    if f.abs() > EPS * scale {
        for _ in 0..8 {
            let df = 3.0 * x * x + g;
            if df == 0.0 {
                break;
            }
            let xold = x;
            x -= f / df;
            let fold = f;
            f = x * (x * x + g) + h;
            if f == 0.0 {
                break;
            }
            if f.abs() >= fold.abs() {
                x = xold;
                break;
            }
        }
    }
    x
}

fn rel(v: f64, target: f64) -> f64 {
    if target == 0.0 {
        v.abs()
    } else {
        ((v - target) / target).abs()
    }
}

/// Backward error of the LDLᵀ parameters (TOMS 1010 eq. 21).
fn err_ldlt(b: f64, c: f64, d: f64, d2: f64, l1: f64, l2: f64, l3: f64) -> f64 {
    rel(d2 + l1 * l1 + 2.0 * l3, b) + rel(2.0 * d2 * l2 + 2.0 * l1 * l3, c) + rel(d2 * l2 * l2 + l3 * l3, d)
}

/// Backward error of a real factorization on a, b, c (eq. 40) and on all four (eq. 53).
fn err_abc(a: f64, b: f64, c: f64, x: [f64; 4]) -> f64 {
    let [aq, bq, cq, dq] = x;
    rel(bq * cq + aq * dq, c) + rel(bq + aq * cq + dq, b) + rel(aq + cq, a)
}
fn err_abcd(a: f64, b: f64, c: f64, d: f64, x: [f64; 4]) -> f64 {
    rel(x[1] * x[3], d) + err_abc(a, b, c, x)
}
fn crel(v: C64, target: f64) -> f64 {
    if target == 0.0 {
        v.norm()
    } else {
        ((v - target) / target).norm()
    }
}
fn err_abcd_complex(a: f64, b: f64, c: f64, d: f64, x: [C64; 4]) -> f64 {
    let [aq, bq, cq, dq] = x;
    crel(bq * dq, d) + crel(bq * cq + aq * dq, c) + crel(bq + aq * cq + dq, b) + crel(aq + cq, a)
}

/// Newton–Raphson on the factor coefficients x = (α₁, β₁, α₂, β₂) for
/// F(x) = (β₁β₂ − d, β₁α₂ + α₁β₂ − c, β₁ + α₁α₂ + β₂ − b, α₁ + α₂ − a) (TOMS 1010 §2.3).
/// Keeps the iterate with the smallest absolute residual; stops when the relative one stops falling.
fn newton_factors(a: f64, b: f64, c: f64, d: f64, x0: [f64; 4]) -> [f64; 4] {
    let target = [d, c, b, a];
    let resid = |x: &[f64; 4]| [x[1] * x[3] - d, x[1] * x[2] + x[0] * x[3] - c, x[1] + x[0] * x[2] + x[3] - b, x[0] + x[2] - a];
    let norms = |f: &[f64; 4]| {
        let rel: f64 = f.iter().zip(target).map(|(fi, t)| if t == 0.0 { fi.abs() } else { (fi / t).abs() }).sum();
        let abs: f64 = f.iter().map(|v| v.abs()).sum();
        (rel, abs)
    };
    let mut x = x0;
    let mut f = resid(&x);
    let (mut errf, mut best_abs) = norms(&f);
    let mut best = x;
    if best_abs == 0.0 {
        return x;
    }
    for _ in 0..20 {
        let Some(dx) = newton_step(&x, &f) else { break };
        for (xi, di) in x.iter_mut().zip(dx.iter()) {
            *xi -= di;
        }
        f = resid(&x);
        let (e, ea) = norms(&f);
        if ea < best_abs {
            best_abs = ea;
            best = x;
        }
        if ea == 0.0 || e >= errf {
            break;
        }
        errf = e;
    }
    best
}

/// Solve J·dx = f for the Jacobian J of the factor equations at x = (α₁, β₁, α₂, β₂),
/// eliminating dα₂ = f₃ − dα₁ and solving the remaining 3×3 system by Cramer's rule.
fn newton_step(x: &[f64; 4], f: &[f64; 4]) -> Option<[f64; 4]> {
    let [a1, b1, a2, b2] = *x;
    let (g1, g2) = (f[1] - b1 * f[3], f[2] - a1 * f[3]);
    // Rows: (dα₁, dβ₁, dβ₂) coefficients and right-hand side.
    let m = [[0.0, b2, b1, f[0]], [b2 - b1, a2, a1, g1], [a2 - a1, 1.0, 1.0, g2]];
    let det3 = |c0: usize, c1: usize, c2: usize| {
        m[0][c0] * (m[1][c1] * m[2][c2] - m[1][c2] * m[2][c1]) - m[0][c1] * (m[1][c0] * m[2][c2] - m[1][c2] * m[2][c0])
            + m[0][c2] * (m[1][c0] * m[2][c1] - m[1][c1] * m[2][c0])
    };
    let det = det3(0, 1, 2);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let da1 = det3(3, 1, 2) / det;
    let db1 = det3(0, 3, 2) / det;
    let db2 = det3(0, 1, 3) / det;
    Some([da1, db1, f[3] - da1, db2])
}

/// Roots of x² + a x + b, stably (real coefficients).
fn quadratic_stable(a: f64, b: f64) -> [C64; 2] {
    let disc = discriminant_fma(1.0, a, b);
    if disc >= 0.0 {
        let div = if a >= 0.0 { -a - disc.sqrt() } else { -a + disc.sqrt() };
        let zmax = div / 2.0;
        let zmin = if zmax == 0.0 { 0.0 } else { b / zmax };
        [C64::new(zmax, 0.0), C64::new(zmin, 0.0)]
    } else {
        let s = (-disc).sqrt();
        [C64::new(-a / 2.0, s / 2.0), C64::new(-a / 2.0, -s / 2.0)]
    }
}

/// Roots of x² + a x + b with complex coefficients, avoiding cancellation.
fn quadratic_complex(a: C64, b: C64) -> [C64; 2] {
    let s = (a * a - b * 4.0).sqrt();
    let (z1, z2) = (-(a + s) * 0.5, -(a - s) * 0.5);
    let zmax = if z1.norm() > z2.norm() { z1 } else { z2 };
    let zmin = if zmax.norm() == 0.0 { C64::new(0.0, 0.0) } else { b / zmax };
    [zmax, zmin]
}

/// The candidate (d₂, l₂) pairs of the LDLᵀ factorization (TOMS 1010 eqs. 18–20): in exact
/// arithmetic, with φ₀ a root of the resolvent (δ₂² = 4 d₂ d₃), all are equal.
fn ldlt_candidates(d2_0: f64, del2: f64, d3_0: f64) -> Vec<(f64, f64)> {
    let mut cands = vec![];
    if d2_0 != 0.0 {
        cands.push((d2_0, del2 / (2.0 * d2_0)));
    }
    if del2 != 0.0 {
        let l2 = 2.0 * d3_0 / del2;
        if l2 != 0.0 {
            cands.push((del2 / (2.0 * l2), l2));
        }
        cands.push((d2_0, l2));
    }
    cands
}

/// The expressions for α₁ of (x² + α₁x + β₁)(x² + α₂x + β₂) = x⁴ + ax³ + bx² + cx + d from
/// the coefficients of c, b and a (TOMS 1010 eq. 40); in exact arithmetic all are equal.
/// By the symmetry of the two factors, α₂'s are the same with (β₂, α₁, β₁) for (β₁, α₂, β₂).
fn alpha1_candidates(a: f64, b: f64, c: f64, b1: f64, a2: f64, b2: f64) -> Vec<f64> {
    let mut v = vec![];
    if b2 != 0.0 {
        v.push((c - b1 * a2) / b2);
    }
    if a2 != 0.0 {
        v.push((b - b2 - b1) / a2);
    }
    v.push(a - a2);
    v
}

/// β₁β₂ = d: recompute the smaller |β| from the larger, which the sum/difference
/// l₃ ± … gave without cancellation (TOMS 1010 §2.4).
fn balance_betas(b1: f64, b2: f64, d: f64) -> (f64, f64) {
    if b2.abs() < b1.abs() {
        (b1, d / b1)
    } else if b2.abs() > b1.abs() {
        (d / b2, b2)
    } else {
        (b1, b2)
    }
}

/// Case III of TOMS 1010: d₂ is zero to √ε relative to the terms it was computed from,
/// so the d₂ = 0 factorization is tried as well.
fn d2_near_zero(d2: f64, b: f64, p0: f64, l1: f64) -> bool {
    d2.abs() <= EPS.sqrt() * ((2.0 * b / 3.0).abs() + p0.abs() + l1 * l1)
}

impl Solver for QuarticOdm {
    fn name(&self) -> &'static str {
        "quartic-odm"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(4)
    }
    /// TOMS 1010 rescales only when its φ₀ overflows; tiny coefficients (roots ≲ 1e-50)
    /// underflow inside it, so the roots are first scaled to magnitude ~1
    /// ([`super::with_root_scaling`]).
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        super::with_root_scaling(k, odm)
    }
}

/// The TOMS 1010 algorithm proper, on k (lowest first, k[4] ≠ 0).
pub(super) fn odm(k: &[f64]) -> Roots {
    let (mut a, mut b, mut c, mut d) = (k[3] / k[4], k[2] / k[4], k[1] / k[4], k[0] / k[4]);
    let mut rfact = 1.0;
    let mut p0 = phi0(a, b, c, d, false);
    if !p0.is_finite() {
        rfact = quartic_rescale();
        a /= rfact;
        b /= rfact * rfact;
        c /= rfact * rfact * rfact;
        d /= rfact * rfact * rfact * rfact;
        p0 = phi0(a, b, c, d, true);
    }
    let l1 = a / 2.0;
    let l3 = b / 6.0 + p0 / 2.0;
    let del2 = c - a * l3;
    let d2_0 = 2.0 * b / 3.0 - p0 - l1 * l1;
    let d3_0 = d - l3 * l3;
    let cands = ldlt_candidates(d2_0, del2, d3_0);
    let (d2, l2) = cands
        .iter()
        .copied()
        .min_by(|x, y| err_ldlt(b, c, d, x.0, l1, x.1, l3).total_cmp(&err_ldlt(b, c, d, y.0, l1, y.1, l3)))
        .unwrap_or((0.0, 0.0));

    enum Fact {
        Real([f64; 4], f64),
        Complex([C64; 4]),
        None,
    }
    let mut fact = if d2 < 0.0 {
        // Case I: real factors.
        let gam = (-d2).sqrt();
        let (mut aq, mut cq) = (l1 + gam, l1 - gam);
        let (bq, dq) = balance_betas(l3 + gam * l2, l3 - gam * l2, d);
        let pick = |vals: Vec<f64>, f: &dyn Fn(f64) -> [f64; 4]| {
            vals.into_iter().map(|v| (v, err_abc(a, b, c, f(v)))).min_by(|x, y| x.1.total_cmp(&y.1)).expect("at least one candidate")
        };
        let errmin;
        if aq.abs() < cq.abs() {
            let (best, e) = pick(alpha1_candidates(a, b, c, bq, cq, dq), &|x| [x, bq, cq, dq]);
            aq = best;
            errmin = e;
        } else {
            let (best, e) = pick(alpha1_candidates(a, b, c, dq, aq, bq), &|x| [aq, bq, x, dq]);
            cq = best;
            errmin = e;
        }
        Fact::Real([aq, bq, cq, dq], errmin)
    } else if d2 > 0.0 {
        // Case II: complex-conjugate factors.
        let gam = d2.sqrt();
        let (ac, bc) = (C64::new(l1, gam), C64::new(l3, gam * l2));
        Fact::Complex([ac, bc, ac.conj(), bc.conj()])
    } else {
        Fact::None
    };
    // Case III: d2 ≈ 0, try the d2 = 0 factorization and keep the better one.
    if matches!(fact, Fact::None) || d2_near_zero(d2, b, p0, l1) {
        let err0 = match &fact {
            Fact::Real(x, errmin) => rel(x[1] * x[3], d) + errmin,
            Fact::Complex(x) => err_abcd_complex(a, b, c, d, *x),
            Fact::None => f64::INFINITY,
        };
        let d3 = d - l3 * l3;
        let (alt, err1) = if d3 <= 0.0 {
            let s = (-d3).sqrt();
            let (bq1, dq1) = balance_betas(l3 + s, l3 - s, d);
            let x = [l1, bq1, l1, dq1];
            (Fact::Real(x, 0.0), err_abcd(a, b, c, d, x))
        } else {
            let bc = C64::new(l3, d3.sqrt());
            let x = [C64::new(l1, 0.0), bc, C64::new(l1, 0.0), bc.conj()];
            (Fact::Complex(x), err_abcd_complex(a, b, c, d, x))
        };
        if matches!(fact, Fact::None) || err1 < err0 {
            fact = alt;
        }
    }
    let mut z: Vec<C64> = match fact {
        Fact::Real(x, _) => {
            let [aq, bq, cq, dq] = newton_factors(a, b, c, d, x);
            let mut v = quadratic_stable(aq, bq).to_vec();
            v.extend(quadratic_stable(cq, dq));
            v
        }
        Fact::Complex([ac, bc, cc, dc]) => {
            let mut v = quadratic_complex(ac, bc).to_vec();
            v.extend(quadratic_complex(cc, dc));
            v
        }
        Fact::None => unreachable!("case III always yields a factorization"),
    };
    for zi in z.iter_mut() {
        *zi *= rfact;
    }
    to_roots(&z)
}

#[cfg(test)]
#[path = "tests_quartic_parts.rs"]
mod parts;
