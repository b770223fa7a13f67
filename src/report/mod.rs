//! Writing (and reading back) a report directory. Everything is written to a temporary
//! sibling directory, renamed over the target only when complete, so an interrupted run
//! leaves the previous report intact.

pub mod html;
pub mod plots;

use crate::spec::{expects_failure, expects_method_failure};
use crate::rows::check::{Check, CHECK_COLUMNS};
use crate::analysis::verdicts::{Finding, Verdict};
use crate::run::{Report, TimingRow, WorkItem};
use crate::checks::solvers::SolverRow;
use crate::numeric::stats::summarize;
use crate::tolerance;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// (case, surface, formula-or-"formula [method]").
pub type GroupKey = (String, String, String);

/// How the checks relate to the declared expectations.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outcome {
    /// Failing groups that were not declared as expected failures.
    pub unexpected_failures: Vec<GroupKey>,
    /// Declared expected failures whose checks all pass: reported, and they fail the run.
    pub unexpected_passes: Vec<GroupKey>,
}

impl Outcome {
    /// 0 when every check passes or fails as declared, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        if self.unexpected_failures.is_empty() && self.unexpected_passes.is_empty() {
            0
        } else {
            1
        }
    }
}

/// Compare the checks with each case's `expect_fail` (carried by the work items).
pub fn outcome(r: &Report) -> Outcome {
    let expect: BTreeMap<&str, Vec<String>> = r
        .items
        .iter()
        .map(|i| {
            (
                i.case.as_str(),
                i.expect_fail
                    .split(';')
                    .filter(|s| !s.is_empty())
                    .map(String::from)
                    .collect(),
            )
        })
        .collect();
    let mut by_formula: BTreeMap<(String, String, String), bool> = BTreeMap::new();
    let mut by_method: BTreeMap<(String, String, String, String), bool> = BTreeMap::new();
    for c in &r.checks {
        // The surfaces of one `vary` sweep (`name@k=…`) are one measurement: expectations
        // are declared, and judged, for `name` as a whole.
        let surface = c.surface.split('@').next().unwrap_or("").to_string();
        *by_formula
            .entry((c.case.clone(), surface.clone(), c.formula.clone()))
            .or_insert(true) &= c.pass;
        *by_method
            .entry((c.case.clone(), surface, c.formula.clone(), c.method.clone()))
            .or_insert(true) &= c.pass;
    }
    let none = vec![];
    let mut o = Outcome::default();
    for ((case, surface, formula), all_pass) in &by_formula {
        if *all_pass
            && expects_failure(expect.get(case.as_str()).unwrap_or(&none), formula, surface)
        {
            o.unexpected_passes
                .push((case.clone(), surface.clone(), formula.clone()));
        }
    }
    for ((case, surface, formula, method), all_pass) in &by_method {
        let e = expect.get(case.as_str()).unwrap_or(&none);
        let whole = expects_failure(e, formula, surface);
        let this = expects_method_failure(e, formula, surface, method);
        let label = format!("{formula} [{method}]");
        match (whole || this, *all_pass) {
            (false, false) => o
                .unexpected_failures
                .push((case.clone(), surface.clone(), label)),
            (true, true) if this => {
                o.unexpected_passes
                    .push((case.clone(), surface.clone(), label))
            }
            _ => {}
        }
    }
    o
}

/// One row of `summary.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    pub case: String,
    pub formula: String,
    pub method: String,
    pub oracle: String,
    pub metric: String,
    pub n: usize,
    pub pass: usize,
    pub fail: usize,
    pub err_max: f64,
    pub err_p99: f64,
    pub err_median: f64,
    pub worst_input: String,
}

