//! Step changes in a series of runs: a piecewise-constant fit with a penalty per step, in
//! the spirit of asv's step detection (airspeed velocity, `asv.step_detect`), on log10 of
//! the values (errors and times change by factors).
//!
//! The fit minimises Σ (yᵢ − μ_segment)² + β·(number of segments) by optimal partitioning
//! (dynamic programming, O(n²)), with β = 3σ² ln n: σ is a robust estimate of the noise,
//! median |yᵢ₊₁ − yᵢ| / (0.6745·√2), floored at `floor`. A change of level smaller than
//! `min_factor` is not a step, and for times a new level must hold for two runs (one slow
//! run is a spike). Pure noise of the same size gives none (tested).

/// One step: the level changes between run `at − 1` and run `at` (indices into the series).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The index of the first point after the step.
    pub at: usize,
    /// The fitted levels before and after, in the series' own units.
    pub before: f64,
    /// The fitted level after it.
    pub after: f64,
}

impl Step {
    /// after / before.
    pub fn factor(&self) -> f64 {
        self.after / self.before
    }
}

/// Tuning of the detector.
#[derive(Debug, Clone, Copy)]
pub struct Detector {
    /// Smallest noise level assumed, in log10 units (deterministic errors repeat exactly).
    pub floor: f64,
    /// Smallest change of level that is a step, as a factor.
    pub min_factor: f64,
    /// Fewest runs on the new level: 1 for errors (deterministic: the first run that changes
    /// is the step), 2 for times, where one slow run is a spike (a timing of one ray
    /// interrupted by the scheduler), not a step.
    pub min_runs: usize,
}

impl Detector {
    /// Errors: deterministic to the last bit for a seed; a step is a factor of 2 or more.
    pub const ERROR: Detector = Detector { floor: 0.01, min_factor: 2.0, min_runs: 1 };
    /// Times: noisy; a step is a factor of 1.5 or more.
    pub const TIME: Detector = Detector { floor: 0.02, min_factor: 1.5, min_runs: 2 };
}

/// log10 of a value, with 0 and ∞ held at the ends of the f64 range; NaN stays NaN.
fn level(v: f64) -> f64 {
    v.clamp(1e-300, 1e300).log10()
}

