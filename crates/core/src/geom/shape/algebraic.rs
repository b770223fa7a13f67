//! Algebraic surfaces without parameters: the cubic xyz − 1 of exercise 5 and the degree-6
//! heart.

use super::{FieldError, Kind};
use crate::geom::closed::ClosedForm;
use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use serde::Deserialize;

/// `xyz-1`: no keys.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct XyzSpec {}

impl XyzSpec {
    /// The model of the case's surface (its implicit form).
    pub fn build(&self) -> Result<Model, FieldError> {
        let mut m = Model::new(Kind::Xyz);
        m.implicit = Some(Implicit::CubicXyz);
        m.closed = Some(ClosedForm::CubicXyz);
        m.bound = ([1.0, 1.0, 1.0], 1.0);
        Ok(m)
    }
}

/// `heart`: no keys.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeartSpec {}

impl HeartSpec {
    /// The model of the case's surface (its implicit form).
    pub fn build(&self) -> Result<Model, FieldError> {
        let mut m = Model::new(Kind::Heart);
        m.implicit = Some(Implicit::Heart);
        m.bound = ([0.0; 3], 1.5);
        Ok(m)
    }
}
