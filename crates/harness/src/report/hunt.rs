//! The files of `surfbench hunt`: `hunt.csv` (a row per work item), `hunt.md` (the same
//! table, with evaluations per second), `hunt.toml` (a case of every shrunk failure as
//! explicit rays: `surfbench run hunt.toml` reproduces each), and `plots/` (the worst
//! ratio against evaluations, per method).

use crate::hunt::HuntRow;
use crate::spec::Case;
use std::path::Path;

/// The columns of `hunt.csv`.
pub const COLUMNS: [&str; 13] =
    ["case", "surface", "method", "evals", "verdict", "ratio", "error", "tolerance", "input", "repro", "metric", "evals_per_s", "note"];

fn num(x: f64) -> String {
    if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:e}")
    }
}

/// The verdict of a row: `fail` when its ratio exceeds 1 (or its hunt could not run),
/// `expected-fail` when that is a failure the case declares (`expect_fail`), `n/a` when no
/// ray could be judged (a plugin that does not act on the surface: it answers "not
/// supported"), else `pass`.
pub fn verdict(r: &HuntRow) -> &'static str {
    match (r.fails(), r.expected) {
        (true, true) => "expected-fail",
        (true, false) => "fail",
        _ if r.score.is_none() => "n/a",
        _ => "pass",
    }
}

/// The file of the repro case of `case` (one case per file: `hunt.toml` when every failure
/// is of one case, else `hunt-<case>.toml`).
pub fn toml_name(rows: &[HuntRow], case: &str) -> String {
    let mut cases: Vec<&str> = rows.iter().filter(|r| r.fails() && r.input.is_some()).map(|r| r.case.as_str()).collect();
    cases.dedup();
    if cases.len() <= 1 {
        "hunt.toml".into()
    } else {
        format!("hunt-{case}.toml")
    }
}

fn repro(dir: &Path, rows: &[HuntRow], r: &HuntRow) -> String {
    if let (true, Some(c)) = (r.fails(), &r.coeffs) {
        // A polynomial: the solver on it, highest power first.
        let hex: Vec<String> = c.iter().rev().map(|x| crate::numeric::hexfloat::hex(*x)).collect();
        return format!("surfbench solve --solver {} -- {}", r.method, hex.join(" "));
    }
    if !r.fails() || r.input.is_none() {
        return String::new();
    }
    format!("surfbench run {} --filter '{}-hunt/{}'", dir.join(toml_name(rows, &r.case)).display(), r.case, r.surface)
}

fn csv_rows(dir: &Path, rows: &[HuntRow]) -> Vec<Vec<String>> {
    rows.iter()
        .map(|r| {
            let s = r.score;
            vec![
                r.case.clone(),
                r.surface.clone(),
                r.method.clone(),
                r.evals.to_string(),
                verdict(r).into(),
                s.map_or(String::new(), |s| num(s.ratio)),
                s.map_or(String::new(), |s| num(s.error)),
                s.map_or(String::new(), |s| num(s.tolerance)),
                input_text(r),
                repro(dir, rows, r),
                s.map_or(String::new(), |s| crate::spec::names::Named::name(s.metric).to_string()),
                format!("{:.0}", r.evals_per_s),
                r.note.clone(),
            ]
        })
        .collect()
}

/// The row's worst input as `run` prints inputs: a ray, or `coeffs=` (lowest power first).
pub fn input_text(r: &HuntRow) -> String {
    match (&r.input, &r.coeffs) {
        (Some(i), _) => i.hex(),
        (None, Some(c)) => crate::rows::Input::Coeffs(c.clone()).to_string(),
        _ => String::new(),
    }
}

/// Write hunt.csv, hunt.md, the repro case(s) and the plots into `dir` (its final paths
/// are used in the repro commands).
pub fn write(tmp: &Path, dir: &Path, cases: &[Case], rows: &[HuntRow]) -> anyhow::Result<()> {
    let table = csv_rows(dir, rows);
    let mut w = csv::Writer::from_path(tmp.join("hunt.csv"))?;
    w.write_record(COLUMNS)?;
    for r in &table {
        w.write_record(r)?;
    }
    w.flush()?;
    std::fs::write(tmp.join("hunt.md"), markdown(rows, &table))?;
    for (name, text) in repro_cases(cases, rows)? {
        std::fs::write(tmp.join(name), text)?;
    }
    plots(&tmp.join("plots"), rows)?;
    Ok(())
}

/// The table as Markdown.
pub fn markdown(rows: &[HuntRow], table: &[Vec<String>]) -> String {
    let fails = rows.iter().filter(|r| verdict(r) == "fail").count();
    let expected = rows.iter().filter(|r| verdict(r) == "expected-fail").count();
    let evals: usize = rows.iter().map(|r| r.evals).sum();
    let mut s = format!(
        "# surfbench hunt\n\n**{}**: {fails} of {} work items fail (ratio = error / tolerance > 1 on some ray) and {expected} fail as their case declares (`expect_fail`), {evals} evaluations in all.\n\n",
        if fails > 0 { "FAIL" } else { "PASS" },
        rows.len()
    );
    s.push_str("| case | surface | method | evals | evals/s | verdict | ratio | metric | input (shrunk) | note |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for (r, t) in rows.iter().zip(table) {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | `{}` | {} |\n",
            r.case, r.surface, r.method, r.evals, t[11], t[4], t[5], t[10], t[8], r.note
        ));
    }
    s.push_str("\nEach failing row's shrunk ray is an explicit ray of the repro case: `surfbench run` on it reproduces the failure (the `repro` column of hunt.csv).\n");
    s
}

