//! A small, bounded expression language for students' answers (untrusted input).
//!
//! Grammar: `expr := term (('+'|'-') term)*`, `term := unary (('*'|'/') unary)*`,
//! `unary := '-' unary | power`, `power := atom ('^' unary)?`,
//! `atom := number | name | name '(' args ')' | '(' expr ')' | '[' args ']'`.
//! Values are scalars, 3-vectors and (only as literals, for exercise 1a) 3×3 matrices.
//! Limits: [`MAX_LEN`] characters, [`MAX_DEPTH`] nesting, [`MAX_NODES`] nodes, and a literal
//! exponent of at most [`MAX_EXPONENT`] in magnitude. Evaluation is one pass over the tree,
//! so it is bounded by the node count; there are no loops, definitions or recursion.

use nalgebra::{Matrix3, Vector3};
use std::collections::BTreeMap;

pub(crate) const MAX_LEN: usize = 2000;
pub(crate) const MAX_DEPTH: usize = 64;
pub(crate) const MAX_NODES: usize = 2000;
pub(crate) const MAX_EXPONENT: f64 = 64.0;

/// Built-in function names (cannot be shadowed).
pub const FUNCTIONS: &[&str] = &["cross", "dot", "norm", "sqrt", "sin", "cos", "tan", "exp", "ln"];
/// Built-in constants.
pub const CONSTANTS: &[&str] = &["pi"];

/// A parse or evaluation problem, with its character position.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    /// The character position (from 0).
    pub pos: usize,
    /// What is wrong.
    pub msg: String,
}

impl std::fmt::Display for ExprError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at character {}: {}", self.pos + 1, self.msg)
    }
}

#[derive(Debug, Clone, PartialEq)]
/// A parsed expression.
pub enum Node {
    /// A number.
    Num(f64),
    /// A name, at its position.
    Var(String, usize),
    /// A call f(args), at its position.
    Call(String, Vec<Node>, usize),
    /// A list [a, b, …], at its position.
    List(Vec<Node>, usize),
    /// −x.
    Neg(Box<Node>),
    /// x op y, at the operator's position.
    Bin(char, Box<Node>, Box<Node>, usize),
}

#[derive(Debug, Clone, Copy, PartialEq)]
/// A value: a scalar, a 3-vector or a 3 × 3 matrix.
pub enum Value {
    /// A scalar.
    S(f64),
    /// A 3-vector.
    V(Vector3<f64>),
    /// A 3 × 3 matrix.
    M(Matrix3<f64>),
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    depth: usize,
    nodes: usize,
}

