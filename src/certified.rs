//! The certified reference for F(L(t)) = 0 (§3.1): the f64 inputs are converted exactly to
//! rationals, F(L(t)) is composed exactly, and its real roots in [t_min, t_max] are counted
//! and isolated with Sturm sequences in exact arithmetic, then refined by bisection on exact
//! signs until the isolating interval rounds to a single f64. The result is the correctly
//! rounded value of every real root of the f64 problem, with its multiplicity.

use crate::poly::{Coeff, Poly1};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

type Q = BigRational;

/// A certified real root.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedRoot {
    /// The root rounded to the nearest f64 (certified: the exact root lies in an interval
    /// whose both ends round to this value).
    pub t: f64,
    /// Multiplicity as a root of F(L(t)).
    pub multiplicity: usize,
}

/// Why there is no certified answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertifyError {
    #[error("F(L(t)) is identically zero: the line lies on the surface")]
    IdenticallyZero,
    #[error("t range is empty or not a number: [{0}, {1}]")]
    BadRange(f64, f64),
}

/// The positive rational multiple of p with coprime integer coefficients (same roots, same
/// signs), which keeps Euclid's remainders small.
pub fn primitive(p: &Poly1<Q>) -> Poly1<Q> {
    use num_integer::Integer;
    let mut l = BigInt::one();
    for c in &p.c {
        l = l.lcm(c.denom());
    }
    let ints: Vec<BigInt> = p.c.iter().map(|c| (c * Q::from_integer(l.clone())).to_integer()).collect();
    let mut g = BigInt::zero();
    for c in &ints {
        g = g.gcd(c);
    }
    if g.is_zero() {
        return p.clone();
    }
    Poly1::new(ints.into_iter().map(|c| Q::from_integer(c / &g)).collect())
}

fn monic(p: &Poly1<Q>) -> Poly1<Q> {
    let lead = p.c.last().cloned().unwrap_or_else(Q::one);
    Poly1::new(p.c.iter().map(|c| c / &lead).collect())
}

/// Quotient and remainder of a / b.
pub fn divrem(a: &Poly1<Q>, b: &Poly1<Q>) -> (Poly1<Q>, Poly1<Q>) {
    let nb = b.degree();
    let lead = b.c[nb].clone();
    let mut r = a.c.clone();
    if r.len() <= nb {
        return (Poly1::new(vec![]), Poly1::new(r));
    }
    let mut q = vec![Q::zero(); r.len() - nb];
    for k in (0..q.len()).rev() {
        let f = &r[k + nb] / &lead;
        if !f.is_zero() {
            for i in 0..=nb {
                let t = &f * &b.c[i];
                r[k + i] -= t;
            }
        }
        q[k] = f;
    }
    r.truncate(nb.max(1));
    (Poly1::new(q), Poly1::new(r))
}

fn is_zero(p: &Poly1<Q>) -> bool {
    p.c.iter().all(|c| c.is_zero())
}

/// Monic gcd by Euclid's algorithm over Q.
pub fn gcd(a: &Poly1<Q>, b: &Poly1<Q>) -> Poly1<Q> {
    let (mut x, mut y) = (primitive(a), primitive(b));
    while !is_zero(&y) {
        let (_, r) = divrem(&x, &y);
        x = y;
        y = primitive(&r);
    }
    monic(&x)
}

fn sub(a: &Poly1<Q>, b: &Poly1<Q>) -> Poly1<Q> {
    let n = a.c.len().max(b.c.len());
    let get = |p: &Poly1<Q>, k: usize| p.c.get(k).cloned().unwrap_or_else(Q::zero);
    Poly1::new((0..n).map(|k| get(a, k) - get(b, k)).collect())
}

