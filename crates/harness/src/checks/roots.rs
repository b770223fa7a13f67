//! How a solver's or a method's roots compare with the certified reference: the relative error
//! of matched roots (∞ for a wrong count) and the missed and spurious roots.

/// How a solver's real roots compare with a reference.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RootErrors {
    /// Largest relative error |t − t_ref| / max(|t_ref|, scale) over matched roots; +∞ when
    /// the counts differ.
    pub max_rel: f64,
    /// The real-root counts agree.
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
    let max_rel = if count_ok { f.iter().zip(reference).map(|(a, r)| rel(*a, *r)).fold(0.0, f64::max) } else { f64::INFINITY };
    // Greedy matching for classification.
    let mut used = vec![false; f.len()];
    let mut missed = 0;
    for r in reference {
        let best = f.iter().enumerate().filter(|(i, _)| !used[*i]).min_by(|a, b| rel(*a.1, *r).total_cmp(&rel(*b.1, *r)));
        match best {
            Some((i, a)) if rel(*a, *r) <= MATCH => used[i] = true,
            _ => missed += 1,
        }
    }
    let spurious = used.iter().filter(|u| !**u).count();
    RootErrors { max_rel: if max_rel.is_nan() { f64::INFINITY } else { max_rel }, count_ok, missed, spurious }
}

/// A reference root of a ray and its floor: how far in t (absolute) the computed root of a
/// careful method may lie from it (its conditioning-aware tolerance times max(|t|, L)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorRoot {
    /// The reference root.
    pub t: f64,
    /// How far from it (absolute, in t) a careful method's root may be.
    pub floor: f64,
}

/// How a ray method's hits compare with the reference roots of the whole line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RayMatch {
    /// Largest relative error of a hit against its root; +∞ when hits are missing or too many.
    pub max_rel: f64,
    /// Reference roots with no hit.
    pub missed: usize,
    /// Hits with no reference root.
    pub spurious: usize,
    /// The reference roots that could be reported or not: within their floor of t_min or
    /// t_max, or in a cluster whose floors overlap (a near-tangent pair, a multiple root).
    pub optional: usize,
    /// The reference roots that were matched (for the tolerance).
    pub matched: Vec<f64>,
}

