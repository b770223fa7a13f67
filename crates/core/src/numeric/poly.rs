//! Exact polynomials: univariate `Poly1` for F(L(t)) (§3.1) and trivariate `Poly3` for
//! implicit polynomial surfaces F(x, y, z) (§1.1).
//!
//! Both are generic over the coefficient ring, so the same composition code runs in f64
//! and in exact rationals (`BigRational`): composing with an affine map (1.1) or a line
//! L(t) = P + t v is plain substitution, with no sampling and no interpolation.

use num_bigint::BigInt;
use num_dual::DualNum;
use num_rational::BigRational;
use num_traits::{One, Zero};
use std::collections::BTreeMap;
use std::ops::{Add, Mul, Neg, Sub};

/// A commutative ring for polynomial coefficients.
pub trait Coeff:
    Clone + PartialEq + Zero + One + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The exact value of an f64 (every finite f64 is a dyadic rational).
    fn from_f64(x: f64) -> Self;
}

impl Coeff for f64 {
    fn from_f64(x: f64) -> Self {
        x
    }
}

impl Coeff for BigRational {
    /// Exact: `BigRational::from_float` decodes mantissa and exponent. Non-finite inputs
    /// have no rational value; callers validate finiteness first, and NaN maps to 0 here.
    fn from_f64(x: f64) -> Self {
        BigRational::from_float(x).unwrap_or_else(|| BigRational::from_integer(BigInt::zero()))
    }
}

/// A univariate polynomial, coefficients lowest power first: `c[0] + c[1] t + ...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly1<T> {
    /// The coefficients, lowest power first, without trailing zeros.
    pub c: Vec<T>,
}

impl<T: Coeff> Poly1<T> {
    /// The polynomial of `c`, trailing zeros dropped.
    pub fn new(mut c: Vec<T>) -> Self {
        while c.len() > 1 && c.last().is_some_and(|x| x.is_zero()) {
            c.pop();
        }
        if c.is_empty() {
            c.push(T::zero());
        }
        Poly1 { c }
    }

    /// Degree, with the zero polynomial given degree 0.
    pub fn degree(&self) -> usize {
        self.c.len() - 1
    }

    /// `a + b t`.
    pub fn linear(a: T, b: T) -> Self {
        Poly1::new(vec![a, b])
    }

    /// p(t) by Horner's rule.
    pub fn eval(&self, t: &T) -> T {
        let mut acc = T::zero();
        for c in self.c.iter().rev() {
            acc = acc * t.clone() + c.clone();
        }
        acc
    }

    /// The derivative.
    pub fn derivative(&self) -> Self {
        let mut out = Vec::with_capacity(self.c.len().saturating_sub(1));
        let mut k = T::one();
        for c in self.c.iter().skip(1) {
            out.push(c.clone() * k.clone());
            k = k + T::one();
        }
        Poly1::new(out)
    }
}

impl Poly1<BigRational> {
    /// Round each exact coefficient to the nearest f64 (ties as num-traits' `to_f64`).
    pub fn to_f64(&self) -> Poly1<f64> {
        use num_traits::ToPrimitive;
        Poly1::new(self.c.iter().map(|x| x.to_f64().unwrap_or(f64::NAN)).collect())
    }
}

impl<T: Coeff> Zero for Poly1<T> {
    fn zero() -> Self {
        Poly1::new(vec![])
    }
    fn is_zero(&self) -> bool {
        self.c.iter().all(|x| x.is_zero())
    }
}

impl<T: Coeff> One for Poly1<T> {
    fn one() -> Self {
        Poly1::new(vec![T::one()])
    }
}

impl<T: Coeff> Add for Poly1<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let n = self.c.len().max(o.c.len());
        let get = |v: &Vec<T>, i: usize| v.get(i).cloned().unwrap_or_else(T::zero);
        Poly1::new((0..n).map(|i| get(&self.c, i) + get(&o.c, i)).collect())
    }
}

