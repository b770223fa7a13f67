//! Seeded input families for the root-solver comparison (§3.1): every solver sees the same
//! polynomials, and every polynomial carries its certified reference roots.

use crate::numeric::certified::{expanded, real_roots};
use crate::geom::implicit::Implicit;
use crate::numeric::poly::Poly1;
use crate::inputs::samples::rng_for;
use nalgebra::Vector3;
use num_rational::BigRational;
use rand::Rng;

/// The families, with their CLI/case names.
pub const FAMILIES: &[&str] = &[
    "sample-b",
    "random-coeffs",
    "torus-rays",
    "sphere-rays",
    "clustered",
    "cubic-real-roots",
    "cubic-rays",
];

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

/// Expand Π (t − rᵢ) in exact rationals, then round each coefficient once to f64.
pub fn from_roots(roots: &[f64]) -> Vec<f64> {
    use crate::numeric::poly::Coeff;
    let mut p = Poly1::new(vec![BigRational::from_f64(1.0)]);
    for &r in roots {
        p = p * Poly1::linear(-BigRational::from_f64(r), BigRational::from_f64(1.0));
    }
    p.to_f64().c
}

fn certify(coeffs: Vec<f64>, nominal: Option<Vec<f64>>) -> Option<Problem> {
    use crate::numeric::poly::Coeff;
    let exact = Poly1::new(coeffs.iter().map(|c| BigRational::from_f64(*c)).collect());
    let r = real_roots(&exact, f64::NEG_INFINITY, f64::INFINITY).ok()?;
    Some(Problem {
        coeffs,
        reference: expanded(&r),
        nominal,
    })
}

/// A unit-ish ray aimed at a point inside the bounding sphere of radius `rad` (seeded).
pub fn random_ray(rng: &mut impl Rng, rad: f64) -> (Vector3<f64>, Vector3<f64>) {
    let dir_on_sphere = |rng: &mut dyn rand::RngCore| -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            );
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    };
    let origin = dir_on_sphere(rng) * (3.0 * rad);
    let target = dir_on_sphere(rng) * (rad * rng.gen_range(0.0..1.0f64).cbrt());
    (origin, (target - origin).normalize())
}

/// `n` problems of `family`, reproducible from `seed`.
pub fn generate(family: &str, n: usize, seed: u64) -> Vec<Problem> {
    let mut rng = rng_for(seed, "family", family);
    let mut out = Vec::with_capacity(n);
    let mut attempts = 0;
    while out.len() < n && attempts < 20 * n.max(1) {
        attempts += 1;
        let p = match family {
            "sample-b" => {
                let r: Vec<f64> = (0..4).map(|_| rng.gen_range(-0.5..0.5)).collect();
                let mut s = r.clone();
                s.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(s))
            }
            "random-coeffs" => certify((0..5).map(|_| rng.gen_range(-1.0..1.0)).collect(), None),
            "torus-rays" => {
                let t = Implicit::Torus {
                    major: 1.0,
                    minor: 0.25,
                };
                let (o, d) = random_ray(&mut rng, 1.25);
                certify(
                    t.line_poly_rounded(o.into(), d.into()).expect("polynomial"),
                    None,
                )
            }
            "sphere-rays" => {
                let s = Implicit::Sphere {
                    center: [0.0; 3],
                    r: 1.0,
                };
                let (o, d) = random_ray(&mut rng, 1.0);
                certify(
                    s.line_poly_rounded(o.into(), d.into()).expect("polynomial"),
                    None,
                )
            }
            "cubic-real-roots" => {
                let r: Vec<f64> = (0..3).map(|_| rng.gen_range(-1.0..1.0)).collect();
                let mut s = r.clone();
                s.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(s))
            }
            "cubic-rays" => {
                // Rays at xyz − 1 = 0 (exercise 5) from around (1, 1, 1).
                let (o, d) = random_ray(&mut rng, 1.0);
                let o = o + Vector3::new(1.0, 1.0, 1.0);
                let exact = Implicit::CubicXyz
                    .line_poly_exact(o.into(), d.into())
                    .expect("polynomial");
                if exact.degree() != 3 {
                    continue;
                }
                certify(exact.to_f64().c, None)
            }
            "clustered" => {
                let base: f64 = rng.gen_range(-1.0..1.0);
                let k = rng.gen_range(1..=12);
                let delta = 10f64.powi(-k);
                let r = match rng.gen_range(0..4) {
                    0 => vec![
                        base,
                        base,
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                    ],
                    1 => vec![base, base, base, rng.gen_range(-1.0..1.0)],
                    2 => vec![base; 4],
                    _ => vec![
                        base,
                        base + delta,
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                    ],
                };
                let mut s = r.clone();
                s.sort_by(f64::total_cmp);
                certify(from_roots(&r), Some(s))
            }
            _ => return vec![],
        };
        if let Some(p) = p {
            out.push(p);
        }
    }
    out
}

