//! Which intersection methods a surface runs: the ones a case lists that apply to it, or,
//! when it lists none, the defaults for what the surface is (its degree, sphere, torus,
//! deformed, parametric).

use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::intersect::Method;

/// The methods run when a case does not list any, by what the surface is.
pub fn default_methods(m: &Model) -> Vec<Method> {
    let deg = m.implicit.as_ref().and_then(|i| i.poly()).map(|p| p.degree());
    let implicit = |names: &[&str]| -> Vec<String> { names.iter().map(|s| format!("implicit/{s}")).collect() };
    let mut v: Vec<String> = match deg {
        Some(2) => implicit(&["quadratic-naive", "quadratic-stable", "roots-crate", "companion-eigen"]),
        Some(3) => implicit(&["cubic-cardano", "cubic-blinn", "roots-crate", "sturm-bisect"]),
        Some(4) => implicit(&["quartic-ferrari", "quartic-odm", "roots-crate", "companion-eigen", "sturm-bisect", "aberth"]),
        Some(_) => implicit(&["sturm-bisect", "aberth", "companion-eigen"]),
        None if m.implicit.is_some() => vec!["sphere-trace".into()],
        None => vec![],
    };
    match &m.implicit {
        Some(Implicit::Sphere { .. }) => {
            v.push("sphere-geometric".into());
            v.push("implicit-f64/quadratic-stable".into());
        }
        Some(Implicit::Torus { .. }) => {
            v.push("torus-shifted/quartic-odm".into());
            v.push("implicit-f64/quartic-odm".into());
        }
        Some(Implicit::Deformed { base, .. }) => {
            match base.as_ref() {
                Implicit::Sphere { .. } => v.push("deformed:sphere-geometric".into()),
                Implicit::Torus { .. } => v.push("deformed:torus-shifted/quartic-odm".into()),
                _ => {}
            }
            if deg == Some(2) {
                v.push("deformed:implicit/quadratic-stable".into());
            } else if deg == Some(4) {
                v.push("deformed:implicit/quartic-odm".into());
            }
        }
        _ => {}
    }
    if m.parametric.is_some() && m.implicit.is_some() {
        v.push("parametric-newton".into());
        v.push("parametric-subdivision".into());
    }
    v.iter().filter_map(|n| Method::parse(n)).collect()
}

/// The intersection methods run on `m`: the case's (the surface's defaults when none),
/// keeping those that apply to its degree. A case may list methods for several surface
/// kinds: a solver method applies to the surfaces whose F has a degree it supports.
pub fn methods_for(m: &Model, listed: &[Method]) -> Vec<Method> {
    let all = if listed.is_empty() { default_methods(m) } else { listed.to_vec() };
    let degree = m.implicit.as_ref().and_then(|i| i.poly()).map(|p| p.degree() as usize);
    all.into_iter().filter(|x| applies(x, degree)).collect()
}

/// Does `m` apply to a surface whose F has total degree `degree` (None: not polynomial)?
/// Solver-based methods need a degree their solver supports; other methods decide per ray.
pub fn applies(m: &Method, degree: Option<usize>) -> bool {
    match m {
        Method::Implicit(s) | Method::ImplicitF64(s) | Method::TorusShifted(s) => degree.is_none_or(|d| s.supports(d)),
        Method::Deformed(inner) => applies(inner, degree),
        _ => true,
    }
}

