//! The typed columns of a check row. Each has one text form, written to `checks.csv` and
//! read back by `merge` (reading never loses a value: text that does not parse is kept as
//! text).

use crate::exercise::Id;
use crate::geom::derivative::Method as Derivative;
use crate::geom::formula::Formula;
use crate::numeric::hexfloat::{hex, parse_hex};
use crate::spec::names::SurfaceName;
pub use crate::spec::names::Tag;
use nalgebra::Vector3;

/// What a row is about: a surface of the case, or a case's solver or exercise section.
#[derive(Debug, Clone, PartialEq)]
pub enum Subject {
    /// A surface of the case.
    Surface(SurfaceName),
    /// The case's `[solvers]` section.
    Solvers,
    /// The case's `[[answer]]` exercises.
    Exercises,
}

impl Subject {
    /// The surface's base name (a `vary` family as a whole), or the section's name.
    pub fn base(&self) -> String {
        match self {
            Subject::Surface(s) => s.base.clone(),
            other => other.to_string(),
        }
    }
}

impl std::fmt::Display for Subject {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Subject::Surface(s) => write!(f, "{s}"),
            Subject::Solvers => f.write_str("[solvers]"),
            Subject::Exercises => f.write_str("[exercises]"),
        }
    }
}

impl std::str::FromStr for Subject {
    type Err = String;
    fn from_str(s: &str) -> Result<Subject, String> {
        Ok(match s {
            "[solvers]" => Subject::Solvers,
            "[exercises]" => Subject::Exercises,
            _ => Subject::Surface(s.parse()?),
        })
    }
}

/// The `formula` column: a formula, an exercise (`ex-<id>`), or `run` for a row that
/// reports a work item that could not run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Label {
    /// A formula.
    Formula(Formula),
    /// An exercise (`ex-<id>`).
    Exercise(Id),
    /// A work item that could not run (`run`).
    Run,
}

impl Label {
    /// The formula, when it is one.
    pub fn formula(self) -> Option<Formula> {
        match self {
            Label::Formula(f) => Some(f),
            _ => None,
        }
    }
}

impl std::fmt::Display for Label {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Label::Formula(x) => f.write_str(x.label()),
            Label::Exercise(id) => write!(f, "ex-{id}"),
            Label::Run => f.write_str("run"),
        }
    }
}

impl std::str::FromStr for Label {
    type Err = String;
    fn from_str(s: &str) -> Result<Label, String> {
        if s == "run" {
            return Ok(Label::Run);
        }
        if let Some(id) = s.strip_prefix("ex-").and_then(Id::parse) {
            return Ok(Label::Exercise(id));
        }
        Formula::parse(s).map(Label::Formula).ok_or_else(|| format!("unknown formula `{s}`"))
    }
}

/// The `method` column: how the value was obtained.
#[derive(Debug, Clone, PartialEq)]
pub enum MethodId {
    /// A derivative method (analytic, autodiff, fd-h<step>).
    Derivative(Derivative),
    /// An intersection method or a root solver, by its registry name.
    Named(String),
    /// A structural check's variant.
    Tag(Tag),
    /// The Embree oracle at mesh resolution n (`embree-n<n>`).
    Embree(usize),
    /// The k-th sample answer of a case (`answer #k`, from 1).
    Answer(usize),
    /// None (`-`): a row about a reference or a work item.
    None,
}

impl MethodId {
    /// A registry name.
    pub fn named(s: impl Into<String>) -> MethodId {
        MethodId::Named(s.into())
    }
}

impl std::fmt::Display for MethodId {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            MethodId::Derivative(d) => f.write_str(&d.name()),
            MethodId::Named(n) => f.write_str(n),
            MethodId::Tag(t) => f.write_str(t.name()),
            MethodId::Embree(n) => write!(f, "embree-n{n}"),
            MethodId::Answer(k) => write!(f, "answer #{k}"),
            MethodId::None => f.write_str("-"),
        }
    }
}

impl std::str::FromStr for MethodId {
    type Err = std::convert::Infallible;
    fn from_str(s: &str) -> Result<MethodId, std::convert::Infallible> {
        Ok(MethodId::from(s))
    }
}