/// Per (case, formula, method, oracle, metric): counts and error statistics (statrs
/// quantiles, Hyndman–Fan definition 8), in first-appearance order.
pub fn summary(checks: &[Check]) -> Vec<SummaryRow> {
    let mut order: Vec<(String, String, String, String, String)> = vec![];
    let mut groups: BTreeMap<(String, String, String, String, String), Vec<&Check>> =
        BTreeMap::new();
    for c in checks {
        let k = (
            c.case.clone(),
            c.formula.clone(),
            c.method.clone(),
            c.oracle.clone(),
            c.metric.clone(),
        );
        if !groups.contains_key(&k) {
            order.push(k.clone());
        }
        groups.entry(k).or_default().push(c);
    }
    order
        .into_iter()
        .map(|k| {
            let g = &groups[&k];
            let errs: Vec<f64> = g.iter().map(|c| c.error).collect();
            let s = summarize(&errs);
            let worst = g
                .iter()
                .max_by(|a, b| a.error.total_cmp(&b.error))
                .expect("non-empty");
            let pass = g.iter().filter(|c| c.pass).count();
            SummaryRow {
                case: k.0,
                formula: k.1,
                method: k.2,
                oracle: k.3,
                metric: k.4,
                n: g.len(),
                pass,
                fail: g.len() - pass,
                err_max: s.max,
                err_p99: s.p99,
                err_median: s.median,
                worst_input: worst.input.clone(),
            }
        })
        .collect()
}

fn write_csv<T: Serialize>(path: &Path, rows: &[T], header: &[&str]) -> anyhow::Result<()> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(!rows.is_empty())
        .from_path(path)?;
    if rows.is_empty() {
        w.write_record(header)?;
    }
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

fn read_csv<T: for<'de> Deserialize<'de>>(path: &Path) -> anyhow::Result<Vec<T>> {
    let mut r =
        csv::Reader::from_path(path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let mut out = vec![];
    for (i, row) in r.deserialize().enumerate() {
        out.push(row.map_err(|e| anyhow::anyhow!("{}: line {}: {e}", path.display(), i + 2))?);
    }
    Ok(out)
}

pub const LECTURE_COLUMNS: [&str; 6] = [
    "label",
    "statement",
    "surface",
    "verdict",
    "max_err",
    "worst_input",
];
pub const FINDING_COLUMNS: [&str; 7] = [
    "label",
    "surface",
    "point",
    "printed",
    "correct",
    "ratio",
    "correct_form",
];
pub const TIMING_COLUMNS: [&str; 8] = [
    "case",
    "formula",
    "method",
    "n",
    "ns_median",
    "ns_p10",
    "ns_p90",
    "family",
];
pub const SUMMARY_COLUMNS: [&str; 12] = [
    "case",
    "formula",
    "method",
    "oracle",
    "metric",
    "n",
    "pass",
    "fail",
    "err_max",
    "err_p99",
    "err_median",
    "worst_input",
];
pub const WORK_COLUMNS: [&str; 5] = ["index", "case", "surface", "modelled", "expect_fail"];

/// Read a report directory back (for `surfbench merge`).
pub fn read(dir: &Path) -> anyhow::Result<Report> {
    Ok(Report {
        items: read_csv::<WorkItem>(&dir.join("work.csv"))?,
        checks: read_csv::<Check>(&dir.join("checks.csv"))?,
        verdicts: read_csv::<Verdict>(&dir.join("lecture.csv"))?,
        findings: read_csv::<Finding>(&dir.join("findings.csv"))?,
        timings: read_csv::<TimingRow>(&dir.join("timings.csv"))?,
        solvers: read_csv::<SolverRow>(&dir.join("solvers.csv"))?,
        embree: read_csv::<crate::rows::embree::EmbreeRow>(&dir.join("embree.csv"))?,
        images: read_images(dir)?,
    })
}

/// A row of `images.csv` (the PNGs themselves are `images/<file>.png`).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ImageRow {
    case: String,
    surface: String,
    file: String,
    title: String,
}

