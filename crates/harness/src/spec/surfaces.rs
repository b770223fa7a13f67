//! `[[surface]]` tables → the surfaces of a case: `kind` is read first, then the keys every
//! surface has and the keys of its kind (a key of another kind is refused), the `vary`
//! sweep is expanded, and each surface is built and validated.

use crate::geom::shape::{Kind, ShapeSpec};
use crate::geom::surface::Model;
use crate::numeric::hexfloat::Num;
use crate::numeric::shown;
use crate::spec::error::closest;
use crate::spec::names::{SurfaceName, VaryKind};
use crate::spec::schema::{SurfaceCommon, COMMON_KEYS};
use crate::spec::vary::{apply, exponents, Vary};

/// Largest explicit sample list or `param_sweep.n`.
pub const MAX_SAMPLES: usize = 100_000;

/// One surface of a case.
#[derive(Debug, Clone)]
pub struct CaseSurface {
    /// Its name.
    pub name: SurfaceName,
    /// Its model.
    pub model: Model,
    /// Explicit sample points (x, y, z), checked before the random ones.
    pub points: Vec<[f64; 3]>,
    /// Explicit sample parameters (s, t) of the parametric form.
    pub params: Vec<[f64; 2]>,
    /// The sweep parameter when this surface is one step of a `vary` sweep.
    pub vary: Option<Vary>,
}

/// An error at a path below the case file's root, e.g. `surface[2].radius`.
pub struct Located {
    /// Where the value is in the case file (`surface[2].radius`).
    pub path: String,
    /// What is wrong and what is accepted.
    pub msg: String,
}

fn at(path: String, msg: String) -> Located {
    Located { path, msg }
}

/// A serde error from reading a table, with the path of the offending value.
fn serde_err(base: &str, e: serde_path_to_error::Error<toml::de::Error>, kind: Option<Kind>) -> Located {
    let path = e.path().to_string();
    let inner = e.into_inner().to_string();
    // toml appends "in `key`"; the path already says where.
    let inner = inner.lines().filter(|l| !l.starts_with("in `")).collect::<Vec<_>>().join(" ");
    let msg = match (kind, inner.split("unknown field `").nth(1).and_then(|r| r.split_once('`'))) {
        (Some(k), Some((field, tail))) => {
            let keys: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
            let own = if keys.is_empty() { "none".to_string() } else { keys.join(", ") };
            let hint =
                closest(field, keys.iter().copied().chain(COMMON_KEYS)).map(|b| format!("; did you mean `{b}`?")).unwrap_or_default();
            format!(
                "field `{field}` does not apply to kind `{k}` (its keys: {own}; every surface also takes {}){hint}",
                COMMON_KEYS.join(", ")
            )
        }
        _ => crate::spec::error::suggest(&inner).replace('\n', "; "),
    };
    let full = if path.is_empty() || path == "." { base.to_string() } else { format!("{base}.{path}") };
    at(full, msg)
}

