//! The report directory: written to a temporary sibling and renamed over the target only
//! when complete (an interrupted run leaves the previous report intact), read back, and
//! merged from shards.

use crate::analysis::Analysis;
use crate::rows::embree::{EmbreeRow, COLUMNS as EMBREE_COLUMNS};
use crate::rows::image::{Image, ImageRow, IMAGE_COLUMNS};
use crate::rows::solver::{SolverRow, COLUMNS as SOLVER_COLUMNS};
use crate::rows::summary::SUMMARY_COLUMNS;
use crate::rows::timing::TIMING_COLUMNS;
use crate::rows::verdict::{FINDING_COLUMNS, LECTURE_COLUMNS};
use crate::rows::work::{EXPECT_COLUMNS, WORK_COLUMNS};
use crate::rows::{Check, Results, TimingRow, WorkItem, CHECK_COLUMNS};
use crate::spec::Expectation;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub fn write_csv<T: Serialize>(path: &Path, rows: &[T], header: &[&str]) -> anyhow::Result<()> {
    let mut w = csv::WriterBuilder::new().has_headers(!rows.is_empty()).from_path(path)?;
    if rows.is_empty() {
        w.write_record(header)?;
    }
    for r in rows {
        w.serialize(r)?;
    }
    w.flush()?;
    Ok(())
}

pub fn read_csv<T: for<'de> Deserialize<'de>>(path: &Path) -> anyhow::Result<Vec<T>> {
    let mut r = csv::Reader::from_path(path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let mut out = vec![];
    for (i, row) in r.deserialize().enumerate() {
        out.push(row.map_err(|e| anyhow::anyhow!("{}: line {}: {e}", path.display(), i + 2))?);
    }
    Ok(out)
}

fn read_images(dir: &Path) -> anyhow::Result<Vec<Image>> {
    let index = dir.join("images.csv");
    if !index.exists() {
        return Ok(vec![]);
    }
    let mut out = vec![];
    for r in read_csv::<ImageRow>(&index)? {
        let path = dir.join("images").join(format!("{}.png", r.file));
        let png = std::fs::read(&path).map_err(|e| anyhow::anyhow!("{}: {e} (listed in {})", path.display(), index.display()))?;
        out.push(Image {
            case: r.case,
            surface: r.surface,
            camera: r.camera,
            file: r.file,
            title: r.title,
            png,
        });
    }
    Ok(out)
}

fn write_images(dir: &Path, images: &[Image]) -> anyhow::Result<()> {
    let rows: Vec<ImageRow> = images.iter().map(ImageRow::from).collect();
    write_csv(&dir.join("images.csv"), &rows, &IMAGE_COLUMNS)?;
    if images.is_empty() {
        return Ok(());
    }
    let d = dir.join("images");
    std::fs::create_dir_all(&d)?;
    for i in images {
        std::fs::write(d.join(format!("{}.png", i.file)), &i.png)?;
    }
    crate::report::plots::legend::write(&d.join("legend.png"))
}

/// A row of `plots.csv`: which plot draws which series.
#[derive(Serialize)]
struct PlotRow {
    file: String,
    title: String,
    series: String,
}

/// `run.json`: the environment and the cases of a run.
#[derive(Serialize, Deserialize)]
struct RunFile {
    env: crate::rows::env::Environment,
    cases: Vec<crate::rows::CaseRef>,
}

/// Write every file of the report into `dir`.
fn write_files(dir: &Path, r: &Results, a: &Analysis) -> anyhow::Result<()> {
    write_csv(&dir.join("checks.csv"), &r.checks, &CHECK_COLUMNS)?;
    write_csv(&dir.join("lecture.csv"), &a.verdicts, &LECTURE_COLUMNS)?;
    write_csv(&dir.join("findings.csv"), &a.findings, &FINDING_COLUMNS)?;
    write_csv(&dir.join("timings.csv"), &r.timings, &TIMING_COLUMNS)?;
    write_csv(&dir.join("solvers.csv"), &r.solvers, &SOLVER_COLUMNS)?;
    write_csv(&dir.join("summary.csv"), &a.summary, &SUMMARY_COLUMNS)?;
    write_csv(&dir.join("work.csv"), &r.items, &WORK_COLUMNS)?;
    write_csv(&dir.join("expect.csv"), &r.expectations, &EXPECT_COLUMNS)?;
    std::fs::write(dir.join("run.json"), serde_json::to_string_pretty(&RunFile { env: r.env.clone(), cases: r.cases.clone() })?)?;
    std::fs::write(dir.join("summary.json"), crate::report::machine::summary_json(r, a))?;
    std::fs::write(dir.join("junit.xml"), crate::report::machine::junit(r, a))?;
    if let Some((base, regs)) = &a.regressions {
        write_csv(&dir.join("compare.csv"), regs, &crate::analysis::compare::COLUMNS)?;
        std::fs::write(dir.join("compare.md"), crate::report::markdown::render(&crate::report::sections::compare_doc(base, &dir.display().to_string(), regs)))?;
    }
    write_csv(&dir.join("embree.csv"), &r.embree, &EMBREE_COLUMNS)?;
    write_csv(&dir.join("pareto.csv"), &a.pareto, &crate::analysis::pareto::COLUMNS)?;
    write_csv(&dir.join("sweeps.csv"), &a.sweeps, &crate::analysis::sweeps::SWEEP_COLUMNS)?;
    write_images(dir, &r.images)?;
    let plots = crate::report::plots::write_all(&dir.join("plots"), r, a)?;
    let index: Vec<PlotRow> = plots
        .iter()
        .flat_map(|p| p.series.iter().map(move |s| PlotRow { file: p.file.clone(), title: p.title.clone(), series: s.clone() }))
        .collect();
    write_csv(&dir.join("plots.csv"), &index, &["file", "title", "series"])?;
    let doc = crate::report::sections::document(r, a, &plots);
    std::fs::write(dir.join("report.md"), crate::report::markdown::render(&doc))?;
    std::fs::write(dir.join("index.html"), crate::report::html::render(&doc))?;
    Ok(())
}

/// Write the report into `out`, atomically (temporary directory, then rename).
pub fn write(out: &Path, r: &Results, base: Option<&crate::analysis::compare::Comparison>) -> anyhow::Result<Analysis> {
    let a = Analysis::with_baseline(r, base);
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    let stem = out.file_name().and_then(|s| s.to_str()).unwrap_or("out");
    let tmp: PathBuf = parent.join(format!(".tmp-{stem}-{}", std::process::id()));
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp)?;
    }
    std::fs::create_dir_all(&tmp)?;
    if let Err(e) = write_files(&tmp, r, &a) {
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
    Ok(a)
}