fn read_images(dir: &Path) -> anyhow::Result<Vec<crate::checks::images::Image>> {
    let index = dir.join("images.csv");
    if !index.exists() {
        return Ok(vec![]);
    }
    let mut out = vec![];
    for r in read_csv::<ImageRow>(&index)? {
        let path = dir.join("images").join(format!("{}.png", r.file));
        let png = std::fs::read(&path).map_err(|e| {
            anyhow::anyhow!("{}: {e} (listed in {})", path.display(), index.display())
        })?;
        out.push(crate::checks::images::Image {
            case: r.case,
            surface: r.surface,
            file: r.file,
            title: r.title,
            png,
        });
    }
    Ok(out)
}

fn write_images(dir: &Path, images: &[crate::checks::images::Image]) -> anyhow::Result<()> {
    let rows: Vec<ImageRow> = images
        .iter()
        .map(|i| ImageRow {
            case: i.case.clone(),
            surface: i.surface.clone(),
            file: i.file.clone(),
            title: i.title.clone(),
        })
        .collect();
    write_csv(
        &dir.join("images.csv"),
        &rows,
        &["case", "surface", "file", "title"],
    )?;
    if images.is_empty() {
        return Ok(());
    }
    let d = dir.join("images");
    std::fs::create_dir_all(&d)?;
    let legend = crate::checks::images::legend().map_err(|e| anyhow::anyhow!(e))?;
    for i in images.iter().chain([&legend]) {
        std::fs::write(d.join(format!("{}.png", i.file)), &i.png)?;
    }
    Ok(())
}

/// The tables derived from the checks, computed once per write and shared by the CSV files,
/// the plots, `report.md` and `index.html`.
pub struct Derived {
    pub sweeps: Vec<crate::analysis::sweeps::SweepPoint>,
    pub breakdowns: Vec<crate::analysis::sweeps::Breakdown>,
    pub pareto: Vec<crate::analysis::pareto::ParetoRow>,
    pub fd: Vec<crate::analysis::fd_step::FdPoint>,
    pub fd_optima: Vec<crate::analysis::fd_step::FdOptimum>,
}

impl Derived {
    pub fn of(r: &Report) -> Derived {
        let sweeps = crate::analysis::sweeps::points(&r.checks);
        let fd = crate::analysis::fd_step::points(&r.checks);
        Derived {
            breakdowns: crate::analysis::sweeps::breakdowns(&sweeps),
            pareto: crate::analysis::pareto::tables(&r.checks, &r.timings),
            fd_optima: crate::analysis::fd_step::optima(&fd),
            sweeps,
            fd,
        }
    }

    /// The generated sections (breakdowns, recommendation and Pareto tables, FD step) as
    /// Markdown: in `report.md` as they are, in `index.html` converted.
    pub fn sections(&self) -> String {
        let mut s = sweep_section(&self.breakdowns);
        s.push_str(&pareto_section(&self.pareto, &self.breakdowns));
        s.push_str(&fd_section(&self.fd_optima));
        s
    }
}

