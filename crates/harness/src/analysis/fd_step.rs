//! The finite-difference step sweep: the error of each `fd-h<h>` method against h, per
//! (case, surface, formula), and the measured optimum h.
//!
//! Central differences have truncation error O(h²) and rounding error O(ε/h) for ∇F (the
//! normal (2.1), (2.2)) and O(ε/h²) for the second derivatives (curvature, §4), so the error
//! against h is U-shaped with its minimum near ε^(1/3) ≈ 6e-6 and ε^(1/4) ≈ 1e-4 (relative
//! to the surface's length scale). The table reports where the minimum actually is.

use crate::geom::derivative::Method;
use crate::rows::{Check, MethodId};

/// One point of an FD curve: the worst and median error of one step h.
#[derive(Debug, Clone, PartialEq)]
pub struct FdPoint {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The formula (its `formula` column).
    pub formula: String,
    /// The finite-difference step, relative to the surface's length scale.
    pub h: f64,
    /// The worst error at this step.
    pub err_max: f64,
    /// The median error at this step.
    pub err_median: f64,
}

/// Fewest distinct steps that make a sweep (cases with one or two FD methods are not sweeps).
pub const MIN_STEPS: usize = 4;

/// FD curves from the checks, in first-appearance order, only for (case, surface, formula)
/// groups with at least [`MIN_STEPS`] distinct steps.
pub fn points(checks: &[Check]) -> Vec<FdPoint> {
    // (case, surface, formula) → [(h, errors)]
    type Group = ((String, String, String), Vec<(f64, Vec<f64>)>);
    let mut groups: Vec<Group> = vec![];
    for c in checks {
        let MethodId::Derivative(Method::Fd(h)) = c.method else {
            continue;
        };
        let key = (c.case.clone(), c.subject.to_string(), c.label.to_string());
        let gi = match groups.iter().position(|g| g.0 == key) {
            Some(i) => i,
            None => {
                groups.push((key, vec![]));
                groups.len() - 1
            }
        };
        let steps = &mut groups[gi].1;
        let si = match steps.iter().position(|s| s.0 == h) {
            Some(i) => i,
            None => {
                steps.push((h, vec![]));
                steps.len() - 1
            }
        };
        steps[si].1.push(if c.error.is_nan() { f64::INFINITY } else { c.error });
    }
    let mut out = vec![];
    for ((case, surface, formula), mut steps) in groups {
        if steps.len() < MIN_STEPS {
            continue;
        }
        steps.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (h, mut e) in steps {
            e.sort_by(f64::total_cmp);
            out.push(FdPoint {
                case: case.clone(),
                surface: surface.clone(),
                formula: formula.clone(),
                h,
                err_max: *e.last().unwrap_or(&f64::NAN),
                err_median: e[e.len() / 2],
            });
        }
    }
    out
}

/// The optimum of one curve.
#[derive(Debug, Clone, PartialEq)]
pub struct FdOptimum {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The formula.
    pub formula: String,
    /// The step with the smallest worst-case error, and that error.
    pub h_best: f64,
    /// The error at `h_best`.
    pub err_best: f64,
    /// The worst-case errors at the largest and the smallest step (the two arms of the U).
    pub err_largest_h: f64,
    /// The worst-case error at the smallest step.
    pub err_smallest_h: f64,
}

/// The optimum step of every curve in `p`.
pub fn optima(p: &[FdPoint]) -> Vec<FdOptimum> {
    let mut out: Vec<FdOptimum> = vec![];
    for x in p {
        match out.iter_mut().find(|o| o.case == x.case && o.surface == x.surface && o.formula == x.formula) {
            None => out.push(FdOptimum {
                case: x.case.clone(),
                surface: x.surface.clone(),
                formula: x.formula.clone(),
                h_best: x.h,
                err_best: x.err_max,
                err_largest_h: x.err_max,
                err_smallest_h: x.err_max,
            }),
            Some(o) => {
                // Points arrive with h decreasing.
                o.err_smallest_h = x.err_max;
                if x.err_max < o.err_best {
                    o.err_best = x.err_max;
                    o.h_best = x.h;
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chk(method: &str, error: f64) -> Check {
        use crate::rows::*;
        Check {
            case: "c".into(),
            subject: Subject::Surface(crate::spec::names::SurfaceName::plain("s")),
            label: Label::Formula(crate::geom::formula::Formula::ImplicitNormal),
            method: MethodId::from(method),
            oracle: Oracle::ClosedForm,
            sample: 0,
            metric: Metric::Angle,
            error,
            tolerance: 1.0,
            pass: crate::rows::Pass::Yes,
            value: Value::text(""),
            reference: Value::text(""),
            sweep: None,
            input: Input::None,
        }
    }

    #[test]
    fn the_optimum_is_the_bottom_of_the_u() {
        let rows: Vec<Check> = [(1e-1, 1e-2), (1e-3, 1e-6), (1e-5, 1e-10), (1e-7, 1e-8), (1e-9, 1e-6)]
            .iter()
            .flat_map(|(h, e)| [chk(&format!("fd-h{h:e}"), *e), chk(&format!("fd-h{h:e}"), e / 10.0)])
            .chain([chk("analytic", 0.0)])
            .collect();
        let p = points(&rows);
        assert_eq!(p.len(), 5);
        assert_eq!(p[2].err_median, 1e-10);
        let o = optima(&p);
        assert_eq!(o.len(), 1);
        assert_eq!((o[0].h_best, o[0].err_best), (1e-5, 1e-10));
        assert_eq!((o[0].err_largest_h, o[0].err_smallest_h), (1e-2, 1e-6));
        // Three steps are not a sweep.
        assert!(points(&rows[..6]).is_empty());
    }
}
