//! `surfbench hunt` (issue #31): for every surface × ray method of the cases, search for the
//! ray where the method is worst, measured as it is in `run`: ratio = error / tolerance over
//! the ray's own check rows against the certified reference, with the conditioning-aware
//! tolerance (∞ for a misclassified hit count or a broken plugin contract). A failure
//! (ratio > 1) is shrunk to the simplest ray that still fails.
//!
//! The search ([`search`]) starts from the case's explicit rays and rays of every class,
//! keeps a population, mutates it ([`moves`]: ulp steps, exponent moves, significand bit
//! flips, special values, moves toward tangency, toward the surface, farther away, along an
//! axis, t windows at a hit), and restarts from the best when it stalls. Each work item has
//! its own random stream (from the seed and the item's name), so the result does not depend
//! on `--threads`. Plugin methods are hunted in a child process (`__hunt`), so a crash costs
//! only that item.

pub mod in_run;
pub mod moves;
pub mod poly;
pub mod search;
pub mod shrink;

use crate::checks::rays::{judge_ray, RayJudge};
use crate::intersect::{Method, Ray, Target};
use crate::rows::Metric;
use crate::spec::Case;
use serde::{Deserialize, Serialize};

/// The options of a hunt.
#[derive(Debug, Clone)]
pub struct HuntOptions {
    /// The seed of the searches (each item's from it).
    pub seed: u64,
    /// Evaluations per work item (the seeds included; the shrinking's are extra).
    pub budget: usize,
    /// Glob on `case/surface` (as `run --filter`).
    pub filter: Option<glob::Pattern>,
    /// Seconds a plugin item's hunt may take in its child process.
    pub plugin_timeout: f64,
}

/// What an evaluation of a polynomial above degree 4 costs against the budget, in
/// evaluations: the filtered certified reference decides degree ≤ 4, and above it every
/// evaluation takes the exact path (milliseconds, not microseconds). The default budget of
/// 20 000 then allows 400 of them. Decided by the degree, not by which path ran, so
/// `--reference exact` searches the same inputs (its rows stay byte-identical).
pub const EXACT_COST: usize = 50;

/// The budget one evaluation of a polynomial of this degree costs (None: not a polynomial).
pub fn evaluation_cost(degree: Option<usize>) -> usize {
    if degree.is_some_and(|d| d > 4) {
        EXACT_COST
    } else {
        1
    }
}

/// The default budget per work item.
pub const DEFAULT_BUDGET: usize = 20_000;

/// How one evaluation scored: the worst row of the ray for the method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Score {
    /// error / tolerance of the worst row (> 1: it fails; ∞: a wrong count or contract).
    #[serde(with = "hexf")]
    pub ratio: f64,
    #[serde(with = "hexf")]
    /// The error of the worst row.
    pub error: f64,
    #[serde(with = "hexf")]
    /// Its tolerance.
    pub tolerance: f64,
    #[serde(with = "crate::rows::text::by_name")]
    /// Its metric.
    pub metric: Metric,
}

/// A ray as numbers (origin, direction, t range), the unit the moves and the shrinking act on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RayInput {
    #[serde(with = "hex3")]
    /// The origin O.
    pub origin: [f64; 3],
    #[serde(with = "hex3")]
    /// The direction d.
    pub dir: [f64; 3],
    #[serde(with = "hexf")]
    /// The smallest t accepted.
    pub t_min: f64,
    #[serde(with = "hexf")]
    /// The largest t accepted.
    pub t_max: f64,
}

/// An f64 as its exact hex float in the child's JSON (JSON has no ∞, and decimal may round).
mod hexf {
    pub fn serialize<S: serde::Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&crate::numeric::hexfloat::hex(*x))
    }
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        let t: String = serde::Deserialize::deserialize(d)?;
        crate::numeric::hexfloat::parse_hex(&t).ok_or_else(|| serde::de::Error::custom(format!("not a hex float: `{t}`")))
    }
}

/// Three f64 the same way.
mod hex3 {
    pub fn serialize<S: serde::Serializer>(x: &[f64; 3], s: S) -> Result<S::Ok, S::Error> {
        use serde::Serialize;
        x.map(crate::numeric::hexfloat::hex).serialize(s)
    }
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
        let t: [String; 3] = serde::Deserialize::deserialize(d)?;
        let mut out = [0.0; 3];
        for (o, x) in out.iter_mut().zip(&t) {
            *o = crate::numeric::hexfloat::parse_hex(x).ok_or_else(|| serde::de::Error::custom(format!("not a hex float: `{x}`")))?;
        }
        Ok(out)
    }
}

