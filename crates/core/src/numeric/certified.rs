//! The certified reference for F(L(t)) = 0 (§3.1): the f64 inputs are converted exactly to
//! integers (every f64 is a dyadic rational), F(L(t)) is composed exactly, and its real
//! roots in [t_min, t_max] are counted and isolated with Sturm sequences in exact integer
//! arithmetic (primitive pseudo-remainder sequences), after a square-free decomposition
//! (Yun) that gives each root's multiplicity. Each isolated root is refined until an
//! interval whose two ends round to the same f64 is certified by exact signs: the result is
//! the correctly rounded value of every real root of the f64 problem.

use crate::numeric::exact::{degree, derivative, exact_div, from_rational, gcd, prem, primitive, sign_at, Dyadic, IPoly};
use crate::numeric::poly::Poly1;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// A certified real root.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedRoot {
    /// The root rounded to the nearest f64.
    pub t: f64,
    /// Multiplicity as a root of F(L(t)).
    pub multiplicity: usize,
}

/// Why there is no certified answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertifyError {
    #[error("F(L(t)) is identically zero: the line lies on the surface")]
    /// F(L(t)) is the zero polynomial.
    IdenticallyZero,
    #[error("t range is empty or not a number: [{0}, {1}]")]
    /// The t range is empty or NaN: (t_min, t_max).
    BadRange(f64, f64),
    #[error("the root isolation did not finish in {0} bisections")]
    /// The isolation ran out of steps (the limit).
    TooManySteps(usize),
}

/// Most bisection steps of one isolation (roots 2⁻¹⁰⁷⁴ apart at 2¹⁰²⁴ need ~2100 levels per
/// root; degree ≤ 100 stays far below).
const MAX_ISOLATION_STEPS: usize = 1_000_000;

fn sub(a: &IPoly, b: &IPoly) -> IPoly {
    let neg: IPoly = b.iter().map(|c| -c).collect();
    crate::numeric::exact::add(a, &neg)
}

/// Yun's square-free decomposition over the integers: p ∝ Π fᵢ^i, as (i, fᵢ) for non-constant fᵢ.
pub fn square_free(p: &IPoly) -> Vec<(usize, IPoly)> {
    let mut out = vec![];
    let dp = derivative(p);
    let a0 = gcd(p, &dp);
    let mut b = exact_div(p, &a0);
    let c = exact_div(&dp, &a0);
    let mut d = sub(&c, &derivative(&b));
    let mut i = 1;
    while degree(&b) > 0 && i <= 64 {
        let a = gcd(&b, &d);
        if degree(&a) > 0 {
            out.push((i, a.clone()));
        }
        b = exact_div(&b, &a);
        let c = exact_div(&d, &a);
        d = sub(&c, &derivative(&b));
        i += 1;
    }
    out
}

/// The square-free parts of p with their multiplicities and Sturm sequences. The Sturm
/// sequence of p itself ends in gcd(p, p′) up to a constant: when that is a constant, p is
/// square-free (the common case) and Yun's decomposition, a second remainder sequence, is
/// skipped; the parts are the same (p up to a constant factor, multiplicity 1).
fn square_free_parts(p: &IPoly) -> Vec<(usize, IPoly, Vec<IPoly>)> {
    let seq = sturm(p);
    if seq.last().is_some_and(|g| degree(g) == 0) {
        return vec![(1, p.clone(), seq)];
    }
    square_free(p)
        .into_iter()
        .map(|(m, f)| {
            let s = sturm(&f);
            (m, f, s)
        })
        .collect()
}

