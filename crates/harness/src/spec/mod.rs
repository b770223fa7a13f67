//! Case files (`cases/**/*.toml`): what to check, on which surfaces, with which methods.
//! Every key is documented in `cases/README.md`. A file is read into the raw schema
//! ([`schema`]), each surface by its kind ([`crate::geom::shape`]), validated, and becomes
//! a [`Case`]; every refusal names the file, the line, the field and what is accepted.

pub mod budget;
pub mod error;
pub mod expect;
pub mod names;
pub mod plugins;
pub mod rays;
pub mod schema;
pub mod sections;
pub mod surfaces;
pub mod vary;

pub use crate::plugin::PluginSpec;
pub use error::CaseError;
pub use expect::Expectation;
pub use rays::{RaySpec, RaySweepSpec, MAX_RAYS};
pub use sections::{AnswerSpec, Camera, EmbreeSpec, HuntSpec, ImageSpec, SolverSpec};
pub use surfaces::{CaseSurface, MAX_SAMPLES};

use crate::geom::derivative::Method;
use crate::geom::formula::Formula;
use crate::tolerance::Tolerance;
use error::{suggest, Locator};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use surfaces::Located;

/// A loaded, validated case.
#[derive(Debug, Clone)]
pub struct Case {
    /// The case file.
    pub file: PathBuf,
    /// SHA-256 of the file's text (shards of one run share their cases).
    pub source_hash: String,
    /// `name`.
    pub name: String,
    /// `description`.
    pub description: String,
    /// `samples`: points per surface and formula.
    pub samples: usize,
    /// `seed`.
    pub seed: u64,
    /// `methods`: the derivative methods.
    pub methods: Vec<Method>,
    /// Formulas to check (all applicable when empty).
    pub formulas: Vec<Formula>,
    /// Declared expected failures.
    pub expect_fail: Vec<Expectation>,
    /// Half-width of the start box of the sample search (centred at the origin); None:
    /// the surface's bounding sphere, doubled (see [`crate::inputs::samples::StartBox`]).
    pub sample_box: Option<f64>,
    /// Ray sampling (§3), when the case asks for intersections.
    pub rays: Option<RaySpec>,
    /// The root-solver comparison, when the case asks for it.
    pub solvers: Option<SolverSpec>,
    /// Sample answers for the exercise checker.
    pub answers: Vec<AnswerSpec>,
    /// Tolerance overrides by name (see `surfbench tolerances`); recorded in each row.
    pub tolerances: BTreeMap<String, f64>,
    /// The Embree mesh oracle, when the case asks for it ("model only what a case requires").
    pub embree: Option<EmbreeSpec>,
    /// Error images, when the case asks for them.
    pub image: Option<ImageSpec>,
    /// `[hunt]`: the hunt's domain, and its budget inside `run` (the defaults when absent).
    pub hunt: HuntSpec,
    /// The `[[surface]]` tables.
    pub surfaces: Vec<CaseSurface>,
    /// `[[plugin]]`: the plugins the case declares (registered by `run::load` before it was parsed).
    pub plugins: Vec<PluginSpec>,
    /// Their names (`NAME` of `plugin:NAME`).
    pub plugin_names: Vec<String>,
}

impl Case {
    /// The tolerance to use: the case's override of `t`, if any, else `t` itself.
    pub fn tol(&self, t: Tolerance) -> Tolerance {
        tol(&self.tolerances, t)
    }

    /// Should `formula` be checked?
    pub fn wants(&self, formula: Formula) -> bool {
        self.formulas.is_empty() || self.formulas.contains(&formula)
    }
}

/// `t`, or its override in `overrides`.
pub fn tol(overrides: &BTreeMap<String, f64>, t: Tolerance) -> Tolerance {
    match overrides.get(t.name) {
        Some(v) => Tolerance { value: *v, ..t },
        None => t,
    }
}

/// Read and validate one case file (its plugins declared already: see [`parse`]).
pub fn load(path: &Path) -> Result<Case, CaseError> {
    parse(&read(path)?, path)
}

/// The text of a case file, or the error that names it.
pub fn read(path: &Path) -> Result<String, CaseError> {
    std::fs::read_to_string(path).map_err(|e| CaseError { file: path.display().to_string(), line: None, msg: format!("cannot read: {e}") })
}

/// The `[[plugin]]` entries of case text, validated (nothing loaded): the loader declares
/// them before it calls [`parse`]. An error is the one [`parse`] would give.
pub fn plugin_entries(text: &str, path: &Path) -> Result<Vec<PluginSpec>, CaseError> {
    let file = path.display().to_string();
    let raw: schema::CaseFile =
        toml::from_str(text).map_err(|e| CaseError { file: file.clone(), line: None, msg: suggest(e.to_string().trim_end()) })?;
    plugins::plugins(&raw.plugin, path).map_err(|l| located(text, path, l))
}