/// Compare a ray method's hits with the reference roots of the whole line (ascending). A
/// root inside [t_min, t_max] by more than its floor must be found; one within its floor of
/// either end, or in a cluster of roots whose floors overlap, may be found or not; any other
/// is outside the range and must not be. A hit matching no reference root is spurious
/// unless `backward_ok` says it is a root of a polynomial within the floor's backward error
/// (a near-tangent complex pair found as two real roots).
pub fn compare_ray(found: &[f64], reference: &[FloorRoot], range: (f64, f64), scale: f64, backward_ok: &dyn Fn(f64) -> bool) -> RayMatch {
    #[derive(Clone, Copy, PartialEq)]
    enum Need {
        Required,
        Optional,
        Excluded,
    }
    let (lo, hi) = range;
    let mut need = vec![Need::Excluded; reference.len()];
    let mut i = 0;
    while i < reference.len() {
        // A cluster: consecutive roots whose floor intervals overlap.
        let mut j = i + 1;
        while j < reference.len() && reference[j].t - reference[j].floor <= reference[j - 1].t + reference[j - 1].floor {
            j += 1;
        }
        let (a, b) = (reference[i].t - reference[i].floor, reference[j - 1].t + reference[j - 1].floor);
        let meets = b >= lo && a <= hi;
        let inside = a >= lo && b <= hi;
        let n = match (j - i, meets, inside) {
            (_, false, _) => Need::Excluded,
            (1, true, true) => Need::Required,
            _ => Need::Optional,
        };
        need[i..j].iter_mut().for_each(|x| *x = n);
        i = j;
    }
    let mut f: Vec<f64> = found.to_vec();
    f.sort_by(f64::total_cmp);
    let rel = |a: f64, r: f64| (a - r).abs() / r.abs().max(scale).max(f64::MIN_POSITIVE);
    let mut used = vec![false; f.len()];
    let mut out = RayMatch { optional: need.iter().filter(|n| **n == Need::Optional).count(), ..RayMatch::default() };
    let mut max_rel: f64 = 0.0;
    let mut unmatched = vec![];
    // The matching: roots (ascending; the excluded ones never match) to hits (ascending),
    // in order (no two pairs cross), each pair within MATCH; the fewest required roots
    // missed, then the most pairs, then the smallest largest error (a dynamic programme
    // over the two sorted lists). Taking the roots one by one, each the nearest hit left,
    // let an optional root just behind t_min take the hit of the root just before t_max
    // (found by `surfbench hunt`: a 10⁻¹¹-long window reported a 4·10⁻⁷ error for a hit
    // 2·10⁻¹⁰ off).
    let idx: Vec<usize> = (0..reference.len()).filter(|&i| need[i] != Need::Excluded).collect();
    let (n, m) = (idx.len(), f.len());
    // cost = (missed required, −pairs, largest error); better is smaller.
    type Cost = (usize, i64, f64);
    let better = |a: &Cost, b: &Cost| (a.0, a.1).cmp(&(b.0, b.1)).then(a.2.total_cmp(&b.2)) == std::cmp::Ordering::Less;
    let mut best: Vec<Vec<Cost>> = vec![vec![(usize::MAX, 0, 0.0); m + 1]; n + 1];
    // 0: skip the root, 1: skip the hit, 2: pair them.
    let mut step = vec![vec![0u8; m + 1]; n + 1];
    best[0][0] = (0, 0, 0.0);
    for i in 0..=n {
        for j in 0..=m {
            if i == 0 && j == 0 {
                continue;
            }
            let mut c: Cost = (usize::MAX, 0, 0.0);
            let mut s = 0u8;
            if i > 0 && best[i - 1][j].0 != usize::MAX {
                let p = best[i - 1][j];
                let cand = (p.0 + usize::from(need[idx[i - 1]] == Need::Required), p.1, p.2);
                c = cand;
                s = 0;
            }
            if j > 0 && best[i][j - 1].0 != usize::MAX {
                let cand = best[i][j - 1];
                if c.0 == usize::MAX || better(&cand, &c) {
                    c = cand;
                    s = 1;
                }
            }
            if i > 0 && j > 0 && best[i - 1][j - 1].0 != usize::MAX {
                let e = rel(f[j - 1], reference[idx[i - 1]].t);
                if e <= MATCH {
                    let p = best[i - 1][j - 1];
                    let cand = (p.0, p.1 - 1, p.2.max(e));
                    if c.0 == usize::MAX || better(&cand, &c) {
                        c = cand;
                        s = 2;
                    }
                }
            }
            best[i][j] = c;
            step[i][j] = s;
        }
    }
    let (mut i, mut j) = (n, m);
    let mut missed_roots = vec![];
    while i > 0 || j > 0 {
        match step[i][j] {
            2 => {
                used[j - 1] = true;
                max_rel = max_rel.max(rel(f[j - 1], reference[idx[i - 1]].t));
                out.matched.push(reference[idx[i - 1]].t);
                i -= 1;
                j -= 1;
            }
            1 => j -= 1,
            _ => {
                if need[idx[i - 1]] == Need::Required {
                    missed_roots.push(reference[idx[i - 1]].t);
                }
                i -= 1;
            }
        }
    }
    out.matched.reverse();
    missed_roots.reverse();
    out.missed = missed_roots.len();
    unmatched.extend(missed_roots);
    let left: Vec<f64> = f
        .iter()
        .zip(&used)
        .filter(|(x, u)| !**u && !(x.is_finite() && **x >= lo && **x <= hi && backward_ok(**x)))
        .map(|(x, _)| *x)
        .collect();
    out.spurious = left.len();
    // The t error pairs what is left in order, as the hit counts allow: a hit found far off
    // its root is one error (classified missed and spurious besides), a hit too many or too
    // few is ∞.
    unmatched.sort_by(f64::total_cmp);
    if unmatched.len() == left.len() {
        for (r, x) in unmatched.iter().zip(&left) {
            out.matched.push(*r);
            max_rel = max_rel.max(rel(*x, *r));
        }
    } else {
        max_rel = f64::INFINITY;
    }
    out.max_rel = if max_rel.is_nan() { f64::INFINITY } else { max_rel };
    out
}

