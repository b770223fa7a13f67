//! The one table of tolerances, each with its reason. Every check in surfbench takes its
//! tolerance from here (a case file may only tighten or override one explicitly, and the
//! override is recorded in the check's `tolerance` column).
//!
//! The tolerances are set from the error analysis of the *correct* formula under each
//! derivative method. A printed formula that fails does so by an O(1) factor (or a power
//! of |∇F|), far past these, so no tolerance is near a printed formula's error.

use crate::geom::derivative::Method;

/// One tolerance with its justification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Its name, as the report and the check rows cite it.
    pub name: &'static str,
    /// The value.
    pub value: f64,
    /// Why it is this value.
    pub reason: &'static str,
}

/// Normal direction, exact derivatives (analytic, autodiff): angle in radians.
pub const NORMAL_EXACT: Tolerance = Tolerance {
    name: "normal-angle-exact",
    value: 1e-13,
    reason: "∇F or P_s×P_t from exact derivatives carries a few ulps per component, but the \
             sample point itself is only within ~1 ulp of the surface and the sums in ∇F cancel \
             (torus: 4S·x − 8R²x, cond ≈ R/r); the worst measured on the shipped cases is 1.2e-15 rad, \
             and 1e-13 rad (≈ 450 ulps of angle) keeps a ~100× margin while a wrong formula is \
             off by ≥ 1e-3 rad",
};

/// Normal direction from central differences: angle in radians.
pub const NORMAL_FD: Tolerance = Tolerance {
    name: "normal-angle-fd",
    value: 1e-5,
    reason: "central differences with step h (relative to L) have truncation error \
             ~h²·|F‴|·L²/(6|∇F|) and rounding error ~ε·|F|/(h|∇F|); at the default h = 1e-4 the \
             truncation term is ≤ 1e-8 × |F‴|L²/|∇F|, a factor that reaches ~1e3 at regular points \
             of the degree-6 heart (measured worst: 1.8e-6 rad there, 1e-7 elsewhere), so 1e-5 \
             flags a broken stencil, not the expected O(h²)",
};

/// Curvature (K, H) from exact derivatives: relative error.
pub const CURVATURE_EXACT: Tolerance = Tolerance {
    name: "curvature-rel-exact",
    value: 1e-11,
    reason: "the curvature formulas subtract O(|∇F|²|hess|) terms ((4.2)'s |∇F|²tr − ∇F·hess·∇Fᵀ) \
             and divide by |∇F|³⁻⁴; with the shipped surfaces' condition (≤ 1e4 at the sampled \
             points) the worst measured error is 4e-13, and 1e-11 keeps a 25× margin",
};

/// Curvature from central differences: relative error.
pub const CURVATURE_FD: Tolerance = Tolerance {
    name: "curvature-rel-fd",
    value: 1e-4,
    reason: "second differences have rounding error ~ε·|F|/(h²|∇F|) plus truncation ~h²; at the \
             default h = 1e-4 (relative to the surface's length scale) that is ~1e-8 + 1e-8·|F⁗|, \
             and 1e-4 leaves room for the larger fourth derivatives of the torus and the sextic",
};

/// Floor for relative curvature errors, as a fraction of the principal-curvature scale
/// κ_max = max(|κ₁|, |κ₂|) of the reference (κ_max² for K, κ_max for H; 1/L when κ_max = 0).
pub const CURVATURE_FLOOR: Tolerance = Tolerance {
    name: "curvature-floor",
    value: 1e-2,
    reason: "K = κ₁κ₂ and H = (κ₁+κ₂)/2 can be 0 or tiny while κ_max is not (cylinders, cones, \
             the torus's top circles), and a correct formula then has an absolute error ~c·ε·κ_max² \
             (resp. κ_max); errors are divided by max(|ref|, 1e-2 × κ_max^p), so values below 1% \
             of the curvature scale are measured against that scale rather than against 0",
};

/// Residual |F(P)| / (|∇F(P)|·L) for a point that should lie on the surface ((1.1), (1.2)).
pub const RESIDUAL: Tolerance = Tolerance {
    name: "residual",
    value: 1e-12,
    reason: "|F|/|∇F| is the first-order distance to the surface; mapping a point by M and back \
             by M⁻¹ costs ~cond(M_u)·ε relative to L, and the shipped maps have cond ≤ 1e2, so \
             1e-12 is 50× the worst expected value (1e2 · 2.2e-16)",
};