/// Write the report into `out`, atomically (temporary directory, then rename).
pub fn write(out: &Path, r: &Report) -> anyhow::Result<Outcome> {
    let outcome = outcome(r);
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    let stem = out.file_name().and_then(|s| s.to_str()).unwrap_or("out");
    let tmp: PathBuf = parent.join(format!(".tmp-{stem}-{}", std::process::id()));
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp)?;
    }
    std::fs::create_dir_all(&tmp)?;
    let summary = summary(&r.checks);
    let derived = Derived::of(r);
    let res = (|| -> anyhow::Result<()> {
        write_csv(&tmp.join("checks.csv"), &r.checks, &CHECK_COLUMNS)?;
        write_csv(&tmp.join("lecture.csv"), &r.verdicts, &LECTURE_COLUMNS)?;
        write_csv(&tmp.join("findings.csv"), &r.findings, &FINDING_COLUMNS)?;
        write_csv(&tmp.join("timings.csv"), &r.timings, &TIMING_COLUMNS)?;
        write_csv(
            &tmp.join("solvers.csv"),
            &r.solvers,
            &crate::checks::solvers::COLUMNS,
        )?;
        write_csv(&tmp.join("summary.csv"), &summary, &SUMMARY_COLUMNS)?;
        write_csv(&tmp.join("work.csv"), &r.items, &WORK_COLUMNS)?;
        write_csv(
            &tmp.join("embree.csv"),
            &r.embree,
            &crate::rows::embree::COLUMNS,
        )?;
        write_csv(
            &tmp.join("pareto.csv"),
            &derived.pareto,
            &crate::analysis::pareto::COLUMNS,
        )?;
        write_images(&tmp, &r.images)?;
        write_csv(
            &tmp.join("sweeps.csv"),
            &derived.sweeps,
            &[
                "case",
                "surface",
                "sweep",
                "method",
                "k",
                "label",
                "t_rel",
                "misclassified",
            ],
        )?;
        let plots = crate::report::plots::write_all(&tmp.join("plots"), r, &derived)?;
        std::fs::write(
            tmp.join("report.md"),
            markdown(r, &outcome, &summary, &plots, &derived),
        )?;
        std::fs::write(
            tmp.join("index.html"),
            crate::report::html::page(r, &outcome, &summary, &plots, &derived),
        )?;
        Ok(())
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    let old = parent.join(format!(".old-{stem}-{}", std::process::id()));
    if out.exists() {
        std::fs::rename(out, &old)?;
    }
    std::fs::rename(&tmp, out)?;
    if old.exists() {
        std::fs::remove_dir_all(&old)?;
    }
    Ok(outcome)
}

/// The lecture verdict table as Markdown (also used in the README sample).
pub fn verdict_table(v: &[Verdict]) -> String {
    let mut s = String::from("| label | surface | verdict | max error |\n|---|---|---|---|\n");
    for x in v {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            x.label, x.surface, x.verdict, x.max_err
        );
    }
    s
}

fn sci(x: f64) -> String {
    if x.is_nan() {
        "—".into()
    } else {
        format!("{x:.2e}")
    }
}