/// Read a report directory back (for `surfbench merge`).
pub fn read(dir: &Path) -> anyhow::Result<Results> {
    let expect = dir.join("expect.csv");
    let run: RunFile = serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).map_err(|e| anyhow::anyhow!("{}: {e}", dir.join("run.json").display()))?)
        .map_err(|e| anyhow::anyhow!("{}: {e}", dir.join("run.json").display()))?;
    Ok(Results {
        env: run.env,
        cases: run.cases,
        items: read_csv::<WorkItem>(&dir.join("work.csv"))?,
        expectations: if expect.exists() { read_csv::<Expectation>(&expect)? } else { vec![] },
        checks: read_csv::<Check>(&dir.join("checks.csv"))?,
        timings: read_csv::<TimingRow>(&dir.join("timings.csv"))?,
        solvers: read_csv::<SolverRow>(&dir.join("solvers.csv"))?,
        embree: read_csv::<EmbreeRow>(&dir.join("embree.csv"))?,
        images: read_images(dir)?,
    })
}

/// Merge shard report directories into one: rows in the unsharded order (by work index).
pub fn merge(dirs: &[PathBuf]) -> anyhow::Result<Results> {
    let mut parts = vec![];
    for d in dirs {
        parts.push(read(d)?);
    }
    let mut items: Vec<(WorkItem, usize)> = vec![];
    for (p, r) in parts.iter().enumerate() {
        for it in &r.items {
            if items.iter().any(|(x, _)| x.index == it.index) {
                anyhow::bail!("work item {} ({}) appears in more than one shard", it.index, it.label());
            }
            items.push((it.clone(), p));
        }
    }
    items.sort_by_key(|(it, _)| it.index);
    let mut out = Results::default();
    // The merged environment: the first shard's, with the slowest shard's run time.
    if let Some(first) = parts.first() {
        out.env = first.env.clone();
        out.env.run_seconds = parts.iter().map(|p| p.env.run_seconds).fold(0.0, f64::max);
        out.env.shard = Some(format!("merged from {} shards", parts.len()));
        out.cases = first.cases.clone();
    }
    for r in &parts {
        for e in &r.expectations {
            if !out.expectations.contains(e) {
                out.expectations.push(e.clone());
            }
        }
    }
    for (it, p) in &items {
        let r = &parts[*p];
        let subject = it.subject();
        let (case, surface) = (it.case.as_str(), subject.to_string());
        out.checks.extend(r.checks.iter().filter(|c| c.case == case && c.subject == subject).cloned());
        match &it.kind {
            crate::rows::WorkKind::Solvers => out.solvers.extend(r.solvers.iter().filter(|s| s.case == case).cloned()),
            crate::rows::WorkKind::Exercises => {}
            crate::rows::WorkKind::Surface { .. } => {
                out.images.extend(r.images.iter().filter(|i| i.case == case && i.surface == surface).cloned());
                out.embree.extend(r.embree.iter().filter(|e| e.case == case && e.surface == surface).cloned());
                out.timings.extend(r.timings.iter().filter(|t| t.case == case && t.surface.to_string() == surface).cloned());
            }
        }
        out.items.push(it.clone());
    }
    Ok(out)
}
