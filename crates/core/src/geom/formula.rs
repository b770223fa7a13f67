//! The lecture's formulas as one list: each [`Formula`] has its label (as the case files,
//! `checks.csv` and `lecture.csv` write it), the statement as printed, the diagnosis of a
//! misprint, and — for the normal and curvature formulas of §2 and §4 — its evaluation.
//! The parser, the checks, the verdict table and the plots all loop over [`Formula::ALL`].
//!
//! Adding a normal or curvature formula: a variant here (label, statement, evaluation in
//! [`Formula::implicit_value`] or [`Formula::parametric_value`]) and its math in
//! `normal.rs` / `curvature.rs`; the checks pick it up from [`Formula::ALL`].

use crate::geom::curvature::*;
use crate::geom::derivative::Method;
use crate::geom::implicit::Implicit;
use crate::geom::parametric::Jet2;
use nalgebra::{Matrix3, Vector3};

crate::named! {
    /// A formula of the lecture, or a check surfbench adds beside them (the standard forms,
    /// `agree`, the Embree oracle). The name of each is its label in `checks.csv`,
    /// `lecture.csv` and case files.
    #[derive(PartialOrd, Ord)]
    pub enum Formula {
        /// (1.1) F_new(P) = F_old(P·M⁻¹).
        DeformedImplicit => "1.1",
        /// (1.2) S_new = S_old·M.
        DeformedParametric => "1.2",
        /// (2.1) N = ∇F.
        ImplicitNormal => "2.1",
        /// (2.2) N = P_s × P_t.
        ParametricNormal => "2.2",
        /// §2.3 N_new = N_old·M_u⁻ᵀ.
        DeformedNormal => "2.3",
        /// §2.3 N_new = N_old·M_u, right for conformal maps only.
        TangentRule => "2.3-tangent-rule",
        /// §2.3 the fourth coordinate of (N, 0)·M⁻ᵀ is not zero in general.
        AffineW => "2.3-w",
        /// (4.1) first form, K = ∇F·hess*·∇Fᵀ/|∇F|³.
        KCofactor => "4.1a",
        /// (4.1) second form, K = −Det[[hess, ∇Fᵀ], [∇F, 0]]/|∇F|⁴.
        KBordered => "4.1b",
        /// The standard implicit K (power 4).
        KImplicitStd => "4.1-std",
        /// (4.2) quotient form.
        HQuotient => "4.2a",
        /// (4.2) divergence form.
        HDivergence => "4.2b",
        /// The standard implicit H (with the factor 1/2).
        HImplicitStd => "4.2-std",
        /// (4.3) K = Det(II)/Det(I).
        KParametric => "4.3",
        /// (4.4) H = Trace(I·II*)/(2 Det I).
        HParametric => "4.4",
        /// §4.3 curvature of a deformed surface from F_new or S_new.
        DeformedCurvature => "S4.3",
        /// Implicit and parametric K, H agree at the same point.
        Agree => "agree",
        /// §3.1 ray–implicit intersection.
        IntersectImplicit => "3.1",
        /// §3.2 ray–parametric intersection.
        IntersectParametric => "3.2",
        /// §3.3 ray–deformed intersection.
        IntersectDeformed => "3.3",
        /// The Embree triangle-mesh oracle.
        OracleEmbree => "oracle-embree",
        /// 5.1's H for implicit surfaces (the parametric (4.4) copied; a verdict only).
        SummaryImplicitH => "5.1-H",
    }
}

/// What a normal or curvature formula computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A normal vector (§2).
    Normal,
    /// The Gaussian curvature K (§4).
    Gaussian,
    /// The mean curvature H (§4).
    Mean,
}

/// The value of a formula at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FormulaValue {
    /// A vector (a normal).
    Vector(Vector3<f64>),
    /// A scalar (K or H).
    Scalar(f64),
}

/// Everything an implicit formula may read at a sample point.
pub struct ImplicitPoint<'a> {
    /// The implicit surface F = 0.
    pub surface: &'a Implicit,
    /// The sample point.
    pub p: Vector3<f64>,
    /// ∇F and hess F by `method`.
    pub g: Vector3<f64>,
    /// hess F by `method`.
    pub h: Matrix3<f64>,
    /// How the derivatives were taken.
    pub method: Method,
    /// The surface's length scale (FD steps are relative to it).
    pub scale: f64,
}

use Formula::*;

