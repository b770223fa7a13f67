// `!(x > 0.0)` and `!(a && x <= hi)` are used on purpose: they are also true for NaN, which
// must be rejected; the "simplified" forms are not.
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]
//! The exercise checker for the lecture's exercises 1–6: a student's answer is evaluated at
//! seeded random points and instances and compared with the reference under the right
//! equivalence (WeBWorK-style). Answers are untrusted: see `expr` for the limits.

pub mod expr;

mod equations;
pub mod grade;
pub mod hints;
mod normals;
mod statements;

use surfbench_core::tolerance;
// The core's geometry and numerics at this crate's root, for the `crate::` paths below.
use expr::{names, parse, ExprError, Node};
use surfbench_core::{geom, numeric};

/// Random instances per check (see `tolerance::EXERCISE_INSTANCES`).
pub const INSTANCES: usize = tolerance::EXERCISE_INSTANCES.value as usize;
/// Sample points per instance (see `tolerance::EXERCISE_POINTS`).
pub const POINTS: usize = tolerance::EXERCISE_POINTS.value as usize;

surfbench_core::named! {
    /// An exercise of the lecture, by its id (`1a`, …, `6`).
    #[derive(PartialOrd, Ord)]
    pub enum Id {
        /// 1a: a counterexample to (u×v)·M = (u·M)×(v·M).
        E1a => "1a",
        /// 1b: show that (u×v)·M = (u·M*)×(v·M*).
        E1b => "1b",
        /// 2: the normal of a generalized cylinder.
        E2 => "2",
        /// 3: the normal of a generalized cone.
        E3 => "3",
        /// 4: the normal of a ruled surface.
        E4 => "4",
        /// 5a: the normal to xyz − 1 = 0 at a point.
        E5a => "5a",
        /// 5b: the implicit equation of xyz − 1 = 0 moved.
        E5b => "5b",
        /// 6: H = 1/R and K = 1/R² for the sphere.
        E6 => "6",
    }
}

impl Id {
    /// The one-line summary of `exercise list`.
    pub fn summary(self) -> &'static str {
        match self {
            Id::E1a => "an example u, v, M with (u×v)·M ≠ (u·M)×(v·M); answer `u=[..]; v=[..]; M=[[..],[..],[..]]`",
            Id::E1b => "show that (u×v)·M = (u·M*)×(v·M*): checks the identity as printed on random instances",
            Id::E2 => "normal N(s,t) of the generalized cylinder C(s,t) = D(s) + t·v; names s, t, D(s), dD(s), v",
            Id::E3 => "normal N(s,t) of the generalized cone C(s,t) = (1−t)·D(s) + t·Q; names s, t, D(s), dD(s), Q",
            Id::E4 => "normal N(s,t) of the ruled surface R(s,t) = (1−t)·U1(s) + t·U2(s); names s, t, U1, U2, dU1, dU2",
            Id::E5a => "the normal to xyz − 1 = 0 at (2, 1, 0.5), as a vector of numbers",
            Id::E5b => "the implicit equation of xyz − 1 = 0 rotated by π/6 about z, then translated by (1, 3, 2); names x, y, z",
            Id::E6 => "derive H = 1/R and K = 1/R² for the sphere: checks every curvature formula of §4, implicit and parametric",
        }
    }

    /// A "show that" exercise, tested as printed (no answer).
    pub fn is_statement(self) -> bool {
        matches!(self, Id::E1b | Id::E6)
    }
}

/// The checker's verdict.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// The answer is correct.
    Correct,
    /// With one counterexample.
    Incorrect {
        /// Where it differs.
        point: String,
        /// The reference's value there.
        expected: String,
        /// The answer's value there.
        got: String,
    },
    /// For the "show that" exercises: whether the statement holds as printed, and the report.
    Statement {
        /// The statement holds as printed.
        holds: bool,
        /// What was tested, and the worst case.
        report: String,
    },
}

/// An answer that cannot be checked (exit status 2).
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerError {
    /// What is wrong.
    pub msg: String,
    /// What is accepted instead (e.g. the exercise ids).
    pub allowed: Vec<String>,
    /// The answer and the byte position of the error in it, when the error has a place.
    pub at: Option<(String, usize)>,
}