/// The steps of `values` (NaN entries are skipped and cannot carry a step).
pub fn detect(values: &[f64], d: Detector) -> Vec<Step> {
    let idx: Vec<usize> = (0..values.len()).filter(|&i| !values[i].is_nan()).collect();
    let y: Vec<f64> = idx.iter().map(|&i| level(values[i])).collect();
    let n = y.len();
    if n < 3 {
        return vec![];
    }
    let mut diffs: Vec<f64> = y.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    diffs.sort_by(f64::total_cmp);
    let sigma = (diffs[diffs.len() / 2] / (0.6745 * std::f64::consts::SQRT_2)).max(d.floor);
    let beta = 3.0 * sigma * sigma * (n as f64).ln();
    // Prefix sums for the cost of a segment [s, t): Σy² − (Σy)²/(t − s).
    let (mut s1, mut s2) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for i in 0..n {
        s1[i + 1] = s1[i] + y[i];
        s2[i + 1] = s2[i] + y[i] * y[i];
    }
    let cost = |s: usize, t: usize| {
        let m = (t - s) as f64;
        (s2[t] - s2[s] - (s1[t] - s1[s]).powi(2) / m).max(0.0)
    };
    let mut best = vec![f64::INFINITY; n + 1];
    let mut prev = vec![0usize; n + 1];
    best[0] = -beta;
    for t in 1..=n {
        for s in 0..t {
            let c = best[s] + cost(s, t) + beta;
            if c < best[t] {
                best[t] = c;
                prev[t] = s;
            }
        }
    }
    let mut cuts = vec![n];
    let mut t = n;
    while t > 0 {
        t = prev[t];
        cuts.push(t);
    }
    cuts.reverse();
    let mean = |s: usize, t: usize| (s1[t] - s1[s]) / (t - s) as f64;
    let mut steps = vec![];
    for w in cuts.windows(3) {
        let (a, b) = (mean(w[0], w[1]), mean(w[1], w[2]));
        // A level held for fewer than `min_runs` runs on either side is a spike.
        let held = w[1] - w[0] >= d.min_runs && w[2] - w[1] >= d.min_runs;
        if held && (b - a).abs() >= d.min_factor.log10() {
            steps.push(Step { at: idx[w[1]], before: 10f64.powf(a), after: 10f64.powf(b) });
        }
    }
    steps
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr_free::normal;

    /// Gaussian noise by Box–Muller (no extra crate).
    mod rand_distr_free {
        use rand::Rng;
        pub fn normal(rng: &mut impl Rng) -> f64 {
            let (u, v): (f64, f64) = (rng.gen_range(1e-12..1.0), rng.gen_range(0.0..1.0));
            (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
        }
    }

    fn noisy(n: usize, level: f64, sigma: f64, seed: u64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| level * 10f64.powf(sigma * normal(&mut rng))).collect()
    }

    #[test]
    fn an_injected_step_is_found_at_its_run_and_pure_noise_has_none() {
        for seed in 0..20 {
            // Times of 500 ns with 12 % noise (σ = 0.05 in log10) over 40 runs.
            let quiet = noisy(40, 500.0, 0.05, seed);
            assert!(detect(&quiet, Detector::TIME).is_empty(), "seed {seed}: steps in pure noise: {:?}", detect(&quiet, Detector::TIME));
            let mut stepped = quiet.clone();
            for v in &mut stepped[25..] {
                *v *= 3.0;
            }
            let s = detect(&stepped, Detector::TIME);
            assert_eq!(s.len(), 1, "seed {seed}: {s:?}");
            assert_eq!(s[0].at, 25, "seed {seed}: {s:?}");
            assert!((s[0].factor() - 3.0).abs() < 0.5, "seed {seed}: {s:?}");
        }
    }

    #[test]
    fn one_slow_run_is_a_spike_not_a_step_two_are_a_step() {
        // The newest timing 20× the others (one ray's timing interrupted): no step; the
        // same rise held for two runs: a step at the first of them. An error that rises in
        // the newest run is a step at once (errors are deterministic).
        let mut t = vec![1.0e5, 1.02e5, 0.99e5, 1.01e5];
        t.push(2.0e6);
        assert!(detect(&t, Detector::TIME).is_empty(), "{:?}", detect(&t, Detector::TIME));
        t.push(2.1e6);
        let s = detect(&t, Detector::TIME);
        // (and a spike in the middle of a series is none either)
        let mid = [1.0e5, 1.01e5, 3.0e6, 0.99e5, 1.0e5, 1.02e5];
        assert!(detect(&mid, Detector::TIME).is_empty());
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].at, 4);
        let e = [1e-15, 1e-15, 1e-15, 1e-15, 1e-12];
        assert_eq!(detect(&e, Detector::ERROR).iter().map(|s| s.at).collect::<Vec<_>>(), vec![4]);
    }

    #[test]
    fn deterministic_errors_step_by_a_factor_of_two_or_more_only() {
        let mut e = vec![1e-15; 10];
        e.extend(vec![4e-15; 10]);
        assert_eq!(detect(&e, Detector::ERROR).iter().map(|s| s.at).collect::<Vec<_>>(), vec![10]);
        let mut small = vec![1e-15; 10];
        small.extend(vec![1.5e-15; 10]);
        assert!(detect(&small, Detector::ERROR).is_empty());
        // A failure (∞) after exact agreement (0) is a step; NaN entries are skipped.
        let z = [0.0, 0.0, f64::NAN, 0.0, f64::INFINITY, f64::INFINITY, f64::INFINITY];
        assert_eq!(detect(&z, Detector::ERROR).iter().map(|s| s.at).collect::<Vec<_>>(), vec![4]);
        assert!(detect(&[1.0, 2.0], Detector::ERROR).is_empty(), "too short to judge");
    }
}