fn err(pos: usize, msg: impl Into<String>) -> ExprError {
    ExprError { pos, msg: msg.into() }
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && (self.s[self.i] as char).is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<char> {
        self.ws();
        self.s.get(self.i).map(|c| *c as char)
    }
    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn node(&mut self) -> Result<(), ExprError> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(err(self.i, format!("the expression is too large (more than {MAX_NODES} nodes)")));
        }
        Ok(())
    }
    fn enter(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(err(self.i, format!("nesting deeper than {MAX_DEPTH} levels")));
        }
        Ok(())
    }
    fn expr(&mut self) -> Result<Node, ExprError> {
        let mut a = self.term()?;
        loop {
            let pos = self.i;
            if self.eat('+') {
                let b = self.term()?;
                self.node()?;
                a = Node::Bin('+', Box::new(a), Box::new(b), pos);
            } else if self.eat('-') {
                let b = self.term()?;
                self.node()?;
                a = Node::Bin('-', Box::new(a), Box::new(b), pos);
            } else {
                break;
            }
        }
        Ok(a)
    }
    fn term(&mut self) -> Result<Node, ExprError> {
        let mut a = self.unary()?;
        loop {
            let pos = self.i;
            let op = match self.peek() {
                Some(c @ ('*' | '/')) => {
                    self.i += 1;
                    c
                }
                // Implicit multiplication by a number: `2cross(a, b)`, `2x`, `3(x + 1)`.
                Some(c) if matches!(a, Node::Num(_)) && (c.is_ascii_alphabetic() || c == '(' || c == '[') => '*',
                _ => break,
            };
            let b = self.unary()?;
            self.node()?;
            a = Node::Bin(op, Box::new(a), Box::new(b), pos);
        }
        Ok(a)
    }
    /// A sign is a level of nesting (`--x` nests), as are a parenthesis, a bracket, a call
    /// and an exponent: each costs one of the [`MAX_DEPTH`] levels, once.
    fn unary(&mut self) -> Result<Node, ExprError> {
        if self.peek() != Some('-') && self.peek() != Some('+') {
            return self.power();
        }
        self.enter()?;
        let r = if self.eat('-') {
            self.node()?;
            Node::Neg(Box::new(self.unary()?))
        } else {
            self.eat('+');
            self.unary()?
        };
        self.depth -= 1;
        Ok(r)
    }
    fn power(&mut self) -> Result<Node, ExprError> {
        let a = self.atom()?;
        let pos = self.i;
        if self.eat('^') {
            self.enter()?;
            let b = self.unary()?;
            self.depth -= 1;
            if let Node::Num(e) = b {
                if e.abs() > MAX_EXPONENT {
                    return Err(err(
                        pos,
                        format!("exponent {e} is too large; accepted are exponents of at most {MAX_EXPONENT} in magnitude"),
                    ));
                }
            }
            self.node()?;
            return Ok(Node::Bin('^', Box::new(a), Box::new(b), pos));
        }
        Ok(a)
    }
    fn args(&mut self, close: char) -> Result<Vec<Node>, ExprError> {
        let mut v = vec![];
        if self.eat(close) {
            return Ok(v);
        }
        loop {
            v.push(self.expr()?);
            if self.eat(close) {
                return Ok(v);
            }
            if !self.eat(',') {
                return Err(err(self.i, format!("expected `,` or `{close}`")));
            }
        }
    }
    fn atom(&mut self) -> Result<Node, ExprError> {
        self.node()?;
        let pos = self.i;
        match self.peek() {
            Some('(') => {
                self.i += 1;
                self.enter()?;
                let e = self.expr()?;
                self.depth -= 1;
                if !self.eat(')') {
                    return Err(err(self.i, "expected `)`"));
                }
                Ok(e)
            }
            Some('[') => {
                self.i += 1;
                self.enter()?;
                let v = self.args(']')?;
                self.depth -= 1;
                Ok(Node::List(v, pos))
            }
            Some(c) if c.is_ascii_digit() || c == '.' => {
                let start = self.i;
                while self.i < self.s.len() && ((self.s[self.i] as char).is_ascii_digit() || self.s[self.i] == b'.') {
                    self.i += 1;
                }
                if self.i < self.s.len() && (self.s[self.i] == b'e' || self.s[self.i] == b'E') {
                    let save = self.i;
                    self.i += 1;
                    if self.i < self.s.len() && (self.s[self.i] == b'+' || self.s[self.i] == b'-') {
                        self.i += 1;
                    }
                    let digits = self.i;
                    while self.i < self.s.len() && (self.s[self.i] as char).is_ascii_digit() {
                        self.i += 1;
                    }
                    if digits == self.i {
                        self.i = save;
                    }
                }
                let text = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
                let v: f64 = text.parse().map_err(|_| err(start, format!("`{text}` is not a number")))?;
                if !v.is_finite() {
                    return Err(err(
                        start,
                        format!("`{text}` is too large for f64; an answer with it cannot be judged: remove the constant factor"),
                    ));
                }
                let mantissa = text.split(['e', 'E']).next().unwrap_or("");
                if v == 0.0 && mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
                    return Err(err(
                        start,
                        format!("`{text}` underflows f64 (it rounds to 0); an answer with it cannot be judged: remove the constant factor"),
                    ));
                }
                Ok(Node::Num(v))
            }
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {
                let start = self.i;
                while self.i < self.s.len() && ((self.s[self.i] as char).is_ascii_alphanumeric() || self.s[self.i] == b'_') {
                    self.i += 1;
                }
                let mut name = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("").to_string();
                // A prime is the derivative: `D'(s)` is `dD(s)`.
                if self.s.get(self.i) == Some(&b'\'') {
                    self.i += 1;
                    name = format!("d{name}");
                }
                if self.eat('(') {
                    self.enter()?;
                    let a = self.args(')')?;
                    self.depth -= 1;
                    Ok(Node::Call(name, a, start))
                } else {
                    Ok(Node::Var(name, start))
                }
            }
            Some(c) => Err(err(pos, format!("unexpected character `{c}`"))),
            None => Err(err(pos, "unexpected end of the expression")),
        }
    }
}

