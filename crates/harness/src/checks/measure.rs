//! The rows of the formula checks: what one sample's rows share ([`At`]), and a row for a
//! formula value measured relative (curvatures, with their floor) or as an angle (normals).

use crate::checks::ctx::{CheckCtx, Measured};
use crate::geom::formula::Formula;
use crate::geom::normal::line_angle;
use crate::rows::check::rel_error;
use crate::rows::{Input, Label, MethodId, Metric, Oracle, Value};
use crate::tolerance::{self, Tolerance};
use nalgebra::Vector3;

/// What every row of one sample shares.
pub struct At<'s> {
    /// The sample's index.
    pub sample: usize,
    /// Its exact inputs.
    pub input: &'s Input,
    /// The surface's length scale.
    pub scale: f64,
}

impl CheckCtx<'_> {
    /// A formula row, when the case checks the formula.
    #[allow(clippy::too_many_arguments)]
    pub fn formula_row(
        &mut self,
        at: &At,
        f: Formula,
        method: MethodId,
        oracle: Oracle,
        metric: Metric,
        error: f64,
        tol: Tolerance,
        value: Value,
        reference: Value,
    ) {
        if !self.wants(f) {
            return;
        }
        let tolerance = self.tol(tol);
        self.push(Measured {
            label: Label::Formula(f),
            method,
            oracle,
            sample: at.sample,
            metric,
            error,
            tolerance,
            value,
            reference,
            sweep: None,
            input: at.input.clone(),
        });
    }

    /// A relative curvature row, the floor scaled to K (power 2) or H (power 1) by the
    /// reference's principal-curvature scale `kmax` (see `tolerance::CURVATURE_FLOOR`).
    #[allow(clippy::too_many_arguments)]
    pub fn curvature_row(
        &mut self,
        at: &At,
        f: Formula,
        method: MethodId,
        oracle: Oracle,
        v: f64,
        r: f64,
        kmax: f64,
        power: i32,
        tol: Tolerance,
    ) {
        let error = rel_error(v, r, floor(kmax, power, at.scale));
        self.formula_row(at, f, method, oracle, Metric::Rel, error, tol, Value::Num(v), Value::Num(r));
    }

    /// An angle row between two normal lines.
    #[allow(clippy::too_many_arguments)]
    pub fn angle_row(&mut self, at: &At, f: Formula, method: MethodId, oracle: Oracle, v: &Vector3<f64>, r: &Vector3<f64>, tol: Tolerance) {
        let a = line_angle(v, r);
        let error = if a.is_finite() { a } else { f64::INFINITY };
        self.formula_row(at, f, method, oracle, Metric::Angle, error, tol, Value::Vec3(*v), Value::Vec3(*r));
    }
}

/// The relative-error floor of a curvature (see `tolerance::CURVATURE_FLOOR`).
pub fn floor(kmax: f64, power: i32, scale: f64) -> f64 {
    let s = if kmax > 0.0 { kmax } else { 1.0 / scale };
    tolerance::CURVATURE_FLOOR.value * s.powi(power)
}