/// Threshold above which a claimed non-zero (the fourth coordinate of (N,0)·M⁻ᵀ) counts as non-zero.
pub const NONZERO: Tolerance = Tolerance {
    name: "nonzero",
    value: 1e-12,
    reason: "the fourth coordinate is −N·(w M_u⁻¹); relative to |N||w M_u⁻¹| rounding alone \
             gives ≤ 3ε, so a value above 1e-12 is a genuine non-zero",
};

/// Distance in units in the last place, for values with a correctly rounded (double-double) reference.
pub const ULP_STD: Tolerance = Tolerance {
    name: "ulp-std",
    value: 256.0,
    reason: "the standard curvature forms take ~40 flops with cancellation of order the \
             surface's local condition; the worst measured on the shipped closed-form cases is \
             23 ulps, and 256 ulps (≈ 5.7e-14 relative) keeps a 10× margin",
};

/// Relative error per unit condition number, for properties over random deformations.
pub const PER_CONDITION: Tolerance = Tolerance {
    name: "per-condition",
    value: 1e-13,
    reason: "under a random map M the f64 error of P·M⁻¹, N·M_u⁻ᵀ and the curvature of F_new grows \
             with cond(M_u); ~450 ulps per unit condition covers the ~40-flop formulas while an \
             O(1) formula error stays visible for cond ≤ 1e6",
};

/// Intersection t: tolerance = this × ε × cond(t), the first-order forward-error bound of a
/// backward-stable root finder on the f64 polynomial F(L(t)) (at least 4ε).
pub const INTERSECT_T: Tolerance = Tolerance {
    name: "intersect-t",
    value: 64.0,
    reason: "a root finder with backward error ≤ k·ε·Σ|cᵢ||t|ⁱ moves a simple root by ≤ k·ε·cond(t), \
             cond(t) = Σ|cᵢ||t|ⁱ/(|p′(t)|·max(|t|, L)) for `implicit/<solver>` (F(L(t)) composed exactly, \
             rounded once); every other method works from the f64 ray (F(L(t)) composed in f64, the \
             origin shifted, the ray mapped) and has the ray problem's own floor beside it, \
             cond_ray(t) = (|P| + |t||v| + L)·|∇F|/(|∇F·v|·max(|t|, L/|v|)), one rounding of each input: \
             the larger of the two. k = 64 covers the O(n) rounding of a degree-≤6 solve and \
             the composition, and a multiple root (cond = ∞) is judged by classification only. A root \
             within k·ε·cond of t_min or t_max may be reported or not",
};

/// Intersection t against the dense-scan reference (non-polynomial surfaces).
pub const DENSE_SCAN_T: Tolerance = Tolerance {
    name: "dense-scan-t",
    value: 1e-9,
    reason: "the dense scan bisects each sign change of F to the last bit, and sphere tracing stops at \
             |F| ≤ 1e-12·L and takes two Newton steps; with |∇F·v| ≥ ~1e-3 at non-grazing hits that is \
             ≤ 1e-9 relative",
};

/// Exercise checker: a student's vector is parallel to the reference when |a×b| ≤ this·|a||b|;
/// an implicit equation vanishes on the surface when |G| ≤ this·max|G| off it.
pub const EXERCISE_PARALLEL: Tolerance = Tolerance {
    name: "exercise-parallel",
    value: 1e-8,
    reason: "the reference and a correct answer are both evaluated in f64 from the same instance \
             (errors ~1e-15 relative); a wrong answer is off by O(1) at a generic point, so 1e-8 \
             separates them by seven orders of magnitude and tolerates equivalent rearrangements",
};

/// Exercise checker: an answer smaller than this × the reference magnitude counts as zero.
pub const EXERCISE_ZERO: Tolerance = Tolerance {
    name: "exercise-zero",
    value: 1e-10,
    reason: "a normal or an implicit function that is ~0 at a generic point is degenerate \
             (the zero vector is parallel to everything); below 1e-10 of the reference's size it \
             can only come from cancellation to zero",
};

/// Exercise checker: random instances per check (a count, not a tolerance).
pub const EXERCISE_INSTANCES: Tolerance = Tolerance {
    name: "exercise-instances",
    value: 8.0,
    reason: "each instance draws new curves (or a new surface point set); a wrong answer that agrees \
             with the reference on one random instance by accident is vanishingly unlikely to do so \
             on 8, and 8 × 6 evaluations keep a check under a millisecond",
};

/// Exercise checker: sample points per instance (a count).
pub const EXERCISE_POINTS: Tolerance = Tolerance {
    name: "exercise-points",
    value: 6.0,
    reason: "a normal that is right only at isolated (s, t) — e.g. one missing a factor that \
             vanishes on a curve — is caught at one of 6 random points per instance",
};

