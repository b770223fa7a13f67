//! The surface kinds of the case files, as one list (their keys and factories are in
//! [`crate::geom::shape`]).

/// Every surface kind, by its case-file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    Plane,
    Sphere,
    Cylinder,
    Cone,
    Torus,
    Ellipsoid,
    Quadric,
    Xyz,
    Heart,
    Blend,
    GeneralizedCylinder,
    GeneralizedCone,
    Ruled,
    Bezier,
}

impl Kind {
    pub const ALL: [Kind; 14] = [
        Kind::Plane,
        Kind::Sphere,
        Kind::Cylinder,
        Kind::Cone,
        Kind::Torus,
        Kind::Ellipsoid,
        Kind::Quadric,
        Kind::Xyz,
        Kind::Heart,
        Kind::Blend,
        Kind::GeneralizedCylinder,
        Kind::GeneralizedCone,
        Kind::Ruled,
        Kind::Bezier,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Plane => "plane",
            Kind::Sphere => "sphere",
            Kind::Cylinder => "cylinder",
            Kind::Cone => "cone",
            Kind::Torus => "torus",
            Kind::Ellipsoid => "ellipsoid",
            Kind::Quadric => "quadric",
            Kind::Xyz => "xyz-1",
            Kind::Heart => "heart",
            Kind::Blend => "blend",
            Kind::GeneralizedCylinder => "generalized-cylinder",
            Kind::GeneralizedCone => "generalized-cone",
            Kind::Ruled => "ruled",
            Kind::Bezier => "bezier",
        }
    }

    pub fn parse(s: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// The kinds' names joined, for messages.
    pub fn accepted() -> String {
        Kind::ALL.map(Kind::name).join(", ")
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