impl std::fmt::Display for AnswerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.msg)?;
        if let Some((text, pos)) = &self.at {
            // The answer, and a caret under the spot (columns counted in characters).
            let col = text.get(..*pos).map_or(0, |s| s.chars().count());
            let shown: String = text.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
            write!(f, "\n  {shown}\n  {}^", " ".repeat(col))?;
        }
        write!(f, "\nallowed names: {}", self.allowed.join(", "))
    }
}

pub(crate) fn allowed(id: Id) -> (Vec<&'static str>, Vec<&'static str>) {
    // (variables, symbolic functions)
    match id {
        Id::E2 => (vec!["s", "t", "v"], vec!["D", "dD"]),
        Id::E3 => (vec!["s", "t", "Q"], vec!["D", "dD"]),
        Id::E4 => (vec!["s", "t"], vec!["U1", "U2", "dU1", "dU2"]),
        Id::E5b => (vec!["x", "y", "z"], vec![]),
        Id::E1a => (vec!["u", "v", "M"], vec![]),
        Id::E1b | Id::E5a | Id::E6 => (vec![], vec![]),
    }
}

pub(crate) fn allowed_list(id: Id) -> Vec<String> {
    let (v, f) = allowed(id);
    let mut out: Vec<String> = v.iter().map(|s| s.to_string()).collect();
    out.extend(f.iter().map(|s| format!("{s}(s)")));
    out.extend(expr::FUNCTIONS.iter().map(|s| format!("{s}(...)")));
    out.extend(expr::CONSTANTS.iter().map(|s| s.to_string()));
    out
}

pub(crate) fn answer_err(id: Id, e: ExprError) -> AnswerError {
    AnswerError { msg: e.to_string(), allowed: allowed_list(id), at: None }
}

/// A plain error about an answer (no position).
pub(crate) fn plain_err(id: Id, msg: impl Into<String>) -> AnswerError {
    AnswerError { msg: msg.into(), allowed: allowed_list(id), at: None }
}

/// Function names written without their argument (`dU1` as `exercise list` prints it) are
/// calls at s: `dU1` is `dU1(s)`.
fn call_bare(n: Node, funcs: &[&str]) -> Node {
    let f = |n: Node| call_bare(n, funcs);
    match n {
        Node::Var(name, pos) if funcs.contains(&name.as_str()) => Node::Call(name, vec![Node::Var("s".into(), pos)], pos),
        Node::Call(name, args, pos) => Node::Call(name, args.into_iter().map(f).collect(), pos),
        Node::List(v, pos) => Node::List(v.into_iter().map(f).collect(), pos),
        Node::Neg(a) => Node::Neg(Box::new(f(*a))),
        Node::Bin(op, a, b, pos) => Node::Bin(op, Box::new(f(*a)), Box::new(f(*b)), pos),
        other => other,
    }
}

/// An implicit equation written as one (`lhs = rhs`, `… = 0`) becomes `(lhs) - (rhs)`
/// (exercise 5b); the positions before `=` are unchanged.
fn equation_text(id: Id, text: &str) -> String {
    match (id, text.split_once('=')) {
        (Id::E5b, Some((lhs, rhs))) if !rhs.contains('=') => {
            if rhs.trim() == "0" {
                lhs.to_string()
            } else {
                format!("({lhs})-({rhs})")
            }
        }
        _ => text.to_string(),
    }
}

/// Parse an answer and check that it names only allowed names (before any evaluation).
pub(crate) fn parse_answer(id: Id, text: &str) -> Result<Node, AnswerError> {
    let placed = |e: ExprError| {
        let pos = e.pos.min(text.len());
        AnswerError { at: Some((text.to_string(), pos)), ..answer_err(id, e) }
    };
    let (vars, funcs) = allowed(id);
    let n = call_bare(parse(&equation_text(id, text)).map_err(placed)?, &funcs);
    let mut used = vec![];
    names(&n, &mut used);
    for (name, pos, call) in used {
        let ok = if call {
            funcs.contains(&name.as_str()) || expr::FUNCTIONS.contains(&name.as_str())
        } else {
            vars.contains(&name.as_str()) || name == "pi"
        };
        if !ok {
            return Err(placed(ExprError { pos, msg: format!("unknown name `{name}`") }));
        }
    }
    Ok(n)
}

