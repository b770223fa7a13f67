//! The names of the case files, each an enum from one list ([`Named::ALL`]) that the parser,
//! the messages, the docs (a test checks `cases/README.md`) and the checks all use; and the
//! structured names the rows carry: a surface of a sweep, a sweep family and its parameter.

use crate::geom::shape::Kind;

pub use crate::names::Named;

surfbench_core::named! {
    /// A polynomial family of the solver comparison (`[solvers] families`).
    pub enum SolverFamily {
        /// Quartics with 4 real roots uniform in (−0.5, 0.5) (TOMS 1010's sample B).
        SampleB => "sample-b",
        /// Quartics with coefficients uniform in (−1, 1).
        RandomCoeffs => "random-coeffs",
        /// F(L(t)) of random rays at a torus (quartics).
        TorusRays => "torus-rays",
        /// F(L(t)) of random rays at the unit sphere (quadratics).
        SphereRays => "sphere-rays",
        /// Double, triple and quadruple roots, and pairs 10⁻ᵏ apart.
        Clustered => "clustered",
        /// Cubics with three real roots.
        CubicRealRoots => "cubic-real-roots",
        /// F(L(t)) of random rays at xyz − 1 = 0 (cubics).
        CubicRays => "cubic-rays",
        /// Wilkinson's Π(t − k), k = 1..10 (exact integer coefficients), scaled by 2^j.
        Wilkinson10 => "wilkinson-10",
        /// The same to k = 20: the coefficients round (20! > 2⁵³), the classic ill-conditioned case.
        Wilkinson20 => "wilkinson-20",
        /// Mignotte-like tⁿ − 2(a t − 1)²: two real roots within ~a^−(n+2)/2 of 1/a.
        Mignotte => "mignotte",
        /// Three or four real roots of magnitudes 10^k, k spread over ±100 (±75 for four).
        WideRange => "wide-range",
        /// (t − a)^m (t − b)^k with dyadic a, b: exactly repeated roots, m, k ≤ 4.
        Repeated => "repeated",
        /// Kahan's quadratics a t² + b t + c with b² ≈ 4ac: two roots 1e-8 apart near 1.
        Kahan => "kahan",
        /// Quartics with four real roots ±10^k, k spread over ±150 (issue #32).
        WideQuartic => "wide-quartic",
        /// Quartics with two real roots 10^−k apart (k = 3..12) beside a complex pair.
        ClosePair => "close-pair",
        /// The published test set of Flocke's Algorithm 954 (ACM TOMS 41(4), 2015): 9 cubics
        /// and 13 quartics with their coefficients as printed.
        Flocke954 => "flocke-954",
    }
}

surfbench_core::named! {
    /// A root-cluster sweep of the solver comparison (`[solvers] sweeps`).
    pub enum ClusterSweep {
        /// Two roots 10^−k apart, k = 1..15.
        PairGap => "pair-gap",
        /// A root of multiplicity k = 2, 3, 4.
        Multiplicity => "multiplicity",
    }
}

impl ClusterSweep {
    /// The sweep parameters k.
    pub fn exponents(self) -> std::ops::RangeInclusive<i32> {
        match self {
            ClusterSweep::PairGap => 1..=15,
            ClusterSweep::Multiplicity => 2..=4,
        }
    }
}

surfbench_core::named! {
    /// A ray sweep family (`[[rays.sweep]] kind`).
    pub enum RaySweep {
        /// Origin at R·10^k from the centre.
        Distance => "distance",
        /// Impact parameter R(1 − 10^−k).
        Grazing => "grazing",
    }
}

