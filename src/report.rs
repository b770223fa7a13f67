//! Running the cases and writing the report directory atomically: everything goes to a
//! temporary sibling directory, which is renamed over the target only when complete, so
//! an interrupted run leaves the previous report intact.

use crate::case::Case;
use crate::check::Check;
use crate::lecture::{verdicts, Finding, Verdict};
use crate::model::Model;
use crate::suite::run_surface;
use crate::tolerance;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Everything one run produced.
pub struct RunResult {
    pub checks: Vec<Check>,
    pub verdicts: Vec<Verdict>,
    pub findings: Vec<Finding>,
    /// (case, surface, formula) groups that fail and were not declared as expected failures.
    pub unexpected_failures: Vec<(String, String, String)>,
    /// Declared expected failures that now pass: reported, and they fail the run.
    pub unexpected_passes: Vec<(String, String, String)>,
    /// (case, surface, modelled representations).
    pub modelled: Vec<(String, String, String)>,
    /// Intersection timings per (case, surface, method).
    pub timings: Vec<crate::ray_suite::Timing>,
    /// The root-solver comparison rows (case, row).
    pub solvers: Vec<(String, crate::solver_table::SolverRow)>,
}

impl RunResult {
    /// 0 when every check passes or fails as declared, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        if self.unexpected_failures.is_empty() && self.unexpected_passes.is_empty() {
            0
        } else {
            1
        }
    }
}

/// Run every case; a panic inside one surface becomes a failed row carrying the reason.
pub fn run(cases: &[Case], seed: u64, log: &mut dyn FnMut(&str)) -> RunResult {
    let mut checks = vec![];
    let mut timings = vec![];
    let mut models: Vec<(String, Model)> = vec![];
    let mut modelled = vec![];
    for case in cases {
        for m in &case.surfaces {
            log(&format!("case {} / surface {}", case.name, m.name));
            let rows = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                run_surface(case, m, seed)
            }));
            match rows {
                Ok((r, t)) => {
                    checks.extend(r);
                    timings.extend(t);
                }
                Err(e) => {
                    let why = e
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| e.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".into());
                    checks.push(Check {
                        case: case.name.clone(),
                        surface: m.name.clone(),
                        formula: "run".into(),
                        method: "-".into(),
                        oracle: "-".into(),
                        sample: 0,
                        metric: "panic".into(),
                        error: f64::INFINITY,
                        tolerance: 0.0,
                        pass: false,
                        value: format!("panic: {why}"),
                        reference: String::new(),
                        input: String::new(),
                    });
                }
            }
            models.push((case.name.clone(), m.clone()));
            modelled.push((case.name.clone(), m.name.clone(), m.modelled()));
        }
    }
    let mut solvers = vec![];
    for case in cases {
        if let Some(spec) = &case.solvers {
            log(&format!("case {} / solver families", case.name));
            let fams: Vec<&str> = spec.families.iter().map(String::as_str).collect();
            for row in crate::solver_table::table(&fams, spec.count, seed ^ case.seed) {
                solvers.push((case.name.clone(), row));
            }
        }
    }
    let (verdicts, findings) = verdicts(&checks, &models);
    // Pass/fail per (case, surface, formula) and per (case, surface, formula, method).
    let mut by_formula: BTreeMap<(String, String, String), bool> = BTreeMap::new();
    let mut by_method: BTreeMap<(String, String, String, String), bool> = BTreeMap::new();
    for c in &checks {
        *by_formula
            .entry((c.case.clone(), c.surface.clone(), c.formula.clone()))
            .or_insert(true) &= c.pass;
        *by_method
            .entry((
                c.case.clone(),
                c.surface.clone(),
                c.formula.clone(),
                c.method.clone(),
            ))
            .or_insert(true) &= c.pass;
    }
    let case_of = |name: &str| cases.iter().find(|c| c.name == name);
    let mut unexpected_failures = vec![];
    let mut unexpected_passes = vec![];
    for ((case, surface, formula), all_pass) in &by_formula {
        let expected = case_of(case).is_some_and(|c| c.expects_failure(formula, surface));
        if expected && *all_pass {
            unexpected_passes.push((case.clone(), surface.clone(), formula.clone()));
        }
    }
    for ((case, surface, formula, method), all_pass) in &by_method {
        let c = case_of(case);
        let whole = c.is_some_and(|c| c.expects_failure(formula, surface));
        let this = c.is_some_and(|c| c.expects_method_failure(formula, surface, method));
        let label = format!("{formula} [{method}]");
        match (whole || this, *all_pass) {
            (false, false) => unexpected_failures.push((case.clone(), surface.clone(), label)),
            (true, true) if this => unexpected_passes.push((case.clone(), surface.clone(), label)),
            _ => {}
        }
    }
    RunResult {
        checks,
        verdicts,
        findings,
        unexpected_failures,
        unexpected_passes,
        modelled,
        timings,
        solvers,
    }
}