impl Formula {
    /// The label of `checks.csv`, `lecture.csv` and case files.
    /// The label of `checks.csv`, `lecture.csv` and case files (its name in the list).
    pub const fn label(self) -> &'static str {
        self.name()
    }

    /// May a case file name it in `formulas` and `expect_fail`? (5.1-H is a verdict only.)
    pub fn in_case_files(self) -> bool {
        self != SummaryImplicitH
    }

    /// The labels a case file accepts, for messages and docs.
    pub fn case_labels() -> Vec<&'static str> {
        Formula::ALL.into_iter().filter(|f| f.in_case_files()).map(Formula::label).collect()
    }

    /// The statement as printed, for the lecture verdict table (None: not a lecture label).
    pub fn statement(self) -> Option<&'static str> {
        Some(match self {
            DeformedImplicit => "F_new(P) = F_old(P*M^-1)",
            DeformedParametric => "S_new = S_old*M",
            ImplicitNormal => "N = grad F",
            ParametricNormal => "N = P_s x P_t",
            DeformedNormal => "N_new = N_old*M_u^-T",
            TangentRule => "N_new = N_old*M_u holds for conformal M and fails for some non-conformal M",
            AffineW => "(N,0)*M^-T has a non-zero fourth coordinate in general",
            KCofactor => "K = grad F*hess*(F)*grad F^T / |grad F|^3",
            KBordered => "K = -Det[[hess F, grad F^T],[grad F, 0]] / |grad F|^4",
            HQuotient => "H = (|grad F|^2 Trace(hess F) - grad F*hess F*grad F^T) / |grad F|^3",
            HDivergence => "H = div(grad F/|grad F|)",
            KParametric => "K = Det(II)/Det(I)",
            HParametric => "H = Trace(I*II^*) / (2 Det(I))",
            DeformedCurvature => "curvature of a deformed surface from F_new or S_new (section 4.3)",
            SummaryImplicitH => "H = Trace(I*II^*) / (2 Det(I)), printed under 5.1 for implicit surfaces",
            KImplicitStd | HImplicitStd | Agree | IntersectImplicit | IntersectParametric | IntersectDeformed | OracleEmbree => {
                return None
            }
        })
    }

    /// The standard form surfbench implements beside a printed formula that can fail, with
    /// the diagnosis of the misprint (checked numerically by the `*-std` rows and the tests).
    pub fn correct_form(self) -> &'static str {
        match self {
            KCofactor => "4.1-std: K = grad F*hess*(F)*grad F^T / |grad F|^4; the printed power 3 makes printed/correct = |grad F| (the formula is right only where |grad F| = 1)",
            HQuotient => "4.2-std: H = (|grad F|^2 Trace(hess F) - grad F*hess F*grad F^T) / (2|grad F|^3); the printed quotient is k1+k2 = 2H",
            HDivergence => "H = (1/2) div(grad F/|grad F|); the divergence of the unit normal is k1+k2 = 2H",
            DeformedImplicit | DeformedParametric | ImplicitNormal | ParametricNormal | DeformedNormal | TangentRule | AffineW | KBordered | KImplicitStd | HImplicitStd | KParametric | HParametric | DeformedCurvature | Agree | IntersectImplicit | IntersectParametric | IntersectDeformed | OracleEmbree | SummaryImplicitH => "",
        }
    }

    /// Does checking it need the surface's parametric form? ("model only what a case requires")
    pub fn needs_parametric(self) -> bool {
        matches!(self, DeformedParametric | ParametricNormal | KParametric | HParametric | DeformedCurvature | Agree | IntersectParametric)
    }

    /// Is it a ray–surface intersection label (§3)?
    pub fn is_intersection(self) -> bool {
        matches!(self, IntersectImplicit | IntersectParametric | IntersectDeformed)
    }

    /// What a normal or curvature formula computes (None for the others).
    pub fn quantity(self) -> Option<Quantity> {
        Some(match self {
            ImplicitNormal | ParametricNormal => Quantity::Normal,
            KCofactor | KBordered | KImplicitStd | KParametric => Quantity::Gaussian,
            HQuotient | HDivergence | HImplicitStd | HParametric => Quantity::Mean,
            DeformedImplicit | DeformedParametric | DeformedNormal | TangentRule | AffineW | DeformedCurvature | Agree
            | IntersectImplicit | IntersectParametric | IntersectDeformed | OracleEmbree | SummaryImplicitH => return None,
        })
    }

    /// A standard (textbook) form, also measured in ulps against the double-double reference.
    pub fn is_standard(self) -> bool {
        matches!(self, KImplicitStd | HImplicitStd)
    }

    /// The implicit normal and curvature formulas, in row order.
    pub fn implicit() -> impl Iterator<Item = Formula> {
        Formula::ALL.into_iter().filter(|f| f.quantity().is_some() && f.is_implicit())
    }

    /// The parametric normal and curvature formulas, in row order.
    pub fn parametric() -> impl Iterator<Item = Formula> {
        Formula::ALL.into_iter().filter(|f| f.quantity().is_some() && !f.is_implicit())
    }

    /// Whether a formula with a [`Formula::quantity`] is written on F (else on S). Every
    /// variant is listed: a new one does not compile until it is placed.
    fn is_implicit(self) -> bool {
        match self {
            ImplicitNormal | KCofactor | KBordered | KImplicitStd | HQuotient | HDivergence | HImplicitStd => true,
            ParametricNormal | KParametric | HParametric => false,
            DeformedImplicit | DeformedParametric | DeformedNormal | TangentRule | AffineW | DeformedCurvature | Agree
            | IntersectImplicit | IntersectParametric | IntersectDeformed | OracleEmbree | SummaryImplicitH => false,
        }
    }

    /// An implicit formula's value at a point (N for 2.1, else K or H for n = −∇F/|∇F|).
    pub fn implicit_value(self, at: &ImplicitPoint) -> Option<FormulaValue> {
        let (g, h) = (&at.g, &at.h);
        let s = FormulaValue::Scalar;
        Some(match self {
            ImplicitNormal => FormulaValue::Vector(*g),
            KCofactor => s(k_41a_printed(g, h)),
            KBordered => s(k_41b_printed(g, h)),
            KImplicitStd => s(k_implicit_std(g, h)),
            HQuotient => s(h_42a_printed(g, h)),
            HDivergence => s(match at.method {
                Method::Analytic => h_42b_divergence_expanded(g, h),
                Method::Autodiff => h_42b_divergence_autodiff(at.surface, &at.p),
                Method::Fd(step) => h_42b_divergence_fd(|q| at.surface.grad_analytic(q), &at.p, step * at.scale),
            }),
            HImplicitStd => s(h_implicit_std(g, h)),
            DeformedImplicit | DeformedParametric | ParametricNormal | DeformedNormal | TangentRule | AffineW | KParametric
            | HParametric | DeformedCurvature | Agree | IntersectImplicit | IntersectParametric | IntersectDeformed | OracleEmbree
            | SummaryImplicitH => return None,
        })
    }

    /// A parametric formula's value (N for 2.2, else K or H for n = P_s×P_t/|P_s×P_t|).
    pub fn parametric_value(self, j: &Jet2) -> Option<FormulaValue> {
        Some(match self {
            ParametricNormal => FormulaValue::Vector(j.ps.cross(&j.pt)),
            KParametric => FormulaValue::Scalar(k_43(j)),
            HParametric => FormulaValue::Scalar(h_44(j)),
            DeformedImplicit | DeformedParametric | ImplicitNormal | DeformedNormal | TangentRule | AffineW | KCofactor | KBordered
            | KImplicitStd | HQuotient | HDivergence | HImplicitStd | DeformedCurvature | Agree | IntersectImplicit
            | IntersectParametric | IntersectDeformed | OracleEmbree | SummaryImplicitH => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_unique_and_parse_back() {
        for f in Formula::ALL {
            assert_eq!(Formula::parse(f.label()), Some(f));
        }
        let mut l: Vec<&str> = Formula::ALL.iter().map(|f| f.label()).collect();
        l.sort_unstable();
        l.dedup();
        assert_eq!(l.len(), Formula::ALL.len());
        assert!(!Formula::case_labels().contains(&"5.1-H"));
    }

    #[test]
    fn row_order_of_the_quantity_formulas() {
        let i: Vec<&str> = Formula::implicit().map(Formula::label).collect();
        assert_eq!(i, ["2.1", "4.1a", "4.1b", "4.1-std", "4.2a", "4.2b", "4.2-std"]);
        let p: Vec<&str> = Formula::parametric().map(Formula::label).collect();
        assert_eq!(p, ["2.2", "4.3", "4.4"]);
    }
}