/// Check `answer` for the exercise named `id` (`1a`, …, `6`; answers are needed for all but
/// 1b and 6): [`check_id`] once the name is known.
pub fn check(id: &str, answer: Option<&str>, seed: u64) -> Result<Verdict, AnswerError> {
    match Id::parse(id) {
        Some(id) => check_id(id, answer, seed),
        None => Err(AnswerError {
            msg: format!("unknown exercise `{id}`"),
            allowed: Id::ALL.iter().map(|e| e.name().to_string()).collect(),
            at: None,
        }),
    }
}

/// Check `answer` for exercise `id` (answers are needed for all but 1b and 6).
pub fn check_id(id: Id, answer: Option<&str>, seed: u64) -> Result<Verdict, AnswerError> {
    fn need(id: Id, a: Option<&str>) -> Result<&str, AnswerError> {
        a.ok_or_else(|| plain_err(id, format!("exercise {id} needs --answer 'EXPR'")))
    }
    if id.is_statement() && answer.is_some() {
        return Err(plain_err(
            id,
            format!(
                "exercise {id} is a \"show that\": it takes no answer (the statement itself is tested as printed); run it without --answer"
            ),
        ));
    }
    match id {
        Id::E1a => statements::check_1a(need(id, answer)?),
        Id::E1b => Ok(statements::check_1b(seed)),
        Id::E2 => normals::check_normal(normals::Swept::Cylinder, need(id, answer)?, seed),
        Id::E3 => normals::check_normal(normals::Swept::Cone, need(id, answer)?, seed),
        Id::E4 => normals::check_normal(normals::Swept::Ruled, need(id, answer)?, seed),
        Id::E5a => normals::check_5a(need(id, answer)?),
        Id::E5b => equations::check_5b(need(id, answer)?, seed),
        Id::E6 => Ok(statements::check_6(seed)),
    }
}

/// What the checker says of an exercise: the reference answer, the equivalence it judges by
/// and what it evaluates. Structured, so that a page shows the reference alone; its text
/// (Display) is what `exercise ID --explain` prints.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Explanation {
    /// The reference answer.
    pub reference: String,
    /// The equivalence the answer is judged by.
    pub equivalence: Option<String>,
    /// What the checker evaluates.
    pub evaluates: Option<String>,
}

impl std::fmt::Display for Explanation {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "reference: {}", self.reference)?;
        if let Some(e) = &self.equivalence {
            write!(f, "\nequivalence: {e}")?;
        }
        if let Some(e) = &self.evaluates {
            write!(f, "\nevaluates: {e}")?;
        }
        Ok(())
    }
}

/// The reference answer, the equivalence and what the checker evaluates, as text (None for
/// an unknown exercise).
pub fn explain(id: &str) -> Option<String> {
    Id::parse(id).map(|id| explanation(id).to_string())
}

