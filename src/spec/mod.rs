//! Case files (`cases/**/*.toml`): what to check, on which surfaces, with which methods.
//! Every key is documented in `cases/README.md`.

pub mod vary;

use crate::geom::affine::Affine;
use crate::geom::derivative::Method;
use crate::geom::implicit::Implicit;
use crate::intersect::{Method as RayMethod, Ray};
use crate::geom::surface::{Deformation, Model};
use crate::geom::parametric::{Curve, Parametric};
use crate::geom::procedural::Blend;
use crate::geom::closed::ClosedForm;
use nalgebra::{Matrix4, Vector3, Vector4};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Largest `samples` (and `[solvers] count`) a case may ask for (keeps `make report` bounded).
pub const MAX_SAMPLES: usize = 100_000;
/// Largest `[rays] random` a case may ask for (a 10⁶-ray sweep takes ~2 minutes on 2 cores).
pub const MAX_RAYS: usize = 1_000_000;

/// Every formula label a case may name.
pub const FORMULAS: &[&str] = &[
    "1.1",
    "1.2",
    "2.1",
    "2.2",
    "2.3",
    "2.3-tangent-rule",
    "2.3-w",
    "4.1a",
    "4.1b",
    "4.1-std",
    "4.2a",
    "4.2b",
    "4.2-std",
    "4.3",
    "4.4",
    "S4.3",
    "agree",
    "3.1",
    "3.2",
    "3.3",
    "oracle-embree",
];

/// Every surface kind a case may name.
pub const KINDS: &[&str] = &[
    "plane",
    "sphere",
    "cylinder",
    "cone",
    "torus",
    "ellipsoid",
    "quadric",
    "xyz-1",
    "heart",
    "blend",
    "generalized-cylinder",
    "generalized-cone",
    "ruled",
    "bezier",
];

/// A case-file error: names the file, the field and what is accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {msg}")]
pub struct CaseError {
    pub file: String,
    pub msg: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default = "default_samples")]
    samples: usize,
    #[serde(default)]
    seed: u64,
    #[serde(default = "default_methods")]
    methods: Vec<String>,
    #[serde(default)]
    formulas: Vec<String>,
    #[serde(default)]
    expect_fail: Vec<String>,
    #[serde(default = "default_bbox")]
    sample_box: f64,
    rays: Option<RaysFile>,
    solvers: Option<SolversFile>,
    #[serde(default)]
    answer: Vec<AnswerSpec>,
    #[serde(default)]
    tolerances: std::collections::BTreeMap<String, f64>,
    embree: Option<EmbreeSpec>,
    image: Option<crate::checks::images::ImageSpec>,
    #[serde(default)]
    surface: Vec<SurfaceSpec>,
}

/// The `[embree]` section: the triangle-mesh oracle at the listed resolutions.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmbreeSpec {
    /// Grid resolutions n (n × n/2 quads on a sphere, n × n on a torus, n³ cells for an isosurface).
    pub resolutions: Vec<usize>,
    /// Seeded random rays per surface, aimed at its bounding sphere.
    #[serde(default = "default_embree_rays")]
    pub rays: usize,
}

fn default_embree_rays() -> usize {
    2000
}

/// One sample answer to a lecture exercise, with the verdict the checker must give.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnswerSpec {
    /// Exercise id (`surfbench exercise list`).
    pub exercise: String,
    /// The answer text (omit for 1b and 6).
    pub answer: Option<String>,
    /// `correct`, `incorrect`, `invalid` (exit 2), `holds` or `fails` (show-that exercises).
    pub expect: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SolversFile {
    #[serde(default)]
    families: Vec<String>,
    #[serde(default)]
    sweeps: Vec<String>,
    #[serde(default = "default_family_count")]
    count: usize,
}

fn default_family_count() -> usize {
    1000
}

/// The `[solvers]` section: the root-solver comparison on seeded families.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverSpec {
    pub families: Vec<String>,
    /// Polynomials per family.
    pub count: usize,
    /// Root-cluster sweeps (see [`crate::checks::clusters`]).
    pub sweeps: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RaysFile {
    #[serde(default)]
    random: usize,
    #[serde(default)]
    methods: Vec<String>,
    #[serde(default)]
    explicit: Vec<RayFile>,
    t_min: Option<f64>,
    t_max: Option<f64>,
    #[serde(default)]
    sweep: Vec<SweepSpec>,
}

/// A sweep family of rays (`[[rays.sweep]]`), relative to the surface's bounding sphere
/// (centre c, radius R) and a fixed unit direction u (with w ⟂ u).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// `distance`: origin c + R·10^k·u aimed at the centre (`target = "centre"`) or at the
    /// edge c + R(1 − 10⁻³)·w (`target = "edge"`); `grazing`: origin c − 3R·u + b·w along u,
    /// with impact parameter b = R(1 − 10^−k), plus the exactly tangent ray b = R and one
    /// just outside, b = R(1 + 10⁻¹²).
    pub kind: String,
    /// The exponents k, from the first to the second, step 1.
    pub exponents: [i32; 2],
    #[serde(default = "default_target")]
    pub target: String,
}