impl From<&str> for MethodId {
    /// Read a `method` cell (never fails: an unknown name is a registry name).
    fn from(s: &str) -> MethodId {
        if s == "-" {
            return MethodId::None;
        }
        if let Some(t) = Tag::ALL.into_iter().find(|t| t.name() == s) {
            return MethodId::Tag(t);
        }
        if let Some(d) = Derivative::parse(s).filter(|d| d.name() == s) {
            return MethodId::Derivative(d);
        }
        if let Some(n) = s.strip_prefix("embree-n").and_then(|n| n.parse().ok()) {
            return MethodId::Embree(n);
        }
        if let Some(k) = s.strip_prefix("answer #").and_then(|n| n.parse().ok()) {
            return MethodId::Answer(k);
        }
        MethodId::Named(s.into())
    }
}

surfbench_core::named! {
    /// The `oracle` column: what the value is compared with.
    pub enum Oracle {
        /// The surface's closed form.
        ClosedForm => "closed-form",
        /// The parametric form, by exact derivatives.
        Parametric => "parametric",
        /// The shape operator of the implicit form (autodiff).
        ShapeOperator => "shape-operator",
        /// The implicit form, by exact derivatives.
        Implicit => "implicit",
        /// K = 0 (developable) and H by the Weingarten map.
        DevelopableWeingarten => "developable+weingarten",
        /// The Weingarten map of the parametric form.
        Weingarten => "weingarten",
        /// The deformed point mapped forward through M.
        ForwardMap => "forward-map",
        /// P_s × P_t of S_new by (1.2).
        Parametric12 => "parametric-1.2",
        /// ∇F_new of (1.1) by autodiff.
        Autodiff11 => "autodiff-1.1",
        /// The definition, evaluated directly.
        Definition => "definition",
        /// The implicit F_new of (1.1).
        Implicit11 => "implicit-1.1",
        /// The certified root isolation.
        Certified => "certified",
        /// A dense sign scan along the ray.
        DenseScan => "dense-scan",
        /// The exercise checker's reference answer.
        Reference => "reference",
        /// No reference (`-`).
        None => "-",
    }
}

/// Decimal text for the value/reference columns (17 significant digits round-trip).
pub fn num(x: f64) -> String {
    format!("{x:.16e}")
}

/// A value or reference cell. A scalar is typed (the verdicts divide printed by correct);
/// vectors and root lists are written as space-separated scalars; the rest is text.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A scalar.
    Num(f64),
    /// A vector.
    Vec3(Vector3<f64>),
    /// Roots or hit parameters, ascending.
    List(Vec<f64>),
    /// Anything else.
    Text(String),
}

impl Value {
    /// Text.
    pub fn text(s: impl Into<String>) -> Value {
        Value::Text(s.into())
    }

    pub(crate) fn as_num(&self) -> Option<f64> {
        match self {
            Value::Num(x) => Some(*x),
            _ => None,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Value::Num(x) => f.write_str(&num(*x)),
            Value::Vec3(v) => write!(f, "{} {} {}", num(v[0]), num(v[1]), num(v[2])),
            Value::List(l) => f.write_str(&l.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")),
            Value::Text(t) => f.write_str(t),
        }
    }
}

impl std::str::FromStr for Value {
    type Err = std::convert::Infallible;
    fn from_str(s: &str) -> Result<Value, std::convert::Infallible> {
        Ok(Value::from(s))
    }
}

impl From<&str> for Value {
    /// Read a cell: a scalar written by [`num`] is a number again; anything else is text.
    fn from(s: &str) -> Value {
        match s.parse::<f64>() {
            Ok(x) if num(x) == s => Value::Num(x),
            _ => Value::Text(s.into()),
        }
    }
}

fn hex3(v: &Vector3<f64>) -> String {
    format!("{},{},{}", hex(v[0]), hex(v[1]), hex(v[2]))
}

/// The `input` column: the sample's exact inputs in hex floats (so a failure replays).
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// No inputs.
    None,
    /// A surface point, with its parameters when it came from P(s, t): `p=x,y,z[;st=s,t]`.
    Point {
        /// The point P.
        p: Vector3<f64>,
        /// Its parameters (s, t), when it came from P(s, t).
        st: Option<[f64; 2]>,
    },
    /// A ray, with its t range when it has one: `o=…;d=…[;t=t_min,t_max]`.
    Ray {
        /// The origin O.
        origin: Vector3<f64>,
        /// The direction d.
        dir: Vector3<f64>,
        /// The (t_min, t_max) range, when it has one.
        range: Option<(f64, f64)>,
    },
    /// Polynomial coefficients, lowest power first: `coeffs=c0,c1,…`.
    Coeffs(Vec<f64>),
    /// Free text (an exercise answer).
    Text(String),
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Input::None => Ok(()),
            Input::Point { p, st: None } => write!(f, "p={}", hex3(p)),
            Input::Point { p, st: Some([a, b]) } => write!(f, "p={};st={},{}", hex3(p), hex(*a), hex(*b)),
            Input::Ray { origin, dir, range } => {
                write!(f, "o={};d={}", hex3(origin), hex3(dir))?;
                if let Some((a, b)) = range {
                    write!(f, ";t={},{}", hex(*a), hex(*b))?;
                }
                Ok(())
            }
            Input::Coeffs(c) => write!(f, "coeffs={}", c.iter().map(|x| hex(*x)).collect::<Vec<_>>().join(",")),
            Input::Text(t) => f.write_str(t),
        }
    }
}