/// The trace's (evaluations, ratio) pairs the same way.
mod hex_trace {
    pub fn serialize<S: serde::Serializer>(x: &[(usize, f64)], s: S) -> Result<S::Ok, S::Error> {
        use serde::Serialize;
        x.iter().map(|(n, r)| (*n, crate::numeric::hexfloat::hex(*r))).collect::<Vec<_>>().serialize(s)
    }
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<(usize, f64)>, D::Error> {
        let t: Vec<(usize, String)> = serde::Deserialize::deserialize(d)?;
        t.into_iter()
            .map(|(n, x)| {
                crate::numeric::hexfloat::parse_hex(&x)
                    .map(|r| (n, r))
                    .ok_or_else(|| serde::de::Error::custom(format!("not a hex float: `{x}`")))
            })
            .collect()
    }
}

impl RayInput {
    /// The numbers of a ray.
    pub fn of(r: &Ray) -> RayInput {
        RayInput { origin: r.origin.into(), dir: r.dir.into(), t_min: r.t_min, t_max: r.t_max }
    }

    /// The ray of these numbers.
    pub fn ray(&self) -> Ray {
        Ray { origin: self.origin.into(), dir: self.dir.into(), t_min: self.t_min, t_max: self.t_max }
    }

    /// The eight numbers, in a fixed order (origin, direction, t_min, t_max).
    pub fn numbers(&self) -> [f64; 8] {
        let (o, d) = (self.origin, self.dir);
        [o[0], o[1], o[2], d[0], d[1], d[2], self.t_min, self.t_max]
    }

    /// The same with number i (in [`RayInput::numbers`] order) set to x.
    pub fn with(&self, i: usize, x: f64) -> RayInput {
        let mut r = *self;
        match i {
            0..=2 => r.origin[i] = x,
            3..=5 => r.dir[i - 3] = x,
            6 => r.t_min = x,
            _ => r.t_max = x,
        }
        r
    }

    /// The ray as `run` prints an input (hex floats): `o=…;d=…;t=t_min,t_max`.
    pub fn hex(&self) -> String {
        let r = self.ray();
        crate::rows::Input::Ray { origin: r.origin, dir: r.dir, range: Some((r.t_min, r.t_max)) }.to_string()
    }
}

/// The domain of a surface's hunt, relative to its length scale L and bounding centre c.
#[derive(Debug, Clone, Copy)]
pub struct Domain {
    /// The bounding centre c.
    pub center: [f64; 3],
    /// The length scale L.
    pub scale: f64,
    /// Origins within this distance of c (`[hunt] distance`·L, default 10¹⁵·L).
    pub max_distance: f64,
    /// The smallest |d| (`[hunt] dir_exponents`, default 2^−30).
    pub dir_min: f64,
    /// The largest |d|.
    pub dir_max: f64,
}

impl Domain {
    /// The domain of a surface's model, as the case's `[hunt]` bounds it.
    pub fn of(m: &crate::geom::surface::Model, h: &crate::spec::HuntSpec) -> Domain {
        Domain {
            center: m.bound.0,
            scale: m.scale,
            max_distance: h.distance * m.scale.max(m.bound.1),
            dir_min: 2f64.powi(h.dir_exponents[0]),
            dir_max: 2f64.powi(h.dir_exponents[1]),
        }
    }

    /// Whether a ray is inside the domain: finite, a direction of length in range, origin
    /// within reach, 0 ≤ t_min ≤ t_max.
    pub fn contains(&self, r: &RayInput) -> bool {
        let n = r.numbers();
        if n[..7].iter().any(|x| !x.is_finite()) || r.t_max.is_nan() {
            return false;
        }
        let dl = (r.dir[0] * r.dir[0] + r.dir[1] * r.dir[1] + r.dir[2] * r.dir[2]).sqrt();
        let off = (0..3).map(|i| (r.origin[i] - self.center[i]).powi(2)).sum::<f64>().sqrt();
        dl >= self.dir_min && dl <= self.dir_max && off <= self.max_distance && r.t_min >= 0.0 && r.t_min <= r.t_max
    }
}