/// The conditioning floor of each reference root: the relative forward error that a
/// backward error of ε·Σ|cᵢ||t|ⁱ (one rounding of each coefficient) allows. For a root of
/// multiplicity m (m equal entries of `reference`), (m!·ε·Σ|cᵢ||t|ⁱ / |p⁽ᵐ⁾(t)|)^(1/m) / |t|;
/// for m = 1 that is ε·cond(t). ∞ where the derivative vanishes in f64.
pub fn floors(c: &[f64], reference: &[f64]) -> Vec<f64> {
    use crate::numeric::poly::horner_d;
    // Relative floors are the same for t = 2^e·u and the coefficients scaled by powers of two:
    // evaluated on the exactly scaled polynomial, so that Σ|cᵢ||t|ⁱ does not underflow at a
    // root of 1e-89 beside coefficients of 2^-878 (it did: floor 0, 16 ulps of tolerance, and a
    // hunt found every solver "off the floor" there).
    let (scaled, e) = crate::solver::scale_for_solving(c);
    let c = scaled.as_deref().unwrap_or(c);
    let reference: Vec<f64> = reference.iter().map(|t| crate::numeric::pow2(*t, -e)).collect();
    let mut out = Vec::with_capacity(reference.len());
    let mut i = 0;
    while i < reference.len() {
        let t = reference[i];
        let m = reference[i..].iter().take_while(|x| **x == t).count();
        // The m-th derivative's coefficients, divided by m! (binomial weights, exact in f64
        // for the degrees solved here).
        let dm: Vec<f64> = (m..c.len()).map(|k| c[k] * (0..m).map(|j| (k - j) as f64 / (m - j) as f64).product::<f64>()).collect();
        let mag = crate::numeric::poly::abs_horner(c, t);
        let (pm, _) = horner_d(&dm, t);
        let f = (f64::EPSILON * mag / pm.abs()).powf(1.0 / m as f64) / t.abs().max(f64::MIN_POSITIVE);
        out.extend(std::iter::repeat_n(if f.is_nan() { f64::INFINITY } else { f }, m));
        i += m;
    }
    out
}

/// Whether `found` is at the conditioning floor: every reference root has its own found
/// root (real, or a complex one: a rounded multiple root may come out as a pair) within
/// [`crate::tolerance::SOLVER_FLOOR`] floors plus as many ulps, and every found real root
/// left over has a backward error within as many ulps (a complex pair of the reference
/// closer to the axis than its floor, found as two real roots).
pub fn at_floor(found: &crate::solver::Roots, c: &[f64], reference: &[f64]) -> bool {
    floor_score(found, c, reference).ratio <= 1.0
}

/// How far `found` is from the floor of [`at_floor`]: the largest ratio of a reference
/// root's distance to its nearest found root (real or complex, each used once) over its
/// tolerance (16 floors + 16 ulps)·|t|, ∞ when a root has no candidate left or a real root
/// is left over beyond 16 ulps of backward error (`count_ok` false then); with the
/// relative error and tolerance of the worst root. At the floor exactly when ratio ≤ 1.
pub fn floor_score(found: &crate::solver::Roots, c: &[f64], reference: &[f64]) -> FloorScore {
    let k = crate::tolerance::SOLVER_FLOOR.value;
    let fl = floors(c, reference);
    let cands: Vec<(f64, f64, bool)> =
        found.real.iter().map(|x| (*x, 0.0, true)).chain(found.complex.iter().map(|z| (z.0, z.1, false))).collect();
    let mut used = vec![false; cands.len()];
    let wrong = FloorScore { ratio: f64::INFINITY, rel_error: f64::INFINITY, rel_tol: 0.0, count_ok: false };
    let mut worst = FloorScore { ratio: 0.0, rel_error: 0.0, rel_tol: 0.0, count_ok: true };
    for (r, f) in reference.iter().zip(&fl) {
        let scale = r.abs().max(f64::MIN_POSITIVE);
        let tol = (k * f + k * f64::EPSILON) * scale;
        let dist = |z: &(f64, f64, bool)| (z.0 - r).hypot(z.1);
        let best = (0..cands.len()).filter(|i| !used[*i]).min_by(|a, b| dist(&cands[*a]).total_cmp(&dist(&cands[*b])));
        let Some(i) = best else { return wrong };
        used[i] = true;
        let d = dist(&cands[i]);
        let ratio = if d <= tol {
            if tol > 0.0 {
                d / tol
            } else {
                0.0
            }
        } else if tol > 0.0 && d.is_finite() {
            (d / tol).max(1.0 + f64::EPSILON)
        } else {
            f64::INFINITY
        };
        if !(ratio <= worst.ratio) {
            worst = FloorScore { ratio, rel_error: d / scale, rel_tol: tol / scale, count_ok: true };
        }
    }
    // A real root left over is at the floor only as a root of a polynomial within the
    // same backward error: |p(x)| (compensated Horner, accurate) ≤ k·ε·Σ|cᵢ||x|ⁱ. That is
    // a complex pair of the reference with an imaginary part below its floor, found as real
    // (b² ≈ 4ac one rounding away from a double root).
    // On the exactly scaled polynomial, as the floors: at a root of 1e91 the terms of the
    // unscaled one overflow (inf ≤ inf is false: a root within its floor counted as wrong).
    let (scaled, e) = crate::solver::scale_for_solving(c);
    let cs = scaled.as_deref().unwrap_or(c);
    let backward_ok = |x: f64| {
        let u = crate::numeric::pow2(x, -e);
        crate::numeric::eft::comp_horner(cs, u).abs() <= k * f64::EPSILON * crate::numeric::poly::abs_horner(cs, u)
    };
    if cands.iter().zip(&used).all(|(z, u)| *u || !z.2 || backward_ok(z.0)) {
        worst
    } else {
        wrong
    }
}