/// What the checker says of exercise `id`.
pub fn explanation(id: Id) -> Explanation {
    let common = format!("{INSTANCES} random instances × {POINTS} points (seeded by --seed); parallelism tolerance {:e} relative, zero threshold {:e} relative", tolerance::EXERCISE_PARALLEL.value, tolerance::EXERCISE_ZERO.value);
    let parallel = tolerance::EXERCISE_PARALLEL.value;
    let e = |reference: String, equivalence: Option<String>, evaluates: Option<String>| Explanation { reference, equivalence, evaluates };
    match id {
        Id::E1a => e(
            "any u, v, M with (u×v)·M ≠ (u·M)×(v·M), e.g. u=[1,0,0]; v=[0,1,0]; M=[[2,0,0],[0,1,0],[0,0,1]] ((u×v)·M = (0,0,1), (u·M)×(v·M) = (0,0,2)).".into(),
            Some(format!("the two sides differ by more than {parallel:e} relative.")),
            Some("both sides for the given u, v, M (row vectors times M).".into()),
        ),
        Id::E1b => e(
            "the printed identity is false unless det M = 1; the correct forms are (u·M)×(v·M) = (u×v)·M* and (u·M*)×(v·M*) = det(M)·(u×v)·M, M* the cofactor matrix.".into(),
            None,
            Some("both sides on random u, v, M, with M* as the cofactor matrix and as the adjugate.".into()),
        ),
        Id::E2 => e(
            "N(s,t) = C_s × C_t = D′(s) × v, i.e. cross(dD(s), v).".into(),
            Some("parallel to the reference, with a non-zero factor that may vary with (s, t).".into()),
            Some(format!("the answer with D a random planar curve (a cubic plus a sine term in a random plane) and v off that plane; {common}.")),
        ),
        Id::E3 => e(
            "N(s,t) = C_s × C_t = (1−t) D′(s) × (Q − D(s)), i.e. (1-t)*cross(dD(s), Q - D(s)).".into(),
            Some("parallel, non-zero factor (t in [0, 0.9], away from the apex).".into()),
            Some(format!("random planar D, Q off its plane; {common}.")),
        ),
        Id::E4 => e(
            "N(s,t) = ((1−t) U1′(s) + t U2′(s)) × (U2(s) − U1(s)).".into(),
            Some("parallel, non-zero factor.".into()),
            Some(format!("random non-planar curves U1, U2, t in [0, 1]; {common}.")),
        ),
        Id::E5a => e(
            "∇(xyz − 1) = (yz, xz, xy) = (0.5, 1, 2) at (2, 1, 0.5).".into(),
            Some(format!("a non-zero multiple (parallelism tolerance {parallel:e}).")),
            None,
        ),
        Id::E5b => e(
            "with P_new = P_old·R + (1, 3, 2), R the rotation by π/6 about z (row vectors), F_new(P) = F_old((P − (1,3,2))·Rᵀ): ((x−1)cos(π/6) + (y−3)sin(π/6))·(−(x−1)sin(π/6) + (y−3)cos(π/6))·(z−2) − 1 = 0.".into(),
            Some(format!("up to a non-zero factor: the answer must vanish at points of the transformed surface (|G| ≤ {parallel:e}·max|G off|) and must not vanish at points moved off it along the normal.")),
            Some(format!("{} points on and {} off the surface.", INSTANCES * POINTS, INSTANCES * POINTS)),
        ),
        Id::E6 => e(
            "H = 1/R, K = 1/R² (H for the inward normal).".into(),
            None,
            Some("K and H of spheres of random radius from the implicit equation (i) by (4.1) both forms, (4.2) both forms and the standard forms, and from the rational parametrization (ii) by (4.3) and (4.4).".into()),
        ),
    }
}
surfbench_core::named! {
    /// A verdict as one word, for case files (`[[answer]] expect`) and the CLI.
    pub enum VerdictWord {
        /// The answer is correct.
        Correct => "correct",
        /// The answer is not.
        Incorrect => "incorrect",
        /// The answer cannot be checked (exit status 2).
        Invalid => "invalid",
        /// A "show that" statement holds as printed.
        Holds => "holds",
        /// A "show that" statement fails as printed.
        Fails => "fails",
    }
}