/// What a work item's evaluation needs: the surface's judge for one method.
pub struct Evaluator<'a> {
    /// The surface, method and tolerances a ray is judged with.
    pub judge: RayJudge<'a>,
    /// Where rays may be drawn.
    pub domain: Domain,
}

impl Evaluator<'_> {
    /// The score of a ray: None outside the domain or where the reference itself fails.
    pub fn score(&self, r: &RayInput) -> Option<Score> {
        if !self.domain.contains(r) {
            return None;
        }
        let j = judge_ray(&self.judge, 0, &r.ray(), &None);
        worst(&j.rows.iter().map(|x| (x.metric, x.error, x.tolerance)).collect::<Vec<_>>())
    }
}

/// The worst of a ray's rows as a score; None when the reference failed (a `reference`
/// row) or there is no row. The ratio is > 1 exactly when the row fails.
pub fn worst(rows: &[(Metric, f64, f64)]) -> Option<Score> {
    if rows.is_empty() || rows.iter().any(|(m, _, _)| *m == Metric::Reference) {
        return None;
    }
    rows.iter()
        .map(|&(metric, error, tolerance)| Score { ratio: ratio(metric, error, tolerance), error, tolerance, metric })
        .max_by(|a, b| a.ratio.total_cmp(&b.ratio))
}

/// error / tolerance, made consistent with the row's verdict: ≤ 1 when it passes, > 1 when
/// it fails (∞ when it fails without a finite ratio: a count, a contract, a NaN).
pub fn ratio(metric: Metric, error: f64, tolerance: f64) -> f64 {
    let pass = !metric.judge(error, tolerance).failed();
    let finite = tolerance > 0.0 && tolerance.is_finite() && error.is_finite();
    match (pass, finite) {
        (true, true) => (error / tolerance).min(1.0),
        (true, false) => 0.0,
        (false, true) => (error / tolerance).max(crate::numeric::certified::next_up(1.0)),
        (false, false) => f64::INFINITY,
    }
}

/// One work item of a hunt: a case's surface and one of its ray methods.
#[derive(Debug, Clone)]
pub struct HuntItem<'a> {
    /// The case.
    pub case: &'a Case,
    /// The surface's position in the case.
    pub surface: usize,
    /// The ray method hunted.
    pub method: Method,
}

impl HuntItem<'_> {
    /// `case/surface/method`, as `--filter` matches it.
    pub fn label(&self) -> String {
        format!("{}/{}/{}", self.case.name, self.case.surfaces[self.surface].name, self.method.name())
    }
}

/// The result of one work item's hunt (a row of `hunt.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HuntRow {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The ray method.
    pub method: String,
    /// Evaluations made.
    pub evals: usize,
    /// The worst score found (None: no ray of the domain could be judged).
    pub score: Option<Score>,
    /// The worst ray found, shrunk when it fails.
    pub input: Option<RayInput>,
    /// A `[solvers]` item's worst polynomial (f64 coefficients, lowest power first), shrunk
    /// when it fails.
    #[serde(default)]
    pub coeffs: Option<Vec<f64>>,
    /// Evaluations the shrinking took.
    pub shrink_evals: usize,
    /// (evaluations so far, best ratio) each time the best improved, and at the end.
    #[serde(with = "hex_trace")]
    pub trace: Vec<(usize, f64)>,
    /// Evaluations per second of the search.
    #[serde(with = "hexf")]
    pub evals_per_s: f64,
    /// Why the item could not be hunted as asked (a crashed plugin child, ...), empty if none.
    pub note: String,
    /// The case declares this surface and method failing (`expect_fail`).
    pub expected: bool,
}

impl HuntRow {
    /// Did the worst input found fail (ratio > 1)?
    pub fn fails(&self) -> bool {
        self.score.is_some_and(|s| s.ratio > 1.0) || !self.note.is_empty()
    }
}

/// Every hunt work item of the cases (surfaces × the ray methods of their `[rays]`), in the
/// cases' order, filtered by `filter` on `case/surface`.
pub fn items<'a>(cases: &'a [Case], filter: Option<&glob::Pattern>) -> Vec<HuntItem<'a>> {
    let mut out = vec![];
    for c in cases {
        for (k, s) in c.surfaces.iter().enumerate() {
            if filter.is_none_or(|f| f.matches(&format!("{}/{}", c.name, s.name))) {
                out.extend(surface_items(c, k));
            }
        }
    }
    out
}