/// The Markdown report.
pub fn markdown(
    r: &Report,
    o: &Outcome,
    summary: &[SummaryRow],
    plots: &[crate::report::plots::Plot],
    derived: &Derived,
) -> String {
    let mut s = String::from("# surfbench report\n\n");
    let (pass, fail) = r.checks.iter().fold(
        (0, 0),
        |(p, f), c| if c.pass { (p + 1, f) } else { (p, f + 1) },
    );
    let _ = writeln!(
        s,
        "{} checks: {pass} pass, {fail} fail; {} unexpected failures, {} expected failures that now pass.\n",
        r.checks.len(),
        o.unexpected_failures.len(),
        o.unexpected_passes.len()
    );
    s.push_str("## Findings: printed formulas that fail\n\n");
    if r.findings.is_empty() {
        s.push_str("None.\n\n");
    } else {
        s.push_str("Each row is the worst sample of a printed formula on one surface, with the value the independent reference gives there.\n\n");
        let mut labels: Vec<&str> = r.findings.iter().map(|f| f.label.as_str()).collect();
        labels.sort_unstable();
        labels.dedup();
        for l in labels {
            let _ = writeln!(s, "- **({l})** → {}", crate::analysis::verdicts::correct_form(l));
        }
        s.push_str("\n| label | surface | point (hex) | printed value | correct value | printed/correct |\n|---|---|---|---|---|---|\n");
        for f in &r.findings {
            let _ = writeln!(
                s,
                "| {} | {} | `{}` | {} | {} | {} |",
                f.label, f.surface, f.point, f.printed, f.correct, f.ratio
            );
        }
        s.push('\n');
    }
    s.push_str("## Lecture verdicts\n\nVerdicts use exact (autodiff) derivatives. Orientation: implicit H is for n = −∇F/|∇F|, parametric H for n = P_s×P_t/|P_s×P_t|, with κ = x″·n (the sphere has H = +1/R for the inward normal).\n\n");
    s.push_str(&verdict_table(&r.verdicts));
    s.push_str("\n## Expected failures that now pass\n\n");
    if o.unexpected_passes.is_empty() {
        s.push_str("None.\n");
    }
    for (c, su, f) in &o.unexpected_passes {
        let _ = writeln!(
            s,
            "- {c} / {su} / {f}: declared in `expect_fail` but every check passes"
        );
    }
    s.push_str("\n## Unexpected failures\n\n");
    if o.unexpected_failures.is_empty() {
        s.push_str("None.\n");
    }
    for (c, su, f) in &o.unexpected_failures {
        let _ = writeln!(s, "- {c} / {su} / {f}");
    }
    s.push_str("\n## Summary per case, formula, method and oracle\n\n| case | formula | method | oracle | metric | n | fail | max | p99 | median |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for x in summary {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            x.case,
            x.formula,
            x.method,
            x.oracle,
            x.metric,
            x.n,
            x.fail,
            sci(x.err_max),
            sci(x.err_p99),
            sci(x.err_median)
        );
    }
    s.push_str(&derived.sections());
    s.push_str(&embree_section(&r.embree));
    s.push_str(&solver_section(&r.solvers));
    let ex: Vec<&Check> = r.checks.iter().filter(|c| c.metric == "verdict").collect();
    if !ex.is_empty() {
        s.push_str("\n## Exercise checker\n\nSample answers from `cases/exercises/`, each with the verdict the checker must give.\n\n| exercise | answer | expected | checker says | ok |\n|---|---|---|---|---|\n");
        for c in ex {
            let _ = writeln!(
                s,
                "| {} | `{}` | {} | {} | {} |",
                c.formula.trim_start_matches("ex-"),
                c.input.replace('|', "\\|"),
                c.reference,
                c.value.replace('|', "\\|"),
                if c.pass { "yes" } else { "**no**" }
            );
        }
    }
    if !r.timings.is_empty() {
        s.push_str("\n## Intersection timings\n\nPer ray, one thread, from this run (timings vary between runs).\n\n| case | formula | surface:method | n | median ns | p10 | p90 |\n|---|---|---|---|---|---|---|\n");
        for t in &r.timings {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.0} | {:.0} | {:.0} |",
                t.case, t.formula, t.method, t.n, t.ns_median, t.ns_p10, t.ns_p90
            );
        }
    }
    if !r.images.is_empty() {
        s.push_str("\n## Error images\n\nPer pixel, log10 of the relative t error of the nearest hit against the certified reference (scale: `images/legend.png`, −17 dark blue … 0 red); magenta: missed hit, black: spurious hit, white: no hit. Shown inline in `index.html`.\n\n");
        for i in &r.images {
            let _ = writeln!(s, "- [{}](images/{}.png)", i.title, i.file);
        }
    }
    if !plots.is_empty() {
        s.push_str("\n## Plots\n\n");
        for p in plots {
            let _ = writeln!(
                s,
                "- [{}](plots/{}.png) ([SVG](plots/{}.svg))",
                p.title, p.file, p.file
            );
        }
    }
    s.push_str(
        "\n## What each case modelled\n\n| case | surface | representations |\n|---|---|---|\n",
    );
    for i in &r.items {
        let _ = writeln!(s, "| {} | {} | {} |", i.case, i.surface, i.modelled);
    }
    s.push_str("\n## Tolerances\n\n| name | value | reason |\n|---|---|---|\n");
    for t in tolerance::TABLE {
        let _ = writeln!(
            s,
            "| {} | {:e} | {} |",
            t.name,
            t.value,
            t.reason.split_whitespace().collect::<Vec<_>>().join(" ")
        );
    }
    s
}