/// Read and build the surfaces (in file order, `vary` expanded in place).
pub fn surfaces(tables: &[toml::Table]) -> Result<Vec<CaseSurface>, Located> {
    let mut out: Vec<CaseSurface> = vec![];
    for (i, table) in tables.iter().enumerate() {
        let base = format!("surface[{i}]");
        let name = table.get("name").and_then(|v| v.as_str()).unwrap_or("").to_string();
        let shown = crate::spec::names::shown_name(&name);
        let here = |m: String| format!("[[surface]] `{shown}` (#{}): {m}", i + 1);
        let kind_text = match table.get("kind") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(_) => return Err(at(format!("{base}.kind"), here("field `kind` must be a string".into()))),
            None => return Err(at(base, here(format!("missing field `kind`; accepted: {}", Kind::accepted())))),
        };
        let kind = Kind::parse(&kind_text).ok_or_else(|| {
            let hint = closest(&kind_text, Kind::ALL.map(Kind::name)).map(|b| format!(" (did you mean `{b}`?)")).unwrap_or_default();
            at(format!("{base}.kind"), here(format!("unknown surface kind `{kind_text}`{hint}; accepted: {}", Kind::accepted())))
        })?;
        let (mut common, mut own) = (toml::Table::new(), toml::Table::new());
        for (k, v) in table {
            if k == "kind" {
                continue;
            }
            if COMMON_KEYS.contains(&k.as_str()) { &mut common } else { &mut own }.insert(k.clone(), v.clone());
        }
        let c: SurfaceCommon = serde_path_to_error::deserialize(toml::Value::Table(common))
            .map_err(|e| serde_err(&base, e, None))
            .map_err(|l| at(l.path, here(l.msg)))?;
        let mut track = serde_path_to_error::Track::new();
        let shape =
            ShapeSpec::deserialize_as(kind, serde_path_to_error::Deserializer::new(toml::Value::Table(own), &mut track)).map_err(|e| {
                let l = serde_err(&base, serde_path_to_error::Error::new(track.path(), e), Some(kind));
                at(l.path, here(l.msg))
            })?;
        if let Err(m) = crate::spec::names::check_name(&c.name) {
            return Err(at(format!("{base}.name"), here(format!("field `name` = {m}"))));
        }
        for s in expand(&c, shape, &base).map_err(|l| at(l.path, here(l.msg)))? {
            if out.iter().any(|m| m.name == s.name) {
                return Err(at(format!("{base}.name"), format!("[[surface]] #{}: duplicate surface name `{}`", i + 1, s.name)));
            }
            out.push(s);
        }
    }
    Ok(out)
}

/// An explicit sample point must lie on the surface: |F|/|∇F| (the first-order distance to
/// F = 0) at most `point-on-surface` × L, or, without an implicit form, a parameter pair the
/// patch reaches.
fn on_surface(m: &crate::geom::surface::Model, q: &[f64; 3]) -> Result<(), String> {
    let p = nalgebra::Vector3::from(*q);
    let tol = crate::tolerance::POINT_ON_SURFACE.value;
    if let Some(imp) = &m.implicit {
        let (f, g, _) = crate::geom::derivative::implicit_autodiff(imp, &p);
        let gn = crate::numeric::norm3(&g);
        let d = f.abs() / gn;
        if !(d <= tol * m.scale) {
            return Err(format!(
                "is not on the surface: |F|/|∇F| = {} (F = {}, |∇F| = {}), accepted is at most {tol:e}·L = {} (`point-on-surface`)",
                shown(d),
                shown(f),
                shown(gn),
                shown(tol * m.scale)
            ));
        }
        return Ok(());
    }
    match &m.parametric {
        Some(par) if crate::intersect::locate(par, &p, m.scale).is_none() => {
            Err("is not on the patch: no parameter pair (s, t) in its domain maps to it".into())
        }
        _ => Ok(()),
    }
}

/// How far from the origin a surface's bounding sphere may reach (its centre's distance plus
/// its radius): rays start 3 radii out, the sample search accepts points 8 radii out.
pub const MAX_EXTENT: f64 = 1e306;

/// The surfaces one table stands for: itself, or one per exponent of its `vary`.
fn expand(c: &SurfaceCommon, shape: ShapeSpec, base: &str) -> Result<Vec<CaseSurface>, Located> {
    let Some(v) = &c.vary else {
        return Ok(vec![build(c, &shape, c.deform.as_ref(), SurfaceName::plain(&c.name), None, base)?]);
    };
    let kind = VaryKind::parse(&v.kind)
        .ok_or_else(|| at(format!("{base}.vary.kind"), format!("field `vary.kind` = `{}`; accepted: {}", v.kind, VaryKind::accepted())))?;
    let steps = |m: String| at(format!("{base}.vary"), m);
    if !kind.kinds().contains(&shape.kind()) {
        return Err(steps(apply(kind, 0.0, &shape).err().unwrap_or_default()));
    }
    if c.deform.is_some() {
        return Err(steps("field `vary`: a varied surface cannot also have `deform`".into()));
    }
    let mut out = vec![];
    for k in exponents(v.exponents[0].0, v.exponents[1].0, v.step.0).map_err(steps)? {
        let (s, deform) = apply(kind, k, &shape).map_err(steps)?;
        let name = SurfaceName { base: c.name.clone(), k: Some(k) };
        out.push(build(c, &s, deform.as_ref(), name, Some(Vary { kind, k }), base)?);
    }
    Ok(out)
}