/// The hunt work items of surface `k` of a case: the ray methods of its `[rays]` that act
/// on it (none without `[rays]` or without an implicit form, the certified reference's).
pub fn surface_items(c: &Case, k: usize) -> Vec<HuntItem<'_>> {
    let (Some(spec), s) = (&c.rays, &c.surfaces[k]) else { return vec![] };
    if s.model.implicit.is_none() {
        return vec![];
    }
    let mut out = vec![];
    for m in crate::checks::rays::methods_for(&s.model, &spec.methods, &c.plugin_names) {
        // Only methods that act on this surface (asked on a trivial ray; a plugin's
        // applicability is its child's to find: it is kept).
        let probe = Ray { origin: nalgebra::Vector3::new(0.0, 0.0, 1e3), dir: -nalgebra::Vector3::z(), t_min: 0.0, t_max: f64::INFINITY };
        let na = m.plugin().is_none()
            && matches!(
                crate::intersect::intersect(Target::of(&s.model), &probe, &m),
                Err(crate::intersect::IntersectError::NotApplicable { .. })
            );
        if !na {
            out.push(HuntItem { case: c, surface: k, method: m });
        }
    }
    out
}

/// `f` with the evaluator of an item: its surface judged for its one method, with the
/// case's tolerances, over the case's `[hunt]` domain.
pub fn with_evaluator<R>(it: &HuntItem, f: impl FnOnce(&Evaluator) -> R) -> R {
    let case = it.case;
    let m = &case.surfaces[it.surface].model;
    let poly = m.implicit.as_ref().and_then(|i| i.poly());
    let methods = [it.method.clone()];
    let t = |x| crate::spec::tol(&case.tolerances, x).value;
    let judge = RayJudge {
        m,
        target: Target::of(m).with_poly(poly.as_ref()),
        methods: &methods,
        t_int: t(crate::tolerance::INTERSECT_T),
        t_ref: t(crate::tolerance::DENSE_SCAN_T),
    };
    f(&Evaluator { judge, domain: Domain::of(m, &case.hunt) })
}

/// Hunt one item in this process (built-in methods, or a plugin's inside its child).
pub fn hunt_item(it: &HuntItem, opt: &HuntOptions) -> HuntRow {
    with_evaluator(it, |ev| hunt_with(it, ev, opt))
}

pub(crate) fn hunt_with(it: &HuntItem, ev: &Evaluator, opt: &HuntOptions) -> HuntRow {
    let case = it.case;
    let s = &case.surfaces[it.surface];
    let m = &s.model;
    let range = case.rays.as_ref().map_or((0.0, f64::INFINITY), |r| (r.t_min, r.t_max));
    let explicit: Vec<RayInput> = case.rays.as_ref().map(|r| r.explicit.iter().map(RayInput::of).collect()).unwrap_or_default();
    let mut rng = crate::inputs::seed::rng_for(opt.seed, &case.name, &format!("hunt/{}/{}", s.name, it.method.name()));
    let t0 = std::time::Instant::now();
    let degree = m.implicit.as_ref().and_then(|i| i.poly()).map(|p| p.degree() as usize);
    let found = search::search(ev, m, &explicit, range, opt.budget, evaluation_cost(degree), &mut rng);
    let secs = t0.elapsed().as_secs_f64();
    let (input, shrink_evals) = match (&found.best, found.score) {
        (Some(r), Some(sc)) if sc.ratio > 1.0 => {
            let (x, n) = shrink::shrink(ev, r);
            (Some(x), n)
        }
        (r, _) => (*r, 0),
    };
    // The row's score is the shrunk ray's (what the repro shows).
    let score = input.as_ref().and_then(|r| ev.score(r)).or(found.score);
    HuntRow {
        case: case.name.clone(),
        surface: s.name.to_string(),
        method: it.method.name(),
        evals: found.evals,
        score,
        input,
        coeffs: None,
        shrink_evals,
        trace: found.trace,
        evals_per_s: if secs > 0.0 { found.evals as f64 / secs } else { 0.0 },
        note: String::new(),
        expected: declared(it),
    }
}

