//! Exact integer polynomials and dyadic numbers, the fast core of the certified reference.
//!
//! Every finite f64 is a dyadic rational m·2^e. F(L(t)) for f64 inputs is therefore a
//! polynomial with dyadic (or, for a deformed surface, rational) coefficients; multiplied by
//! a positive constant it has integer coefficients and the same roots and signs. Working in
//! `BigInt` avoids the gcd normalisation of every `BigRational` operation.

use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// An integer polynomial, lowest power first, without trailing zeros (zero is `[]`).
pub type IPoly = Vec<BigInt>;

/// A dyadic rational m / 2^k.
#[derive(Debug, Clone, PartialEq)]
pub struct Dyadic {
    /// The numerator m.
    pub m: BigInt,
    /// The exponent k of the denominator 2^k.
    pub k: u64,
}

impl Dyadic {
    /// The exact value of a finite f64.
    pub fn from_f64(x: f64) -> Dyadic {
        let (m, e) = decompose(x);
        if e >= 0 {
            Dyadic { m: m << (e as usize), k: 0 }
        } else {
            Dyadic { m, k: (-e) as u64 }
        }
    }

    /// (a + b) / 2, exactly.
    pub fn midpoint(a: &Dyadic, b: &Dyadic) -> Dyadic {
        let big_k = a.k.max(b.k);
        let s = (&a.m << ((big_k - a.k) as usize)) + (&b.m << ((big_k - b.k) as usize));
        Dyadic { m: s, k: big_k + 1 }.reduced()
    }

    /// Remove common factors of two.
    pub fn reduced(mut self) -> Dyadic {
        if self.m.is_zero() {
            return Dyadic { m: BigInt::zero(), k: 0 };
        }
        let tz = self.m.trailing_zeros().unwrap_or(0).min(self.k);
        self.m >>= tz as usize;
        self.k -= tz;
        self
    }

    /// Nearest f64 (round to nearest via the rational value).
    /// m / 2^k rounded to the nearest f64 (ties to even; ±∞ beyond the range, subnormals
    /// rounded at 2⁻¹⁰⁷⁴), from the top bits of m: no rational, no gcd (the certified
    /// reference converts every bisection end). Equal to [`Dyadic::to_f64_rational`] on
    /// every input (tested).
    pub fn to_f64(&self) -> f64 {
        dyadic_to_f64(&self.m, self.k as i64)
    }

    /// The same through `BigRational::to_f64` (the slower path it replaced, kept for the test).
    pub fn to_f64_rational(&self) -> f64 {
        BigRational::new(self.m.clone(), BigInt::one() << (self.k as usize)).to_f64().unwrap_or(f64::NAN)
    }
}

/// m · 2^-k rounded to the nearest f64, ties to even.
pub fn dyadic_to_f64(m: &BigInt, k: i64) -> f64 {
    if m.is_zero() {
        return 0.0;
    }
    let neg = m.sign() == Sign::Minus;
    let a = m.magnitude();
    let nb = a.bits() as i64;
    // The value is in [2^e, 2^(e+1)); its ulp as an f64 is 2^ulp_exp.
    let e = nb - 1 - k;
    let signed = |x: f64| if neg { -x } else { x };
    if e > 1023 {
        return signed(f64::INFINITY);
    }
    let ulp_exp = (e - 52).max(-1074);
    let shift = ulp_exp + k; // mant = round(a / 2^shift)
    let mant: u64 = if shift <= 0 {
        (a << ((-shift) as usize)).to_u64().expect("at most 53 bits")
    } else if shift > nb + 1 {
        0 // below half the smallest subnormal
    } else {
        let q = (a >> (shift as usize)).to_u64().expect("at most 53 bits");
        let half_bit = a.bit((shift - 1) as u64);
        let below_half = a.trailing_zeros().is_some_and(|z| (z as i64) < shift - 1);
        if half_bit && (below_half || q & 1 == 1) {
            q + 1
        } else {
            q
        }
    };
    // mant · 2^ulp_exp as IEEE bits: the exponent field carries a rounding overflow.
    let bits = (((ulp_exp + 1074) as u64) << 52) + mant;
    if mant == 0 {
        return signed(0.0);
    }
    if bits >= 0x7ff0_0000_0000_0000 {
        return signed(f64::INFINITY);
    }
    signed(f64::from_bits(bits))
}

/// x = m·2^e exactly, m an integer (0 for x = 0). x must be finite.
pub fn decompose(x: f64) -> (BigInt, i64) {
    if x == 0.0 {
        return (BigInt::zero(), 0);
    }
    let bits = x.to_bits();
    let sign = if bits >> 63 == 1 { Sign::Minus } else { Sign::Plus };
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    let (mant, e) = if exp == 0 { (frac, -1074) } else { (frac | (1u64 << 52), exp - 1075) };
    (BigInt::from_biguint(sign, mant.into()), e)
}