impl<T: Coeff> Mul for Poly1<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut out = vec![T::zero(); self.c.len() + o.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in o.c.iter().enumerate() {
                out[i + j] = out[i + j].clone() + a.clone() * b.clone();
            }
        }
        Poly1::new(out)
    }
}

/// Exponents `[i, j, k]` of `x^i y^j z^k`.
pub type Monomial = [u32; 3];

/// A trivariate polynomial `sum c_ijk x^i y^j z^k`, stored sparsely.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly3<T> {
    /// The coefficient of each monomial (exponents of x, y, z); absent ones are 0.
    pub terms: BTreeMap<Monomial, T>,
}

impl<T: Coeff> Poly3<T> {
    /// The constant `c`.
    pub fn constant(c: T) -> Self {
        let mut terms = BTreeMap::new();
        if !c.is_zero() {
            terms.insert([0, 0, 0], c);
        }
        Poly3 { terms }
    }

    /// The coordinate `x` (axis 0), `y` (1) or `z` (2).
    pub fn var(axis: usize) -> Self {
        let mut e = [0u32; 3];
        e[axis] = 1;
        Poly3 { terms: BTreeMap::from([(e, T::one())]) }
    }

    /// Build from `(coefficient, [i, j, k])` pairs given as f64 (exactly converted).
    pub fn from_terms(terms: &[(f64, Monomial)]) -> Self {
        let mut p = Poly3::zero();
        for &(c, e) in terms {
            let mut t = BTreeMap::new();
            t.insert(e, T::from_f64(c));
            p = p + Poly3 { terms: t };
        }
        p
    }

    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.terms.keys().map(|e| e[0] + e[1] + e[2]).max().unwrap_or(0)
    }

    /// k·p.
    pub fn scale(&self, k: &T) -> Self {
        let mut out = Poly3::zero();
        for (e, c) in &self.terms {
            let v = c.clone() * k.clone();
            if !v.is_zero() {
                out.terms.insert(*e, v);
            }
        }
        out
    }

    pub(crate) fn pow(&self, n: u32) -> Self {
        let mut acc = Poly3::one();
        for _ in 0..n {
            acc = acc * self.clone();
        }
        acc
    }

    /// Substitute a ring element for each coordinate: `F(vars[0], vars[1], vars[2])`.
    /// With linear `Poly3` arguments this is the affine composition (1.1); with linear
    /// `Poly1` arguments it is F(L(t)) (§3.1). Exact whenever the ring is exact.
    pub fn substitute<R>(&self, vars: &[R; 3], lift: impl Fn(&T) -> R) -> R
    where
        R: Clone + Zero + One + Add<Output = R> + Mul<Output = R>,
    {
        let deg = self.degree() as usize;
        let powers: Vec<Vec<R>> = vars
            .iter()
            .map(|v| {
                let mut p = vec![R::one()];
                for k in 1..=deg {
                    let next = p[k - 1].clone() * v.clone();
                    p.push(next);
                }
                p
            })
            .collect();
        let mut acc = R::zero();
        for (e, c) in &self.terms {
            let term = lift(c) * powers[0][e[0] as usize].clone() * powers[1][e[1] as usize].clone() * powers[2][e[2] as usize].clone();
            acc = acc + term;
        }
        acc
    }

    /// F(P * A) for a 4x4 affine matrix `A` in the row-vector convention (1.1 with A = M^{-1}),
    /// rounding A's entries into the ring (exact for f64 entries and rationals).
    pub fn compose_affine(&self, a: &nalgebra::Matrix4<f64>) -> Poly3<T> {
        self.compose_affine_with(&std::array::from_fn(|i| std::array::from_fn(|j| T::from_f64(a[(i, j)]))))
    }

    /// F(P * A) for a 4x4 affine matrix given in the coefficient ring (row-vector convention).
    pub fn compose_affine_with(&self, a: &[[T; 4]; 4]) -> Poly3<T> {
        let vars: [Poly3<T>; 3] = std::array::from_fn(|j| {
            let mut l = Poly3::constant(a[3][j].clone());
            for (i, row) in a.iter().take(3).enumerate() {
                l = l + Poly3::var(i).scale(&row[j]);
            }
            l
        });
        self.substitute(&vars, |c| Poly3::constant(c.clone()))
    }

    /// F(L(t)) with L(t) = P + t v, exact in the coefficient ring (§3.1).
    pub fn compose_line(&self, p: [f64; 3], v: [f64; 3]) -> Poly1<T> {
        let vars: [Poly1<T>; 3] = std::array::from_fn(|j| Poly1::linear(T::from_f64(p[j]), T::from_f64(v[j])));
        self.substitute(&vars, |c| Poly1::new(vec![c.clone()]))
    }
}

