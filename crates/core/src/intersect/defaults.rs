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
    let mut out: Vec<Method> = v.iter().filter_map(|n| Method::parse(n)).collect();
    // A library user's registered solvers and intersectors (not the case plugins: those
    // join only the cases that declare them, through `extra` of [`methods_for`]).
    if deg.is_some() {
        out.extend(crate::solver::extras().into_iter().filter(|s| !s.name().starts_with("plugin:")).map(Method::Implicit));
    }
    if m.implicit.is_some() {
        out.extend(crate::intersect::external::extras().into_iter().filter(|x| !x.name().starts_with("plugin:")).map(Method::External));
    }
    out
}

/// The methods a case's plugins add to a surface's defaults: `plugin:NAME` for each
/// intersector, `implicit/plugin:NAME` for each solver (a polynomial F only).
pub fn plugin_methods(m: &Model, plugins: &[String]) -> Vec<Method> {
    let mut v = vec![];
    for p in plugins {
        let name = format!("plugin:{p}");
        if m.implicit.is_some() {
            if let Some(x) = crate::intersect::external::by_name(&name) {
                v.push(Method::External(x));
            }
        }
        if m.implicit.as_ref().and_then(|i| i.poly()).is_some() {
            if let Some(s) = crate::solver::by_name(&name).filter(|s| s.timing_note().is_none()) {
                v.push(Method::Implicit(s));
            }
        }
    }
    v
}

/// The intersection methods run on `m`: the case's (the surface's defaults when none),
/// keeping those that apply to its degree. A case may list methods for several surface
/// kinds: a solver method applies to the surfaces whose F has a degree it supports.
/// `plugins` are the case's `[[plugin]]` names, added to the defaults.
pub fn methods_for(m: &Model, listed: &[Method], plugins: &[String]) -> Vec<Method> {
    let all = if listed.is_empty() {
        let mut d = default_methods(m);
        d.extend(plugin_methods(m, plugins));
        d
    } else {
        listed.to_vec()
    };
    let degree = m.implicit.as_ref().and_then(|i| i.poly()).map(|p| p.degree() as usize);
    all.into_iter().filter(|x| applies(x, degree)).collect()
}

/// Does `m` apply to a surface whose F has total degree `degree` (None: not polynomial)?
/// Solver-based methods need a degree their solver supports; other methods decide per ray.
pub fn applies(m: &Method, degree: Option<usize>) -> bool {
    match m {
        Method::Implicit(s) | Method::ImplicitF64(s) | Method::TorusShifted(s) | Method::TorusCulled(s) => degree.is_none_or(|d| s.supports(d)),
        Method::Deformed(inner) => applies(inner, degree),
        _ => true,
    }
}

