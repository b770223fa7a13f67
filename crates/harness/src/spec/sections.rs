//! The optional sections of a case: `[solvers]`, `[embree]`, `[image]`, `[[answer]]` and
//! `[tolerances]`, validated. Errors carry the path of the refused value.

use crate::exercise::{Id, VerdictWord};
use crate::numeric::hexfloat::Num;
use crate::spec::names::{ClusterSweep, SolverFamily};
use crate::spec::schema::{AnswerFile, EmbreeFile, HuntFile, ImageFile, SolversFile};
use crate::spec::surfaces::{Located, MAX_SAMPLES};
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// The `[solvers]` section: the root-solver comparison on seeded families.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverSpec {
    /// The polynomial families.
    pub families: Vec<SolverFamily>,
    /// Polynomials per family.
    pub count: usize,
    /// Root-cluster sweeps.
    pub sweeps: Vec<ClusterSweep>,
}

/// The `[embree]` section: the triangle-mesh oracle at the listed resolutions.
#[derive(Debug, Clone, PartialEq)]
pub struct EmbreeSpec {
    /// Grid resolutions n (n × n/2 quads on a sphere, n × n on a torus, n³ cells for an isosurface).
    pub resolutions: Vec<usize>,
    /// Seeded random rays per surface, aimed at its bounding sphere.
    pub rays: usize,
}

/// A pinhole camera: eye, the point it looks at, the up direction, full field of view (°).
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// The camera's name.
    pub name: String,
    /// The eye.
    pub eye: [f64; 3],
    /// The point looked at.
    pub look_at: [f64; 3],
    /// The up vector.
    pub up: [f64; 3],
    /// The vertical field of view, degrees.
    pub fov: f64,
}

/// The `[image]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageSpec {
    /// Pixels per side.
    pub size: usize,
    /// The cameras.
    pub cameras: Vec<Camera>,
}

/// Largest image side a case may ask for.
pub const MAX_IMAGE: usize = 1024;

/// One sample answer to a lecture exercise, with the verdict the checker must give.
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerSpec {
    /// The exercise.
    pub exercise: Id,
    /// The answer text (none for the show-that exercises 1b and 6).
    pub answer: Option<String>,
    /// The verdict expected.
    pub expect: VerdictWord,
}

fn at(path: impl Into<String>, msg: String) -> Located {
    Located { path: path.into(), msg }
}

/// The `[solvers]` section, checked.
pub fn solvers(sv: &SolversFile) -> Result<SolverSpec, Located> {
    let mut families = vec![];
    for (i, f) in sv.families.iter().enumerate() {
        families.push(SolverFamily::parse(f).ok_or_else(|| {
            at(format!("solvers.families[{i}]"), format!("[solvers]: unknown family `{f}`; accepted: {}", SolverFamily::accepted()))
        })?);
    }
    let mut sweeps = vec![];
    for (i, f) in sv.sweeps.iter().enumerate() {
        sweeps.push(ClusterSweep::parse(f).ok_or_else(|| {
            at(
                format!("solvers.sweeps[{i}]"),
                format!("[solvers]: unknown sweep `{f}` in `sweeps`; accepted: {}", ClusterSweep::accepted()),
            )
        })?);
    }
    if families.is_empty() && sweeps.is_empty() {
        return Err(at("solvers", "[solvers]: give `families` or `sweeps` (or both)".into()));
    }
    if sv.count == 0 || sv.count > MAX_SAMPLES {
        return Err(at("solvers.count", format!("[solvers]: field `count` = {}: accepted is 1 to {MAX_SAMPLES}", sv.count)));
    }
    Ok(SolverSpec { families, count: sv.count, sweeps })
}

/// The `[hunt]` section: the domain of the hunt's search, and a budget that runs it inside
/// `surfbench run` (its worst inputs become check rows tagged `hunt`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HuntSpec {
    /// `budget`: evaluations per work item of the in-run hunt (None: `run` does not hunt).
    pub budget: Option<usize>,
    /// `distance`: origins within this many length scales L of the bounding centre.
    pub distance: f64,
    /// `dir_exponents`: direction lengths |d| from 2^lo to 2^hi.
    pub dir_exponents: [i32; 2],
    /// `root_decades`: a polynomial's roots kept within ±10^±this (and 0).
    pub root_decades: i32,
}

impl Default for HuntSpec {
    fn default() -> HuntSpec {
        HuntSpec { budget: None, distance: 1e15, dir_exponents: [-30, 30], root_decades: 100 }
    }
}

/// Most evaluations per work item of an in-run hunt.
pub const MAX_HUNT_BUDGET: usize = 1_000_000;

/// The `[hunt]` section, checked: every value within the range careful f64 code handles
/// (an origin within 10^100·L, |d| within 2^±100, roots within 10^±100).
pub fn hunt(h: &HuntFile) -> Result<HuntSpec, Located> {
    let d = HuntSpec::default();
    if let Some(b) = h.budget.filter(|b| *b == 0 || *b > MAX_HUNT_BUDGET) {
        return Err(at(
            "hunt.budget",
            format!("[hunt]: field `budget` = {b}: accepted is 1 to {MAX_HUNT_BUDGET} evaluations per work item"),
        ));
    }
    let distance = match h.distance {
        None => d.distance,
        Some(x) if x.get().is_finite() && x.get() >= 1.0 && x.get() <= 1e100 => x.get(),
        Some(x) => {
            return Err(at(
                "hunt.distance",
                format!("[hunt]: field `distance` = {}: accepted is a number from 1 to 1e100 (length scales L)", x.get()),
            ))
        }
    };
    let dir_exponents = match h.dir_exponents {
        None => d.dir_exponents,
        Some([lo, hi]) if -100 <= lo && lo <= hi && hi <= 100 => [lo, hi],
        Some(e) => {
            return Err(at(
                "hunt.dir_exponents",
                format!("[hunt]: field `dir_exponents` = {e:?}: accepted is [lo, hi], integers with -100 ≤ lo ≤ hi ≤ 100"),
            ))
        }
    };
    let root_decades = match h.root_decades {
        None => d.root_decades,
        Some(k) if (1..=100).contains(&k) => k,
        Some(k) => {
            return Err(at("hunt.root_decades", format!("[hunt]: field `root_decades` = {k}: accepted is an integer from 1 to 100")))
        }
    };
    Ok(HuntSpec { budget: h.budget, distance, dir_exponents, root_decades })
}