/// Whether the item's case declares its surface and method failing.
pub fn declared(it: &HuntItem) -> bool {
    let (f, base, m) = (it.method.formula(), &it.case.surfaces[it.surface].name.base, it.method.name());
    it.case.expect_fail.iter().any(|e| e.declares(f, base, &m))
}

/// Hunt every item: built-in methods in this process, in parallel (each item's search is
/// sequential, on its own random stream: the result does not depend on the thread count);
/// plugin methods each in a child process (`__hunt`), so a crash or a hang costs only
/// that item (its row says what happened, and fails). `progress` gets (done, total, label).
pub fn run(cases: &[Case], opt: &HuntOptions, progress: &(dyn Fn(usize, usize, &str) + Sync)) -> Vec<HuntRow> {
    use rayon::prelude::*;
    let rays = items(cases, opt.filter.as_ref());
    let polys = poly::items(cases, opt.filter.as_ref());
    let total = rays.len() + polys.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tick = |label: String| {
        let n = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
        progress(n, total, &label);
    };
    let mut rows: Vec<HuntRow> = rays
        .par_iter()
        .map(|it| {
            let row = if it.method.plugin().is_some() { in_child(it, opt) } else { hunt_item(it, opt) };
            tick(it.label());
            row
        })
        .collect();
    rows.extend(
        polys
            .par_iter()
            .map(|it| {
                let row = if it.solver.name().starts_with("plugin:") { poly_in_child(it, opt) } else { poly::hunt_item(it, opt) };
                tick(it.label());
                row
            })
            .collect::<Vec<_>>(),
    );
    rows
}

/// A plugin item's hunt in a child process (`surfbench __hunt`), its answer on descriptor 3.
fn in_child(it: &HuntItem, opt: &HuntOptions) -> HuntRow {
    let k = it.surface.to_string();
    let what = [("--surface", k.as_str()), ("--method", &it.method.name())].map(|(a, b)| (a, b.to_string()));
    child_row(it.case, &it.case.surfaces[it.surface].name.to_string(), &it.method.name(), &what, declared(it), opt)
}

/// A plugin solver's polynomial hunt in a child process (`surfbench __hunt --family`).
fn poly_in_child(it: &poly::PolyItem, opt: &HuntOptions) -> HuntRow {
    let what = [("--family", it.family.to_string()), ("--solver", it.solver.name().to_string())];
    child_row(it.case, &it.family.to_string(), it.solver.name(), &what, false, opt)
}

/// Run `__hunt --case FILE <what> --seed S --budget N` and read its row; a child that
/// crashed, hung or answered garbage is a failing row saying so.
fn child_row(case: &Case, surface: &str, method: &str, what: &[(&str, String)], expected: bool, opt: &HuntOptions) -> HuntRow {
    let failed = |note: String| HuntRow {
        case: case.name.clone(),
        surface: surface.to_string(),
        method: method.to_string(),
        evals: 0,
        score: None,
        input: None,
        coeffs: None,
        shrink_evals: 0,
        trace: vec![],
        evals_per_s: 0.0,
        note,
        expected,
    };
    let Some(exe) = crate::plugin::worker() else {
        return failed("no surfbench executable to run the plugin's hunt in".into());
    };
    let (seed, budget) = (opt.seed.to_string(), opt.budget.to_string());
    let mut args: Vec<&std::ffi::OsStr> = vec!["__hunt".as_ref(), "--case".as_ref(), case.file.as_os_str()];
    for (flag, v) in what {
        args.push(flag.as_ref());
        args.push(v.as_ref());
    }
    args.extend(["--seed".as_ref(), seed.as_ref(), "--budget".as_ref(), budget.as_ref()] as [&std::ffi::OsStr; 4]);
    let f = match crate::plugin::child::run(exe, &args, std::time::Duration::from_secs_f64(opt.plugin_timeout)) {
        Ok(f) => f,
        Err(e) => return failed(format!("the plugin's hunt {e}")),
    };
    if let Some(why) = f.failure("the plugin's hunt") {
        return failed(why);
    }
    serde_json::from_slice::<HuntRow>(&f.wire).unwrap_or_else(|e| failed(format!("the plugin's hunt answered garbage: {e}")))
}