/// Parse one expression.
pub fn parse(text: &str) -> Result<Node, ExprError> {
    if text.len() > MAX_LEN {
        return Err(err(MAX_LEN, format!("the answer is longer than {MAX_LEN} characters")));
    }
    if let Some((i, c)) = text.char_indices().find(|(_, c)| !c.is_ascii()) {
        return Err(err(i, format!("character `{c}` is not accepted; write expressions in ASCII")));
    }
    let mut p = Parser { s: text.as_bytes(), i: 0, depth: 0, nodes: 0 };
    let n = p.expr()?;
    p.ws();
    if p.i < p.s.len() {
        return Err(err(p.i, format!("unexpected `{}`", &text[p.i..(p.i + 1).min(text.len())])));
    }
    Ok(n)
}

/// Parse `name = expr; name = expr; ...` (exercise 1a). Names must not shadow built-ins.
pub fn parse_assignments(text: &str, allowed: &[&str]) -> Result<BTreeMap<String, Node>, ExprError> {
    if text.len() > MAX_LEN {
        return Err(err(MAX_LEN, format!("the answer is longer than {MAX_LEN} characters")));
    }
    let mut out = BTreeMap::new();
    let mut offset = 0;
    for part in text.split(';') {
        let here = offset;
        offset += part.len() + 1;
        if part.trim().is_empty() {
            continue;
        }
        let (name, rhs) = part.split_once('=').ok_or_else(|| err(here, "expected `name = value`"))?;
        let name = name.trim();
        if FUNCTIONS.contains(&name) || CONSTANTS.contains(&name) {
            return Err(err(here, format!("`{name}` is a built-in name and cannot be assigned")));
        }
        if !allowed.contains(&name) {
            return Err(err(here, format!("unknown name `{name}`; accepted: {}", allowed.join(", "))));
        }
        let at = here + part.find('=').unwrap_or(0) + 1;
        let node = parse(rhs).map_err(|e| err(at + e.pos, e.msg))?;
        if out.insert(name.to_string(), node).is_some() {
            return Err(err(here, format!("`{name}` is assigned twice; give each name once")));
        }
    }
    Ok(out)
}

/// What names mean when evaluating.
pub struct Env<'a> {
    /// The values of the variables.
    pub vars: &'a BTreeMap<&'a str, Value>,
    /// Symbolic functions such as `D(s)`: name → curve evaluated at a scalar.
    pub funcs: &'a dyn Fn(&str, f64) -> Option<Vector3<f64>>,
    /// The names of the symbolic functions (for the error messages).
    pub func_names: &'a [&'a str],
}

fn num(v: Value, pos: usize, what: &str) -> Result<f64, ExprError> {
    match v {
        Value::S(x) => Ok(x),
        _ => Err(err(pos, format!("{what} needs a number, got a vector or matrix"))),
    }
}

fn vec3(v: Value, pos: usize, what: &str) -> Result<Vector3<f64>, ExprError> {
    match v {
        Value::V(x) => Ok(x),
        _ => Err(err(pos, format!("{what} needs a vector [a, b, c]"))),
    }
}

