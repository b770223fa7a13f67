//! Aberth–Ehrlich simultaneous iteration (any degree).

use super::{Degrees, Roots, Solver};
use nalgebra::Complex;

type C64 = Complex<f64>;

/// All n roots at once: z_k ← z_k − w_k / (1 − w_k Σ_{j≠k} 1/(z_k − z_j)) with
/// w_k = p(z_k)/p′(z_k), from starting points on circles whose radii come from the Newton
/// polygon of the coefficients (Bini 1996: the upper convex hull of (i, log|cᵢ|); an edge
/// from i to j puts j − i points on the circle of radius |cᵢ/cⱼ|^{1/(j−i)}), so roots
/// spread over 1e±100 each start near their own magnitude. A root stops moving once |p(z_k)| is
/// within the rounding error of evaluating p there (4ε Σ|c_i||z_k|^i, a backward-error
/// test, while its correction is under a tenth of the distance to its nearest neighbour)
/// or its correction is below 4ε|z_k|; at most 500 sweeps. A root is reported real when |im z| ≤ 8ε·|z| (8 ulps), else complex;
/// a real root is then polished by Newton steps evaluated in compensated Horner (Graillat's
/// EFT, [`crate::numeric::eft`]), kept while they lower |p|. Zero roots (c₀ = … = 0) are
/// deflated exactly first; every complex division is Smith's ([`div`]).
pub struct Aberth;

/// a / b by Smith's algorithm (1962): scaled by the larger part of b, so it neither
/// underflows nor overflows where the quotient is representable. The textbook form divides by
/// |b|², which is subnormal once |b| < 1e-154: after root scaling, p′ at a root 1e-93 of a
/// wide-range polynomial is ~1e-157, and the textbook quotient is noise.
fn div(a: C64, b: C64) -> C64 {
    if b.re.abs() >= b.im.abs() {
        let r = b.im / b.re;
        let den = b.re + b.im * r;
        C64::new((a.re + a.im * r) / den, (a.im - a.re * r) / den)
    } else {
        let r = b.re / b.im;
        let den = b.re * r + b.im;
        C64::new((a.re * r + a.im) / den, (a.im * r - a.re) / den)
    }
}

fn eval(k: &[f64], z: C64) -> (C64, C64) {
    let (mut p, mut d) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    for &c in k.iter().rev() {
        d = d * z + p;
        p = p * z + c;
    }
    (p, d)
}

/// Starting points from the Newton polygon: for each edge (i, j) of the upper convex hull of
/// (i, log₂|cᵢ|), j − i points on the circle of radius (|cᵢ|/|cⱼ|)^{1/(j−i)}, spread in angle
/// and rotated off the real axis. A zero c₀ gives a hull starting at the first nonzero one.
fn newton_polygon_start(k: &[f64]) -> Vec<C64> {
    let n = k.len() - 1;
    let hull = crate::numeric::poly::newton_polygon(k, 0);
    let mut z = Vec::with_capacity(n);
    // Roots at 0 (c₀ = … = c_{i0−1} = 0): start them at a tiny radius.
    let i0 = hull.first().map_or(0, |p| p.0);
    for j in 0..i0 {
        z.push(C64::from_polar(f64::MIN_POSITIVE.sqrt(), 0.4 + j as f64));
    }
    for w in hull.windows(2) {
        let ((i, li), (j, lj)) = (w[0], w[1]);
        let m = j - i;
        let r = ((li - lj) / m as f64).exp2().clamp(f64::MIN_POSITIVE, f64::MAX.sqrt());
        for q in 0..m {
            z.push(C64::from_polar(r, 2.0 * std::f64::consts::PI * (q as f64 + 0.5) / m as f64 + 0.4 + i as f64));
        }
    }
    z
}

