//! What composing F(L(t)) exactly (§3.1, step 1) needs that does not depend on the line:
//! the base surface's F as integer terms over one positive integer, and the deformations'
//! exact inverses (1.1) folded into one integer affine map. Built once per surface, so the
//! certified reference of a ray composes in integers only (no rational, no gcd per ray).

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Zero};

/// F = Σ terms / k0 on the base surface; a point P of the deformed space maps to the base
/// as (P·A + b) / q (row vectors), or is the base point when `map` is None.
#[derive(Debug, Clone)]
pub struct ExactLineForm {
    /// The monomials x^i y^j z^k of F's numerator, with their integer coefficients.
    pub terms: Vec<([u32; 3], BigInt)>,
    /// The common denominator k0 of the coefficients.
    pub k0: BigInt,
    /// The exact map to the base surface: (A, b, q) with P_base = (P·A + b) / q.
    pub map: Option<([[BigInt; 3]; 3], [BigInt; 3], BigInt)>,
}

impl ExactLineForm {
    /// The form of `poly` seen through the exact inverse maps `inverses` (4×4, row-vector
    /// convention, the outermost deformation first).
    pub fn new(poly: &crate::numeric::poly::Poly3<BigRational>, inverses: &[&[[BigRational; 4]; 4]]) -> ExactLineForm {
        let k0 = poly.terms.values().fold(BigInt::one(), |acc, c| acc.lcm(c.denom()));
        let kq = BigRational::from_integer(k0.clone());
        let terms = poly.terms.iter().map(|(e, c)| (*e, (c * &kq).to_integer())).collect();
        if inverses.is_empty() {
            return ExactLineForm { terms, k0, map: None };
        }
        let zero = || BigRational::zero();
        let mut m: [[BigRational; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| if i == j { BigRational::one() } else { zero() }));
        let mut t: [BigRational; 3] = std::array::from_fn(|_| zero());
        for inv in inverses {
            // P·m + t, then mapped by inv: P·(m·inv) + (t·inv + inv[3]).
            let m2 = std::array::from_fn(|i| std::array::from_fn(|j| (0..3).fold(zero(), |acc, k| acc + &m[i][k] * &inv[k][j])));
            let t2 = std::array::from_fn(|j| (0..3).fold(inv[3][j].clone(), |acc, k| acc + &t[k] * &inv[k][j]));
            m = m2;
            t = t2;
        }
        let q = m.iter().flatten().chain(t.iter()).fold(BigInt::one(), |acc, c| acc.lcm(c.denom()));
        let qr = BigRational::from_integer(q.clone());
        let a = std::array::from_fn(|i| std::array::from_fn(|j| (&m[i][j] * &qr).to_integer()));
        let b = std::array::from_fn(|j| (&t[j] * &qr).to_integer());
        ExactLineForm { terms, k0, map: Some((a, b, q)) }
    }

    /// The line O/2^e + t V/2^e of the deformed space as a line of the base space, in
    /// integers over one denominator: (O′, V′, D) with base point (O′ + t V′)/D.
    pub fn map_line(&self, o: [BigInt; 3], v: [BigInt; 3], e: usize) -> ([BigInt; 3], [BigInt; 3], BigInt) {
        match &self.map {
            None => (o, v, BigInt::one() << e),
            Some((a, b, q)) => {
                let row = |x: &[BigInt; 3], j: usize| (0..3).fold(BigInt::zero(), |acc, i| acc + &x[i] * &a[i][j]);
                (std::array::from_fn(|j| row(&o, j) + (&b[j] << e)), std::array::from_fn(|j| row(&v, j)), q << e)
            }
        }
    }
}