/// How a solver's real roots compare with a reference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RootErrors {
    /// Largest relative error |t − t_ref| / max(|t_ref|, scale) over matched roots; +∞ when
    /// the counts differ.
    pub max_rel: f64,
    pub count_ok: bool,
    /// Reference roots with no found root within `MATCH` relative.
    pub missed: usize,
    /// Found roots with no reference root within `MATCH` relative.
    pub spurious: usize,
}

/// Relative distance within which a found root "is" a reference root for classification.
pub const MATCH: f64 = 1e-6;

/// Compare `found` with `reference` (both with multiplicity).
pub fn compare(found: &[f64], reference: &[f64], scale: f64) -> RootErrors {
    let mut f: Vec<f64> = found.to_vec();
    f.sort_by(f64::total_cmp);
    let rel = |a: f64, r: f64| (a - r).abs() / r.abs().max(scale).max(f64::MIN_POSITIVE);
    let count_ok = f.len() == reference.len();
    let max_rel = if count_ok {
        f.iter()
            .zip(reference)
            .map(|(a, r)| rel(*a, *r))
            .fold(0.0, f64::max)
    } else {
        f64::INFINITY
    };
    // Greedy matching for classification.
    let mut used = vec![false; f.len()];
    let mut missed = 0;
    for r in reference {
        let best = f
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .min_by(|a, b| rel(*a.1, *r).total_cmp(&rel(*b.1, *r)));
        match best {
            Some((i, a)) if rel(*a, *r) <= MATCH => used[i] = true,
            _ => missed += 1,
        }
    }
    let spurious = used.iter().filter(|u| !**u).count();
    RootErrors {
        max_rel: if max_rel.is_nan() {
            f64::INFINITY
        } else {
            max_rel
        },
        count_ok,
        missed,
        spurious,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_are_reproducible_and_certified() {
        for f in FAMILIES {
            let a = generate(f, 5, 1);
            assert_eq!(a.len(), 5, "{f}");
            assert_eq!(a, generate(f, 5, 1));
        }
        let b = generate("sample-b", 3, 2);
        for p in &b {
            assert_eq!(p.reference.len(), 4);
            for (r, n) in p.reference.iter().zip(p.nominal.as_ref().unwrap()) {
                assert!((r - n).abs() < 1e-12, "{r} vs {n}");
            }
        }
    }

    #[test]
    fn compare_classifies() {
        let e = compare(&[1.0, 2.0 + 1e-12], &[1.0, 2.0], 0.0);
        assert!(e.count_ok && e.missed == 0 && e.spurious == 0 && e.max_rel < 1e-11);
        let e = compare(&[1.0], &[1.0, 2.0], 0.0);
        assert!(!e.count_ok && e.missed == 1 && e.max_rel.is_infinite());
        let e = compare(&[1.0, 5.0], &[1.0], 0.0);
        assert_eq!((e.missed, e.spurious), (0, 1));
    }
}