/// Evaluate a tree. Unknown names and type errors are errors (status 2 for the CLI).
pub fn eval(n: &Node, env: &Env) -> Result<Value, ExprError> {
    Ok(match n {
        Node::Num(x) => Value::S(*x),
        Node::Var(name, pos) => {
            if name == "pi" {
                Value::S(std::f64::consts::PI)
            } else if let Some(v) = env.vars.get(name.as_str()) {
                *v
            } else {
                return Err(err(*pos, format!("unknown name `{name}`")));
            }
        }
        Node::Neg(a) => match eval(a, env)? {
            Value::S(x) => Value::S(-x),
            Value::V(v) => Value::V(-v),
            Value::M(m) => Value::M(-m),
        },
        Node::List(items, pos) => {
            let vals: Vec<Value> = items.iter().map(|i| eval(i, env)).collect::<Result<_, _>>()?;
            match vals.as_slice() {
                [Value::S(a), Value::S(b), Value::S(c)] => Value::V(Vector3::new(*a, *b, *c)),
                [Value::V(a), Value::V(b), Value::V(c)] => Value::M(Matrix3::from_rows(&[a.transpose(), b.transpose(), c.transpose()])),
                _ => return Err(err(*pos, "a vector literal needs exactly 3 numbers, a matrix literal 3 vectors")),
            }
        }
        Node::Call(name, args, pos) => {
            let vals: Vec<Value> = args.iter().map(|a| eval(a, env)).collect::<Result<_, _>>()?;
            let one = |what: &str| -> Result<f64, ExprError> {
                if vals.len() != 1 {
                    return Err(err(*pos, format!("`{what}` takes 1 argument")));
                }
                num(vals[0], *pos, what)
            };
            match name.as_str() {
                "sqrt" => Value::S(one("sqrt")?.sqrt()),
                "sin" => Value::S(one("sin")?.sin()),
                "cos" => Value::S(one("cos")?.cos()),
                "tan" => Value::S(one("tan")?.tan()),
                "exp" => Value::S(one("exp")?.exp()),
                "ln" => Value::S(one("ln")?.ln()),
                "norm" => {
                    if vals.len() != 1 {
                        return Err(err(*pos, "`norm` takes 1 vector"));
                    }
                    Value::S(vec3(vals[0], *pos, "norm")?.norm())
                }
                "cross" | "dot" => {
                    if vals.len() != 2 {
                        return Err(err(*pos, format!("`{name}` takes 2 vectors")));
                    }
                    let (a, b) = (vec3(vals[0], *pos, name)?, vec3(vals[1], *pos, name)?);
                    if name == "cross" {
                        Value::V(a.cross(&b))
                    } else {
                        Value::S(a.dot(&b))
                    }
                }
                f if env.func_names.contains(&f) => {
                    let x = one(f)?;
                    Value::V((env.funcs)(f, x).ok_or_else(|| err(*pos, format!("`{f}` cannot be evaluated here")))?)
                }
                other => return Err(err(*pos, format!("unknown function `{other}`"))),
            }
        }
        Node::Bin(op, a, b, pos) => {
            let (x, y) = (eval(a, env)?, eval(b, env)?);
            match (op, x, y) {
                ('+', Value::S(p), Value::S(q)) => Value::S(p + q),
                ('+', Value::V(p), Value::V(q)) => Value::V(p + q),
                ('-', Value::S(p), Value::S(q)) => Value::S(p - q),
                ('-', Value::V(p), Value::V(q)) => Value::V(p - q),
                ('*', Value::S(p), Value::S(q)) => Value::S(p * q),
                ('*', Value::S(p), Value::V(q)) | ('*', Value::V(q), Value::S(p)) => Value::V(q * p),
                ('/', Value::S(p), Value::S(q)) => Value::S(p / q),
                ('/', Value::V(p), Value::S(q)) => Value::V(p / q),
                ('^', Value::S(p), Value::S(q)) => {
                    if q.abs() > MAX_EXPONENT {
                        return Err(err(
                            *pos,
                            format!("exponent {q} is too large; accepted are exponents of at most {MAX_EXPONENT} in magnitude"),
                        ));
                    }
                    Value::S(p.powf(q))
                }
                ('*', Value::V(_), Value::V(_)) => return Err(err(*pos, "`*` of two vectors is ambiguous: use dot(a, b) or cross(a, b)")),
                _ => return Err(err(*pos, format!("`{op}` does not apply to these operands (scalar/vector mismatch)"))),
            }
        }
    })
}

