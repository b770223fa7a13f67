//! The surface kinds of the case files, as one list (their keys and factories are in
//! [`crate::geom::shape`]).

crate::named! {
    /// Every surface kind, by its case-file name.
    pub enum Kind {
        Plane => "plane",
        Sphere => "sphere",
        Cylinder => "cylinder",
        Cone => "cone",
        Torus => "torus",
        Ellipsoid => "ellipsoid",
        Quadric => "quadric",
        Xyz => "xyz-1",
        Heart => "heart",
        Blend => "blend",
        GeneralizedCylinder => "generalized-cylinder",
        GeneralizedCone => "generalized-cone",
        Ruled => "ruled",
        Bezier => "bezier",
    }
}