/// One repro case per case with failures: the case's surfaces that failed, its tolerances
/// and plugins (library paths made absolute), and every shrunk failing ray of it as an
/// explicit ray, the failing methods as its methods.
pub fn repro_cases(cases: &[Case], rows: &[HuntRow]) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = vec![];
    for c in cases {
        let failing: Vec<&HuntRow> = rows.iter().filter(|r| r.case == c.name && r.fails() && r.input.is_some()).collect();
        if failing.is_empty() {
            continue;
        }
        let src: toml::Table = std::fs::read_to_string(&c.file)?.parse()?;
        let mut t = toml::Table::new();
        t.insert("name".into(), format!("{}-hunt", c.name).into());
        t.insert("description".into(), format!("the shrunk failures `surfbench hunt` found in {}", c.file.display()).into());
        if let Some(f) = src.get("formulas") {
            t.insert("formulas".into(), f.clone());
        }
        if let Some(tol) = src.get("tolerances") {
            t.insert("tolerances".into(), tol.clone());
        }
        let bases: Vec<String> = failing
            .iter()
            .filter_map(|r| c.surfaces.iter().find(|s| s.name.to_string() == r.surface).map(|s| s.name.base.clone()))
            .collect();
        let surfaces: Vec<toml::Value> = src
            .get("surface")
            .and_then(|v| v.as_array())
            .map(|a| {
                a.iter().filter(|s| s.get("name").and_then(|n| n.as_str()).is_some_and(|n| bases.iter().any(|b| b == n))).cloned().collect()
            })
            .unwrap_or_default();
        t.insert("surface".into(), toml::Value::Array(surfaces));
        if let Some(plugins) = src.get("plugin").and_then(|v| v.as_array()) {
            let folder = c.file.parent().map(|p| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())).unwrap_or_default();
            let fixed: Vec<toml::Value> = plugins
                .iter()
                .map(|p| {
                    let mut p = p.clone();
                    if let Some(lib) = p.get("library").and_then(|l| l.as_str()).map(|l| folder.join(l).display().to_string()) {
                        p.as_table_mut().map(|t| t.insert("library".into(), lib.into()));
                    }
                    p
                })
                .collect();
            t.insert("plugin".into(), toml::Value::Array(fixed));
        }
        let methods: Vec<String> = crate::numeric::unique(failing.iter().map(|r| r.method.clone()));
        let hex = |x: f64| toml::Value::String(crate::numeric::hexfloat::hex(x));
        let explicit: Vec<toml::Value> = failing
            .iter()
            .filter_map(|r| r.input)
            .map(|i| {
                let mut e = toml::Table::new();
                e.insert("origin".into(), toml::Value::Array(i.origin.iter().map(|x| hex(*x)).collect()));
                e.insert("dir".into(), toml::Value::Array(i.dir.iter().map(|x| hex(*x)).collect()));
                e.insert("t_min".into(), hex(i.t_min));
                e.insert("t_max".into(), hex(i.t_max));
                toml::Value::Table(e)
            })
            .collect();
        let mut rays = toml::Table::new();
        rays.insert("methods".into(), toml::Value::Array(methods.into_iter().map(toml::Value::String).collect()));
        rays.insert("explicit".into(), toml::Value::Array(explicit));
        t.insert("rays".into(), toml::Value::Table(rays));
        let text =
            format!("# Written by `surfbench hunt`: run it with `surfbench run` to reproduce each failure.\n{}", toml::to_string(&t)?);
        out.push((toml_name(rows, &c.name), text));
    }
    Ok(out)
}

/// The worst ratio against evaluations, one plot per case and surface, a series per method.
fn plots(dir: &Path, rows: &[HuntRow]) -> anyhow::Result<()> {
    use crate::report::plots::chart::{write, Chart, Series};
    let mut keys: Vec<(String, String)> = rows.iter().map(|r| (r.case.clone(), r.surface.clone())).collect();
    keys.dedup();
    for (case, surface) in keys {
        let series: Vec<Series> = rows
            .iter()
            .filter(|r| r.case == case && r.surface == surface && !r.trace.is_empty())
            .map(|r| Series { name: r.method.clone(), points: r.trace.iter().map(|(n, x)| (*n as f64, *x)).collect() })
            .collect();
        if series.is_empty() {
            continue;
        }
        let mut c = Chart::new(format!("hunt: {case}/{surface}"), "evaluations", "worst error / tolerance", series);
        c.log_x = true;
        c.thresholds.push((1.0, "fails above 1".into()));
        write(dir, &crate::rows::image::file_stem(&format!("hunt-{case}-{surface}")), &c)?;
    }
    Ok(())
}
