//! Seeded input families for the root-solver comparison (§3.1): every solver sees the same
//! polynomials, and every polynomial carries its certified reference roots.

use crate::geom::implicit::Implicit;
use crate::inputs::seed::rng_for;
use crate::numeric::certified::expanded;
use crate::numeric::poly::Poly1;
use crate::solver::reference::real_roots_rational as real_roots;
use crate::spec::names::SolverFamily;
use nalgebra::Vector3;
use num_rational::BigRational;
use rand::Rng;

/// One polynomial of a family.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// f64 coefficients, lowest power first.
    pub coeffs: Vec<f64>,
    /// The certified real roots of the f64 polynomial, with multiplicity, ascending.
    pub reference: Vec<f64>,
    /// The roots the family was built from, before rounding the coefficients (if any).
    pub nominal: Option<Vec<f64>>,
}

pub use crate::numeric::poly::from_roots;

fn certify(coeffs: Vec<f64>, nominal: Option<Vec<f64>>) -> Option<Problem> {
    let reference = certified_roots(&coeffs)?;
    Some(Problem { coeffs, reference, nominal })
}

/// The certified real roots of the f64 polynomial `coeffs`, with multiplicity, ascending.
pub fn certified_roots(coeffs: &[f64]) -> Option<Vec<f64>> {
    use crate::numeric::poly::Coeff;
    let exact = Poly1::new(coeffs.iter().map(|c| BigRational::from_f64(*c)).collect());
    let r = real_roots(&exact, f64::NEG_INFINITY, f64::INFINITY).ok()?;
    Some(expanded(&r))
}

/// `n` problems of `family`, reproducible from `seed`.
pub fn generate(family: SolverFamily, n: usize, seed: u64) -> Vec<Problem> {
    let mut rng = rng_for(seed, "family", family.name());
    let mut out = Vec::with_capacity(n);
    let mut attempts = 0;
    while out.len() < n && attempts < 20 * n.max(1) {
        attempts += 1;
        let p = match family {
            SolverFamily::SampleB => {
                let r: Vec<f64> = (0..4).map(|_| rng.gen_range(-0.5..0.5)).collect();
                let mut s = r.clone();
                s.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(s))
            }
            SolverFamily::RandomCoeffs => certify((0..5).map(|_| rng.gen_range(-1.0..1.0)).collect(), None),
            SolverFamily::TorusRays => {
                let t = Implicit::Torus { major: 1.0, minor: 0.25 };
                let (o, d) = crate::inputs::rays::random_ray(&mut rng, 1.25);
                certify(t.line_poly_rounded(o.into(), d.into()).expect("polynomial"), None)
            }
            SolverFamily::SphereRays => {
                let s = Implicit::Sphere { center: [0.0; 3], r: 1.0 };
                let (o, d) = crate::inputs::rays::random_ray(&mut rng, 1.0);
                certify(s.line_poly_rounded(o.into(), d.into()).expect("polynomial"), None)
            }
            SolverFamily::CubicRealRoots => {
                let r: Vec<f64> = (0..3).map(|_| rng.gen_range(-1.0..1.0)).collect();
                let mut s = r.clone();
                s.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(s))
            }
            SolverFamily::CubicRays => {
                // Rays at xyz − 1 = 0 (exercise 5) from around (1, 1, 1).
                let (o, d) = crate::inputs::rays::random_ray(&mut rng, 1.0);
                let o = o + Vector3::new(1.0, 1.0, 1.0);
                let exact = Implicit::CubicXyz.line_poly_exact(o.into(), d.into()).expect("polynomial");
                if exact.degree() != 3 {
                    continue;
                }
                certify(exact.to_f64().c, None)
            }
            SolverFamily::Clustered => {
                let base: f64 = rng.gen_range(-1.0..1.0);
                let k = rng.gen_range(1..=12);
                let delta = 10f64.powi(-k);
                let r = match rng.gen_range(0..4) {
                    0 => vec![base, base, rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)],
                    1 => vec![base, base, base, rng.gen_range(-1.0..1.0)],
                    2 => vec![base; 4],
                    _ => vec![base, base + delta, rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)],
                };
                let mut s = r.clone();
                s.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(s))
            }
            SolverFamily::Wilkinson10 | SolverFamily::Wilkinson20 => {
                let n = if family == SolverFamily::Wilkinson10 { 10 } else { 20 };
                // Scaled by 2^j (exact) and mirrored at random: the same conditioning at
                // every scale and sign.
                let s = 2f64.powi(rng.gen_range(-8..=8)) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
                let r: Vec<f64> = (1..=n).map(|k| k as f64 * s).collect();
                let mut sorted = r.clone();
                sorted.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(sorted))
            }
            SolverFamily::Mignotte => {
                let n = rng.gen_range(5..=10usize);
                let a = rng.gen_range(3..=20) as f64;
                // tⁿ − 2(a t − 1)² = tⁿ − 2a²t² + 4a t − 2.
                let mut c = vec![0.0; n + 1];
                c[n] = 1.0;
                c[2] -= 2.0 * a * a;
                c[1] += 4.0 * a;
                c[0] -= 2.0;
                certify(c, None)
            }
            SolverFamily::WideRange => {
                let (m, span) = if rng.gen_bool(0.5) { (3, 100) } else { (4, 75) };
                let mut ks: Vec<i32> = vec![];
                while ks.len() < m {
                    let k = rng.gen_range(-span..=span);
                    if !ks.contains(&k) {
                        ks.push(k);
                    }
                }
                let r: Vec<f64> = ks.iter().map(|k| 10f64.powi(*k) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 }).collect();
                certify(from_roots(&r), None)
            }
            SolverFamily::Repeated => {
                let a = rng.gen_range(-16..=16) as f64 / 8.0;
                let b = loop {
                    let b = rng.gen_range(-16..=16) as f64 / 8.0;
                    if b != a {
                        break b;
                    }
                };
                let (m, k) = (rng.gen_range(2..=4), rng.gen_range(1..=3));
                let r: Vec<f64> = std::iter::repeat_n(a, m).chain(std::iter::repeat_n(b, k)).collect();
                let mut sorted = r.clone();
                sorted.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(sorted))
            }
            SolverFamily::Kahan => {
                // a (t − r₁)(t − r₂), r = 1 + δ, δ ~ 1e-8, a ~ 1e8 (Kahan's 94906265.625 t² −
                // 189812534 t + 94906268.375 is one such): b² − 4ac cancels to ~1e-16 of b².
                let a = (rng.gen_range(1e7..1e8f64) * 8.0).round() / 8.0;
                let (r1, r2) = (1.0 + rng.gen_range(-1e-8..1e-8), 1.0 + rng.gen_range(-1e-8..1e-8));
                certify(vec![a * r1 * r2, -a * (r1 + r2), a], None)
            }
        };
        if let Some(p) = p {
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_are_reproducible_and_certified() {
        for f in SolverFamily::ALL.iter().copied() {
            let a = generate(f, 5, 1);
            assert_eq!(a.len(), 5, "{f:?}");
            assert_eq!(a, generate(f, 5, 1));
        }
        let b = generate(SolverFamily::SampleB, 3, 2);
        for p in &b {
            assert_eq!(p.reference.len(), 4);
            for (r, n) in p.reference.iter().zip(p.nominal.as_ref().unwrap()) {
                assert!((r - n).abs() < 1e-12, "{r} vs {n}");
            }
        }
    }
}