fn default_target() -> String {
    "centre".into()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RayFile {
    origin: [f64; 3],
    dir: [f64; 3],
    t_min: Option<f64>,
    t_max: Option<f64>,
}

/// The `[rays]` section: which rays to trace and by which methods.
#[derive(Debug, Clone)]
pub struct RaySpec {
    /// Seeded random rays aimed at each surface's bounding sphere.
    pub random: usize,
    /// Explicit rays.
    pub explicit: Vec<Ray>,
    /// Intersection methods (validated names); empty means the surface's defaults.
    pub methods: Vec<String>,
    /// t range of the random rays.
    pub t_min: f64,
    pub t_max: f64,
    /// Sweep families.
    pub sweeps: Vec<SweepSpec>,
}

fn default_samples() -> usize {
    32
}
fn default_methods() -> Vec<String> {
    vec!["analytic".into(), "autodiff".into(), "fd-h1e-4".into()]
}
fn default_bbox() -> f64 {
    2.0
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SurfaceSpec {
    name: String,
    kind: String,
    radius: Option<f64>,
    center: Option<[f64; 3]>,
    major: Option<f64>,
    minor: Option<f64>,
    axes: Option<[f64; 3]>,
    slope: Option<f64>,
    normal: Option<[f64; 3]>,
    offset: Option<f64>,
    matrix: Option<[[f64; 4]; 4]>,
    coeffs: Option<[f64; 10]>,
    c1: Option<[f64; 3]>,
    r1: Option<f64>,
    c2: Option<[f64; 3]>,
    r2: Option<f64>,
    k: Option<f64>,
    curve: Option<CurveSpec>,
    curve2: Option<CurveSpec>,
    v: Option<[f64; 3]>,
    apex: Option<[f64; 3]>,
    ctrl: Option<Vec<Vec<[f64; 3]>>>,
    deform: Option<DeformSpec>,
    points: Option<Vec<[f64; 3]>>,
    params: Option<Vec<[f64; 2]>>,
    param_sweep: Option<ParamSweep>,
    vary: Option<VarySpec>,
}

/// A surface-parameter sweep (`vary`): one surface per exponent k (see [`crate::spec::vary`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VarySpec {
    kind: String,
    exponents: [f64; 2],
    #[serde(default = "one")]
    step: f64,
}

fn one() -> f64 {
    1.0
}

/// The surfaces a `[[surface]]` stands for: itself, or one per exponent of its `vary`.
fn expand(s: &SurfaceSpec) -> Result<Vec<(SurfaceSpec, Option<crate::spec::vary::Vary>)>, String> {
    let Some(v) = &s.vary else {
        return Ok(vec![(s.clone(), None)]);
    };
    let kind = v.kind.as_str();
    if !crate::spec::vary::KINDS.contains(&kind) {
        return Err(format!(
            "field `vary.kind` = `{kind}`; accepted: {}",
            crate::spec::vary::KINDS.join(", ")
        ));
    }
    let kinds_ok: &[&str] = match kind {
        "thin" => &["torus"],
        "aspect" => &["ellipsoid"],
        _ => &["sphere", "torus", "ellipsoid"],
    };
    if !kinds_ok.contains(&s.kind.as_str()) {
        return Err(format!(
            "field `vary.kind` = `{kind}` applies to surface kinds {}; this surface is `{}`",
            kinds_ok.join(", "),
            s.kind
        ));
    }
    if s.deform.is_some() {
        return Err("field `vary`: a varied surface cannot also have `deform`".into());
    }
    let mut out = vec![];
    for k in crate::spec::vary::exponents(v.exponents[0], v.exponents[1], v.step)? {
        let l = 10f64.powf(k);
        let mut g = s.clone();
        g.vary = None;
        g.name = format!("{}@k={k}", s.name);
        match kind {
            "scale-up" | "scale-down" => {
                let f = if kind == "scale-up" { l } else { 1.0 / l };
                g.radius = g.radius.map(|x| x * f);
                g.major = g.major.map(|x| x * f);
                g.minor = g.minor.map(|x| x * f);
                g.axes = g.axes.map(|a| a.map(|x| x * f));
                g.center = g.center.map(|a| a.map(|x| x * f));
            }
            "thin" => g.minor = g.major.map(|x| x / l),
            "aspect" => g.axes = g.axes.map(|a| [a[0], a[1], a[0] / l]),
            _ => {
                let rot = |deg: f64| StepSpec {
                    scale: None,
                    rotate: Some(RotateSpec {
                        axis: [1.0, 1.0, 1.0],
                        degrees: deg,
                    }),
                    shear: None,
                    translate: None,
                };
                g.deform = Some(DeformSpec {
                    matrix: None,
                    steps: Some(vec![
                        rot(-30.0),
                        StepSpec {
                            scale: Some([1.0, 1.0 / l.sqrt(), 1.0 / l]),
                            rotate: None,
                            shear: None,
                            translate: None,
                        },
                        rot(30.0),
                    ]),
                });
            }
        }
        out.push((
            g,
            Some(crate::spec::vary::Vary {
                kind: kind.to_string(),
                k,
            }),
        ));
    }
    Ok(out)
}

/// A sweep family of surface points: `n` parameter pairs evenly spaced from `from` to `to`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamSweep {
    from: [f64; 2],
    to: [f64; 2],
    n: usize,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CurveSpec {
    kind: String,
    center: Option<[f64; 3]>,
    a: Option<[f64; 3]>,
    b: Option<[f64; 3]>,
    coeffs: Option<Vec<[f64; 3]>>,
    r: Option<f64>,
    pitch: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DeformSpec {
    matrix: Option<[[f64; 4]; 4]>,
    steps: Option<Vec<StepSpec>>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StepSpec {
    scale: Option<[f64; 3]>,
    rotate: Option<RotateSpec>,
    shear: Option<ShearSpec>,
    translate: Option<[f64; 3]>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RotateSpec {
    axis: [f64; 3],
    degrees: f64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShearSpec {
    from: String,
    to: String,
    k: f64,
}

/// A loaded, validated case.
#[derive(Debug, Clone)]
pub struct Case {
    pub file: PathBuf,
    pub name: String,
    pub description: String,
    pub samples: usize,
    pub seed: u64,
    pub methods: Vec<Method>,
    /// Formula labels to check (all applicable when empty).
    pub formulas: Vec<String>,
    /// Declared expected failures: `label` (any surface), `label@surface`, or
    /// `label@surface#method` (one method only).
    pub expect_fail: Vec<String>,
    pub sample_box: f64,
    /// Ray sampling (§3), when the case asks for intersections.
    pub rays: Option<RaySpec>,
    /// The root-solver comparison, when the case asks for it.
    pub solvers: Option<SolverSpec>,
    /// Sample answers for the exercise checker.
    pub answers: Vec<AnswerSpec>,
    /// Tolerance overrides by name (see `surfbench tolerances`); recorded in each row.
    pub tolerances: std::collections::BTreeMap<String, f64>,
    /// The Embree mesh oracle, when the case asks for it ("model only what a case requires").
    pub embree: Option<EmbreeSpec>,
    /// Error images, when the case asks for them (see [`crate::checks::images`]).
    pub image: Option<crate::checks::images::ImageSpec>,
    pub surfaces: Vec<Model>,
}

impl Case {
    /// Is (formula, surface) declared as an expected failure for every method?
    pub fn expects_failure(&self, formula: &str, surface: &str) -> bool {
        expects_failure(&self.expect_fail, formula, surface)
    }

    /// The tolerance to use: the case's override of `t`, if any, else `t` itself.
    pub fn tol(&self, t: crate::tolerance::Tolerance) -> crate::tolerance::Tolerance {
        match self.tolerances.get(t.name) {
            Some(v) => crate::tolerance::Tolerance { value: *v, ..t },
            None => t,
        }
    }

    /// Should `formula` be checked?
    pub fn wants(&self, formula: &str) -> bool {
        self.formulas.is_empty() || self.formulas.iter().any(|f| f == formula)
    }
}

/// Is (formula, surface) declared in `expect_fail` for every method (`label`, `label@surface`)?
pub fn expects_failure(expect_fail: &[String], formula: &str, surface: &str) -> bool {
    expect_fail.iter().any(|e| match e.split_once('@') {
        Some((f, s)) => f == formula && s == surface,
        None => e == formula,
    })
}

/// Is (formula, surface, method) declared for that method alone (`label@surface#method`)?
pub fn expects_method_failure(
    expect_fail: &[String],
    formula: &str,
    surface: &str,
    method: &str,
) -> bool {
    expect_fail.iter().any(|e| {
        match e
            .split_once('@')
            .and_then(|(f, rest)| rest.split_once('#').map(|(s, m)| (f, s, m)))
        {
            Some((f, s, m)) => f == formula && s == surface && m == method,
            None => false,
        }
    })
}

/// Levenshtein distance, for "did you mean" suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            cur.push(
                (prev[j] + (ca != *cb) as usize)
                    .min(prev[j + 1] + 1)
                    .min(cur[j] + 1),
            );
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Add "did you mean `x`?" to serde's "unknown field `y`, expected one of `a`, `b`" messages.
fn suggest(msg: &str) -> String {
    // Say Rust's type names in plain words.
    let msg = &msg
        .replace("expected usize", "expected a non-negative integer")
        .replace("expected u64", "expected a non-negative integer")
        .replace("expected f64", "expected a number")
        .replace("expected i32", "expected an integer");
    let Some(rest) = msg.split("unknown field `").nth(1) else {
        return msg.to_string();
    };
    let Some((field, tail)) = rest.split_once('`') else {
        return msg.to_string();
    };
    let expected: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
    match expected.iter().min_by_key(|e| edit_distance(field, e)) {
        Some(best) if edit_distance(field, best) <= 3 => format!("{msg} | did you mean `{best}`?"),
        _ => msg.to_string(),
    }
}

/// Load and validate one case file.
pub fn load(path: &Path) -> Result<Case, CaseError> {
    let file = path.display().to_string();
    let err = |msg: String| CaseError {
        file: file.clone(),
        msg,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read: {e}")))?;
    parse(&text, path)
}

/// Parse and validate case text (`path` is used in messages).
pub fn parse(text: &str, path: &Path) -> Result<Case, CaseError> {
    let file = path.display().to_string();
    let err = |msg: String| CaseError {
        file: file.clone(),
        msg,
    };
    let raw: CaseFile = toml::from_str(text)
        .map_err(|e| err(suggest(&e.to_string().trim_end().replace('\n', " | "))))?;
    if raw.samples == 0 || raw.samples > MAX_SAMPLES {
        return Err(err(format!(
            "field `samples` = {}: accepted is 1 to {MAX_SAMPLES}",
            raw.samples
        )));
    }
    if !(raw.sample_box > 0.0 && raw.sample_box.is_finite()) {
        return Err(err(format!(
            "field `sample_box` = {}: accepted is a finite number > 0",
            raw.sample_box
        )));
    }
    let mut methods = vec![];
    for m in &raw.methods {
        methods.push(Method::parse(m).ok_or_else(|| {
            err(format!("field `methods`: unknown method `{m}`; accepted: analytic, autodiff, fd-h<step> (e.g. fd-h1e-5)"))
        })?);
    }
    for f in raw.formulas.iter().map(String::as_str).chain(
        raw.expect_fail
            .iter()
            .map(|e| e.split('@').next().unwrap_or("")),
    ) {
        if !FORMULAS.contains(&f) {
            return Err(err(format!(
                "unknown formula `{f}` in `formulas`/`expect_fail`; accepted: {}",
                FORMULAS.join(", ")
            )));
        }
    }
    let rays = match &raw.rays {
        None => None,
        Some(r) => Some(rays(r).map_err(|m| err(format!("[rays]: {m}")))?),
    };
    let mut surfaces = vec![];
    for (i, spec) in raw.surface.iter().enumerate() {
        let here = |m: String| err(format!("[[surface]] `{}` (#{}): {m}", spec.name, i + 1));
        if spec.name.is_empty() || spec.name.contains(['@', '#', '/', ';']) {
            return Err(here(
                "field `name`: accepted is a non-empty name without `@`, `#`, `/` or `;` (they separate the parts of `expect_fail` entries, filters and sweep tags)".into(),
            ));
        }
        for (s, vary) in expand(spec).map_err(here)? {
            if surfaces.iter().any(|m: &Model| m.name == s.name) {
                return Err(err(format!(
                    "[[surface]] #{}: duplicate surface name `{}`",
                    i + 1,
                    s.name
                )));
            }
            let mut m = build(&s)
                .map_err(|m| err(format!("[[surface]] `{}` (#{}): {m}", s.name, i + 1)))?;
            m.vary = vary;
            surfaces.push(m);
        }
    }
    let solvers = match &raw.solvers {
        None => None,
        Some(sv) => {
            for f in &sv.families {
                if !crate::inputs::families::FAMILIES.contains(&f.as_str()) {
                    return Err(err(format!(
                        "[solvers]: unknown family `{f}`; accepted: {}",
                        crate::inputs::families::FAMILIES.join(", ")
                    )));
                }
            }
            for f in &sv.sweeps {
                if !crate::checks::clusters::SWEEPS.contains(&f.as_str()) {
                    return Err(err(format!(
                        "[solvers]: unknown sweep `{f}` in `sweeps`; accepted: {}",
                        crate::checks::clusters::SWEEPS.join(", ")
                    )));
                }
            }
            if sv.families.is_empty() && sv.sweeps.is_empty() {
                return Err(err(
                    "[solvers]: give `families` or `sweeps` (or both)".into()
                ));
            }
            if sv.count == 0 || sv.count > MAX_SAMPLES {
                return Err(err(format!(
                    "[solvers]: field `count` = {}: accepted is 1 to {MAX_SAMPLES}",
                    sv.count
                )));
            }
            Some(SolverSpec {
                families: sv.families.clone(),
                count: sv.count,
                sweeps: sv.sweeps.clone(),
            })
        }
    };
    if let Some(e) = &raw.embree {
        if e.resolutions.is_empty() || e.resolutions.iter().any(|n| *n < 4 || *n > 512) {
            return Err(err(format!("[embree]: field `resolutions` = {:?}: accepted is a non-empty list of integers from 4 to 512", e.resolutions)));
        }
        if e.rays == 0 || e.rays > MAX_SAMPLES {
            return Err(err(format!(
                "[embree]: field `rays` = {}: accepted is 1 to {MAX_SAMPLES}",
                e.rays
            )));
        }
    }
    if let Some(im) = &raw.image {
        im.validate().map_err(|m| err(format!("[image]: {m}")))?;
    }
    for (name, v) in &raw.tolerances {
        if !crate::tolerance::TABLE.iter().any(|t| t.name == name) {
            let names: Vec<&str> = crate::tolerance::TABLE.iter().map(|t| t.name).collect();
            return Err(err(format!(
                "[tolerances]: unknown tolerance `{name}`; accepted: {}",
                names.join(", ")
            )));
        }
        if !(v.is_finite() && *v >= 0.0) {
            return Err(err(format!(
                "[tolerances]: `{name}` = {v}: accepted is a finite number ≥ 0"
            )));
        }
    }
    for (i, a) in raw.answer.iter().enumerate() {
        if !crate::exercise::EXERCISES.iter().any(|e| e.0 == a.exercise) {
            let ids: Vec<&str> = crate::exercise::EXERCISES.iter().map(|e| e.0).collect();
            return Err(err(format!(
                "[[answer]] #{}: unknown exercise `{}`; accepted: {}",
                i + 1,
                a.exercise,
                ids.join(", ")
            )));
        }
        if !["correct", "incorrect", "invalid", "holds", "fails"].contains(&a.expect.as_str()) {
            return Err(err(format!("[[answer]] #{}: field `expect` = `{}`; accepted: correct, incorrect, invalid, holds, fails", i + 1, a.expect)));
        }
    }
    if surfaces.is_empty() && solvers.is_none() && raw.answer.is_empty() {
        return Err(err(
            "a case needs at least one [[surface]], a [solvers] section or an [[answer]]".into(),
        ));
    }
    // Model only what the case requires: without a formula or ray method that uses it, the
    // parametric form is not built (samples then come from Newton projection onto F = 0).
    let param_formulas = ["1.2", "2.2", "4.3", "4.4", "S4.3", "agree", "3.2"];
    let param_rays = rays.as_ref().is_some_and(|r| {
        r.methods.is_empty() || r.methods.iter().any(|m| m.starts_with("parametric"))
    });
    let needs_param = raw.formulas.is_empty()
        || raw
            .formulas
            .iter()
            .any(|f| param_formulas.contains(&f.as_str()))
        || (param_rays && raw.formulas.iter().any(|f| f == "3.2"));
    if !needs_param {
        for m in surfaces.iter_mut() {
            if m.implicit.is_some() && m.params.is_empty() {
                m.parametric = None;
                if let Some(d) = m.deformation.as_mut() {
                    d.old_parametric = None;
                }
            }
        }
    }
    Ok(Case {
        file: path.to_path_buf(),
        name: raw.name,
        description: raw.description,
        samples: raw.samples,
        seed: raw.seed,
        methods,
        formulas: raw.formulas,
        expect_fail: raw.expect_fail,
        sample_box: raw.sample_box,
        rays,
        solvers,
        answers: raw.answer,
        tolerances: raw.tolerances,
        embree: raw.embree,
        image: raw.image,
        surfaces,
    })
}

fn rays(r: &RaysFile) -> Result<RaySpec, String> {
    if r.random > MAX_RAYS {
        return Err(format!(
            "field `random` = {}: accepted is 0 to {MAX_RAYS}",
            r.random
        ));
    }
    for m in &r.methods {
        if RayMethod::parse(m).is_none() {
            return Err(format!(
                "field `methods`: unknown intersection method `{m}`; accepted: {}",
                RayMethod::accepted()
            ));
        }
    }
    let t_min = r.t_min.unwrap_or(0.0);
    let t_max = r.t_max.unwrap_or(f64::INFINITY);
    if t_min.is_nan() || t_max.is_nan() || t_min > t_max {
        return Err(format!(
            "t_min = {t_min} > t_max = {t_max}; accepted is t_min ≤ t_max"
        ));
    }
    let mut explicit = vec![];
    for (i, e) in r.explicit.iter().enumerate() {
        let ray = Ray::new(
            Vector3::from(e.origin),
            Vector3::from(e.dir),
            e.t_min.unwrap_or(0.0),
            e.t_max.unwrap_or(f64::INFINITY),
        )
        .map_err(|er| format!("explicit ray #{}: {er}", i + 1))?;
        explicit.push(ray);
    }
    for (i, sw) in r.sweep.iter().enumerate() {
        if !["distance", "grazing"].contains(&sw.kind.as_str()) {
            return Err(format!(
                "sweep #{}: field `kind` = `{}`; accepted: distance, grazing",
                i + 1,
                sw.kind
            ));
        }
        if !["centre", "edge"].contains(&sw.target.as_str()) {
            return Err(format!(
                "sweep #{}: field `target` = `{}`; accepted: centre, edge",
                i + 1,
                sw.target
            ));
        }
        let [a, b] = sw.exponents;
        if a > b || a < -300 || b > 300 {
            return Err(format!("sweep #{}: field `exponents` = [{a}, {b}]: accepted is an increasing range within [-300, 300]", i + 1));
        }
    }
    Ok(RaySpec {
        random: r.random,
        explicit,
        methods: r.methods.clone(),
        t_min,
        t_max,
        sweeps: r.sweep.clone(),
    })
}

fn need<T: Copy>(v: Option<T>, field: &str, kind: &str, what: &str) -> Result<T, String> {
    v.ok_or_else(|| format!("kind `{kind}` requires field `{field}` ({what})"))
}

fn positive(x: f64, field: &str) -> Result<f64, String> {
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(format!(
            "field `{field}` = {x}: accepted is a finite number > 0"
        ))
    }
}

fn finite<const N: usize>(v: [f64; N], field: &str) -> Result<[f64; N], String> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(format!(
            "field `{field}` has a non-finite entry: accepted are finite numbers"
        ))
    }
}

fn axis(s: &str) -> Result<usize, String> {
    match s {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        _ => Err(format!("shear axis `{s}`: accepted are x, y, z")),
    }
}

fn deformation(d: &DeformSpec) -> Result<Affine, String> {
    let bad = |e: crate::geom::affine::AffineError| format!("field `deform`: {e}");
    match (&d.matrix, &d.steps) {
        (Some(m), None) => Affine::new(Matrix4::from_fn(|i, j| m[i][j])).map_err(bad),
        (None, Some(steps)) => {
            let mut acc = Affine::identity();
            for (i, st) in steps.iter().enumerate() {
                let n = [
                    st.scale.is_some(),
                    st.rotate.is_some(),
                    st.shear.is_some(),
                    st.translate.is_some(),
                ]
                .iter()
                .filter(|x| **x)
                .count();
                if n != 1 {
                    return Err(format!(
                        "deform step #{}: give exactly one of scale, rotate, shear, translate",
                        i + 1
                    ));
                }
                let step = if let Some(s) = st.scale {
                    Affine::scale(finite(s, "deform.steps.scale")?)
                } else if let Some(r) = &st.rotate {
                    Affine::rotate(
                        finite(r.axis, "deform.steps.rotate.axis")?,
                        r.degrees.to_radians(),
                    )
                } else if let Some(sh) = &st.shear {
                    let (f, t) = (axis(&sh.from)?, axis(&sh.to)?);
                    if f == t {
                        return Err("shear `from` and `to` must differ".into());
                    }
                    Affine::shear(f, t, sh.k)
                } else {
                    Affine::translate(finite(
                        st.translate.unwrap_or_default(),
                        "deform.steps.translate",
                    )?)
                }
                .map_err(|e| format!("deform step #{}: {e}", i + 1))?;
                acc = acc.then(&step).map_err(bad)?;
            }
            Ok(acc)
        }
        _ => Err(
            "field `deform`: give exactly one of `matrix` (4x4, row-vector convention) or `steps`"
                .into(),
        ),
    }
}

fn curve(c: &CurveSpec, field: &str) -> Result<Curve, String> {
    let k = c.kind.as_str();
    let ctx = |m: String| format!("`{field}`: {m}");
    Ok(match k {
        "ellipse" | "circle" => Curve::Ellipse {
            center: finite(c.center.unwrap_or_default(), "center").map_err(ctx)?,
            a: finite(need(c.a, "a", k, "first axis vector").map_err(ctx)?, "a").map_err(ctx)?,
            b: finite(need(c.b, "b", k, "second axis vector").map_err(ctx)?, "b").map_err(ctx)?,
        },
        "poly" => {
            let coeffs = c
                .coeffs
                .clone()
                .ok_or_else(|| ctx("kind `poly` requires `coeffs`".into()))?;
            if coeffs.len() < 2 || coeffs.iter().flatten().any(|x| !x.is_finite()) {
                return Err(ctx("`coeffs` needs at least 2 finite 3-vectors".into()));
            }
            Curve::Poly { coeffs }
        }
        "helix" => Curve::Helix {
            r: positive(need(c.r, "r", k, "radius").map_err(ctx)?, "r").map_err(ctx)?,
            pitch: need(c.pitch, "pitch", k, "rise per radian").map_err(ctx)?,
        },
        _ => {
            return Err(ctx(format!(
                "unknown curve kind `{k}`; accepted: ellipse, circle, poly, helix"
            )))
        }
    })
}

fn build(s: &SurfaceSpec) -> Result<Model, String> {
    let k = s.kind.as_str();
    let mut m = Model {
        name: s.name.clone(),
        kind: k.to_string(),
        implicit: None,
        parametric: None,
        closed: None,
        closed_map: None,
        deformation: None,
        developable: false,
        scale: 1.0,
        bound: ([0.0; 3], 2.0),
        points: vec![],
        params: vec![],
        vary: None,
    };
    match k {
        "plane" => {
            let n = finite(need(s.normal, "normal", k, "normal vector")?, "normal")?;
            if n.iter().all(|x| *x == 0.0) {
                return Err("field `normal` must not be the zero vector".into());
            }
            m.implicit = Some(Implicit::Plane {
                n,
                d: s.offset.unwrap_or(0.0),
            });
            m.closed = Some(ClosedForm::Plane { n });
        }
        "sphere" => {
            let r = positive(need(s.radius, "radius", k, "radius > 0")?, "radius")?;
            let center = finite(s.center.unwrap_or_default(), "center")?;
            m.implicit = Some(Implicit::Sphere { center, r });
            let base = Parametric::RationalSphere { r };
            m.parametric = Some(if center == [0.0; 3] {
                base
            } else {
                Parametric::Deformed {
                    base: Box::new(base),
                    map: Affine::translate(center).map_err(|e| e.to_string())?,
                }
            });
            m.closed = Some(ClosedForm::Sphere { center, r });
            m.scale = r;
            m.bound = (center, r);
        }
        "cylinder" => {
            let r = positive(need(s.radius, "radius", k, "radius > 0")?, "radius")?;
            m.implicit = Some(Implicit::Cylinder { r });
            m.parametric = Some(Parametric::Cylinder {
                curve: Curve::Ellipse {
                    center: [0.0; 3],
                    a: [r, 0.0, 0.0],
                    b: [0.0, r, 0.0],
                },
                v: [0.0, 0.0, r],
            });
            m.closed = Some(ClosedForm::Cylinder { r });
            m.developable = true;
            m.scale = r;
            m.bound = ([0.0; 3], 2.0 * r);
        }
        "cone" => {
            let kk = positive(
                need(s.slope, "slope", k, "tan of the half-angle, > 0")?,
                "slope",
            )?;
            m.implicit = Some(Implicit::Cone { k: kk });
            m.parametric = Some(Parametric::Cone {
                curve: Curve::Ellipse {
                    center: [0.0, 0.0, 1.0],
                    a: [kk, 0.0, 0.0],
                    b: [0.0, kk, 0.0],
                },
                apex: [0.0; 3],
            });
            m.closed = Some(ClosedForm::Cone { k: kk });
            m.developable = true;
            m.bound = ([0.0, 0.0, 0.5], 0.5 + kk);
        }
        "torus" => {
            let major = positive(need(s.major, "major", k, "major radius R > 0")?, "major")?;
            let minor = positive(need(s.minor, "minor", k, "tube radius r > 0")?, "minor")?;
            if minor >= major {
                return Err(format!("torus needs minor < major (a ring torus); got minor = {minor}, major = {major}"));
            }
            m.implicit = Some(Implicit::Torus { major, minor });
            m.parametric = Some(Parametric::Torus { major, minor });
            m.closed = Some(ClosedForm::Torus { major, minor });
            m.scale = minor;
            m.bound = ([0.0; 3], major + minor);
        }
        "ellipsoid" => {
            let [a, b, c] = need(s.axes, "axes", k, "semi-axes [a, b, c] > 0")?;
            for (v, f) in [(a, "axes[0]"), (b, "axes[1]"), (c, "axes[2]")] {
                positive(v, f)?;
            }
            // A deformed unit sphere (§1.3): M = diag(a, b, c).
            let map = Affine::scale([a, b, c]).map_err(|e| format!("field `axes`: {e}"))?;
            m.implicit = Some(Implicit::Deformed {
                base: Box::new(Implicit::Sphere {
                    center: [0.0; 3],
                    r: 1.0,
                }),
                map: map.clone(),
            });
            m.parametric = Some(Parametric::Deformed {
                base: Box::new(Parametric::RationalSphere { r: 1.0 }),
                map: map.clone(),
            });
            m.deformation = Some(Deformation {
                map,
                old_implicit: Some(Implicit::Sphere {
                    center: [0.0; 3],
                    r: 1.0,
                }),
                old_parametric: Some(Parametric::RationalSphere { r: 1.0 }),
            });
            m.closed = Some(ClosedForm::Ellipsoid { a, b, c });
            m.scale = a.min(b).min(c);
            m.bound = ([0.0; 3], a.max(b).max(c));
        }
        "quadric" => {
            let q = match (s.matrix, s.coeffs) {
                (Some(q), None) => {
                    let q = Matrix4::from_fn(|i, j| q[i][j]);
                    if q.iter().any(|x| !x.is_finite()) || (q - q.transpose()).norm() > 0.0 {
                        return Err("field `matrix` must be a finite symmetric 4x4 matrix".into());
                    }
                    q
                }
                (None, Some(c)) => {
                    // A x² + B y² + C z² + D xy + E yz + F xz + G x + H y + I z + J
                    let c = finite(c, "coeffs")?;
                    let mut q = Matrix4::from_diagonal(&Vector4::new(c[0], c[1], c[2], c[9]));
                    let mut put = |i: usize, j: usize, v: f64| {
                        q[(i, j)] = v / 2.0;
                        q[(j, i)] = v / 2.0;
                    };
                    put(0, 1, c[3]);
                    put(1, 2, c[4]);
                    put(0, 2, c[5]);
                    put(0, 3, c[6]);
                    put(1, 3, c[7]);
                    put(2, 3, c[8]);
                    q
                }
                _ => return Err("kind `quadric` requires exactly one of `matrix` (symmetric 4x4) or `coeffs` (10 numbers)".into()),
            };
            if q.fixed_view::<3, 3>(0, 0).norm() == 0.0 {
                return Err("quadric has no quadratic part (the upper 3x3 block is zero)".into());
            }
            m.implicit = Some(Implicit::Quadric { q });
        }
        "xyz-1" => {
            m.implicit = Some(Implicit::CubicXyz);
            m.closed = Some(ClosedForm::CubicXyz);
            m.bound = ([1.0, 1.0, 1.0], 1.0);
        }
        "heart" => {
            m.implicit = Some(Implicit::Heart);
            m.bound = ([0.0; 3], 1.5);
        }
        "blend" => {
            let b = Blend::two_spheres(
                finite(need(s.c1, "c1", k, "first centre")?, "c1")?,
                positive(need(s.r1, "r1", k, "first radius")?, "r1")?,
                finite(need(s.c2, "c2", k, "second centre")?, "c2")?,
                positive(need(s.r2, "r2", k, "second radius")?, "r2")?,
                positive(need(s.k, "k", k, "blend radius")?, "k")?,
            );
            m.scale = b.r1.min(b.r2);
            let mid = [
                0.5 * (b.c1[0] + b.c2[0]),
                0.5 * (b.c1[1] + b.c2[1]),
                0.5 * (b.c1[2] + b.c2[2]),
            ];
            let half = 0.5 * (Vector3::from(b.c1) - Vector3::from(b.c2)).norm();
            m.bound = (mid, half + b.r1.max(b.r2) + b.k);
            m.implicit = Some(Implicit::Blend(b));
        }
        "generalized-cylinder" => {
            let c = curve(
                s.curve
                    .as_ref()
                    .ok_or("kind `generalized-cylinder` requires `curve`")?,
                "curve",
            )?;
            let v = finite(need(s.v, "v", k, "direction vector")?, "v")?;
            m.parametric = Some(Parametric::Cylinder { curve: c, v });
            m.developable = true;
        }
        "generalized-cone" => {
            let c = curve(
                s.curve
                    .as_ref()
                    .ok_or("kind `generalized-cone` requires `curve`")?,
                "curve",
            )?;
            let apex = finite(need(s.apex, "apex", k, "apex point")?, "apex")?;
            m.parametric = Some(Parametric::Cone { curve: c, apex });
            m.developable = true;
        }
        "ruled" => {
            let u1 = curve(
                s.curve
                    .as_ref()
                    .ok_or("kind `ruled` requires `curve` (U1) and `curve2` (U2)")?,
                "curve",
            )?;
            let u2 = curve(
                s.curve2
                    .as_ref()
                    .ok_or("kind `ruled` requires `curve2` (U2)")?,
                "curve2",
            )?;
            m.parametric = Some(Parametric::Ruled { u1, u2 });
        }
        "bezier" => {
            let c = s
                .ctrl
                .as_ref()
                .ok_or("kind `bezier` requires `ctrl` (4 rows of 4 control points)")?;
            if c.len() != 4
                || c.iter().any(|r| r.len() != 4)
                || c.iter().flatten().flatten().any(|x| !x.is_finite())
            {
                return Err(
                    "field `ctrl`: accepted is 4 rows of 4 finite control points [x, y, z]".into(),
                );
            }
            let ctrl = std::array::from_fn(|i| std::array::from_fn(|j| c[i][j]));
            m.parametric = Some(Parametric::Bezier { ctrl });
        }
        _ => {
            return Err(format!(
                "unknown surface kind `{k}`; accepted: {}",
                KINDS.join(", ")
            ))
        }
    }
    if let Some(d) = &s.deform {
        let map = deformation(d)?;
        apply_deformation(&mut m, map);
    }
    if let Some(p) = &s.points {
        for (i, q) in p.iter().enumerate() {
            finite(*q, &format!("points[{i}]"))?;
        }
        m.points = p.clone();
    }
    if let Some(sw) = &s.param_sweep {
        if m.parametric.is_none() {
            return Err(format!(
                "field `param_sweep`: kind `{k}` has no parametric form"
            ));
        }
        finite(sw.from, "param_sweep.from")?;
        finite(sw.to, "param_sweep.to")?;
        if sw.n < 2 || sw.n > MAX_SAMPLES {
            return Err(format!(
                "field `param_sweep.n` = {}: accepted is 2 to {MAX_SAMPLES}",
                sw.n
            ));
        }
        for i in 0..sw.n {
            let a = i as f64 / (sw.n - 1) as f64;
            m.params.push([
                sw.from[0] + a * (sw.to[0] - sw.from[0]),
                sw.from[1] + a * (sw.to[1] - sw.from[1]),
            ]);
        }
    }
    if let Some(p) = &s.params {
        if m.parametric.is_none() {
            return Err(format!(
                "field `params`: kind `{k}` has no parametric form; give `points` instead"
            ));
        }
        for (i, q) in p.iter().enumerate() {
            finite(*q, &format!("params[{i}]"))?;
        }
        m.params.extend(p.iter().copied());
    }
    Ok(m)
}

/// Deform a model by `map` (1.1), (1.2): F_new(P) = F_old(P·M⁻¹), S_new = S_old·M.
fn apply_deformation(m: &mut Model, map: Affine) {
    let (old_i, old_p) = (m.implicit.take(), m.parametric.take());
    m.implicit = old_i.clone().map(|b| Implicit::Deformed {
        base: Box::new(b),
        map: map.clone(),
    });
    m.parametric = old_p.clone().map(|b| Parametric::Deformed {
        base: Box::new(b),
        map: map.clone(),
    });
    // A closed form survives a conformal map (K/s², H/s); any other map drops it.
    if m.closed.is_some() && m.closed_map.is_none() && map.is_conformal(1e-12) {
        let s = map.mu().determinant().abs().cbrt();
        m.closed_map = Some((map.clone(), s));
        m.scale *= s;
    } else {
        m.closed = None;
        m.closed_map = None;
        let sv = map.mu().singular_values();
        m.scale *= sv.min();
    }
    // The bounding sphere maps to a sphere of radius R·σ_max(M_u) about the mapped centre.
    let c = map.point(&Vector3::from(m.bound.0));
    m.bound = (
        [c[0], c[1], c[2]],
        m.bound.1 * map.mu().singular_values().max(),
    );
    m.deformation = Some(Deformation {
        map,
        old_implicit: old_i,
        old_parametric: old_p,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deformed_bound_encloses_the_surface() {
        let text = "name='b'\n[[surface]]\nname='e'\nkind='ellipsoid'\naxes=[1.5, 1.0, 0.7]\ndeform = { steps = [ { shear = { from = 'x', to = 'y', k = 0.5 } }, { translate = [0.2, 0.0, -0.1] } ] }\n";
        let c = parse(text, Path::new("b.toml")).unwrap();
        let m = &c.surfaces[0];
        let (center, r) = (Vector3::from(m.bound.0), m.bound.1);
        assert!((center - Vector3::new(0.2, 0.0, -0.1)).norm() < 1e-15);
        let p = m.parametric.as_ref().unwrap();
        for i in 0..40 {
            for j in 0..40 {
                let q = p.point(-2.0 + 4.0 * i as f64 / 39.0, -2.0 + 4.0 * j as f64 / 39.0);
                assert!(
                    (q - center).norm() <= r * (1.0 + 1e-12),
                    "{q:?} outside the bound {r}"
                );
            }
        }
    }
}