fn finite<const N: usize>(v: [Num; N], path: String, field: &str) -> Result<[f64; N], Located> {
    if v.iter().all(|x| x.0.is_finite()) {
        Ok(v.map(Num::get))
    } else {
        Err(at(path, format!("field `{field}` has a non-finite entry: accepted are finite numbers")))
    }
}

fn build(
    c: &SurfaceCommon,
    shape: &ShapeSpec,
    deform: Option<&crate::geom::shape::DeformSpec>,
    name: SurfaceName,
    vary: Option<Vary>,
    base: &str,
) -> Result<CaseSurface, Located> {
    let field = |e: crate::geom::shape::FieldError| at(format!("{base}.{}", e.field), e.msg);
    let mut m = shape.build().map_err(field)?;
    if let Some(d) = deform {
        m = m.deformed(d.build().map_err(field)?);
    }
    let (centre, radius) = (crate::numeric::norm3(&nalgebra::Vector3::from(m.bound.0)), m.bound.1);
    if !(centre + radius <= MAX_EXTENT) {
        let at_field = if deform.is_some() { format!("{base}.deform") } else { base.to_string() };
        return Err(at(at_field, format!("the surface's bounding sphere (centre at distance {} from the origin, radius {}) reaches past {MAX_EXTENT:e}: random rays start 3 bounding radii out and the sample search looks 8 radii out, which would leave the f64 range; accepted are surfaces within {MAX_EXTENT:e} of the origin", shown(centre), shown(radius))));
    }
    let mut points = vec![];
    for (i, q) in c.points.iter().flatten().enumerate() {
        let q = finite(*q, format!("{base}.points[{i}]"), &format!("points[{i}]"))?;
        on_surface(&m, &q).map_err(|why| {
            at(format!("{base}.points[{i}]"), format!("field `points[{i}]` = [{}, {}, {}] {why}", shown(q[0]), shown(q[1]), shown(q[2])))
        })?;
        points.push(q);
    }
    let mut params = vec![];
    let kind = m.kind;
    if let Some(sw) = &c.param_sweep {
        if m.parametric.is_none() {
            return Err(at(format!("{base}.param_sweep"), format!("field `param_sweep`: kind `{kind}` has no parametric form")));
        }
        let from = finite(sw.from, format!("{base}.param_sweep.from"), "param_sweep.from")?;
        let to = finite(sw.to, format!("{base}.param_sweep.to"), "param_sweep.to")?;
        if sw.n < 2 || sw.n > MAX_SAMPLES {
            return Err(at(format!("{base}.param_sweep.n"), format!("field `param_sweep.n` = {}: accepted is 2 to {MAX_SAMPLES}", sw.n)));
        }
        for i in 0..sw.n {
            let a = i as f64 / (sw.n - 1) as f64;
            params.push([from[0] + a * (to[0] - from[0]), from[1] + a * (to[1] - from[1])]);
        }
    }
    if let Some(p) = &c.params {
        if m.parametric.is_none() {
            return Err(at(
                format!("{base}.params"),
                format!("field `params`: kind `{kind}` has no parametric form; give `points` instead"),
            ));
        }
        for (i, q) in p.iter().enumerate() {
            params.push(finite(*q, format!("{base}.params[{i}]"), &format!("params[{i}]"))?);
        }
    }
    Ok(CaseSurface { name, model: m, points, params, vary })
}
