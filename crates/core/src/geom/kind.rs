//! The surface kinds of the case files, as one list (their keys and factories are in
//! [`crate::geom::shape`]).

crate::named! {
    /// Every surface kind, by its case-file name.
    pub enum Kind {
        /// n·P = d (§1.1).
        Plane => "plane",
        /// |P − C|² = r².
        Sphere => "sphere",
        /// x² + y² = r².
        Cylinder => "cylinder",
        /// x² + y² = k²z².
        Cone => "cone",
        /// (|P|² + R² − r²)² = 4R²(x² + y²).
        Torus => "torus",
        /// x²/a² + y²/b² + z²/c² = 1.
        Ellipsoid => "ellipsoid",
        /// P·Q·Pᵀ = 0, any quadric.
        Quadric => "quadric",
        /// xyz − 1 = 0 (exercise 5).
        Xyz => "xyz-1",
        /// The heart surface, a sextic.
        Heart => "heart",
        /// The smooth union of two spheres (§1.4).
        Blend => "blend",
        /// C(s, t) = D(s) + t·v (exercise 2).
        GeneralizedCylinder => "generalized-cylinder",
        /// C(s, t) = (1 − t)·D(s) + t·Q (exercise 3).
        GeneralizedCone => "generalized-cone",
        /// R(s, t) = (1 − t)·U1(s) + t·U2(s) (exercise 4).
        Ruled => "ruled",
        /// A bicubic Bézier patch.
        Bezier => "bezier",
    }
}