/// A [`Located`] error of case text as a [`CaseError`]: the file, and the line of its field.
pub fn located(text: &str, path: &Path, l: Located) -> CaseError {
    CaseError { file: path.display().to_string(), line: Locator::new(text).line(&l.path), msg: l.msg }
}

/// Parse and validate case text (`path` is used in messages). Pure: its plugins must have
/// been declared already (`run::load` does that), else the case is refused.
pub fn parse(text: &str, path: &Path) -> Result<Case, CaseError> {
    let file = path.display().to_string();
    let raw: schema::CaseFile =
        toml::from_str(text).map_err(|e| CaseError { file: file.clone(), line: None, msg: suggest(e.to_string().trim_end()) })?;
    let loc = Locator::new(text);
    let err = |l: Located| CaseError { file: file.clone(), line: loc.line(&l.path), msg: l.msg };
    let here = |path: &str, msg: String| err(Located { path: path.into(), msg });
    if raw.samples == 0 || raw.samples > MAX_SAMPLES {
        return Err(here("samples", format!("field `samples` = {}: accepted is 1 to {MAX_SAMPLES}", raw.samples)));
    }
    let sample_box = raw.sample_box.map(crate::numeric::hexfloat::Num::get);
    if let Some(b) = sample_box {
        if !((f64::MIN_POSITIVE..=1e300).contains(&b)) {
            return Err(here("sample_box", format!("field `sample_box` = {}: accepted is a number from 2.2e-308 to 1e300 (the start box ±sample_box must have a finite, non-subnormal width)", crate::numeric::shown(b))));
        }
    }
    if let Err(m) = names::check_name(&raw.name) {
        return Err(here("name", format!("field `name` = {m}")));
    }
    let plugins = plugins::plugins(&raw.plugin, path).map_err(err)?;
    plugins::all_declared(&plugins).map_err(err)?;
    let plugin_names: Vec<String> = plugins.iter().map(|p| p.name.clone()).collect();
    let mut methods = vec![];
    for (i, m) in raw.methods.iter().enumerate() {
        methods.push(Method::parse(m).ok_or_else(|| {
            here(
                &format!("methods[{i}]"),
                format!("field `methods`: unknown method `{m}`; accepted: analytic, autodiff, fd-h<step> (e.g. fd-h1e-5)"),
            )
        })?);
    }
    let unknown = |f: &str| format!("unknown formula `{f}` in `formulas`/`expect_fail`; accepted: {}", Formula::case_labels().join(", "));
    let mut formulas = vec![];
    for (i, f) in raw.formulas.iter().enumerate() {
        formulas.push(Formula::parse(f).filter(|x| x.in_case_files()).ok_or_else(|| here(&format!("formulas[{i}]"), unknown(f)))?);
    }
    let mut expect_fail = vec![];
    for (i, e) in raw.expect_fail.iter().enumerate() {
        let label = e.split('@').next().unwrap_or("");
        if Formula::parse(label).filter(|x| x.in_case_files()).is_none() {
            return Err(here(&format!("expect_fail[{i}]"), unknown(label)));
        }
        expect_fail.push(Expectation::parse(&raw.name, e).map_err(|m| here(&format!("expect_fail[{i}]"), m))?);
    }
    let rays = match &raw.rays {
        None => None,
        Some(r) => Some(rays::rays(r).map_err(|(p, m)| here(&format!("rays.{p}"), format!("[rays]: {m}")))?),
    };
    let mut surfaces = surfaces::surfaces(&raw.surface).map_err(err)?;
    let solvers = raw.solvers.as_ref().map(sections::solvers).transpose().map_err(err)?;
    let embree = raw.embree.as_ref().map(sections::embree).transpose().map_err(err)?;
    let image = raw.image.as_ref().map(sections::image).transpose().map_err(err)?;
    let hunt = raw.hunt.as_ref().map(sections::hunt).transpose().map_err(err)?.unwrap_or_default();
    let tolerances = sections::tolerances(&raw.tolerances).map_err(err)?;
    let answers = sections::answers(&raw.answer).map_err(err)?;
    if surfaces.is_empty() && solvers.is_none() && answers.is_empty() {
        return Err(here("name", "a case needs at least one [[surface]], a [solvers] section or an [[answer]]".into()));
    }
    // Model only what the case requires: without a formula that uses it, the parametric
    // form is not built (samples then come from Newton projection onto F = 0).
    let needs_param = formulas.is_empty() || formulas.iter().any(|f| f.needs_parametric());
    if !needs_param {
        for s in surfaces.iter_mut() {
            if s.params.is_empty() {
                s.model = s.model.clone().without_parametric();
            }
        }
    }
    let case = Case {
        file: path.to_path_buf(),
        source_hash: {
            use sha2::Digest;
            crate::numeric::hexfloat::bytes_hex(&sha2::Sha256::digest(text.as_bytes()))
        },
        name: raw.name,
        description: raw.description,
        samples: raw.samples,
        seed: raw.seed,
        methods,
        formulas,
        expect_fail,
        sample_box,
        rays,
        solvers,
        answers,
        tolerances,
        embree,
        image,
        hunt,
        surfaces,
        plugins,
        plugin_names,
    };
    budget::expectations(&case).map_err(err)?;
    budget::budget(&case).map_err(err)?;
    listed_methods_apply(&case).map_err(|(p, m)| here(&p, m))?;
    Ok(case)
}