/// What [`floor_score`] measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorScore {
    /// The worst relative error over its tolerance (≤ 1: at the floor).
    pub ratio: f64,
    /// The relative error of that root.
    pub rel_error: f64,
    /// Its tolerance.
    pub rel_tol: f64,
    /// No root without a candidate, no real root left over.
    pub count_ok: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_roots_at_the_ends_of_the_range_may_go_either_way() {
        let no = |_: f64| false;
        let r = |t: f64| FloorRoot { t, floor: 1e-15 };
        // On the surface: the true t is 0 = t_min; ±ε or nothing are all fine, but 1 must be found.
        for found in [&[1.0][..], &[1e-17, 1.0], &[-1e-17, 1.0]] {
            let m = compare_ray(found, &[r(0.0), r(1.0)], (0.0, f64::INFINITY), 1.0, &no);
            assert_eq!((m.missed, m.spurious, m.optional), (0, 0, 1), "{found:?}");
        }
        let m = compare_ray(&[], &[r(0.0), r(1.0)], (0.0, f64::INFINITY), 1.0, &no);
        assert_eq!((m.missed, m.spurious), (1, 0));
        assert!(m.max_rel.is_infinite());
        // A root well outside the range must not be reported; one well inside must.
        let m = compare_ray(&[-1.0, 1.0], &[r(-1.0), r(1.0)], (0.0, 2.0), 1.0, &no);
        assert_eq!((m.missed, m.spurious), (0, 1));
        let m = compare_ray(&[1.0], &[r(1.0), r(3.0)], (0.0, 2.0), 1.0, &no);
        assert_eq!((m.missed, m.spurious, m.optional), (0, 0, 0));
        // A segment ending at the hit (t_max = t): either way.
        for found in [&[][..], &[1.0]] {
            let m = compare_ray(found, &[r(1.0)], (0.5, 1.0), 1.0, &no);
            assert_eq!((m.missed, m.spurious), (0, 0), "{found:?}");
        }
        // Two roots whose floors overlap (near tangent): none, one pair, or split.
        let pair = [FloorRoot { t: 1.0, floor: 1e-8 }, FloorRoot { t: 1.0 + 1e-9, floor: 1e-8 }];
        for found in [&[][..], &[1.0, 1.0], &[1.0 - 1e-9, 1.0 + 2e-9]] {
            let m = compare_ray(found, &pair, (0.0, f64::INFINITY), 1.0, &no);
            assert_eq!((m.missed, m.spurious), (0, 0), "{found:?}");
        }
        // No real root, and two found: spurious, unless their backward error is small.
        assert_eq!(compare_ray(&[1.0, 1.0], &[], (0.0, 9.0), 1.0, &no).spurious, 2);
        assert_eq!(compare_ray(&[1.0, 1.0], &[], (0.0, 9.0), 1.0, &|_| true).spurious, 0);
        // A NaN is never a hit.
        assert_eq!(compare_ray(&[f64::NAN], &[], (0.0, 9.0), 1.0, &|_| true).spurious, 1);
    }

    /// Found by `surfbench hunt`: a window [0, t_max] of 6·10⁻¹¹ with one root just behind
    /// t_min and one just before t_max, both optional (within their floors of an end). The
    /// one hit found, 4·10⁻¹⁴ from the second, is that root's; taken in order, the first root
    /// took it and the row said 4.6·10⁻⁷ (the scale is 1.66·10⁻⁴).
    #[test]
    fn a_hit_is_matched_to_its_own_root_not_to_the_first_optional_one() {
        let no = |_: f64| false;
        let r = |t: f64| FloorRoot { t, floor: 1.85e-11 };
        let refs = [r(-1.777e-11), r(5.860_831_899_413_606e-11)];
        let m = compare_ray(&[5.864_594_447_380_218e-11], &refs, (0.0, 5.89e-11), 1.66e-4, &no);
        assert_eq!((m.missed, m.spurious, m.optional), (0, 0, 2));
        assert!(m.max_rel < 3e-10, "{}", m.max_rel);
        assert_eq!(m.matched, vec![5.860_831_899_413_606e-11]);
        // In order: two hits of a near-double root pair with the roots in order, not crossed.
        let pair = [FloorRoot { t: 3.0 - 1.4e-7, floor: 1e-6 }, FloorRoot { t: 3.0 + 1.4e-7, floor: 1e-6 }];
        let m = compare_ray(&[3.0, 3.0 + 4.8e-7], &pair, (0.0, 9.0), 1.0, &no);
        assert!((m.max_rel - 3.4e-7 / 3.0).abs() < 1e-9, "{}", m.max_rel);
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

    #[test]
    fn floors_of_simple_and_multiple_roots() {
        // Kahan's case: the f64 quadratic has a complex pair 1e-8 off the axis (no real
        // reference root); two real roots with backward error below 16ε are at the floor,
        // a real root with a large residual is not.
        let kahan = [23108445.075967792, -46216889.82596779, 23108444.75];
        let two = crate::solver::Roots { real: vec![0.9999999896012272, 1.0000000448076705], complex: vec![] };
        assert!(at_floor(&two, &kahan, &[]));
        assert!(!at_floor(&crate::solver::Roots { real: vec![0.999], complex: vec![] }, &kahan, &[]));
        use crate::solver::Roots;
        // (t − 1)(t − 2) = t² − 3t + 2: cond(1) = (1 + 3 + 2)/(|p′(1)|·1) = 6, cond(2) = (4 + 6 + 2)/(1·2) = 6.
        let c = [2.0, -3.0, 1.0];
        let f = floors(&c, &[1.0, 2.0]);
        assert!((f[0] - 6.0 * f64::EPSILON).abs() < 1e-30 && (f[1] - 6.0 * f64::EPSILON).abs() < 1e-30, "{f:?}");
        // (t − 1)² = t² − 2t + 1: m = 2, p″/2! = 1, Σ|c| = 4: floor √(4ε).
        let f = floors(&[1.0, -2.0, 1.0], &[1.0, 1.0]);
        assert!((f[0] - (4.0 * f64::EPSILON).sqrt()).abs() < 1e-20 && f[0] == f[1], "{f:?}");
        // A double root found as a complex pair within the floor is at the floor; a far one is not.
        let pair = Roots { real: vec![], complex: vec![(1.0, 1e-9), (1.0, -1e-9)] };
        assert!(at_floor(&pair, &[1.0, -2.0, 1.0], &[1.0, 1.0]));
        let far = Roots { real: vec![1.0 + 1e-6, 1.0 - 1e-6], complex: vec![] };
        assert!(!at_floor(&far, &[1.0, -2.0, 1.0], &[1.0, 1.0]));
        // A simple root off by 100 floors is not; a leftover real root is not.
        assert!(at_floor(&Roots { real: vec![1.0, 2.0], complex: vec![] }, &c, &[1.0, 2.0]));
        assert!(!at_floor(&Roots { real: vec![1.0 + 600.0 * f64::EPSILON, 2.0], complex: vec![] }, &c, &[1.0, 2.0]));
        assert!(!at_floor(&Roots { real: vec![1.0, 2.0, 3.0], complex: vec![] }, &c, &[1.0, 2.0]));
    }
}