/// The verdict word of a check result.
pub fn verdict_word(r: &Result<Verdict, AnswerError>) -> VerdictWord {
    match r {
        Ok(Verdict::Correct) => VerdictWord::Correct,
        Ok(Verdict::Incorrect { .. }) => VerdictWord::Incorrect,
        Ok(Verdict::Statement { holds: true, .. }) => VerdictWord::Holds,
        Ok(Verdict::Statement { holds: false, .. }) => VerdictWord::Fails,
        Err(_) => VerdictWord::Invalid,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_counterexample_to_1a_is_judged_after_exact_scaling() {
        // Reliability III: with tiny vectors both sides underflowed to 0 and a true
        // counterexample was judged incorrect; huge ones overflowed.
        for k in ["1e-200", "1e-160", "1e200", "1"] {
            let a = format!("u = [{k}, 0, 0]; v = [0, {k}, 0]; M = [[2, 0, 0], [0, 1, 0], [0, 0, 1]]");
            assert_eq!(check("1a", Some(&a), 0), Ok(Verdict::Correct), "{a}");
            let a = format!("u = [{k}, 0, 0]; v = [0, {k}, 0]; M = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]");
            assert!(matches!(check("1a", Some(&a), 0), Ok(Verdict::Incorrect { .. })), "{a}: M = I is no counterexample");
        }
        // M's scale matters (the right side is quadratic in M): 2I is a counterexample, tiny or not.
        for c in ["2", "1e-150", "1e150"] {
            let a = format!("u = [1e-200, 0, 0]; v = [0, 1e-200, 0]; M = [[{c}, 0, 0], [0, {c}, 0], [0, 0, {c}]]");
            assert_eq!(check("1a", Some(&a), 0), Ok(Verdict::Correct), "{a}");
        }
        assert!(check("1a", Some("u = [1e308*10, 0, 0]; v = [0, 1, 0]; M = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]"), 0).is_err());
    }

    fn verdict(id: &str, a: &str) -> Verdict {
        check(id, Some(a), 1).unwrap()
    }

    #[test]
    fn right_and_wrong_answers() {
        assert_eq!(verdict("2", "cross(dD(s), v)"), Verdict::Correct);
        assert_eq!(verdict("2", "-3*cross(v, dD(s))"), Verdict::Correct);
        assert!(matches!(verdict("2", "cross(D(s), v)"), Verdict::Incorrect { .. }));
        assert_eq!(verdict("3", "(1-t)*cross(dD(s), Q - D(s))"), Verdict::Correct);
        assert_eq!(verdict("3", "cross(dD(s), Q - D(s))"), Verdict::Correct, "the factor 1 − t > 0 may be dropped");
        assert!(matches!(verdict("3", "cross(dD(s), Q)"), Verdict::Incorrect { .. }));
        assert_eq!(verdict("4", "cross((1-t)*dU1(s) + t*dU2(s), U2(s) - U1(s))"), Verdict::Correct);
        assert!(matches!(verdict("4", "cross(dU1(s), U2(s) - U1(s))"), Verdict::Incorrect { .. }));
        assert_eq!(verdict("5a", "[0.5, 1, 2]"), Verdict::Correct);
        assert_eq!(verdict("5a", "[1, 2, 4]"), Verdict::Correct);
        assert!(matches!(verdict("5a", "[2, 1, 0.5]"), Verdict::Incorrect { .. }));
        let good5b = "((x-1)*cos(pi/6) + (y-3)*sin(pi/6)) * (-(x-1)*sin(pi/6) + (y-3)*cos(pi/6)) * (z-2) - 1";
        assert_eq!(verdict("5b", good5b), Verdict::Correct);
        assert_eq!(verdict("5b", &format!("2*({good5b})")), Verdict::Correct);
        let wrong_dir = "((x-1)*cos(pi/6) - (y-3)*sin(pi/6)) * ((x-1)*sin(pi/6) + (y-3)*cos(pi/6)) * (z-2) - 1";
        assert!(matches!(verdict("5b", wrong_dir), Verdict::Incorrect { .. }), "rotating the wrong way");
        assert!(matches!(verdict("5b", "0*x"), Verdict::Incorrect { .. }), "zero everywhere");
        assert_eq!(verdict("1a", "u=[1,0,0]; v=[0,1,0]; M=[[2,0,0],[0,1,0],[0,0,1]]"), Verdict::Correct);
        assert!(matches!(verdict("1a", "u=[1,0,0]; v=[0,1,0]; M=[[1,0,0],[0,1,0],[0,0,1]]"), Verdict::Incorrect { .. }));
    }

    #[test]
    fn show_that_exercises() {
        match check("1b", None, 3).unwrap() {
            Verdict::Statement { holds, report } => {
                assert!(!holds, "{report}");
                assert!(
                    report.contains("counterexample") && report.contains("(u·M)×(v·M) = (u×v)·M*  (M* cofactor matrix): holds"),
                    "{report}"
                );
            }
            v => panic!("{v:?}"),
        }
        match check("6", None, 3).unwrap() {
            Verdict::Statement { holds, report } => {
                assert!(holds, "{report}");
                assert!(
                    report.contains("(4.2) quotient, implicit: disagrees") && report.contains("(4.4) |H|, parametric (ii): confirms"),
                    "{report}"
                );
            }
            v => panic!("{v:?}"),
        }
    }

    #[test]
    fn hostile_answers_are_refused() {
        for a in ["cross(dD(s), w)", "foo(s)", "2^99999", "((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((((s))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))))", "dD(s) +", "s"] {
            assert!(check("2", Some(a), 1).is_err(), "{a}");
        }
        assert!(check("1a", Some("sin=[1,2,3]; v=[0,1,0]; M=[[1,0,0],[0,1,0],[0,0,1]]"), 1).unwrap_err().msg.contains("built-in"));
        assert!(check("9", Some("1"), 1).is_err());
    }
}