fn write_csv<T: serde::Serialize>(path: &Path, rows: &[T], header: &[&str]) -> anyhow::Result<()> {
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

/// `timings.csv`: case,formula,method,n,ns_median,ns_p10,ns_p90 (statrs quantiles, definition 8).
/// The method column is `surface:method`, so each surface's methods stay apart.
fn write_timings(path: &Path, t: &[crate::ray_suite::Timing]) -> anyhow::Result<()> {
    use statrs::statistics::{Data, OrderStatistics};
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "case",
        "formula",
        "method",
        "n",
        "ns_median",
        "ns_p10",
        "ns_p90",
    ])?;
    for x in t {
        let mut d = Data::new(x.ns.clone());
        w.write_record([
            x.case.clone(),
            x.formula.clone(),
            format!("{}:{}", x.surface, x.method),
            x.ns.len().to_string(),
            format!("{:.1}", d.median()),
            format!("{:.1}", d.quantile(0.1)),
            format!("{:.1}", d.quantile(0.9)),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// Write the report into `out`, atomically (temporary directory, then rename).
pub fn write(out: &Path, r: &RunResult) -> anyhow::Result<()> {
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    let tmp: PathBuf = parent.join(format!(
        ".tmp-{}-{}",
        out.file_name().and_then(|s| s.to_str()).unwrap_or("out"),
        std::process::id()
    ));
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp)?;
    }
    std::fs::create_dir_all(&tmp)?;
    let res = (|| -> anyhow::Result<()> {
        write_csv(
            &tmp.join("checks.csv"),
            &r.checks,
            &crate::check::CHECK_COLUMNS,
        )?;
        write_csv(
            &tmp.join("lecture.csv"),
            &r.verdicts,
            &[
                "label",
                "statement",
                "surface",
                "verdict",
                "max_err",
                "worst_input",
            ],
        )?;
        write_timings(&tmp.join("timings.csv"), &r.timings)?;
        let rows: Vec<&crate::solver_table::SolverRow> = r.solvers.iter().map(|(_, x)| x).collect();
        write_csv(&tmp.join("solvers.csv"), &rows, &crate::solver_table::COLUMNS)?;
        write_csv(
            &tmp.join("findings.csv"),
            &r.findings,
            &[
                "label",
                "surface",
                "point",
                "printed",
                "correct",
                "ratio",
                "correct_form",
            ],
        )?;
        std::fs::write(tmp.join("report.md"), markdown(r))?;
        Ok(())
    })();
    if let Err(e) = res {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    let old = parent.join(format!(".old-{}", std::process::id()));
    if out.exists() {
        std::fs::rename(out, &old)?;
    }
    std::fs::rename(&tmp, out)?;
    if old.exists() {
        std::fs::remove_dir_all(&old)?;
    }
    Ok(())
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

fn markdown(r: &RunResult) -> String {
    let mut s = String::from("# surfbench report\n\n");
    let (pass, fail) = r.checks.iter().fold(
        (0, 0),
        |(p, f), c| if c.pass { (p + 1, f) } else { (p, f + 1) },
    );
    let _ = writeln!(s, "{} checks: {pass} pass, {fail} fail.\n", r.checks.len());
    s.push_str("## Findings: printed formulas that fail\n\n");
    if r.findings.is_empty() {
        s.push_str("None.\n\n");
    } else {
        s.push_str("Each row is the worst sample of a printed formula on one surface, with the value the independent reference gives there.\n\n");
        let mut labels: Vec<&str> = r.findings.iter().map(|f| f.label.as_str()).collect();
        labels.sort_unstable();
        labels.dedup();
        for l in labels {
            let _ = writeln!(s, "- **({l})** → {}", crate::lecture::correct_form(l));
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
    if r.unexpected_passes.is_empty() {
        s.push_str("None.\n");
    }
    for (c, su, f) in &r.unexpected_passes {
        let _ = writeln!(
            s,
            "- {c} / {su} / {f}: declared in `expect_fail` but every check passes"
        );
    }
    s.push_str("\n## Unexpected failures\n\n");
    if r.unexpected_failures.is_empty() {
        s.push_str("None.\n");
    }
    for (c, su, f) in &r.unexpected_failures {
        let _ = writeln!(s, "- {c} / {su} / {f}");
    }
    s.push_str("\n## Per formula and method\n\n| formula | method | n | pass | fail | max error |\n|---|---|---|---|---|---|\n");
    let mut agg: BTreeMap<(String, String), (usize, usize, f64)> = BTreeMap::new();
    for c in &r.checks {
        let e = agg
            .entry((c.formula.clone(), format!("{} ({})", c.method, c.metric)))
            .or_insert((0, 0, 0.0));
        e.0 += 1;
        if c.pass {
            e.1 += 1;
        }
        if c.metric != "nonzero" {
            e.2 = e.2.max(c.error);
        }
    }
    for ((f, m), (n, p, mx)) in agg {
        let _ = writeln!(s, "| {f} | {m} | {n} | {p} | {} | {mx:.3e} |", n - p);
    }
    s.push_str(&solver_section(&r.solvers));
    s.push_str(
        "\n## What each case modelled\n\n| case | surface | representations |\n|---|---|---|\n",
    );
    for (c, su, m) in &r.modelled {
        let _ = writeln!(s, "| {c} | {su} | {m} |");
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

fn sci(x: f64) -> String {
    if x.is_nan() {
        "—".into()
    } else {
        format!("{x:.2e}")
    }
}

/// The solver comparison tables (per family, Pareto front marked) and the measured targets.
fn solver_section(rows: &[(String, crate::solver_table::SolverRow)]) -> String {
    let mut s = String::new();
    if rows.is_empty() {
        return s;
    }
    s.push_str("\n## Root solvers\n\nEvery solver on the same seeded polynomials; errors are max relative root errors per polynomial against the certified roots of the f64 polynomial (∞ when the real-root count is wrong); p99 and median are statrs quantiles (Hyndman–Fan 8). ★ marks the Pareto front of median time against p99 error.\n");
    let mut fams: Vec<&str> = rows.iter().map(|(_, r)| r.family.as_str()).collect();
    fams.dedup();
    for f in fams {
        let _ = writeln!(s, "\n### {f}\n\n| solver | n | median ns | median err | p99 err | max err | wrong count | missed | spurious | max err vs nominal | front |\n|---|---|---|---|---|---|---|---|---|---|---|");
        for (_, r) in rows.iter().filter(|(_, r)| r.family == f) {
            let _ = writeln!(
                s,
                "| {} | {} | {:.0} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.solver, r.n, r.ns_median, sci(r.err_median), sci(r.err_p99), sci(r.err_max), r.wrong_count, r.missed, r.spurious, sci(r.nominal_err_max), if r.pareto { "★" } else { "" }
            );
        }
    }
    let find = |f: &str, n: &str| rows.iter().map(|(_, r)| r).find(|r| r.family == f && r.solver == n);
    if let (Some(o), Some(rc)) = (find("sample-b", "quartic-odm"), find("sample-b", "roots-crate")) {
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