/// p without its trailing zero coefficients.
pub fn trim(mut p: IPoly) -> IPoly {
    while p.last().is_some_and(|c| c.is_zero()) {
        p.pop();
    }
    p
}

/// The degree (0 for the zero polynomial).
pub fn degree(p: &IPoly) -> usize {
    p.len().saturating_sub(1)
}

/// a·b.
pub fn mul(a: &IPoly, b: &IPoly) -> IPoly {
    if a.is_empty() || b.is_empty() {
        return vec![];
    }
    let mut out = vec![BigInt::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    trim(out)
}

/// a + b.
pub fn add(a: &IPoly, b: &IPoly) -> IPoly {
    let n = a.len().max(b.len());
    trim((0..n).map(|i| a.get(i).cloned().unwrap_or_default() + b.get(i).cloned().unwrap_or_default()).collect())
}

/// k·a.
pub fn scale(a: &IPoly, k: &BigInt) -> IPoly {
    trim(a.iter().map(|x| x * k).collect())
}

/// a′.
pub fn derivative(a: &IPoly) -> IPoly {
    trim(a.iter().enumerate().skip(1).map(|(i, c)| c * BigInt::from(i)).collect())
}

/// The content-free, positive-leading-sign-preserving part: p / gcd(coefficients).
pub fn primitive(p: &IPoly) -> IPoly {
    let mut g = BigInt::zero();
    for c in p {
        g = g.gcd(c);
        if g.is_one() {
            return p.clone();
        }
    }
    if g.is_zero() {
        return p.clone();
    }
    p.iter().map(|c| c / &g).collect()
}

/// Pseudo-remainder: lc(b)^{deg a − deg b + 1} · a mod b, over the integers.
pub fn prem(a: &IPoly, b: &IPoly) -> IPoly {
    let nb = degree(b);
    let lead = b[nb].clone();
    let mut r = a.clone();
    while !r.is_empty() && degree(&r) >= nb {
        let n = degree(&r);
        let f = r[n].clone();
        // r = lead·r − f·x^{n−nb}·b
        r = r.iter().map(|c| c * &lead).collect();
        for i in 0..=nb {
            r[n - nb + i] -= &f * &b[i];
        }
        r = trim(r);
    }
    r
}

/// Exact quotient a / b when b divides a over Q with b primitive (Gauss: integer quotient).
pub fn exact_div(a: &IPoly, b: &IPoly) -> IPoly {
    let nb = degree(b);
    let lead = &b[nb];
    let mut r = a.clone();
    if r.len() <= nb {
        return vec![];
    }
    let mut q = vec![BigInt::zero(); r.len() - nb];
    for k in (0..q.len()).rev() {
        let f = &r[k + nb] / lead;
        if !f.is_zero() {
            for i in 0..=nb {
                r[k + i] -= &f * &b[i];
            }
        }
        q[k] = f;
    }
    trim(q)
}

/// Primitive gcd (positive leading coefficient) by the primitive PRS.
pub fn gcd(a: &IPoly, b: &IPoly) -> IPoly {
    let (mut x, mut y) = (primitive(a), primitive(b));
    while !y.is_empty() {
        let r = primitive(&prem(&x, &y));
        x = y;
        y = r;
    }
    if x.last().is_some_and(|c| c.is_negative()) {
        x = x.iter().map(|c| -c).collect();
    }
    x
}

/// Sign of p at the dyadic x = m/2^k, exactly: sign of Σ cᵢ mⁱ 2^{k(n−i)}.
pub fn sign_at(p: &IPoly, x: &Dyadic) -> i8 {
    if p.is_empty() {
        return 0;
    }
    let n = degree(p);
    let mut acc = p[n].clone();
    for j in 1..=n {
        acc = acc * &x.m + (&p[n - j] << ((x.k as usize) * j));
    }
    match acc.sign() {
        Sign::Plus => 1,
        Sign::Minus => -1,
        Sign::NoSign => 0,
    }
}

/// The integer polynomial proportional (by a positive factor) to a rational one.
pub fn from_rational(p: &[BigRational]) -> IPoly {
    let mut l = BigInt::one();
    for c in p {
        l = l.lcm(c.denom());
    }
    primitive(&trim(p.iter().map(|c| (c * BigRational::from_integer(l.clone())).to_integer()).collect()))
}

/// Scale a list of f64 by a common 2^S so all are integers: value = int / 2^S.
pub fn common_dyadic(values: &[f64]) -> (Vec<BigInt>, u64) {
    let parts: Vec<(BigInt, i64)> = values.iter().map(|v| decompose(*v)).collect();
    let emin = parts.iter().filter(|(m, _)| !m.is_zero()).map(|(_, e)| *e).min().unwrap_or(0).min(0);
    let s = (-emin) as u64;
    (parts.into_iter().map(|(m, e)| if m.is_zero() { m } else { m << ((e - emin) as usize) }).collect(), s)
}

/// F(L(t)) for a trivariate polynomial with f64 coefficients and the line
/// x_j(t) = (O_j + t V_j) / D (integers O, V, D > 0), exactly:
/// returns (P, K) with F(L(t)) = P(t) / K, P integer, K > 0 rational.
pub fn compose_line(f: &crate::numeric::poly::Poly3<f64>, o: &[BigInt; 3], v: &[BigInt; 3], den: &BigInt) -> (IPoly, BigRational) {
    let coeffs: Vec<f64> = f.terms.values().copied().collect();
    let (ci, g) = common_dyadic(&coeffs);
    let terms: Vec<([u32; 3], BigInt)> = f.terms.keys().copied().zip(ci).collect();
    compose_line_int(&terms, BigRational::from_integer(BigInt::one() << (g as usize)), o, v, den)
}

/// [`compose_line`] for a polynomial with rational coefficients (the exact F of a surface).
pub fn compose_line_exact(
    f: &crate::numeric::poly::Poly3<BigRational>,
    o: &[BigInt; 3],
    v: &[BigInt; 3],
    den: &BigInt,
) -> (IPoly, BigRational) {
    let l = f.terms.values().fold(BigInt::one(), |acc, c| acc.lcm(c.denom()));
    let terms: Vec<([u32; 3], BigInt)> =
        f.terms.iter().map(|(e, c)| (*e, (c * BigRational::from_integer(l.clone())).to_integer())).collect();
    compose_line_int(&terms, BigRational::from_integer(l), o, v, den)
}

/// F(L(t)) for F = Σ cₑ xᵉ / k0 (integer cₑ, k0 > 0) and the line (O + tV)/D:
/// (P, K) with F(L(t)) = P(t)/K.
pub fn compose_line_int(
    terms: &[([u32; 3], BigInt)],
    k0: BigRational,
    o: &[BigInt; 3],
    v: &[BigInt; 3],
    den: &BigInt,
) -> (IPoly, BigRational) {
    let deg = terms.iter().filter(|(_, c)| !c.is_zero()).map(|(e, _)| (e[0] + e[1] + e[2]) as usize).max().unwrap_or(0);
    // Powers of the linear forms (only as high as a term needs) and of D.
    let lin: Vec<IPoly> = (0..3).map(|j| trim(vec![o[j].clone(), v[j].clone()])).collect();
    let top: Vec<usize> =
        (0..3).map(|j| terms.iter().filter(|(_, c)| !c.is_zero()).map(|(e, _)| e[j] as usize).max().unwrap_or(0)).collect();
    let powers: Vec<Vec<IPoly>> = lin
        .iter()
        .zip(&top)
        .map(|(l, &top)| {
            let mut p = vec![vec![BigInt::one()]];
            for k in 1..=top {
                let next = if k == 1 { l.clone() } else { mul(&p[k - 1], l) };
                p.push(next);
            }
            p
        })
        .collect();
    let mut dpow = vec![BigInt::one()];
    for k in 1..=deg {
        let next = &dpow[k - 1] * den;
        dpow.push(next);
    }
    // Σ c·D^(deg − |e|)·Πⱼ (Oⱼ + t Vⱼ)^eⱼ, accumulated in place.
    let mut acc: IPoly = vec![BigInt::zero(); deg + 1];
    for (e, c) in terms {
        if c.is_zero() {
            continue;
        }
        let total = (e[0] + e[1] + e[2]) as usize;
        let factor = if total == deg { c.clone() } else { c * &dpow[deg - total] };
        // The product of the non-trivial powers (x⁰ = 1 is skipped).
        let parts: Vec<&IPoly> = (0..3).filter(|&j| e[j] > 0).map(|j| &powers[j][e[j] as usize]).collect();
        let term = match parts.as_slice() {
            [] => vec![BigInt::one()],
            [a] => (*a).clone(),
            [a, b] => mul(a, b),
            [a, b, c] => mul(&mul(a, b), c),
            _ => unreachable!("three coordinates"),
        };
        for (i, x) in term.iter().enumerate() {
            if !x.is_zero() {
                acc[i] += x * &factor;
            }
        }
    }
    let acc = trim(acc);
    // F(L) = acc / (k0 · D^deg)
    let k = k0 * BigRational::from_integer(dpow[deg].clone());
    (acc, k)
}

/// n / d rounded to the nearest f64 (d > 0), without a gcd: the quotient is taken to at
/// least 66 bits with a sticky bit (round to odd), which `BigInt::to_f64` (itself round-to-odd
/// then nearest) rounds correctly; only results in the subnormal range can round twice.
pub fn div_to_f64(n: &BigInt, d: &BigInt) -> f64 {
    if n.is_zero() {
        return 0.0;
    }
    let shift = (66 + d.bits() as i64 - n.bits() as i64).max(0) as u64;
    let (q, r) = (n.abs() << (shift as usize)).div_rem(d);
    let q = if r.is_zero() { q } else { q | BigInt::one() };
    let mag = q.to_f64().unwrap_or(f64::INFINITY);
    // mag · 2^{−shift}, in steps so the scale itself never underflows.
    let mut v = mag;
    let mut s = shift as i64;
    while s > 0 {
        let step = s.min(1000);
        v *= 2f64.powi(-(step as i32));
        s -= step;
    }
    if n.is_negative() {
        -v
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ip(v: &[i64]) -> IPoly {
        v.iter().map(|x| BigInt::from(*x)).collect()
    }

    #[test]
    fn dyadic_to_f64_rounds_as_the_rational_conversion_on_every_kind_of_input() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut cases: Vec<Dyadic> = vec![];
        // Random magnitudes of 1 to 400 bits over the whole range, normal to underflow and overflow.
        for _ in 0..40_000 {
            let bits = rng.gen_range(1..400u32);
            let mut m = BigInt::zero();
            for _ in 0..bits.div_ceil(32) {
                m = (m << 32usize) + BigInt::from(rng.gen::<u32>());
            }
            m >>= (bits.div_ceil(32) * 32 - bits) as usize;
            if rng.gen() {
                m = -m;
            }
            cases.push(Dyadic { m, k: rng.gen_range(0..1600) });
        }
        // Ties and near-ties at 53 bits, at the subnormal edge and at the top of the range.
        for j in 0..80usize {
            for d in [-1i64, 0, 1] {
                let m = ((BigInt::one() << 53usize) + BigInt::one()) << j;
                cases.push(Dyadic { m: m + d, k: j as u64 });
                cases.push(Dyadic { m: BigInt::from(3) + d, k: 1074 + j as u64 });
                cases.push(Dyadic { m: (BigInt::one() << (1024 + j)) - (BigInt::one() << (970 + j)) + d, k: j as u64 });
            }
        }
        for x in cases {
            let (fast, slow) = (x.to_f64(), x.to_f64_rational());
            assert_eq!(fast.to_bits(), slow.to_bits(), "{} / 2^{}: {fast:e} against {slow:e}", x.m, x.k);
        }
    }

    #[test]
    fn dyadic_round_trip_and_signs() {
        for x in [0.1, -3.5, 1e-300, 5e-324, 1e300] {
            assert_eq!(Dyadic::from_f64(x).to_f64(), x);
        }
        let p = ip(&[-2, 0, 1]); // t² − 2
        let r2 = std::f64::consts::SQRT_2;
        assert_eq!(sign_at(&p, &Dyadic::from_f64(r2)), 1);
        assert_eq!(sign_at(&p, &Dyadic::from_f64(f64::from_bits(r2.to_bits() - 1))), -1);
        let m = Dyadic::midpoint(&Dyadic::from_f64(1.0), &Dyadic::from_f64(2.0));
        assert_eq!(m.to_f64(), 1.5);
    }

    #[test]
    fn division_rounds_correctly() {
        use num_traits::FromPrimitive;
        assert_eq!(div_to_f64(&BigInt::from(1), &BigInt::from(3)), 1.0 / 3.0);
        assert_eq!(div_to_f64(&BigInt::from(-2), &BigInt::from(7)), -2.0 / 7.0);
        let big = BigInt::from_f64(1e300).unwrap();
        assert_eq!(div_to_f64(&big, &(BigInt::from(3) * &big)), 1.0 / 3.0);
        assert_eq!(div_to_f64(&BigInt::from(1), &(BigInt::one() << 1100usize)), 0.0f64.max(2f64.powi(-1100)));
    }

    #[test]
    fn gcd_and_division() {
        // (t − 1)²(t + 2) and its derivative share (t − 1).
        let p = mul(&mul(&ip(&[-1, 1]), &ip(&[-1, 1])), &ip(&[2, 1]));
        let g = gcd(&p, &derivative(&p));
        assert_eq!(g, ip(&[-1, 1]));
        assert_eq!(exact_div(&p, &g), mul(&ip(&[-1, 1]), &ip(&[2, 1])));
    }
}