/// Every name a tree uses (variables and functions), for "unknown name" messages up front.
pub fn names(n: &Node, out: &mut Vec<(String, usize, bool)>) {
    match n {
        Node::Var(s, p) => out.push((s.clone(), *p, false)),
        Node::Call(s, a, p) => {
            out.push((s.clone(), *p, true));
            for x in a {
                names(x, out);
            }
        }
        Node::List(a, _) => a.iter().for_each(|x| names(x, out)),
        Node::Neg(a) => names(a, out),
        Node::Bin(_, a, b, _) => {
            names(a, out);
            names(b, out);
        }
        Node::Num(_) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(text: &str) -> Result<Value, ExprError> {
        let vars: BTreeMap<&str, Value> = [("s", Value::S(2.0)), ("v", Value::V(Vector3::new(1.0, 0.0, 0.0)))].into_iter().collect();
        let f = |_: &str, x: f64| Some(Vector3::new(x, x * x, 1.0));
        let env = Env { vars: &vars, funcs: &f, func_names: &["D"] };
        eval(&parse(text)?, &env)
    }

    #[test]
    fn evaluates() {
        assert_eq!(ev("1 + 2*3^2 - -1").unwrap(), Value::S(20.0));
        assert_eq!(ev("2^3^2").unwrap(), Value::S(512.0), "right associative");
        assert_eq!(ev("cross(D(s), v)").unwrap(), Value::V(Vector3::new(0.0, 1.0, -4.0)));
        assert_eq!(ev("dot([1,2,3], [4,5,6]) / 2").unwrap(), Value::S(16.0));
        assert!(matches!(ev("norm(v)*pi").unwrap(), Value::S(x) if (x - std::f64::consts::PI).abs() < 1e-15));
    }

    #[test]
    fn rejects_hostile_input() {
        assert!(ev("2^1000").unwrap_err().msg.contains("exponent"));
        assert!(ev("s^(10*10)").unwrap_err().msg.contains("exponent"));
        assert!(ev(&"(".repeat(200)).unwrap_err().msg.contains("nesting"));
        assert!(ev(&"1+".repeat(1500)).unwrap_err().msg.contains("longer"));
        assert!(ev("foo(s)").unwrap_err().msg.contains("unknown function"));
        assert!(ev("q + 1").unwrap_err().msg.contains("unknown name"));
        assert!(ev("v * v").unwrap_err().msg.contains("ambiguous"));
        assert_eq!(ev("1 +").unwrap_err().pos, 3);
        assert!(parse_assignments("sin = [1,2,3]", &["u", "v", "M"]).unwrap_err().msg.contains("built-in"));
    }

    #[test]
    fn each_parenthesis_is_one_level_of_nesting() {
        // Reliability III: each parenthesis cost three of the 64 levels (21 were accepted).
        let nested = |n: usize| format!("{}s{}", "(".repeat(n), ")".repeat(n));
        assert_eq!(ev(&nested(MAX_DEPTH)).unwrap(), Value::S(2.0));
        assert!(ev(&nested(MAX_DEPTH + 1)).unwrap_err().msg.contains("nesting deeper than 64"));
        let brackets = format!("{}1{}", "[1, 1, ".repeat(MAX_DEPTH), "]".repeat(MAX_DEPTH));
        assert!(parse(&brackets).is_ok());
        assert!(parse(&format!("{}s", "-".repeat(MAX_DEPTH))).is_ok());
        assert!(parse(&format!("{}s", "-".repeat(MAX_DEPTH + 1))).unwrap_err().msg.contains("nesting"));
        let tower = format!("s{}", "^1".repeat(MAX_DEPTH + 1));
        assert!(parse(&tower).unwrap_err().msg.contains("nesting"));
    }

    #[test]
    fn a_literal_that_leaves_f64_cannot_be_judged_and_a_name_is_assigned_once() {
        for (t, word) in [("1e-400", "underflows"), ("3.5e-999", "underflows"), ("1e400", "too large")] {
            let e = ev(&format!("cross(D(s), v)*{t}")).unwrap_err();
            assert!(e.msg.contains(word) && e.msg.contains("cannot be judged"), "{t}: {}", e.msg);
        }
        // Zero written as zero, and the smallest subnormal, are numbers.
        for t in ["0", "0.0", "0e-400", "0.000e5", "5e-324"] {
            assert!(parse(t).is_ok(), "{t}");
        }
        let e = parse_assignments("u = [1,0,0]; v = [0,1,0]; u = [0,0,1]", &["u", "v", "M"]).unwrap_err();
        assert!(e.msg.contains("`u` is assigned twice"), "{}", e.msg);
        assert_eq!(e.pos, 25);
        let e = parse_assignments(" u = [1,0,", &["u"]).unwrap_err();
        assert_eq!(e.pos, 10, "the position of an error after a name with a blank before it");
    }
}