/// The `[embree]` section, checked.
pub fn embree(e: &EmbreeFile) -> Result<EmbreeSpec, Located> {
    if e.resolutions.is_empty()
        || e.resolutions.len() > crate::spec::budget::MAX_RESOLUTIONS
        || e.resolutions.iter().any(|n| *n < 4 || *n > 512)
    {
        return Err(at(
            "embree.resolutions",
            format!(
                "[embree]: field `resolutions` = {:?}: accepted is a list of 1 to {} integers from 4 to 512",
                e.resolutions,
                crate::spec::budget::MAX_RESOLUTIONS
            ),
        ));
    }
    if e.rays == 0 || e.rays > MAX_SAMPLES {
        return Err(at("embree.rays", format!("[embree]: field `rays` = {}: accepted is 1 to {MAX_SAMPLES}", e.rays)));
    }
    Ok(EmbreeSpec { resolutions: e.resolutions.clone(), rays: e.rays })
}

/// The `[image]` section, checked.
pub fn image(im: &ImageFile) -> Result<ImageSpec, Located> {
    let err = |p: String, m: String| at(p, format!("[image]: {m}"));
    if im.size < 8 || im.size > MAX_IMAGE {
        return Err(err("image.size".into(), format!("field `size` = {}: accepted is 8 to {MAX_IMAGE}", im.size)));
    }
    if im.cameras.is_empty() {
        return Err(err("image.cameras".into(), "field `cameras`: give at least one camera".into()));
    }
    let mut cameras = vec![];
    for (i, c) in im.cameras.iter().enumerate() {
        let p = |f: &str| format!("image.cameras[{i}].{f}");
        let (eye, look_at, up) = (c.eye.map(Num::get), c.look_at.map(Num::get), c.up.map(Num::get));
        if !eye.iter().chain(&look_at).chain(&up).all(|x| x.is_finite()) {
            return Err(err(p("eye"), format!("camera #{}: non-finite `eye`, `look_at` or `up`", i + 1)));
        }
        let fov = c.fov.0;
        if !(fov > 0.0 && fov < 180.0) {
            return Err(err(
                p("fov"),
                format!("camera #{}: field `fov` = {}: accepted is 0 < fov < 180 (degrees)", i + 1, crate::numeric::shown(fov)),
            ));
        }
        let f = Vector3::from(look_at) - Vector3::from(eye);
        if f.norm() == 0.0 || f.cross(&Vector3::from(up)).norm() == 0.0 {
            return Err(err(
                p("look_at"),
                format!("camera #{}: `look_at` must differ from `eye` and `up` must not be parallel to the view direction", i + 1),
            ));
        }
        if c.name.is_empty() || !c.name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '-') {
            return Err(err(p("name"), format!("camera #{}: field `name` = `{}`: accepted are letters, digits and `-`", i + 1, c.name)));
        }
        cameras.push(Camera { name: c.name.clone(), eye, look_at, up, fov });
    }
    Ok(ImageSpec { size: im.size, cameras })
}

/// The `[[answer]]` entries, checked.
pub fn answers(list: &[AnswerFile]) -> Result<Vec<AnswerSpec>, Located> {
    let mut out = vec![];
    for (i, a) in list.iter().enumerate() {
        let exercise = Id::parse(&a.exercise).ok_or_else(|| {
            let ids: Vec<&str> = Id::ALL.iter().map(|e| e.name()).collect();
            at(
                format!("answer[{i}].exercise"),
                format!("[[answer]] #{}: unknown exercise `{}`; accepted: {}", i + 1, a.exercise, ids.join(", ")),
            )
        })?;
        let expect = VerdictWord::parse(&a.expect).ok_or_else(|| {
            at(
                format!("answer[{i}].expect"),
                format!("[[answer]] #{}: field `expect` = `{}`; accepted: correct, incorrect, invalid, holds, fails", i + 1, a.expect),
            )
        })?;
        out.push(AnswerSpec { exercise, answer: a.answer.clone(), expect });
    }
    Ok(out)
}

/// The `[tolerances]` overrides, checked against the tolerance table.
pub fn tolerances(t: &BTreeMap<String, Num>) -> Result<BTreeMap<String, f64>, Located> {
    let mut out = BTreeMap::new();
    for (name, v) in t {
        if !crate::tolerance::TABLE.iter().any(|t| t.name == name) {
            let names: Vec<&str> = crate::tolerance::TABLE.iter().map(|t| t.name).collect();
            return Err(at(
                format!("tolerances.{name}"),
                format!("[tolerances]: unknown tolerance `{name}`; accepted: {}", names.join(", ")),
            ));
        }
        let v = v.0;
        if !(v.is_finite() && v >= 0.0) {
            return Err(at(
                format!("tolerances.{name}"),
                format!("[tolerances]: `{name}` = {}: accepted is a finite number ≥ 0", crate::numeric::shown(v)),
            ));
        }
        out.insert(name.clone(), v);
    }
    Ok(out)
}