surfbench_core::named! {
    /// A class of the random rays (`[rays] classes`): `random = N` draws its rays from the
    /// classes in turn (ray i from class i mod |classes|), each tagged `class=<name>` in `input`.
    pub enum RayClass {
        /// An origin at three bounding radii, a unit direction aimed into the bounding sphere.
        Outside => "outside",
        /// The same with |d| = 2^k (k in ±30), a non-dyadic |d| = 10^x (x in ±8), or an
        /// axis-aligned d whose other components are exact 0 or −0.
        Scaled => "scaled",
        /// An origin inside the surface (F < 0), any direction.
        Inside => "inside",
        /// An origin on the surface, or ±1 ulp or ±10^−k·L (k = 1..15) from it along the normal,
        /// aimed in or out (secondary rays).
        Near => "near",
        /// t_min > 0 and a finite t_max ending before, at or just after a hit (shadow rays).
        Segment => "segment",
        /// Tangent to the surface itself at one of its points (for a torus also on the outer
        /// and inner equators and the top circle).
        Tangent => "tangent",
    }
}

surfbench_core::named! {
    /// Where a distance sweep aims (`[[rays.sweep]] target`).
    pub enum SweepTarget {
        /// At the centre.
        Centre => "centre",
        /// At c + R(1 − 10⁻³)·w, just inside the silhouette.
        Edge => "edge",
    }
}

surfbench_core::named! {
    /// A surface-parameter sweep (`vary.kind`).
    pub enum VaryKind {
        /// Every length × L.
        ScaleUp => "scale-up",
        /// Every length × 1/L.
        ScaleDown => "scale-down",
        /// A torus's minor radius = major/L.
        Thin => "thin",
        /// An ellipsoid's third axis = first/L.
        Aspect => "aspect",
        /// A deformation of condition number L.
        Condition => "condition",
    }
}

impl VaryKind {
    /// The surface kinds the sweep applies to.
    pub fn kinds(self) -> &'static [Kind] {
        match self {
            VaryKind::Thin => &[Kind::Torus],
            VaryKind::Aspect => &[Kind::Ellipsoid],
            _ => &[Kind::Sphere, Kind::Torus, Kind::Ellipsoid],
        }
    }
}

surfbench_core::named! {
    /// One of the fixed rays of a surface sweep.
    pub enum VaryRay {
        /// From three bounding radii, at the centre.
        Centre => "centre",
        /// The same, half a radius beside it.
        Offset => "offset",
        /// From above onto an ellipsoid's flat side.
        Face => "face",
        /// A torus: along x through the centre (4 hits).
        Hole => "hole",
        /// A torus: down its axis (no hit).
        Axis => "axis",
        /// A torus: parallel to z through x = R (hits at ±r).
        Tube => "tube",
        /// A torus: parallel to z at x = R + r(1 − 10⁻³).
        Graze => "graze",
        /// The `centre` ray with its direction not of unit length but of the scene's size.
        Stretched => "stretched",
    }
}

/// A sweep family: what the breakdown tables and plots are keyed by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sweep {
    /// A ray sweep; `distance` aimed at the edge is its own family (`distance-edge`).
    Ray(RaySweep, SweepTarget),
    /// A surface sweep's ray, e.g. `thin-tube`.
    Vary(VaryKind, VaryRay),
    /// A root-cluster sweep of the solver comparison.
    Cluster(ClusterSweep),
    /// A class of the random rays (not a sweep: no parameter; tagged `class=<name>`).
    Class(RayClass),
    /// The worst input an in-run hunt found (`[hunt] budget`; no parameter, tagged
    /// `sweep=hunt:drawn`).
    Hunt,
}

impl Sweep {
    /// A ray class rather than a sweep with a parameter.
    pub fn is_class(self) -> bool {
        matches!(self, Sweep::Class(_))
    }

    /// A sweep with a parameter k (the sweep tables and plots), not a class or the hunt.
    pub fn has_parameter(self) -> bool {
        match self {
            Sweep::Ray(..) | Sweep::Vary(..) | Sweep::Cluster(_) => true,
            Sweep::Class(_) | Sweep::Hunt => false,
        }
    }
}