impl Poly3<f64> {
    /// Evaluate for any dual number type, so automatic differentiation applies.
    pub fn eval<D: DualNum<Primitive = f64> + Copy>(&self, p: [D; 3]) -> D {
        let mut acc = D::from(0.0);
        for (e, c) in &self.terms {
            acc += p[0].powi(e[0] as i32) * p[1].powi(e[1] as i32) * p[2].powi(e[2] as i32) * *c;
        }
        acc
    }

    /// The exact rational polynomial with the same (f64) coefficients.
    pub fn to_rational(&self) -> Poly3<BigRational> {
        Poly3 { terms: self.terms.iter().map(|(e, c)| (*e, BigRational::from_f64(*c))).collect() }
    }
}

/// The exact inverse of an affine 4x4 matrix (row-vector convention) with f64 entries,
/// in rationals: M_u⁻¹ = adj(M_u)/det(M_u), bottom row −w·M_u⁻¹. None if M_u is singular.
pub fn exact_affine_inverse(m: &nalgebra::Matrix4<f64>) -> Option<[[BigRational; 4]; 4]> {
    let q = |i: usize, j: usize| BigRational::from_f64(m[(i, j)]);
    let mu: [[BigRational; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| q(i, j)));
    let cof = |i: usize, j: usize| {
        let (r0, r1, c0, c1) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
        mu[r0][c0].clone() * mu[r1][c1].clone() - mu[r0][c1].clone() * mu[r1][c0].clone()
    };
    let det = (0..3).fold(BigRational::zero(), |acc, j| acc + mu[0][j].clone() * cof(0, j));
    if det.is_zero() {
        return None;
    }
    // inverse = adj / det, adj[i][j] = cof(j, i)
    let inv: [[BigRational; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cof(j, i) / det.clone()));
    let mut out: [[BigRational; 4]; 4] = std::array::from_fn(|_| std::array::from_fn(|_| BigRational::zero()));
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = inv[i][j].clone();
        }
    }
    for j in 0..3 {
        let mut acc = BigRational::zero();
        for (k, row) in inv.iter().enumerate() {
            acc += q(3, k) * row[j].clone();
        }
        out[3][j] = -acc;
    }
    out[3][3] = BigRational::one();
    Some(out)
}

impl<T: Coeff> Zero for Poly3<T> {
    fn zero() -> Self {
        Poly3 { terms: BTreeMap::new() }
    }
    fn is_zero(&self) -> bool {
        self.terms.values().all(|c| c.is_zero())
    }
}

impl<T: Coeff> One for Poly3<T> {
    fn one() -> Self {
        Poly3::constant(T::one())
    }
}

impl<T: Coeff> Add for Poly3<T> {
    type Output = Self;
    fn add(mut self, o: Self) -> Self {
        for (e, c) in o.terms {
            let v = match self.terms.remove(&e) {
                Some(a) => a + c,
                None => c,
            };
            if !v.is_zero() {
                self.terms.insert(e, v);
            }
        }
        self
    }
}

impl<T: Coeff> Sub for Poly3<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + o.scale(&-T::one())
    }
}

