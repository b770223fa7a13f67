//! The case file as written: serde structs of its sections (every key is documented in
//! `cases/README.md`). `[[surface]]` tables are read in two parts, the keys every surface
//! has ([`SurfaceCommon`]) and the keys of its kind (`crate::geom::shape`).

use crate::geom::shape::DeformSpec;
use crate::numeric::hexfloat::Num;
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CaseFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default = "default_samples")]
    pub samples: usize,
    #[serde(default)]
    pub seed: u64,
    #[serde(default = "default_methods")]
    pub methods: Vec<String>,
    #[serde(default)]
    pub formulas: Vec<String>,
    #[serde(default)]
    pub expect_fail: Vec<String>,
    pub sample_box: Option<Num>,
    pub rays: Option<RaysFile>,
    pub solvers: Option<SolversFile>,
    #[serde(default)]
    pub answer: Vec<AnswerFile>,
    #[serde(default)]
    pub tolerances: BTreeMap<String, Num>,
    pub embree: Option<EmbreeFile>,
    pub image: Option<ImageFile>,
    pub hunt: Option<HuntFile>,
    #[serde(default)]
    pub surface: Vec<toml::Table>,
    #[serde(default)]
    pub plugin: Vec<PluginFile>,
}

/// `[[plugin]]`: user code, a shared library (the C ABI) or a batch command.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PluginFile {
    /// `name`.
    pub name: String,
    /// `library`: a shared library's path.
    pub library: Option<String>,
    /// `command`: a batch peer's argv.
    pub command: Option<Vec<String>>,
}

fn default_samples() -> usize {
    32
}
fn default_methods() -> Vec<String> {
    vec!["analytic".into(), "autodiff".into(), "fd-h1e-4".into()]
}

/// `[rays]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RaysFile {
    #[serde(default)]
    /// `random`: how many random rays.
    pub random: usize,
    /// The classes the random rays are drawn from (default: all).
    pub classes: Option<Vec<String>>,
    #[serde(default)]
    /// `methods`.
    pub methods: Vec<String>,
    #[serde(default)]
    /// `explicit`.
    pub explicit: Vec<RayFile>,
    /// `t_min`.
    pub t_min: Option<Num>,
    /// `t_max`.
    pub t_max: Option<Num>,
    #[serde(default)]
    /// `sweep`.
    pub sweep: Vec<SweepFile>,
}

/// `[[rays.sweep]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// `kind`.
    pub kind: String,
    /// `exponents`.
    pub exponents: [i32; 2],
    #[serde(default = "default_target")]
    /// `target`.
    pub target: String,
}

fn default_target() -> String {
    "centre".into()
}

/// An explicit ray.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RayFile {
    /// `origin`.
    pub origin: [Num; 3],
    /// `dir`.
    pub dir: [Num; 3],
    /// `t_min`.
    pub t_min: Option<Num>,
    /// `t_max`.
    pub t_max: Option<Num>,
}

/// `[hunt]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HuntFile {
    /// `budget`: evaluations per work item of a hunt inside `surfbench run`.
    pub budget: Option<usize>,
    /// `distance`: how far origins may be, in length scales L.
    pub distance: Option<Num>,
    /// `dir_exponents`: |d| from 2^lo to 2^hi.
    pub dir_exponents: Option<[i32; 2]>,
    /// `root_decades`: polynomial roots within ±10^±this.
    pub root_decades: Option<i32>,
}

/// The keys of `[hunt]` (each documented in `cases/README.md`, a test checks).
pub const HUNT_KEYS: [&str; 4] = ["budget", "distance", "dir_exponents", "root_decades"];

/// `[solvers]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolversFile {
    #[serde(default)]
    /// `families`.
    pub families: Vec<String>,
    #[serde(default)]
    /// `sweeps`.
    pub sweeps: Vec<String>,
    #[serde(default = "default_family_count")]
    /// `count`: polynomials per family.
    pub count: usize,
}

fn default_family_count() -> usize {
    1000
}

/// `[embree]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmbreeFile {
    /// `resolutions`.
    pub resolutions: Vec<usize>,
    #[serde(default = "default_embree_rays")]
    /// `rays`.
    pub rays: usize,
}

fn default_embree_rays() -> usize {
    2000
}

/// `[image]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageFile {
    #[serde(default = "default_size")]
    /// `size`: pixels per side.
    pub size: usize,
    /// `cameras`.
    pub cameras: Vec<CameraFile>,
}

fn default_size() -> usize {
    256
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
/// `[[image.cameras]]`.
pub struct CameraFile {
    /// `name`.
    pub name: String,
    /// `eye`.
    pub eye: [Num; 3],
    /// `look_at`.
    pub look_at: [Num; 3],
    #[serde(default = "up")]
    /// `up`.
    pub up: [Num; 3],
    /// `fov`: vertical field of view, degrees.
    pub fov: Num,
}

fn up() -> [Num; 3] {
    [Num(0.0), Num(0.0), Num(1.0)]
}

/// `[[answer]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnswerFile {
    /// `exercise`.
    pub exercise: String,
    /// `answer`.
    pub answer: Option<String>,
    /// `expect`.
    pub expect: String,
}

/// The keys every `[[surface]]` has, besides `kind` and the keys of its kind.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceCommon {
    /// `name`.
    pub name: String,
    /// `deform`.
    pub deform: Option<DeformSpec>,
    /// `points`.
    pub points: Option<Vec<[Num; 3]>>,
    /// `params`.
    pub params: Option<Vec<[Num; 2]>>,
    /// `param_sweep`.
    pub param_sweep: Option<ParamSweepFile>,
    /// `vary`.
    pub vary: Option<VaryFile>,
}

/// The keys of [`SurfaceCommon`], and `kind`.
pub const COMMON_KEYS: [&str; 7] = ["name", "kind", "deform", "points", "params", "param_sweep", "vary"];

/// `param_sweep = { from, to, n }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamSweepFile {
    /// `from`.
    pub from: [Num; 2],
    /// `to`.
    pub to: [Num; 2],
    /// `n`.
    pub n: usize,
}

/// `vary = { kind, exponents, step }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VaryFile {
    /// `kind`.
    pub kind: String,
    /// `exponents`.
    pub exponents: [Num; 2],
    #[serde(default = "one")]
    /// `step`.
    pub step: Num,
}

fn one() -> Num {
    Num(1.0)
}