/// The intersection methods a surface runs: the listed ones, or its defaults.
/// Every method a case lists in `[rays] methods` acts on at least one of its surfaces: a
/// listed method that applies to none is an error, never silently skipped.
fn listed_methods_apply(case: &Case) -> Result<(), (String, String)> {
    let Some(r) = &case.rays else { return Ok(()) };
    for (i, m) in r.methods.iter().enumerate() {
        let on = |s: &CaseSurface| crate::intersect::applies_to(crate::intersect::Target::of(&s.model), m);
        if !case.surfaces.is_empty() && !case.surfaces.iter().any(on) {
            let kinds: Vec<String> = case.surfaces.iter().map(|s| format!("`{}` ({})", s.name, s.model.kind)).collect();
            return Err((
                format!("rays.methods[{i}]"),
                format!("[rays]: field `methods`: the method `{}` applies to none of the case's surfaces ({}); list only methods that act on one of them, or no `methods` for each surface's defaults", m.name(), kinds.join(", ")),
            ));
        }
    }
    Ok(())
}

pub(crate) fn default_ray_methods(
    m: &crate::geom::surface::Model,
    listed: &[crate::intersect::Method],
    plugins: &[String],
) -> Vec<crate::intersect::Method> {
    crate::intersect::defaults::methods_for(m, listed, plugins)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn deformed_bound_encloses_the_surface() {
        let text = "name='b'\n[[surface]]\nname='e'\nkind='ellipsoid'\naxes=[1.5, 1.0, 0.7]\ndeform = { steps = [ { shear = { from = 'x', to = 'y', k = 0.5 } }, { translate = [0.2, 0.0, -0.1] } ] }\n";
        let c = parse(text, Path::new("b.toml")).unwrap();
        let m = &c.surfaces[0].model;
        let (center, r) = (Vector3::from(m.bound.0), m.bound.1);
        assert!((center - Vector3::new(0.2, 0.0, -0.1)).norm() < 1e-15);
        let p = m.parametric.as_ref().unwrap();
        for i in 0..40 {
            for j in 0..40 {
                let q = p.point(-2.0 + 4.0 * i as f64 / 39.0, -2.0 + 4.0 * j as f64 / 39.0);
                assert!((q - center).norm() <= r * (1.0 + 1e-12), "{q:?} outside the bound {r}");
            }
        }
    }

    #[test]
    fn a_key_of_another_kind_is_refused_with_its_line() {
        let text = "name='t'\n[[surface]]\nname='t'\nkind='torus'\nmajor=1.0\nminor=0.3\nradius=2.0\n";
        let e = parse(text, Path::new("t.toml")).unwrap_err();
        assert_eq!(e.line, Some(7), "{e}");
        assert!(e.msg.contains("field `radius` does not apply to kind `torus`"), "{e}");
        assert!(e.msg.contains("major, minor"), "{e}");
    }

    #[test]
    fn semantic_errors_name_the_line_and_hex_floats_are_numbers() {
        let text = "name='s'\nsamples=2\n[[surface]]\nname='s'\nkind='sphere'\n\nradius=-1.0\n";
        let e = parse(text, Path::new("s.toml")).unwrap_err();
        assert_eq!(e.line, Some(7), "{e}");
        assert!(e.to_string().starts_with("s.toml:7: "), "{e}");
        let ok = "name='s'\n[[surface]]\nname='s'\nkind='sphere'\nradius=\"0x1.8p+0\"\n";
        let c = parse(ok, Path::new("s.toml")).unwrap();
        assert_eq!(c.surfaces[0].model.scale, 1.5);
    }
}
