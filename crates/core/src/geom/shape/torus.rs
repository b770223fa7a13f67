//! The ring torus about the z axis: (|P|² + R² − r²)² = 4R²(x² + y²), and its angle
//! parametrization.

use super::{need, positive, FieldError, Kind};
use crate::geom::closed::ClosedForm;
use crate::geom::implicit::Implicit;
use crate::geom::parametric::Parametric;
use crate::geom::surface::Model;
use crate::numeric::hexfloat::Num;
use serde::Deserialize;

/// `torus`: major radius R, tube radius r, 0 < r < R.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorusSpec {
    /// `major`: R, > `minor`.
    pub major: Option<Num>,
    /// `minor`: r, > 0.
    pub minor: Option<Num>,
}

impl TorusSpec {
    /// The model of the case's surface, or the key that is wrong.
    pub fn build(&self) -> Result<Model, FieldError> {
        let k = Kind::Torus;
        let major = positive(need(self.major, "major", k, "major radius R > 0")?, "major")?;
        let minor = positive(need(self.minor, "minor", k, "tube radius r > 0")?, "minor")?;
        if minor >= major {
            return Err(FieldError::new(
                "minor",
                format!(
                    "field `minor` = {}: a torus needs minor < major (a ring torus), and major = {}",
                    crate::numeric::shown(minor),
                    crate::numeric::shown(major)
                ),
            ));
        }
        let mut m = Model::new(k);
        m.implicit = Some(Implicit::Torus { major, minor });
        m.parametric = Some(Parametric::Torus { major, minor });
        m.closed = Some(ClosedForm::Torus { major, minor });
        m.scale = minor;
        m.bound = ([0.0; 3], major + minor);
        Ok(m)
    }
}
