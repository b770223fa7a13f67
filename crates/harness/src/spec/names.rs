//! The names of the case files, each an enum from one list ([`Named::ALL`]) that the parser,
//! the messages, the docs (a test checks `cases/README.md`) and the checks all use; and the
//! structured names the rows carry: a surface of a sweep, a sweep family and its parameter.

use crate::geom::shape::Kind;

/// A name enum: one list, its case-file spellings, a parser and the "accepted:" text.
pub trait Named: Copy + PartialEq + 'static {
    const ALL: &'static [Self];
    fn name(self) -> &'static str;
    fn parse(s: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|x| x.name() == s)
    }
    /// Every name, comma-separated.
    fn accepted() -> String {
        Self::ALL.iter().map(|x| x.name()).collect::<Vec<_>>().join(", ")
    }
}

/// A polynomial family of the solver comparison (`[solvers] families`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SolverFamily {
    SampleB,
    RandomCoeffs,
    TorusRays,
    SphereRays,
    Clustered,
    CubicRealRoots,
    CubicRays,
    /// Wilkinson's Π(t − k), k = 1..10 (exact integer coefficients), scaled by 2^j.
    Wilkinson10,
    /// The same to k = 20: the coefficients round (20! > 2⁵³), the classic ill-conditioned case.
    Wilkinson20,
    /// Mignotte-like tⁿ − 2(a t − 1)²: two real roots within ~a^−(n+2)/2 of 1/a.
    Mignotte,
    /// Three or four real roots of magnitudes 10^k, k spread over ±100 (±75 for four).
    WideRange,
    /// (t − a)^m (t − b)^k with dyadic a, b: exactly repeated roots, m, k ≤ 4.
    Repeated,
    /// Kahan's quadratics a t² + b t + c with b² ≈ 4ac: two roots 1e-8 apart near 1.
    Kahan,
}

impl Named for SolverFamily {
    const ALL: &'static [SolverFamily] = &[
        SolverFamily::SampleB,
        SolverFamily::RandomCoeffs,
        SolverFamily::TorusRays,
        SolverFamily::SphereRays,
        SolverFamily::Clustered,
        SolverFamily::CubicRealRoots,
        SolverFamily::CubicRays,
        SolverFamily::Wilkinson10,
        SolverFamily::Wilkinson20,
        SolverFamily::Mignotte,
        SolverFamily::WideRange,
        SolverFamily::Repeated,
        SolverFamily::Kahan,
    ];
    fn name(self) -> &'static str {
        match self {
            SolverFamily::SampleB => "sample-b",
            SolverFamily::RandomCoeffs => "random-coeffs",
            SolverFamily::TorusRays => "torus-rays",
            SolverFamily::SphereRays => "sphere-rays",
            SolverFamily::Clustered => "clustered",
            SolverFamily::CubicRealRoots => "cubic-real-roots",
            SolverFamily::CubicRays => "cubic-rays",
            SolverFamily::Wilkinson10 => "wilkinson-10",
            SolverFamily::Wilkinson20 => "wilkinson-20",
            SolverFamily::Mignotte => "mignotte",
            SolverFamily::WideRange => "wide-range",
            SolverFamily::Repeated => "repeated",
            SolverFamily::Kahan => "kahan",
        }
    }
}

/// A root-cluster sweep of the solver comparison (`[solvers] sweeps`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClusterSweep {
    /// Two roots 10^−k apart, k = 1..15.
    PairGap,
    /// A root of multiplicity k = 2, 3, 4.
    Multiplicity,
}

impl Named for ClusterSweep {
    const ALL: &'static [ClusterSweep] = &[ClusterSweep::PairGap, ClusterSweep::Multiplicity];
    fn name(self) -> &'static str {
        match self {
            ClusterSweep::PairGap => "pair-gap",
            ClusterSweep::Multiplicity => "multiplicity",
        }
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

/// A ray sweep family (`[[rays.sweep]] kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RaySweep {
    /// Origin at R·10^k from the centre.
    Distance,
    /// Impact parameter R(1 − 10^−k).
    Grazing,
}

impl Named for RaySweep {
    const ALL: &'static [RaySweep] = &[RaySweep::Distance, RaySweep::Grazing];
    fn name(self) -> &'static str {
        match self {
            RaySweep::Distance => "distance",
            RaySweep::Grazing => "grazing",
        }
    }
}

/// A class of the random rays (`[rays] classes`): `random = N` draws its rays from the
/// classes in turn (ray i from class i mod |classes|), each tagged `class=<name>` in `input`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RayClass {
    /// An origin at three bounding radii, a unit direction aimed into the bounding sphere.
    Outside,
    /// The same with |d| = 2^k (k in ±30), a non-dyadic |d| = 10^x (x in ±8), or an
    /// axis-aligned d whose other components are exact 0 or −0.
    Scaled,
    /// An origin inside the surface (F < 0), any direction.
    Inside,
    /// An origin on the surface, or ±1 ulp or ±10^−k·L (k = 1..15) from it along the normal,
    /// aimed in or out (secondary rays).
    Near,
    /// t_min > 0 and a finite t_max ending before, at or just after a hit (shadow rays).
    Segment,
    /// Tangent to the surface itself at one of its points (for a torus also on the outer
    /// and inner equators and the top circle).
    Tangent,
}

