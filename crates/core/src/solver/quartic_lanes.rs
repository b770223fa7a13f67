//! `quartic-fast` on two quartics at once, one per lane of [`F2`]: the same steps as
//! [`super::quartic_real_roots`] ([`super::quartic_fast`]'s, written once over lanes), so each
//! lane gets the bits the scalar path gives, for a quarter fewer instructions per quartic and
//! two dependency chains in flight. Branches become masks; work no lane needs is skipped.
//!
//! A lane is left to the scalar path (not `answered`) for the biquadratic (q below rounding:
//! y² solves a quadratic), which the lanes do not do, and wherever the a-posteriori test
//! ([`super::quartic_certify`]) does not pass: the scalar path then takes the robust one.

use super::quartic_certify::{alternates, polish_certified};
use super::quartic_fast::{biquadratic, cardano, newton3, quadratic_disc, quadratic_roots, resolvent_depressed, viete, Depressed};
use crate::numeric::lanes::{Lane, Mask, F2, M2};

/// The real roots of the quartic k₀ + k₁x + … + k₄x⁴ in each lane of `live` (k₄ ≠ 0, as for
/// [`super::quartic_real_roots`]): four slots per lane, NaN where there is no root, unsorted;
/// and the lanes answered. In an answered lane the slots hold, in some order, exactly the
/// roots [`super::quartic_real_roots`] gives (bit for bit); an unanswered lane must be solved
/// alone.
pub fn real_roots_x2(k: &[F2; 5], live: M2) -> ([F2; 4], M2) {
    let s = F2::splat;
    let none = [s(f64::NAN); 4];
    let dep = Depressed::of(k);
    let (no_root, two) = dep.real_count();
    let mut todo = live & !no_root;
    if !todo.any() {
        return (none, live);
    }
    let (p, q, r) = (dep.p, dep.q, dep.r);
    let (ra, rb, rc) = (p, s(0.25) * p * p - r, s(-0.125) * q * q);
    let (pp, qq, disc) = resolvent_depressed(ra, rb, rc);
    // One real resolvent root (two real roots): Cardano; three (four or no real roots):
    // Viète, refined by Newton.
    let one_real = disc.gt(s(0.0));
    let m = cardano(ra, rc, pp, qq, disc);
    let three = todo & !one_real;
    let m = if three.any() { newton3(ra, rb, rc, F2::select(three, viete(ra, pp, qq), m), three) } else { m };
    let sq = (s(2.0) * m).sqrt();
    let alone = todo & biquadratic(p, q, r, sq);
    todo = todo & !alone;
    if !todo.any() {
        return (none, live & !alone);
    }
    let h = s(0.5) * q / sq;
    let (b1, c1, b2, c2) = (sq, s(0.5) * p + m - h, -sq, s(0.5) * p + m + h);
    let (d1, d2) = (quadratic_disc(b1, c1), quadratic_disc(b2, c2));
    let (x1, x2) = quadratic_roots(b1, c1, d1);
    let (x3, x4) = quadratic_roots(b2, c2, d2);
    let (r1, r2) = (d1.ge(s(0.0)), d2.ge(s(0.0)));
    // The real pair first (one real pair is the rule: one real resolvent root means two
    // real roots), so that the second pair is polished only where both are real.
    let first = [F2::select(r1, x1, x3), F2::select(r1, x2, x4)];
    let second = [F2::select(r1, x3, x1), F2::select(r1, x4, x2)];
    let (v1, v2) = (todo & (r1 | r2), todo & r1 & r2);
    // The count (as the scalar path): four roots, or two where Δ < 0 proves the rest complex.
    let mut proved = v2 | (v1 & two);
    let mut out = none;
    let mut slope = [s(0.0); 4];
    for (i, x) in first.into_iter().enumerate() {
        let (y, ok, d) = polish_certified(k, x - dep.shift);
        out[i] = F2::select(v1, y, s(f64::NAN));
        (slope[i], proved) = (d, proved & ok);
    }
    if v2.any() {
        for (i, x) in second.into_iter().enumerate() {
            let (y, ok, d) = polish_certified(k, x - dep.shift);
            out[2 + i] = F2::select(v2, y, s(f64::NAN));
            (slope[2 + i], proved) = (d, proved & (ok | !v2));
        }
    }
    // The signs of p′ in each proved lane (its roots in the scalar path's order is not needed).
    let alternating = F2::from_fn(|l| {
        let n = if v2.lane(l) { 4 } else { 2 };
        let x: [f64; 4] = std::array::from_fn(|i| out[i].lane(l));
        let d: [f64; 4] = std::array::from_fn(|i| slope[i].lane(l));
        if proved.lane(l) && alternates(&x[..n], &d[..n], k[4].lane(l)) {
            0.0
        } else {
            1.0
        }
    })
    .eq(s(0.0));
    let proved = proved & alternating;
    (out, live & !(todo & !proved) & !alone)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::poly::from_roots;
    use rand::{Rng, SeedableRng};

    /// The answered lanes' roots, sorted, against the scalar path's, bit for bit.
    fn check_pair(a: [f64; 5], b: [f64; 5]) -> [bool; 2] {
        let k: [F2; 5] = std::array::from_fn(|i| F2::from_fn(|l| [a, b][l][i]));
        let (slots, answered) = real_roots_x2(&k, F2::splat(0.0).eq(F2::splat(0.0)));
        let mut done = [false; 2];
        for (l, c) in [a, b].iter().enumerate() {
            if !answered.lane(l) {
                continue;
            }
            done[l] = true;
            let mut got: Vec<f64> = slots.iter().map(|x| x.lane(l)).filter(|x| !x.is_nan()).collect();
            got.sort_by(f64::total_cmp);
            let want: Vec<u64> = super::super::quartic_real_roots(c).as_slice().iter().map(|x| x.to_bits()).collect();
            assert_eq!(got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), want, "lane {l} of {a:?} / {b:?}: {got:?}");
        }
        done
    }

    #[test]
    fn each_lane_gives_the_scalar_roots_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut answered = 0;
        let mut n = 0;
        for _ in 0..4000 {
            // Two real roots and a complex pair (the lanes' case), four real, or none.
            let quartic = |rng: &mut rand_chacha::ChaCha8Rng| -> [f64; 5] {
                let re: f64 = rng.gen_range(-3.0..3.0);
                let im: f64 = rng.gen_range(0.01..2.0);
                let pair = [re * re + im * im, -2.0 * re, 1.0];
                let roots: Vec<f64> = (0..2).map(|_| rng.gen_range(-5.0..5.0)).collect();
                let real = from_roots(&roots);
                let mut c = [0.0; 5];
                match rng.gen_range(0..4) {
                    0 => c.copy_from_slice(&from_roots(&[roots[0], roots[1], re, re + im])),
                    1 => {
                        let other = [pair[0] + 1.0, pair[1], 1.0];
                        for (i, x) in pair.iter().enumerate() {
                            for (j, y) in other.iter().enumerate() {
                                c[i + j] += x * y;
                            }
                        }
                    }
                    _ => {
                        for (i, x) in pair.iter().enumerate() {
                            for (j, y) in real.iter().enumerate() {
                                c[i + j] += x * y;
                            }
                        }
                    }
                }
                c.map(|x| x * rng.gen_range(0.5..2.0))
            };
            let (a, b) = (quartic(&mut rng), quartic(&mut rng));
            answered += check_pair(a, b).iter().filter(|x| **x).count();
            n += 2;
        }
        // Two, four or no real roots: all answered in the lanes (none is biquadratic).
        assert_eq!(answered, n);
    }

    #[test]
    fn lanes_of_different_kinds_do_not_mix() {
        // A two-root quartic beside a four-root one (Viète's resolvent), beside a no-root
        // one, and beside a biquadratic (left alone); with a dead lane.
        let two = from_roots(&[1.0, 2.0]);
        let mut two_pair = [0.0; 5];
        for (i, x) in [2.0, 0.0, 1.0].iter().enumerate() {
            for (j, y) in two.iter().enumerate() {
                two_pair[i + j] += x * y;
            }
        }
        let four: [f64; 5] = from_roots(&[-2.0, -1.0, 0.5, 3.0]).try_into().unwrap();
        let none = [4.0, 0.0, 5.0, 0.0, 1.0];
        let biq = [4.0, 0.0, -5.0, 0.0, 1.0];
        assert_eq!(check_pair(two_pair, four), [true, true]);
        assert_eq!(check_pair(none, two_pair), [true, true]);
        assert_eq!(check_pair(two_pair, biq), [true, false]);
        let k: [F2; 5] = std::array::from_fn(|i| F2::from_fn(|l| [two_pair, none][l][i]));
        let live = F2::from_fn(|l| l as f64).eq(F2::splat(0.0));
        let (slots, answered) = real_roots_x2(&k, live);
        assert!(answered.lane(0) && !answered.lane(1));
        assert_eq!(slots.iter().filter(|x| !x.lane(0).is_nan()).count(), 2);
    }
}