/// Yun's square-free decomposition: p = c · Π fᵢ^i, returning (i, fᵢ) for non-constant fᵢ.
pub fn square_free(p: &Poly1<Q>) -> Vec<(usize, Poly1<Q>)> {
    let mut out = vec![];
    let a0 = gcd(p, &p.derivative());
    let mut b = divrem(p, &a0).0;
    let c = divrem(&p.derivative(), &a0).0;
    let mut d = sub(&c, &b.derivative());
    let mut i = 1;
    while b.degree() > 0 && i <= 64 {
        let a = gcd(&b, &d);
        if a.degree() > 0 {
            out.push((i, a.clone()));
        }
        b = divrem(&b, &a).0;
        let c = divrem(&d, &a).0;
        d = sub(&c, &b.derivative());
        i += 1;
    }
    out
}

fn sign(x: &Q) -> i8 {
    if x.is_positive() {
        1
    } else if x.is_negative() {
        -1
    } else {
        0
    }
}

fn sturm(p: &Poly1<Q>) -> Vec<Poly1<Q>> {
    // Positive rescaling of each member does not change the sign variations.
    let mut seq = vec![primitive(p), primitive(&p.derivative())];
    while seq.last().is_some_and(|q| q.degree() > 0) {
        let n = seq.len();
        let (_, r) = divrem(&seq[n - 2], &seq[n - 1]);
        if is_zero(&r) {
            break;
        }
        seq.push(primitive(&Poly1::new(r.c.iter().map(|x| -x).collect())));
    }
    seq
}

fn variations(seq: &[Poly1<Q>], x: &Q) -> usize {
    let mut last = 0i8;
    let mut n = 0;
    for p in seq {
        let s = sign(&p.eval(x));
        if s != 0 {
            if last != 0 && s != last {
                n += 1;
            }
            last = s;
        }
    }
    n
}

fn q(x: f64) -> Q {
    Q::from_f64(x)
}

/// A power of two ≥ every |root| (Cauchy's bound, rounded up).
fn root_bound(p: &Poly1<Q>) -> Q {
    let n = p.degree();
    let lead = p.c[n].abs();
    let m = p.c[..n]
        .iter()
        .map(|c| c.abs() / &lead)
        .fold(Q::zero(), |a, b| if b > a { b } else { a });
    let b = m + Q::one();
    let mut pow = Q::one();
    while pow < b {
        pow *= Q::from_integer(BigInt::from(2));
    }
    pow
}

/// Refine a simple root of the square-free `f` in (lo, hi) with f(lo)·f(hi) < 0, by
/// bisection on exact signs, until both ends round to the same f64.
fn refine(f: &Poly1<Q>, mut lo: Q, mut hi: Q) -> f64 {
    let mut slo = sign(&f.eval(&lo));
    let two = Q::from_integer(BigInt::from(2));
    for _ in 0..4000 {
        let (a, b) = (
            lo.to_f64().unwrap_or(f64::NAN),
            hi.to_f64().unwrap_or(f64::NAN),
        );
        if a == b {
            return a;
        }
        // Bisect at an f64 point when the interval spans several f64s (cheap, dyadic), else exactly.
        let mid_f = 0.5 * a + 0.5 * b;
        let mid = if mid_f > a && mid_f < b && q(mid_f) > lo && q(mid_f) < hi {
            q(mid_f)
        } else {
            (&lo + &hi) / &two
        };
        let s = sign(&f.eval(&mid));
        if s == 0 {
            return mid.to_f64().unwrap_or(f64::NAN);
        }
        if s == slo {
            lo = mid;
            slo = s;
        } else {
            hi = mid;
        }
    }
    (&lo + &hi).to_f64().unwrap_or(f64::NAN) / 2.0
}