impl std::fmt::Display for Sweep {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Sweep::Ray(RaySweep::Distance, SweepTarget::Edge) => f.write_str("distance-edge"),
            Sweep::Ray(k, _) => f.write_str(k.name()),
            Sweep::Vary(k, r) => write!(f, "{}-{}", k.name(), r.name()),
            Sweep::Cluster(c) => f.write_str(c.name()),
            Sweep::Class(c) => write!(f, "class-{}", c.name()),
            Sweep::Hunt => f.write_str("hunt"),
        }
    }
}

impl std::str::FromStr for Sweep {
    type Err = String;
    fn from_str(s: &str) -> Result<Sweep, String> {
        if s == "distance-edge" {
            return Ok(Sweep::Ray(RaySweep::Distance, SweepTarget::Edge));
        }
        if s == "hunt" {
            return Ok(Sweep::Hunt);
        }
        if let Some(k) = RaySweep::parse(s) {
            return Ok(Sweep::Ray(k, SweepTarget::Centre));
        }
        if let Some(c) = ClusterSweep::parse(s) {
            return Ok(Sweep::Cluster(c));
        }
        if let Some(c) = s.strip_prefix("class-").and_then(RayClass::parse) {
            return Ok(Sweep::Class(c));
        }
        for k in VaryKind::ALL {
            if let Some(r) = s.strip_prefix(k.name()).and_then(|r| r.strip_prefix('-')).and_then(VaryRay::parse) {
                return Ok(Sweep::Vary(k, r));
            }
        }
        Err(format!("unknown sweep family `{s}`"))
    }
}

/// Where on its sweep an input sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SweepAt {
    /// The sweep parameter k (larger is more extreme).
    K(f64),
    /// The grazing family's exactly tangent ray.
    Tangent,
    /// The grazing family's ray just outside.
    Outside,
    /// A random ray of a class: no parameter.
    Drawn,
}

impl SweepAt {
    /// k, for a point of a sweep in k.
    pub fn k(self) -> Option<f64> {
        match self {
            SweepAt::K(k) => Some(k),
            _ => None,
        }
    }
}

impl std::fmt::Display for SweepAt {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            SweepAt::K(k) => write!(f, "k={k}"),
            SweepAt::Tangent => f.write_str("tangent"),
            SweepAt::Outside => f.write_str("outside"),
            SweepAt::Drawn => f.write_str("drawn"),
        }
    }
}

/// The sweep membership of one input: its family and parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepTag {
    /// The family.
    pub sweep: Sweep,
    /// The point of it.
    pub at: SweepAt,
}

impl std::fmt::Display for SweepTag {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{}:{}", self.sweep, self.at)
    }
}

impl std::str::FromStr for SweepTag {
    type Err = String;
    /// `<family>:k=<k>`, `<family>:tangent`, `<family>:outside`.
    fn from_str(s: &str) -> Result<SweepTag, String> {
        let (fam, at) = s.split_once(':').ok_or_else(|| format!("sweep tag `{s}` has no `:`"))?;
        let at = match at {
            "tangent" => SweepAt::Tangent,
            "outside" => SweepAt::Outside,
            "drawn" => SweepAt::Drawn,
            _ => SweepAt::K(
                at.strip_prefix("k=").and_then(|k| k.parse().ok()).ok_or_else(|| format!("sweep tag `{s}`: bad parameter `{at}`"))?,
            ),
        };
        Ok(SweepTag { sweep: fam.parse()?, at })
    }
}

/// Longest case or surface name.
pub const MAX_NAME: usize = 100;

