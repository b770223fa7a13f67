//! The quartics of the root-cluster sweeps (`[solvers] sweeps`): a pair of roots 10^−k
//! apart (`pair-gap`) or a root of multiplicity k (`multiplicity`), plus roots away from the
//! cluster. Each is Π(t − rᵢ) expanded exactly and rounded once to f64, with the certified
//! real roots of that f64 polynomial.

use crate::inputs::families::{from_roots, Problem};
use crate::inputs::seed::rng_for;
use crate::numeric::certified::expanded;
use crate::numeric::poly::{Coeff, Poly1};
use crate::solver::reference::real_roots_rational as real_roots;
use crate::spec::names::ClusterSweep;
use num_rational::BigRational;
use rand::Rng;

/// Polynomials per sweep point.
pub const PER_K: usize = 8;

/// The nominal roots of one polynomial at k: a cluster at b plus roots away from it.
pub fn nominal(sweep: ClusterSweep, k: i32, rng: &mut impl Rng) -> Vec<f64> {
    let b: f64 = rng.gen_range(-0.8..0.8);
    let mut away = || loop {
        let r: f64 = rng.gen_range(-1.0..1.0);
        if (r - b).abs() > 0.2 {
            return r;
        }
    };
    let (r3, r4) = (away(), away());
    let mut v = match sweep {
        ClusterSweep::PairGap => vec![b, b + 10f64.powi(-k), r3, r4],
        ClusterSweep::Multiplicity => {
            let mut v = vec![b; k as usize];
            v.extend([r3, r4].iter().take(4 - k as usize));
            v
        }
    };
    v.sort_by(f64::total_cmp);
    v
}

/// The [`PER_K`] certified quartics of one sweep point.
pub fn polynomials(sweep: ClusterSweep, k: i32, seed: u64) -> Vec<Problem> {
    let mut rng = rng_for(seed, &format!("cluster/{}", sweep.name()), &k.to_string());
    (0..PER_K)
        .filter_map(|_| {
            let nom = nominal(sweep, k, &mut rng);
            let c = from_roots(&nom);
            let exact = Poly1::new(c.iter().map(|x| BigRational::from_f64(*x)).collect());
            let r = real_roots(&exact, f64::NEG_INFINITY, f64::INFINITY).ok()?;
            Some(Problem { coeffs: c, reference: expanded(&r), nominal: Some(nom) })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_roots_have_the_cluster() {
        let mut rng = rng_for(1, "t", "t");
        let v = nominal(ClusterSweep::PairGap, 6, &mut rng);
        assert_eq!(v.len(), 4);
        assert!(v.windows(2).any(|w| ((w[1] - w[0]) - 1e-6).abs() < 1e-12));
        for m in 2..=4 {
            let v = nominal(ClusterSweep::Multiplicity, m, &mut rng);
            assert_eq!(v.len(), 4);
            let most = v.iter().map(|x| v.iter().filter(|y| *y == x).count()).max();
            assert_eq!(most, Some(m as usize), "{v:?}");
        }
    }
}