/// The solver comparison tables (per family, Pareto front marked) and the measured targets.
pub fn solver_section(rows: &[SolverRow]) -> String {
    let mut s = String::new();
    if rows.is_empty() {
        return s;
    }
    s.push_str("\n## Root solvers\n\nEvery solver on the same seeded polynomials; errors are max relative root errors per polynomial against the certified roots of the f64 polynomial (∞ when the real-root count is wrong); p99 and median are statrs quantiles (Hyndman–Fan 8). ★ marks the Pareto front of median time against p99 error.\n");
    let mut fams: Vec<&str> = rows.iter().map(|r| r.family.as_str()).collect();
    fams.dedup();
    for f in fams {
        let _ = writeln!(s, "\n### {f}\n\n| solver | n | median ns | median err | p99 err | max err | wrong count | missed | spurious | max err vs nominal | front |\n|---|---|---|---|---|---|---|---|---|---|---|");
        for r in rows.iter().filter(|r| r.family == f) {
            let _ = writeln!(
                s,
                "| {} | {} | {:.0} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.solver,
                r.n,
                r.ns_median,
                sci(r.err_median),
                sci(r.err_p99),
                sci(r.err_max),
                r.wrong_count,
                r.missed,
                r.spurious,
                sci(r.nominal_err_max),
                if r.pareto { "★" } else { "" }
            );
        }
    }
    let find = |f: &str, n: &str| rows.iter().find(|r| r.family == f && r.solver == n);
    if let (Some(o), Some(rc)) = (
        find("sample-b", "quartic-odm"),
        find("sample-b", "roots-crate"),
    ) {
        let ratio = o.ns_median / rc.ns_median;
        let _ = writeln!(
            s,
            "\n**Targets, measured in this run** (sample B): quartic-odm median relative error {:.2e} (target ≤ 1e-15: {}), wrong root counts {} (target 0: {}); median time {:.0} ns against roots-crate's {:.0} ns, ratio {:.2} (target ≤ 2.5: {}).",
            o.err_median,
            if o.err_median <= 1e-15 { "met" } else { "missed" },
            o.wrong_count,
            if o.wrong_count == 0 { "met" } else { "missed" },
            o.ns_median,
            rc.ns_median,
            ratio,
            if ratio <= 2.5 { "met" } else { "missed" }
        );
    }
    s
}

/// Merge shard report directories into one: rows in the unsharded order (by work index).
pub fn merge(dirs: &[PathBuf]) -> anyhow::Result<Report> {
    let mut parts = vec![];
    for d in dirs {
        parts.push(read(d)?);
    }
    let mut items: Vec<(WorkItem, usize)> = vec![];
    for (p, r) in parts.iter().enumerate() {
        for it in &r.items {
            if items.iter().any(|(x, _)| x.index == it.index) {
                anyhow::bail!(
                    "work item {} ({} / {}) appears in more than one shard",
                    it.index,
                    it.case,
                    it.surface
                );
            }
            items.push((it.clone(), p));
        }
    }
    items.sort_by_key(|(it, _)| it.index);
    let mut out = Report::default();
    for (it, p) in &items {
        let r = &parts[*p];
        let mine = |case: &str, surface: &str| case == it.case && surface == it.surface;
        out.checks.extend(
            r.checks
                .iter()
                .filter(|c| mine(&c.case, &c.surface))
                .cloned(),
        );
        if it.surface == "[solvers]" {
            // Solver rows carry no case: take them from the shard that ran this item.
            out.solvers.extend(r.solvers.iter().cloned());
        } else {
            out.verdicts.extend(
                r.verdicts
                    .iter()
                    .filter(|v| v.surface == it.surface)
                    .cloned(),
            );
            out.findings.extend(
                r.findings
                    .iter()
                    .filter(|f| f.surface == it.surface)
                    .cloned(),
            );
            out.images.extend(
                r.images
                    .iter()
                    .filter(|i| mine(&i.case, &i.surface))
                    .cloned(),
            );
            out.embree.extend(
                r.embree
                    .iter()
                    .filter(|e| e.case == it.case && e.surface == it.surface)
                    .cloned(),
            );
            out.timings.extend(
                r.timings
                    .iter()
                    .filter(|t| {
                        t.case == it.case && t.method.starts_with(&format!("{}:", it.surface))
                    })
                    .cloned(),
            );
        }
        out.items.push(it.clone());
    }
    Ok(out)
}

