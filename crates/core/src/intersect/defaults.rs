//! Which intersection methods a surface runs: the ones a case lists that apply to it, or,
//! when it lists none, the defaults for what the surface is (its degree, sphere, torus,
//! deformed, parametric).

use crate::geom::implicit::Implicit;
use crate::geom::surface::Model;
use crate::intersect::Method;

/// The methods run when a case does not list any, by what the surface is.
pub fn default_methods(m: &Model) -> Vec<Method> {
    use crate::solver::builtin::*;
    let deg = m.implicit.as_ref().and_then(|i| i.poly()).map(|p| p.degree());
    let implicit =
        |solvers: &[&'static dyn crate::solver::Solver]| -> Vec<Method> { solvers.iter().map(|s| Method::Implicit(*s)).collect() };
    let deformed = |inner: Method| Method::Deformed(Box::new(inner));
    let mut out: Vec<Method> = match deg {
        Some(2) => implicit(&[QUADRATIC_NAIVE, QUADRATIC_STABLE, ROOTS_CRATE, COMPANION_EIGEN]),
        Some(3) => implicit(&[CUBIC_CARDANO, CUBIC_BLINN, ROOTS_CRATE, STURM_BISECT]),
        Some(4) => implicit(&[QUARTIC_FERRARI, QUARTIC_ODM, ROOTS_CRATE, COMPANION_EIGEN, STURM_BISECT, ABERTH]),
        Some(_) => implicit(&[STURM_BISECT, ABERTH, COMPANION_EIGEN]),
        None if m.implicit.is_some() => vec![Method::SphereTrace],
        None => vec![],
    };
    match &m.implicit {
        Some(Implicit::Sphere { .. }) => {
            out.push(Method::SphereGeometric);
            out.push(Method::ImplicitF64(QUADRATIC_STABLE));
        }
        Some(Implicit::Torus { .. }) => {
            out.push(Method::TorusShifted(QUARTIC_ODM));
            out.push(Method::ImplicitF64(QUARTIC_ODM));
        }
        Some(Implicit::Deformed { base, .. }) => {
            match base.as_ref() {
                Implicit::Sphere { .. } => out.push(deformed(Method::SphereGeometric)),
                Implicit::Torus { .. } => out.push(deformed(Method::TorusShifted(QUARTIC_ODM))),
                _ => {}
            }
            if deg == Some(2) {
                out.push(deformed(Method::Implicit(QUADRATIC_STABLE)));
            } else if deg == Some(4) {
                out.push(deformed(Method::Implicit(QUARTIC_ODM)));
            }
        }
        _ => {}
    }
    if m.parametric.is_some() && m.implicit.is_some() {
        out.push(Method::ParametricNewton);
        out.push(Method::ParametricSubdivision);
    }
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
        Method::Implicit(s) | Method::ImplicitF64(s) | Method::TorusShifted(s) | Method::TorusCulled(s) => {
            degree.is_none_or(|d| s.supports(d))
        }
        Method::Deformed(inner) => applies(inner, degree),
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::kind::Kind;
    use crate::geom::shape::ShapeSpec;

    fn model(kind: &str, keys: &str) -> Model {
        let kind = Kind::parse(kind).unwrap();
        let v: toml::Table = toml::from_str(keys).unwrap();
        ShapeSpec::deserialize_as(kind, v).unwrap().build().unwrap()
    }

    fn names(m: &Model) -> Vec<String> {
        default_methods(m).iter().map(|x| x.name()).collect()
    }

    /// The defaults are typed values now; these are the names the case files, checks.csv
    /// and cases/README.md have always shown for them (none dropped, same order).
    #[test]
    fn the_default_methods_keep_their_names_and_order() {
        let q = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert_eq!(
            names(&model("sphere", "radius = 1.0")),
            q(&[
                "implicit/quadratic-naive",
                "implicit/quadratic-stable",
                "implicit/roots-crate",
                "implicit/companion-eigen",
                "sphere-geometric",
                "implicit-f64/quadratic-stable",
                "parametric-newton",
                "parametric-subdivision",
            ])
        );
        let torus = names(&model("torus", "major = 1.0\nminor = 0.25"));
        assert_eq!(
            torus[..8],
            q(&[
                "implicit/quartic-ferrari",
                "implicit/quartic-odm",
                "implicit/roots-crate",
                "implicit/companion-eigen",
                "implicit/sturm-bisect",
                "implicit/aberth",
                "torus-shifted/quartic-odm",
                "implicit-f64/quartic-odm",
            ])[..]
        );
        let egg = names(&model("ellipsoid", "axes = [2.0, 1.0, 0.5]"));
        assert!(egg.contains(&"deformed:sphere-geometric".to_string()), "{egg:?}");
        assert!(egg.contains(&"deformed:implicit/quadratic-stable".to_string()), "{egg:?}");
        assert_eq!(names(&model("heart", ""))[..3], q(&["implicit/sturm-bisect", "implicit/aberth", "implicit/companion-eigen"])[..]);
    }
}