/// The Sturm sequence of f, each member a positive multiple of the classical one.
pub fn sturm(f: &IPoly) -> Vec<IPoly> {
    let mut seq = vec![primitive(f), primitive(&derivative(f))];
    while seq.last().is_some_and(|q| degree(q) > 0) {
        let n = seq.len();
        let (a, b) = (&seq[n - 2], &seq[n - 1]);
        let r = prem(a, b);
        if r.is_empty() {
            break;
        }
        // prem = lc(b)^δ · rem; the Sturm member is −rem (up to a positive factor).
        let delta = degree(a) - degree(b) + 1;
        let flip = b[degree(b)].is_negative() && delta % 2 == 1;
        let next: IPoly = if flip { r } else { r.iter().map(|c| -c).collect() };
        seq.push(primitive(&next));
    }
    seq
}

fn variations(seq: &[IPoly], x: &Dyadic) -> usize {
    let mut last = 0i8;
    let mut n = 0;
    for p in seq {
        let s = sign_at(p, x);
        if s != 0 {
            if last != 0 && s != last {
                n += 1;
            }
            last = s;
        }
    }
    n
}

/// A power of two bounding every |root| (Cauchy), as a dyadic.
fn root_bound(p: &IPoly) -> Dyadic {
    let n = degree(p);
    let lead = p[n].abs();
    let mut m = BigInt::zero();
    for c in &p[..n] {
        // ⌈|c| / |lead|⌉
        let q = (c.abs() + &lead - BigInt::one()) / &lead;
        if q > m {
            m = q;
        }
    }
    let b = m + BigInt::one();
    let bits = b.bits();
    Dyadic { m: BigInt::one() << (bits as usize), k: 0 }
}

/// f64 approximation of f scaled so its coefficients stay in range (for Newton guesses).
fn approx(f: &IPoly) -> Vec<f64> {
    let top = f.iter().map(|c| c.bits()).max().unwrap_or(0);
    let shift = top.saturating_sub(900);
    f.iter().map(|c| BigRational::new(c.clone(), BigInt::one() << (shift as usize)).to_f64().unwrap_or(0.0)).collect()
}

/// The next f64 above x (x itself for NaN and +∞).
pub fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

/// The next f64 below x (x itself for NaN and −∞).
pub fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// Certify that the root of the square-free f nearest the f64 x rounds to x: f changes
/// sign between the midpoints of x and its neighbours.
pub fn certify_rounding(f: &IPoly, x: f64) -> bool {
    if !x.is_finite() {
        return false;
    }
    let (lo, hi) = (next_down(x), next_up(x));
    if !lo.is_finite() || !hi.is_finite() {
        return false;
    }
    let a = Dyadic::midpoint(&Dyadic::from_f64(lo), &Dyadic::from_f64(x));
    let b = Dyadic::midpoint(&Dyadic::from_f64(x), &Dyadic::from_f64(hi));
    let (sa, sb) = (sign_at(f, &a), sign_at(f, &b));
    sa != 0 && sb != 0 && sa != sb
}

/// Most bisections of one refinement: from the Cauchy bound of coefficients 2^±4000 apart
/// (a torus of size 2^1000) down to one ulp takes over 3 000 (the cap was 3 000, and an
/// unfinished refinement returned its midpoint, uncertified: found by the filter's test).
const MAX_REFINE_STEPS: usize = 20_000;

/// Refine the single simple root of f in (lo, hi), with f(lo)·f(hi) < 0: its correctly
/// rounded value, or None when [`MAX_REFINE_STEPS`] bisections did not certify it.
fn refine(f: &IPoly, mut lo: Dyadic, mut hi: Dyadic) -> Option<f64> {
    let fa = approx(f);
    let mut slo = sign_at(f, &lo);
    for _ in 0..MAX_REFINE_STEPS {
        let (a, b) = (lo.to_f64(), hi.to_f64());
        if a == b {
            return Some(a);
        }
        if a.is_finite() && b.is_finite() && next_up(a) >= b {
            // Two adjacent f64: the root rounds to one of them.
            for x in [a, b] {
                if certify_rounding(f, x) {
                    return Some(x);
                }
            }
        }
        // A Newton guess from the midpoint, certified in two exact evaluations.
        if a.is_finite() && b.is_finite() {
            let mut x = 0.5 * a + 0.5 * b;
            for _ in 0..4 {
                let (p, d) = crate::numeric::poly::horner_d(&fa, x);
                if d == 0.0 || !p.is_finite() {
                    break;
                }
                let nx = x - p / d;
                if !(nx > a && nx < b) {
                    break;
                }
                x = nx;
            }
            if x > a && x < b && certify_rounding(f, x) {
                return Some(x);
            }
        }
        let mid = Dyadic::midpoint(&lo, &hi);
        let s = sign_at(f, &mid);
        if s == 0 {
            return Some(mid.to_f64());
        }
        if s == slo {
            lo = mid;
            slo = s;
        } else {
            hi = mid;
        }
    }
    None
}