impl Named for RayClass {
    const ALL: &'static [RayClass] =
        &[RayClass::Outside, RayClass::Scaled, RayClass::Inside, RayClass::Near, RayClass::Segment, RayClass::Tangent];
    fn name(self) -> &'static str {
        match self {
            RayClass::Outside => "outside",
            RayClass::Scaled => "scaled",
            RayClass::Inside => "inside",
            RayClass::Near => "near",
            RayClass::Segment => "segment",
            RayClass::Tangent => "tangent",
        }
    }
}

/// Where a distance sweep aims (`[[rays.sweep]] target`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SweepTarget {
    Centre,
    Edge,
}

impl Named for SweepTarget {
    const ALL: &'static [SweepTarget] = &[SweepTarget::Centre, SweepTarget::Edge];
    fn name(self) -> &'static str {
        match self {
            SweepTarget::Centre => "centre",
            SweepTarget::Edge => "edge",
        }
    }
}

/// A surface-parameter sweep (`vary.kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VaryKind {
    ScaleUp,
    ScaleDown,
    Thin,
    Aspect,
    Condition,
}

impl Named for VaryKind {
    const ALL: &'static [VaryKind] = &[VaryKind::ScaleUp, VaryKind::ScaleDown, VaryKind::Thin, VaryKind::Aspect, VaryKind::Condition];
    fn name(self) -> &'static str {
        match self {
            VaryKind::ScaleUp => "scale-up",
            VaryKind::ScaleDown => "scale-down",
            VaryKind::Thin => "thin",
            VaryKind::Aspect => "aspect",
            VaryKind::Condition => "condition",
        }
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

/// One of the fixed rays of a surface sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VaryRay {
    Centre,
    Offset,
    Face,
    Hole,
    Axis,
    Tube,
    Graze,
    /// The `centre` ray with its direction not of unit length but of the scene's size.
    Stretched,
}

impl Named for VaryRay {
    const ALL: &'static [VaryRay] =
        &[VaryRay::Centre, VaryRay::Offset, VaryRay::Face, VaryRay::Hole, VaryRay::Axis, VaryRay::Tube, VaryRay::Graze, VaryRay::Stretched];
    fn name(self) -> &'static str {
        match self {
            VaryRay::Centre => "centre",
            VaryRay::Offset => "offset",
            VaryRay::Face => "face",
            VaryRay::Hole => "hole",
            VaryRay::Axis => "axis",
            VaryRay::Tube => "tube",
            VaryRay::Graze => "graze",
            VaryRay::Stretched => "stretched",
        }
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
}

impl Sweep {
    /// A ray class rather than a sweep with a parameter.
    pub fn is_class(self) -> bool {
        matches!(self, Sweep::Class(_))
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
        }
    }
}

impl std::str::FromStr for Sweep {
    type Err = String;
    fn from_str(s: &str) -> Result<Sweep, String> {
        if s == "distance-edge" {
            return Ok(Sweep::Ray(RaySweep::Distance, SweepTarget::Edge));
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
                return Ok(Sweep::Vary(*k, r));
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
    pub sweep: Sweep,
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
    pub base: String,
    pub k: Option<f64>,
}

impl SurfaceName {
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

/// A fixed variant name of the structural checks (§1.3, §2.3, §4.3, `agree`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Tag {
    /// Through the generic (autodiff) F_new.
    Generic,
    /// Through the composed polynomial of F_new.
    Poly,
    Exact,
    Conformal,
    NonConformal,
    KImplicitVsParametric,
    HImplicitVsParametric,
    FNewK,
    FNewH,
    SNewK,
    SNewH,
}

impl Tag {
    pub const ALL: [Tag; 11] = [
        Tag::Generic,
        Tag::Poly,
        Tag::Exact,
        Tag::Conformal,
        Tag::NonConformal,
        Tag::KImplicitVsParametric,
        Tag::HImplicitVsParametric,
        Tag::FNewK,
        Tag::FNewH,
        Tag::SNewK,
        Tag::SNewH,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Tag::Generic => "generic",
            Tag::Poly => "poly",
            Tag::Exact => "exact",
            Tag::Conformal => "conformal",
            Tag::NonConformal => "non-conformal",
            Tag::KImplicitVsParametric => "K:implicit-vs-parametric",
            Tag::HImplicitVsParametric => "H:implicit-vs-parametric",
            Tag::FNewK => "F_new:K",
            Tag::FNewH => "F_new:H",
            Tag::SNewK => "S_new:K",
            Tag::SNewH => "S_new:H",
        }
    }
}