/// Whether a conjugate pair z, z̄ is as close to the real axis as the polynomial determines:
/// a perturbation within the stop's backward error, 4ε·Σ|cᵢ||x|ⁱ at x = re z, makes it a real
/// double root (or two real roots). With p = ((x − re z)² + (im z)²)·q, merging the pair costs
/// |q|·(im z)², and |q(z)| = |p′(z)|/(2|im z|) at the root: the test is |p′(z)|·|im z|/2 within
/// that backward error. Such a pair is reported as two real roots at re z (a grazing ray's two
/// close hits, which a tiny imaginary part would otherwise lose). Near a double root this is
/// the radius √(2·4ε·Σ|cᵢ||x|ⁱ/|p″(x)|) it replaced, which is ∞ where p″(re z) = 0 for
/// another reason: Flocke's cubic (x − 1)((x − 1)² + 10¹⁴) had its pair 1 ± 10⁷i reported real.
fn within_double_root_floor(k: &[f64], z: &C64) -> bool {
    if k.len() < 3 {
        return false;
    }
    let (_, d) = eval(k, *z);
    let mag = crate::numeric::poly::abs_horner(k, z.re);
    0.5 * d.norm() * z.im.abs() <= 4.0 * f64::EPSILON * mag
}

/// Newton on a real root with p and p′ from compensated Horner: up to 4 steps, each kept
/// only when it lowers |p(x)| and stays within `reach` of the start.
fn polish_real(k: &[f64], x0: f64, reach: f64) -> f64 {
    let mut x = x0;
    use crate::numeric::eft::comp_horner;
    let d: Vec<f64> = (1..k.len()).map(|i| k[i] * i as f64).collect();
    let mut px = comp_horner(k, x);
    for _ in 0..4 {
        if px == 0.0 || d.is_empty() {
            break;
        }
        let dp = comp_horner(&d, x);
        let step = px / dp;
        if !step.is_finite() {
            break;
        }
        let y = x - step;
        if (y - x0).abs() > reach {
            break;
        }
        let py = comp_horner(k, y);
        if py.abs() >= px.abs() {
            break;
        }
        (x, px) = (y, py);
    }
    x
}

/// The roots of a polynomial as [`Solver::solve`] hands it to `solve_as_given` (trimmed,
/// checked, not plain, degree within the limit) that its one exact scaling would not hold (a
/// coefficient pushed into the subnormals or to 0) and whose roots spread over more than one
/// group of magnitudes, by group; None for everything else (the scaling answers those).
fn wide(t: &[f64]) -> Option<Roots> {
    if t.len() < 3 || super::scales_losslessly(t) || !super::quartic_wide::is_wide(t) {
        return None;
    }
    let r = super::quartic_wide::roots_by_magnitude(t);
    let finite = r.real.iter().all(|x| x.is_finite()) && r.complex.iter().all(|z| z.0.is_finite() && z.1.is_finite());
    finite.then_some(r)
}