/// Every real root of the integer polynomial p in [t_min, t_max] (infinite ends allowed),
/// sorted, each once with its multiplicity. Distinct roots that round to the same f64 (1e200
/// ± 1) are distinct hits and are listed once each.
pub fn real_roots_int(p: &IPoly, t_min: f64, t_max: f64) -> Result<Vec<CertifiedRoot>, CertifyError> {
    if t_min.is_nan() || t_max.is_nan() || t_min > t_max {
        return Err(CertifyError::BadRange(t_min, t_max));
    }
    if p.is_empty() {
        return Err(CertifyError::IdenticallyZero);
    }
    if degree(p) == 0 {
        return Ok(vec![]);
    }
    let bound = root_bound(p);
    let lo0 = if t_min.is_finite() { Dyadic::from_f64(t_min) } else { Dyadic { m: -bound.m.clone(), k: 0 } };
    let hi0 = if t_max.is_finite() { Dyadic::from_f64(t_max) } else { bound };
    let mut out: Vec<CertifiedRoot> = vec![];
    for (mult, f, seq) in square_free_parts(p) {
        // Each exact root is met once: at an end of the range, at a bisection midpoint, or
        // isolated inside an interval (a, b] that excludes the roots already met.
        let push = |t: f64, out: &mut Vec<CertifiedRoot>| {
            out.push(CertifiedRoot { t, multiplicity: mult });
        };
        let single = lo0 == hi0;
        for end in if single { vec![&lo0] } else { vec![&lo0, &hi0] } {
            if sign_at(&f, end) == 0 {
                push(end.to_f64(), &mut out);
            }
        }
        let mut stack = if single { vec![] } else { vec![(lo0.clone(), hi0.clone())] };
        let mut steps = 0;
        while let Some((a, b)) = stack.pop() {
            steps += 1;
            if steps > MAX_ISOLATION_STEPS {
                return Err(CertifyError::TooManySteps(MAX_ISOLATION_STEPS));
            }
            // Sturm counts roots in (a, b]; an exact root at b was pushed already.
            let mut count = variations(&seq, &a) as i64 - variations(&seq, &b) as i64;
            let (fa, fb) = (sign_at(&f, &a), sign_at(&f, &b));
            if fb == 0 {
                count -= 1;
            }
            if count <= 0 {
                continue;
            }
            if count == 1 && fa != 0 && fb != 0 && fa != fb {
                push(refine(&f, a, b).ok_or(CertifyError::TooManySteps(MAX_REFINE_STEPS))?, &mut out);
                continue;
            }
            let m = Dyadic::midpoint(&a, &b);
            if sign_at(&f, &m) == 0 {
                push(m.to_f64(), &mut out);
            }
            stack.push((m.clone(), b));
            stack.push((a, m));
        }
    }
    out.sort_by(|x, y| x.t.total_cmp(&y.t));
    Ok(out)
}