/// The intersection Pareto tables per problem family, and the generated recommendation.
pub fn pareto_section(
    rows: &[crate::analysis::pareto::ParetoRow],
    breakdowns: &[crate::analysis::sweeps::Breakdown],
) -> String {
    let mut s = String::new();
    if rows.is_empty() {
        return s;
    }
    s.push_str("\n## Intersections: what to use for what accuracy\n\nGenerated from this run's tables below: per problem family, the fastest method whose max relative t error is within the need with no failed ray.\n\n");
    for line in crate::analysis::pareto::recommendation(rows, breakdowns) {
        let _ = writeln!(s, "- {line}");
    }
    s.push_str("\n## Intersections: speed–accuracy per problem family\n\nA family is a ray sweep of one case (over its surfaces) or the random and explicit rays of one surface. ns: median over the family's surfaces of the per-ray median time (rays run in parallel, so times are indicative; compare within one run). Errors: relative t error against the certified reference (∞: wrong hit count). ★: on the Pareto front of median ns against p99 error. Also in `pareto.csv`.\n");
    for f in crate::unique(rows.iter().map(|r| r.family.as_str())) {
        let _ = writeln!(s, "\n**{f}**\n\n| method | rays | median ns | median err | p99 err | max err | failed rays | front |\n|---|---|---|---|---|---|---|---|");
        for x in rows.iter().filter(|r| r.family == f) {
            let _ = writeln!(
                s,
                "| {} | {} | {:.0} | {} | {} | {} | {} | {} |",
                x.method,
                x.rays,
                x.ns_median,
                sci(x.err_median),
                sci(x.err_p99),
                sci(x.err_max),
                x.failures,
                if x.front { "★" } else { "" }
            );
        }
    }
    s
}

/// The FD step table: the measured optimum h per (case, surface, formula).
pub fn fd_section(o: &[crate::analysis::fd_step::FdOptimum]) -> String {
    let mut s = String::new();
    if o.is_empty() {
        return s;
    }
    s.push_str("\n## Finite-difference step: the U-curve\n\nWorst error over the samples for each step h (relative to the surface's length scale): truncation O(h²) on the left arm, rounding O(ε/h) (normals) or O(ε/h²) (curvatures) on the right; theory puts the optimum near ε^(1/3) ≈ 6e-6 for normals and ε^(1/4) ≈ 1e-4 for curvatures. Plots: `plots/fd-step-*`.\n\n| case | surface | formula | best h | worst error at best h | at the largest h | at the smallest h |\n|---|---|---|---|---|---|---|\n");
    for x in o {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:e} | {} | {} | {} |",
            x.case,
            x.surface,
            x.formula,
            x.h_best,
            sci(x.err_best),
            sci(x.err_largest_h),
            sci(x.err_smallest_h)
        );
    }
    s
}

/// The breakdown table of the sweep families.
pub fn sweep_section(b: &[crate::analysis::sweeps::Breakdown]) -> String {
    let mut s = String::new();
    if b.is_empty() {
        return s;
    }
    s.push_str("\n## Sweeps: breakdown points\n\nThe first sweep parameter k at which a method's relative t error exceeds 1e-12 and 1e-6 (— : never within the sweep; a wrong hit count counts as an error), the k from which it stays above the threshold to the end of the sweep (sustained; — : it recovers), and the total missed plus spurious hits over the sweep (tangent and just-outside rays included). Larger k is always the more extreme end. Ray sweeps: distance (origin at R·10^k from the centre; k = 0 puts the origin on the sphere, an isolated early failure), grazing (impact parameter R(1 − 10^−k)); surface sweeps (`vary`): scale-up/-down (lengths × 10^±k), thin (r = R·10^−k), aspect (c = a·10^−k), condition (cond M = 10^k); solver sweeps: pair-gap (roots 10^−k apart), multiplicity (k-fold root). Plots: `plots/sweep-*`.\n\n| case | surface | sweep | method | first k > 1e-12 | first k > 1e-6 | sustained > 1e-12 | sustained > 1e-6 | missed + spurious |\n|---|---|---|---|---|---|---|---|---|\n");
    let f = |x: Option<f64>| x.map(|k| format!("{k}")).unwrap_or_else(|| "—".into());
    for x in b {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            x.case,
            x.surface,
            x.sweep,
            x.method,
            f(x.first[0]),
            f(x.first[1]),
            f(x.sustained[0]),
            f(x.sustained[1]),
            x.missed_or_spurious
        );
    }
    s
}