impl Solver for Aberth {
    /// Every root, a complex pair as both members.
    fn all_roots(&self) -> bool {
        true
    }
    fn name(&self) -> &'static str {
        "aberth"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn max_degree(&self) -> usize {
        super::HIGH_DEGREE
    }
    /// A polynomial whose roots spread over more magnitudes than one exact scaling holds (its
    /// smallest would sink below the subnormals) is solved once per group of magnitudes
    /// ([`super::quartic_wide`]).
    fn solve_as_given(&self, c: &[f64]) -> Option<Roots> {
        wide(c)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        // c₀ = … = c_{m−1} = 0: x = 0 is a root of multiplicity m, exactly; iterating on it
        // would leave m approximations scattered about 1e-154 (the repeated family).
        let m = k.iter().take_while(|c| **c == 0.0).count();
        if m > 0 {
            let mut r = if k.len() - m > 1 { self.solve_exact_degree(&k[m..]) } else { Roots::default() };
            r.real.extend(std::iter::repeat_n(0.0, m));
            r.real.sort_by(f64::total_cmp);
            return r;
        }
        let n = k.len() - 1;
        let mut z = newton_polygon_start(k);
        let mut done = vec![false; n];
        let abs_k: Vec<f64> = k.iter().map(|c| c.abs()).collect();
        for _ in 0..500 {
            let mut converged = true;
            for i in 0..n {
                if done[i] {
                    continue;
                }
                let (p, d) = eval(k, z[i]);
                let bound = 4.0 * f64::EPSILON * abs_k.iter().rev().fold(0.0, |acc, c| acc * z[i].norm() + c);
                let one = C64::new(1.0, 0.0);
                let w = div(p, d);
                let s: C64 = (0..n).filter(|&j| j != i).map(|j| div(one, z[i] - z[j])).sum();
                let step = div(w, one - w * s);
                // At the backward-error floor a root stops, unless its correction is still
                // more than a tenth of the way to its nearest neighbour: then more
                // approximations than roots share one pseudo-zero component (seen on
                // Wilkinson-20, whose components around 192 and 208 merge), and the
                // iteration must push them apart.
                if p.norm() <= bound {
                    let near = (0..n).filter(|&j| j != i).map(|j| (z[i] - z[j]).norm()).fold(f64::INFINITY, f64::min);
                    if !(step.norm() > 0.1 * near) {
                        done[i] = true;
                        continue;
                    }
                }
                if !step.re.is_finite() || !step.im.is_finite() {
                    continue;
                }
                z[i] -= step;
                if step.norm() > 4.0 * f64::EPSILON * z[i].norm() {
                    converged = false;
                } else {
                    done[i] = true;
                }
            }
            if converged {
                break;
            }
        }
        let mut real = vec![];
        let mut complex = vec![];
        for (i, c) in z.iter().enumerate() {
            let partner = (0..n).filter(|&j| j != i).any(|j| (z[j] - c.conj()).norm() < c.im.abs());
            if c.im.abs() <= 8.0 * f64::EPSILON * c.norm() || !partner || within_double_root_floor(k, c) {
                real.push(c.re);
            } else {
                complex.push((c.re, c.im));
            }
        }
        // Polish each real root, never further than a quarter of the way to its nearest
        // neighbour among all the roots (two roots of a cluster must not merge).
        let all: Vec<C64> = z.clone();
        for x in real.iter_mut() {
            let gap = all.iter().map(|w| (w - *x).norm()).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
            *x = polish_real(k, *x, 0.25 * gap);
        }
        real.sort_by(f64::total_cmp);
        Roots { real, complex }
    }
}

#[cfg(test)]
mod tests {
    use super::{div, C64};

    #[test]
    fn smith_division_survives_where_the_textbook_one_underflows() {
        // |b|² = 1e-314 is subnormal: the textbook quotient loses its digits.
        let (a, b) = (C64::new(3e-250, -1e-250), C64::new(1e-157, 2e-158));
        let q = div(a, b);
        let exact = (3e-250 / 1e-157) * C64::new(1.0, -1.0 / 3.0) / C64::new(1.0, 0.2);
        assert!((q - exact).norm() <= 4.0 * f64::EPSILON * exact.norm(), "{q} vs {exact}");
        let textbook = a / b;
        assert!((textbook - exact).norm() > 1e-6 * exact.norm(), "the textbook form is accurate here after all: {textbook}");
        // Both branches (|re b| ≥ |im b| and not) on ordinary values.
        for (a, b) in [(C64::new(1.0, 2.0), C64::new(3.0, -4.0)), (C64::new(-2.0, 0.5), C64::new(0.25, 8.0))] {
            assert!((div(a, b) - a / b).norm() <= 4.0 * f64::EPSILON * (a / b).norm());
        }
    }

    #[test]
    fn zero_roots_are_deflated_exactly() {
        use crate::solver::Solver;
        let r = super::Aberth.solve(&[0.0, 0.0, 0.0, 0.375, 1.0]).unwrap();
        assert_eq!(r.real, vec![-0.375, 0.0, 0.0, 0.0]);
        let r = super::Aberth.solve(&[0.0, 0.0, 1.0]).unwrap();
        assert_eq!(r.real, vec![0.0, 0.0]);
    }
}