/// The same for a rational polynomial (converted to a positive integer multiple).
pub fn real_roots(p: &Poly1<BigRational>, t_min: f64, t_max: f64) -> Result<Vec<CertifiedRoot>, CertifyError> {
    if p.c.iter().all(|c| c.is_zero()) {
        return Err(CertifyError::IdenticallyZero);
    }
    real_roots_int(&from_rational(&p.c), t_min, t_max)
}

/// The real roots with multiplicity, expanded (a double root appears twice).
pub fn expanded(r: &[CertifiedRoot]) -> Vec<f64> {
    r.iter().flat_map(|x| std::iter::repeat_n(x.t, x.multiplicity)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    type Q = BigRational;

    fn qi(n: i64) -> Q {
        Q::from_integer(BigInt::from(n))
    }

    #[test]
    fn finds_roots_with_multiplicity() {
        // (t − 1)² (t − 3)(t + 2) = t⁴ − 3t³ − 3t² + 11t − 6
        let p = Poly1::new(vec![qi(-6), qi(11), qi(-3), qi(-3), qi(1)]);
        let r = real_roots(&p, f64::NEG_INFINITY, f64::INFINITY).unwrap();
        assert_eq!(
            r,
            vec![
                CertifiedRoot { t: -2.0, multiplicity: 1 },
                CertifiedRoot { t: 1.0, multiplicity: 2 },
                CertifiedRoot { t: 3.0, multiplicity: 1 }
            ]
        );
        let r = real_roots(&p, 0.0, 2.0).unwrap();
        assert_eq!(expanded(&r), vec![1.0, 1.0]);
        assert_eq!(real_roots(&p, 3.0, 10.0).unwrap().len(), 1, "a root at the end counts");
        // A root exactly at both ends of a one-point range counts once.
        assert_eq!(expanded(&real_roots(&p, 1.0, 1.0).unwrap()), vec![1.0, 1.0]);
        assert_eq!(real_roots(&p, 2.0, 2.0).unwrap(), vec![]);
        // Two distinct roots that round to the same f64 are two hits: (t − o)² − 1 with
        // o = 2^665 (a ray from ~1e200 through the unit sphere's centre).
        let o = BigRational::from_float(2f64.powi(665)).unwrap();
        let far = Poly1::new(vec![&o * &o - qi(1), -(qi(2) * &o), qi(1)]);
        let r = real_roots(&far, 0.0, f64::INFINITY).unwrap();
        assert_eq!(expanded(&r), vec![2f64.powi(665); 2]);
        // Triple root.
        let t3 = Poly1::new(vec![qi(-1), qi(3), qi(-3), qi(1)]);
        assert_eq!(real_roots(&t3, -5.0, 5.0).unwrap(), vec![CertifiedRoot { t: 1.0, multiplicity: 3 }]);
    }

    #[test]
    fn irrational_roots_are_correctly_rounded() {
        let p = Poly1::new(vec![qi(-2), qi(0), qi(1)]);
        let r = real_roots(&p, f64::NEG_INFINITY, f64::INFINITY).unwrap();
        assert_eq!(r.iter().map(|x| x.t).collect::<Vec<_>>(), vec![-std::f64::consts::SQRT_2, std::f64::consts::SQRT_2]);
        let e = Q::new(BigInt::from(1), BigInt::from(1u64 << 40));
        let a = qi(1) + e;
        let p = Poly1::new(vec![a.clone(), -(qi(1) + a), qi(1)]);
        let r = real_roots(&p, 0.0, 2.0).unwrap();
        assert_eq!(r.len(), 2);
        assert_eq!(r[1].t, 1.0 + 2f64.powi(-40));
        assert_eq!(real_roots(&Poly1::new(vec![qi(0)]), 0.0, 1.0), Err(CertifyError::IdenticallyZero));
        // 1/3 is not dyadic: the nearest f64.
        let p = Poly1::new(vec![qi(-1), qi(3)]);
        assert_eq!(real_roots(&p, 0.0, 1.0).unwrap()[0].t, 1.0 / 3.0);
    }
}
