//! The geometry of the lecture: implicit (§1.1), parametric (§1.2), deformed (§1.3) and
//! procedural (§1.4) surfaces; their derivatives, normals (§2) and curvatures (§4).

pub mod affine;
pub mod closed;
pub mod curvature;
pub mod derivative;
pub mod formula;
pub mod implicit;
pub mod kind;
pub mod line_form;
pub mod normal;
pub mod parametric;
pub mod procedural;
pub mod shape;
pub mod surface;

#[cfg(test)]
mod tests;