fn hexes(s: &str) -> Option<Vec<f64>> {
    s.split(',').map(parse_hex).collect()
}

fn vec3(s: &str) -> Option<Vector3<f64>> {
    let v = hexes(s)?;
    (v.len() == 3).then(|| Vector3::new(v[0], v[1], v[2]))
}

impl Input {
    /// Read an `input` cell (text that does not parse is kept as text, so it writes back
    /// unchanged).
    pub fn read(s: &str) -> Input {
        let parsed = Input::parse(s);
        match parsed {
            Some(i) if i.to_string() == s => i,
            _ if s.is_empty() => Input::None,
            _ => Input::Text(s.into()),
        }
    }

    fn parse(s: &str) -> Option<Input> {
        let parts: Vec<&str> = s.split(';').collect();
        let field = |k: &str| parts.iter().find_map(|p| p.strip_prefix(k));
        if let Some(c) = s.strip_prefix("coeffs=") {
            return Some(Input::Coeffs(if c.is_empty() { vec![] } else { hexes(c)? }));
        }
        if let Some(p) = field("p=") {
            let st = match field("st=") {
                Some(t) => {
                    let v = hexes(t)?;
                    (v.len() == 2).then_some([v[0], v[1]])
                }
                None => None,
            };
            return Some(Input::Point { p: vec3(p)?, st });
        }
        if let (Some(o), Some(d)) = (field("o="), field("d=")) {
            let range = match field("t=") {
                Some(t) => {
                    let v = hexes(t)?;
                    (v.len() == 2).then_some((v[0], v[1]))
                }
                None => None,
            };
            return Some(Input::Ray { origin: vec3(o)?, dir: vec3(d)?, range });
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_round_trip() {
        for s in [
            "p=0x1p+0,0x0p+0,-0x1.8p-3",
            "p=0x1p+0,0x0p+0,0x0p+0;st=0x1p-1,0x1p+1",
            "o=0x1p+0,0x0p+0,0x0p+0;d=-0x1p+0,0x0p+0,0x0p+0;t=0x0p+0,inf",
            "o=0x1p+0,0x0p+0,0x0p+0;d=-0x1p+0,0x0p+0,0x0p+0",
            "coeffs=0x1p+0,-0x1p+1",
            "u=[1,0,0]; v=[0,1,0]",
            "",
        ] {
            assert_eq!(Input::read(s).to_string(), s);
        }
        assert!(matches!(Input::read("p=0x1p+0,0x0p+0,0x0p+0"), Input::Point { .. }));
        for s in ["1.0000000000000000e0", "0", "!=0", "missed 0 spurious 0"] {
            assert_eq!(Value::from(s).to_string(), s);
        }
        assert_eq!(Value::from("2.5000000000000000e-1").as_num(), Some(0.25));
        assert_eq!(Value::from("0").as_num(), None);
        for s in ["fd-h1e-4", "autodiff", "implicit/quartic-odm", "K:implicit-vs-parametric", "embree-n16", "answer #3", "-"] {
            assert_eq!(MethodId::from(s).to_string(), s);
        }
        assert!(matches!(MethodId::from("fd-h1e-4"), MethodId::Derivative(Derivative::Fd(h)) if h == 1e-4));
        for s in ["4.1a", "ex-5b", "run", "oracle-embree"] {
            assert_eq!(s.parse::<Label>().unwrap().to_string(), s);
        }
    }
}