/// The Embree oracle tables: agreement, disagreements, convergence and throughput.
pub fn embree_section(rows: &[crate::rows::embree::EmbreeRow]) -> String {
    let mut s = String::new();
    if rows.is_empty() {
        return s;
    }
    s.push_str("\n## Embree mesh oracle\n\nEach surface tessellated (lat–long sphere, torus (s, t) grid, vertices transformed by M for deformed surfaces; marching tetrahedra otherwise) and traced by Embree 3 (ROBUST scene, f32). A hit agrees when |t_embree − t_ref| ≤ (κh²/4 + f32 rounding)/|cos θ| (the deviation of an inscribed triangle with longest edge h at the largest principal curvature κ, with a 1.5× margin; derivation in src/embree_suite.rs); hit/miss disagreements within |cos θ| ≤ hκ of the silhouette are expected; any other is genuine and fails. Times are ns per ray on this machine, from one run.\n\n| surface | n | triangles | h | agree | silhouette | genuine | max \\|Δt\\| | p99 \\|Δt\\| | Embree 1 thread | stream | all threads | analytic | analytic ns | t only | analytic max \\|Δt\\| |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2e} | {} | {} | {} | {} | {} | {:.0} | {:.0} | {:.0} | {} | {:.0} | {:.0} | {} |",
            r.surface, r.resolution, r.triangles, r.max_edge, r.agree, r.silhouette, r.genuine, sci(r.t_err_max), sci(r.t_err_p99), r.embree_ns_single, r.embree_ns_stream, r.embree_ns_all_threads, r.analytic_method, r.analytic_ns, r.analytic_ns_t_only, sci(r.analytic_err_max)
        );
    }
    // Targets, as ratios measured in this run.
    let pick = |kind: &str, tris: usize| {
        rows.iter()
            .filter(|r| r.surface.contains(kind) && !r.surface.contains("sheared"))
            .min_by_key(|r| (r.triangles as i64 - tris as i64).abs())
    };
    if let Some(sp) = pick("sphere", 20_000) {
        let ratio = sp.embree_ns_single / sp.analytic_ns_t_only;
        let _ = writeln!(s, "\n**Targets, measured in this run.** Sphere ({} triangles): analytic `{}` {:.0} ns/ray t only ({:.0} with hit records and normals) against Embree's {:.0} ns/ray on one thread: {:.1}× (target ≥ 20×: {}).", sp.triangles, sp.analytic_method, sp.analytic_ns_t_only, sp.analytic_ns, sp.embree_ns_single, ratio, if ratio >= 20.0 { "met" } else { "missed" });
    }
    if let Some(to) = pick("torus", 20_000) {
        let ratio = to.embree_ns_single / to.analytic_ns_t_only;
        let err_ratio = to.t_err_max / to.analytic_err_max.max(f64::MIN_POSITIVE);
        let _ = writeln!(s, "Torus ({} triangles): analytic {:.0} ns/ray t only against Embree's {:.0}: {:.2}× (target ≥ 1×: {}); max error {:.2e} against Embree's {:.2e}, {:.1e}× smaller (target ≥ 1e6×: {}).", to.triangles, to.analytic_ns_t_only, to.embree_ns_single, ratio, if ratio >= 1.0 { "met" } else { "missed" }, to.analytic_err_max, to.t_err_max, err_ratio, if err_ratio >= 1e6 { "met" } else { "missed" });
    }
    s
}