/// Every real root of `p` in [t_min, t_max] (infinite ends allowed), sorted, each once
/// with its multiplicity.
pub fn real_roots(
    p: &Poly1<Q>,
    t_min: f64,
    t_max: f64,
) -> Result<Vec<CertifiedRoot>, CertifyError> {
    if t_min.is_nan() || t_max.is_nan() || t_min > t_max {
        return Err(CertifyError::BadRange(t_min, t_max));
    }
    if is_zero(p) {
        return Err(CertifyError::IdenticallyZero);
    }
    if p.degree() == 0 {
        return Ok(vec![]);
    }
    let bound = root_bound(p);
    let lo0 = if t_min.is_finite() {
        q(t_min)
    } else {
        -bound.clone()
    };
    let hi0 = if t_max.is_finite() {
        q(t_max)
    } else {
        bound.clone()
    };
    let mut out: Vec<CertifiedRoot> = vec![];
    for (mult, f) in square_free(p) {
        let seq = sturm(&f);
        // Roots exactly at the ends.
        for end in [&lo0, &hi0] {
            if f.eval(end).is_zero()
                && !out
                    .iter()
                    .any(|r| r.t == end.to_f64().unwrap_or(f64::NAN) && r.multiplicity == mult)
            {
                out.push(CertifiedRoot {
                    t: end.to_f64().unwrap_or(f64::NAN),
                    multiplicity: mult,
                });
            }
        }
        // Sturm counts roots in (a, b]; exclude an exact root at b (handled above).
        let mut stack = vec![(lo0.clone(), hi0.clone())];
        let two = Q::from_integer(BigInt::from(2));
        let mut guard = 0;
        while let Some((a, b)) = stack.pop() {
            guard += 1;
            if guard > 100_000 {
                break;
            }
            let mut count = variations(&seq, &a) as i64 - variations(&seq, &b) as i64;
            if f.eval(&b).is_zero() {
                count -= 1;
            }
            if count <= 0 {
                continue;
            }
            if count == 1 {
                let (fa, fb) = (sign(&f.eval(&a)), sign(&f.eval(&b)));
                if fa != 0 && fb != 0 && fa != fb {
                    out.push(CertifiedRoot {
                        t: refine(&f, a, b),
                        multiplicity: mult,
                    });
                    continue;
                }
            }
            let m = (&a + &b) / &two;
            if f.eval(&m).is_zero() {
                out.push(CertifiedRoot {
                    t: m.to_f64().unwrap_or(f64::NAN),
                    multiplicity: mult,
                });
            }
            stack.push((m.clone(), b));
            stack.push((a, m));
        }
    }
    out.sort_by(|x, y| x.t.total_cmp(&y.t));
    Ok(out)
}

/// The real roots with multiplicity, expanded (a double root appears twice).
pub fn expanded(r: &[CertifiedRoot]) -> Vec<f64> {
    r.iter()
        .flat_map(|x| std::iter::repeat(x.t).take(x.multiplicity))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
                CertifiedRoot {
                    t: -2.0,
                    multiplicity: 1
                },
                CertifiedRoot {
                    t: 1.0,
                    multiplicity: 2
                },
                CertifiedRoot {
                    t: 3.0,
                    multiplicity: 1
                }
            ]
        );
        let r = real_roots(&p, 0.0, 2.0).unwrap();
        assert_eq!(expanded(&r), vec![1.0, 1.0]);
        assert_eq!(
            real_roots(&p, 3.0, 10.0).unwrap().len(),
            1,
            "a root at the end counts"
        );
    }

    #[test]
    fn irrational_roots_are_correctly_rounded() {
        // t² − 2: ±√2, correctly rounded.
        let p = Poly1::new(vec![qi(-2), qi(0), qi(1)]);
        let r = real_roots(&p, f64::NEG_INFINITY, f64::INFINITY).unwrap();
        assert_eq!(
            r.iter().map(|x| x.t).collect::<Vec<_>>(),
            vec![-std::f64::consts::SQRT_2, std::f64::consts::SQRT_2]
        );
        // Close roots 1 and 1 + 2⁻⁴⁰ are separated.
        let e = Q::new(BigInt::from(1), BigInt::from(1u64 << 40));
        let a = qi(1) + e;
        let p = Poly1::new(vec![a.clone(), -(qi(1) + a), qi(1)]);
        let r = real_roots(&p, 0.0, 2.0).unwrap();
        assert_eq!(r.len(), 2);
        assert_eq!(r[1].t, 1.0 + 2f64.powi(-40));
        assert_eq!(
            real_roots(&Poly1::new(vec![qi(0)]), 0.0, 1.0),
            Err(CertifyError::IdenticallyZero)
        );
    }
}