impl<T: Coeff> Mul for Poly3<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut out = Poly3::zero();
        for (ea, a) in &self.terms {
            for (eb, b) in &o.terms {
                let e = [ea[0] + eb[0], ea[1] + eb[1], ea[2] + eb[2]];
                let mut t = BTreeMap::new();
                t.insert(e, a.clone() * b.clone());
                out = out + Poly3 { terms: t };
            }
        }
        out
    }
}

/// Expand Π (t − rᵢ) in exact rationals, then round each coefficient once to f64.
pub fn from_roots(roots: &[f64]) -> Vec<f64> {
    let mut p = Poly1::new(vec![<BigRational as Coeff>::from_f64(1.0)]);
    for &r in roots {
        p = p * Poly1::linear(-<BigRational as Coeff>::from_f64(r), <BigRational as Coeff>::from_f64(1.0));
    }
    p.to_f64().c
}

/// p(x) by Horner, lowest-first coefficients.
pub fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0f64, |acc, &k| acc * x + k)
}

/// Σ|cᵢ||x|ⁱ by Horner (the scale of p's rounding error at x, and of its backward error):
/// the same operations as `horner_d(|c|, |x|).0`, without building |c|.
pub fn abs_horner(c: &[f64], x: f64) -> f64 {
    let ax = x.abs();
    c.iter().rev().fold(0.0, |acc, k| acc * ax + k.abs())
}

/// p(x) and p′(x) by Horner, lowest-first coefficients.
pub fn horner_d(c: &[f64], x: f64) -> (f64, f64) {
    let (mut p, mut d) = (0.0f64, 0.0f64);
    for &k in c.iter().rev() {
        d = d * x + p;
        p = p * x + k;
    }
    (p, d)
}

/// The Newton polygon of k: the upper convex hull of (i, log₂|kᵢ|) over the nonzero kᵢ,
/// i ≥ `from`, by increasing i (Andrew's monotone chain). An edge from i to j holds j − i roots
/// of modulus near (|kᵢ|/|kⱼ|)^{1/(j−i)}.
pub fn newton_polygon(k: &[f64], from: usize) -> Vec<(usize, f64)> {
    let mut hull: Vec<(usize, f64)> = vec![];
    for (i, c) in k.iter().enumerate().skip(from).filter(|(_, c)| **c != 0.0) {
        let p = (i, c.abs().log2());
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            let cross = (b.0 as f64 - a.0 as f64) * (p.1 - a.1) - (b.1 - a.1) * (p.0 as f64 - a.0 as f64);
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(BigInt::from(n), BigInt::from(d))
    }

    #[test]
    fn sphere_line_composition_is_exact() {
        // x^2 + y^2 + z^2 - 1 along P = (0.1, 0, -3), v = (0, 0.5, 1):
        // (0.1)^2 + (0.5 t)^2 + (t - 3)^2 - 1 = 1.25 t^2 - 6 t + (8 + 0.01) exactly in Q,
        // where 0.1 is the f64 nearest to 1/10 (not 1/10 itself).
        let f: Poly3<BigRational> = Poly3::from_terms(&[(1.0, [2, 0, 0]), (1.0, [0, 2, 0]), (1.0, [0, 0, 2]), (-1.0, [0, 0, 0])]);
        let g = f.compose_line([0.1, 0.0, -3.0], [0.0, 0.5, 1.0]);
        let tenth = BigRational::from_f64(0.1);
        assert_eq!(g.c, vec![tenth.clone() * tenth + q(8, 1), q(-6, 1), q(5, 4)]);
    }

    #[test]
    fn derivative_and_eval() {
        let p = Poly1::new(vec![1.0, -3.0, 0.0, 2.0]); // 2t^3 - 3t + 1
        assert_eq!(p.derivative().c, vec![-3.0, 0.0, 6.0]);
        assert_eq!(p.eval(&2.0), 11.0);
        assert_eq!(Poly1::new(vec![0.0, 0.0]).degree(), 0);
    }
}
