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
    // Roots whose coefficients leave the f64 range (a product 10^±600) are not a polynomial.
    if !coeffs.iter().all(|c| c.is_finite()) {
        return None;
    }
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

/// The test polynomials of Flocke, "Algorithm 954: An accurate and efficient cubic and
/// quartic equation solver for physical applications", ACM TOMS 41(4), 2015, coefficients
/// highest power first as printed there (the monic forms of polynomials with the roots the
/// paper gives: e.g. 10⁹, 10⁶, 10³, 1; four roots near 1.001; 10⁸⁰ beside −10⁷⁴…; complex
/// pairs of very different sizes). Printed decimals, so the f64 polynomials' roots are
/// certified from the rounded coefficients, not taken from the paper.
const FLOCKE_954: [&[f64]; 22] = [
    &[1.0, -1.00000010000001e14, 1.00000010000001e21, -1e21],
    &[1.0, -3.000003, 3.000006000002, -1.000003000002],
    &[1.0, 8.999e80, -1.0009e161, 1e238],
    &[1.0, 1e24, -1.0, -1e24],
    &[1.0, -1.99999999999999e14, 0.99999999999998e28, 1e28],
    &[1.0, -3e5, 3.0000000001e10, -1.0000000001e15],
    &[1.0, -3.0, 1.00000000000003e14, -1.00000000000001e14],
    &[1.0, -2.0000001e7, 1.00000020000001e14, -1.00000000000001e14],
    &[1.0, 0.99999999999998e14, -1.99999999999998e14, 2e14],
    &[1.0, -1.001001001e9, 1.001002001001e15, -1.001001001e18, 1e18],
    &[1.0, -4.006, 6.018011, -4.018022006, 1.006011006],
    &[1.0, -9.98899e79, -1.1008989e157, -1.010999e233, -1e307],
    &[1.0, -1.00000000000002e14, 1.99999999999999e14, 1.00000000000002e14, -2e14],
    &[1.0, 1e7, -2.00000000000001e14, -1e7, 2e14],
    &[1.0, -9.000002e6, -0.9999981999998e13, 1.9999982e13, -2e13],
    &[1.0, 2.000011e6, 1.010022000028e12, 1.1110056e13, 2.828e13],
    &[1.0, -1.00002011e8, 2.01101022001e11, -1.02200111000011e14, 1.1000011e15],
    &[1.0, -2.0000002e7, 1.01000040000005e14, -2.020001e14, 5.05e14],
    &[1.0, -1.9986e4, 1.00720058e8, -1.8600979874e10, 1.00004909000441e14],
    &[1.0, -4.006, 5.6008018e1, -1.04148036024e2, 6.75896068064016e2],
    &[1.0, -4e3, 6.00001e6, -4.00002e9, 1.000010000009e12],
    &[1.0, -6.0, 1.01000013e8, -2.04000012e8, 1.00000104000004e14],
];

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
            SolverFamily::WideQuartic => {
                let mut ks: Vec<i32> = vec![];
                while ks.len() < 4 {
                    let k = rng.gen_range(-150..=150);
                    if !ks.contains(&k) {
                        ks.push(k);
                    }
                }
                let r: Vec<f64> = ks.iter().map(|k| 10f64.powi(*k) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 }).collect();
                certify(from_roots(&r), None)
            }
            SolverFamily::ClosePair => {
                // (t − a)(t − a − 10^−k)·((t − re)² + im²): the pair beside the complex roots.
                let a: f64 = rng.gen_range(-1.0..1.0);
                let gap = 10f64.powi(-rng.gen_range(3..=12));
                let (re, im): (f64, f64) = (rng.gen_range(-1.0..1.0), rng.gen_range(0.05..1.0));
                let pair = from_roots(&[a, a + gap]);
                let quad = [re * re + im * im, -2.0 * re, 1.0];
                let mut c = vec![0.0; 5];
                for (i, x) in pair.iter().enumerate() {
                    for (j, y) in quad.iter().enumerate() {
                        c[i + j] += x * y;
                    }
                }
                certify(c, Some(vec![a, a + gap]))
            }
            SolverFamily::Flocke954 => {
                // Fixed: the set once, in its order, whatever `count` asks.
                return FLOCKE_954.iter().filter_map(|high| certify(high.iter().rev().copied().collect(), None)).collect();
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
            // A published set is the set, whatever the count.
            let want = if f == SolverFamily::Flocke954 { FLOCKE_954.len() } else { 5 };
            assert_eq!(a.len(), want, "{f:?}");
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