/// Case and surface names: 1 to [`MAX_NAME`] characters, no control characters, none of the
/// separators `@ # ; : / \ [ ] * ? |` (they part `expect_fail` entries, filters, sweep tags,
/// timing keys and paths), not `..`. Other characters (HTML ones included) are kept as they
/// are in the CSV files, escaped in HTML and reduced to `[A-Za-z0-9._-@=]` in file names.
pub fn check_name(s: &str) -> Result<(), String> {
    let shown = shown_name(s);
    let n = s.chars().count();
    if s.is_empty() || n > MAX_NAME {
        return Err(format!("`{shown}` ({n} characters): accepted is a name of 1 to {MAX_NAME} characters"));
    }
    if let Some(c) = s.chars().find(|c| c.is_control()) {
        return Err(format!("`{shown}` holds the control character {:?}; accepted is a name without control characters", c));
    }
    if let Some(c) = s.chars().find(|c| "@#;:/\\[]*?|".contains(*c)) {
        return Err(format!("`{shown}` holds `{c}`; accepted is a non-empty name without `@`, `#`, `;`, `:`, `/`, `\\`, `[`, `]`, `*`, `?` or `|` (they separate the parts of `expect_fail` entries, filters, sweep tags and timing keys)"));
    }
    if s.contains("..") || s.trim() != s {
        return Err(format!("`{shown}`: accepted is a name without `..` and without leading or trailing spaces"));
    }
    Ok(())
}

/// A name as messages show it: control characters escaped, cut to 40 characters (`…`).
pub fn shown_name(s: &str) -> String {
    let mut out: String = s.chars().take(40).flat_map(char::escape_debug).collect();
    if s.chars().count() > 40 {
        out.push('…');
    }
    out
}

/// A surface's name in a run: the case file's `name`, with the sweep parameter k when the
/// surface is one step of a `vary` sweep (written `name@k=<k>`).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceName {
    /// The case file's `name`.
    pub base: String,
    /// The `vary` parameter k, for one step of a sweep.
    pub k: Option<f64>,
}

impl SurfaceName {
    /// A name without k.
    pub fn plain(base: &str) -> SurfaceName {
        SurfaceName { base: base.into(), k: None }
    }
}

impl std::fmt::Display for SurfaceName {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self.k {
            None => f.write_str(&self.base),
            Some(k) => write!(f, "{}@k={k}", self.base),
        }
    }
}

impl std::str::FromStr for SurfaceName {
    type Err = String;
    fn from_str(s: &str) -> Result<SurfaceName, String> {
        match s.split_once("@k=") {
            None => Ok(SurfaceName::plain(s)),
            Some((b, k)) => {
                Ok(SurfaceName { base: b.into(), k: Some(k.parse().map_err(|_| format!("surface `{s}`: bad sweep parameter"))?) })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_tags_round_trip() {
        for t in [
            "distance:k=3",
            "distance-edge:k=-1",
            "grazing:tangent",
            "grazing:outside",
            "thin-tube:k=0.25",
            "scale-down-centre:k=300",
            "pair-gap:k=15",
            "multiplicity:k=2",
        ] {
            let tag: SweepTag = t.parse().unwrap();
            assert_eq!(tag.to_string(), t);
        }
        assert!("wobble:k=1".parse::<SweepTag>().is_err());
    }

    #[test]
    fn surface_names_round_trip() {
        for s in ["torus", "t@k=0.25", "scale-up-sphere@k=165"] {
            assert_eq!(s.parse::<SurfaceName>().unwrap().to_string(), s);
        }
    }
}

surfbench_core::named! {
    /// A fixed variant name of the structural checks (§1.3, §2.3, §4.3, `agree`).
    pub enum Tag {
        /// Through the generic (autodiff) F_new.
        Generic => "generic",
        /// Through the composed polynomial of F_new.
        Poly => "poly",
        /// Through the exact rational F_new.
        Exact => "exact",
        /// A conformal map (§2.3).
        Conformal => "conformal",
        /// A non-conformal map (§2.3).
        NonConformal => "non-conformal",
        /// K of the implicit form against the parametric one.
        KImplicitVsParametric => "K:implicit-vs-parametric",
        /// H of the implicit form against the parametric one.
        HImplicitVsParametric => "H:implicit-vs-parametric",
        /// K of F_new (§4.3).
        FNewK => "F_new:K",
        /// H of F_new (§4.3).
        FNewH => "F_new:H",
        /// K of S_new (§4.3).
        SNewK => "S_new:K",
        /// H of S_new (§4.3).
        SNewH => "S_new:H",
    }
}