/// Spawned-ray offset (property tests at the extremes): a hit point reprojected onto the
/// sphere, c + R(p − c)/|p − c|, is within this many ε of the surface, times |c| + R.
pub const SPAWN_OFFSET: Tolerance = Tolerance {
    name: "spawn-offset",
    value: 8.0,
    reason: "the reprojection costs a subtraction, a norm (4 roundings), a division, a product and \
             an addition: ≤ 7 roundings of quantities bounded by |c| + R (pbrt-v4 uses γ₅|p| for a \
             sphere at the origin); 8 ε·(|c| + R) bounds the distance to the surface",
};

/// Rigid-motion invariance of the nearest hit (property tests at the extremes).
pub const RIGID_T: Tolerance = Tolerance {
    name: "rigid-t",
    value: 64.0,
    reason: "moving the scene rounds every coordinate once more (rotation: 3 products and 2 sums per \
             component, translation: 1 sum), an absolute change ≤ 6ε·S with S = |o| + |c| + |T| + R \
             summed over both scenes; for rays aimed within R/2 of the centre, cos θ ≥ 0.86, so t \
             moves by ≤ 7ε·S/cos θ plus the two solves' 4ε·t; 64 ε·(S + t) covers both with margin",
};

/// An explicit sample point (`points`) is on the surface (a validation at load, relative to L).
pub const POINT_ON_SURFACE: Tolerance = Tolerance {
    name: "point-on-surface",
    value: 1e-9,
    reason: "a point typed to 17 digits and rounded to f64 is within ~ε·L of the surface, and \
             |F|/|∇F| evaluated in f64 adds ~cond·ε·L (cond ≤ 1e4 at the shipped points); a point \
             farther than 1e-9·L is a typo, and the formulas checked there would be compared with \
             the reference at another point",
};

/// Every entry, for the report and `surfbench tolerances`.
/// A solver is at the conditioning floor on a polynomial when each root is within this
/// many floors (plus as many ulps) of the certified one ([`crate::checks::roots::floors`]).
pub const SOLVER_FLOOR: Tolerance = Tolerance {
    name: "solver-floor",
    value: 16.0,
    reason: "the floor is the forward error that a backward error of one rounding per \
             coefficient allows (ε·cond(t), or (m!·ε·Σ|cᵢ||t|ⁱ/|p⁽ᵐ⁾(t)|)^(1/m) for a root of \
             multiplicity m); a backward-stable solver's backward error is a small multiple of \
             n·ε, so 16 floors + 16 ulps admits degrees up to ~16 at that constant while an \
             iteration that stops early (a fixed x-tolerance of 1e-12) is off by 1e3 or more",
};

/// Every tolerance, in the order the report lists them.
pub const TABLE: &[Tolerance] = &[
    SOLVER_FLOOR,
    NORMAL_EXACT,
    NORMAL_FD,
    CURVATURE_EXACT,
    CURVATURE_FD,
    CURVATURE_FLOOR,
    RESIDUAL,
    NONZERO,
    ULP_STD,
    PER_CONDITION,
    INTERSECT_T,
    DENSE_SCAN_T,
    EXERCISE_PARALLEL,
    EXERCISE_ZERO,
    EXERCISE_INSTANCES,
    EXERCISE_POINTS,
    SPAWN_OFFSET,
    POINT_ON_SURFACE,
    RIGID_T,
];

/// The normal tolerance for a derivative method.
pub fn normal(method: Method) -> Tolerance {
    match method {
        Method::Fd(_) => NORMAL_FD,
        _ => NORMAL_EXACT,
    }
}

/// The curvature tolerance for a derivative method.
pub fn curvature(method: Method) -> Tolerance {
    match method {
        Method::Fd(_) => CURVATURE_FD,
        _ => CURVATURE_EXACT,
    }
}

#[cfg(test)]
mod tests {
    /// Every `pub const …: Tolerance` in this file is in TABLE (so the report lists it).
    #[test]
    fn table_lists_every_tolerance() {
        let src = include_str!("tolerance.rs");
        let defined = src.lines().filter(|l| l.starts_with("pub const ") && l.contains(": Tolerance =")).count();
        assert_eq!(defined, super::TABLE.len());
        let mut names: Vec<&str> = super::TABLE.iter().map(|t| t.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), super::TABLE.len(), "tolerance names are unique");
    }
}
