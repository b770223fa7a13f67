//! The report directory: written to a temporary sibling and renamed over the target only
//! when complete (an interrupted run leaves the previous report intact), read back, and
//! merged from shards.

use crate::analysis::Analysis;
use crate::report::outdir::OutDir;
use crate::rows::embree::{EmbreeRow, COLUMNS as EMBREE_COLUMNS};
use crate::rows::image::{Image, ImageRow, IMAGE_COLUMNS};
use crate::rows::solver::{SolverRow, COLUMNS as SOLVER_COLUMNS};
use crate::rows::summary::SUMMARY_COLUMNS;
use crate::rows::timing::TIMING_COLUMNS;
use crate::rows::verdict::{FINDING_COLUMNS, LECTURE_COLUMNS};
use crate::rows::work::{EXPECT_COLUMNS, WORK_COLUMNS};
use crate::rows::{Check, Results, TimingRow, WorkItem};
use crate::spec::Expectation;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Write `rows` to `path` as CSV with `header` (the header alone when there are none).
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

/// The rows of a report's `checks.csv`, one at a time: (line, row or what is wrong with it).
pub fn check_rows(dir: &Path) -> anyhow::Result<impl Iterator<Item = (usize, Result<Check, String>)>> {
    let path = dir.join("checks.csv");
    let r = csv::Reader::from_path(&path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(r.into_deserialize::<Check>()
        .enumerate()
        .map(move |(i, row)| (i + 2, row.map_err(|e| format!("{}: line {}: {e}", path.display(), i + 2)))))
}

pub(crate) fn read_csv<T: for<'de> Deserialize<'de>>(path: &Path) -> anyhow::Result<Vec<T>> {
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
        if !crate::report::manifest::safe_stem(&r.file) {
            anyhow::bail!("{}: image file `{}` is not a plain file name (letters, digits, `._-@=`); refused", index.display(), r.file);
        }
        let path = dir.join("images").join(format!("{}.png", r.file));
        let png = std::fs::read(&path).map_err(|e| anyhow::anyhow!("{}: {e} (listed in {})", path.display(), index.display()))?;
        out.push(Image { case: r.case, surface: r.surface, camera: r.camera, file: r.file, title: r.title, png });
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

/// `run.json`: the environment, the cases and the manifest of a report folder.
#[derive(Serialize, Deserialize)]
pub struct RunFile {
    /// Where and how the run happened.
    pub env: crate::rows::env::Environment,
    /// The cases run.
    pub cases: Vec<crate::rows::CaseRef>,
    /// The files written, with their checksums.
    pub manifest: crate::report::manifest::Manifest,
}

pub use crate::report::outdir::SPOOL;

/// Write every file of the report into `dir`.
fn write_files(dir: &Path, r: &Results, a: &Analysis, hist: Option<&crate::history::view::View>) -> anyhow::Result<()> {
    r.checks.write_csv(&dir.join("checks.csv")).map_err(|e| anyhow::anyhow!(e))?;
    // The spooled parts are in checks.csv now.
    if dir.join(SPOOL).exists() {
        std::fs::remove_dir_all(dir.join(SPOOL))?;
    }
    write_csv(&dir.join("lecture.csv"), &a.verdicts, &LECTURE_COLUMNS)?;
    write_csv(&dir.join("findings.csv"), &a.findings, &FINDING_COLUMNS)?;
    write_csv(&dir.join("timings.csv"), &r.timings, &TIMING_COLUMNS)?;
    write_csv(&dir.join("solvers.csv"), &r.solvers, &SOLVER_COLUMNS)?;
    write_csv(&dir.join("summary.csv"), &a.summary, &SUMMARY_COLUMNS)?;
    write_csv(&dir.join("work.csv"), &r.items, &WORK_COLUMNS)?;
    write_csv(&dir.join("expect.csv"), &r.expectations, &EXPECT_COLUMNS)?;
    std::fs::write(dir.join("summary.json"), crate::report::json::summary_json(r, a))?;
    crate::report::columns::write(dir)?;
    std::fs::write(dir.join("junit.xml"), crate::report::machine::junit(r, a))?;
    if let Some((base, regs)) = &a.regressions {
        let changes = crate::analysis::compare::Changes { regressions: regs.clone(), improvements: a.improvements.clone() };
        write_csv(&dir.join("compare.csv"), &changes.all(), &crate::analysis::compare::COLUMNS)?;
        std::fs::write(
            dir.join("compare.md"),
            crate::report::markdown::render(&crate::report::sections::compare_doc(base, &dir.display().to_string(), &changes)),
        )?;
    }
    write_csv(&dir.join("embree.csv"), &r.embree, &EMBREE_COLUMNS)?;
    write_csv(&dir.join("plugins.csv"), &r.plugin_output, &crate::rows::PLUGIN_OUTPUT_COLUMNS)?;
    let by_source: Vec<_> = r.env.reference.by_source.iter().map(|u| u.csv_row()).collect();
    write_csv(&dir.join("reference.csv"), &by_source, &crate::rows::env::REFERENCE_COLUMNS)?;
    write_csv(&dir.join("pareto.csv"), &a.pareto, &crate::analysis::pareto::COLUMNS)?;
    write_csv(&dir.join("sweeps.csv"), &a.sweeps, &crate::analysis::sweeps::SWEEP_COLUMNS)?;
    write_images(dir, &r.images)?;
    let plots = crate::report::plots::write_all(&dir.join("plots"), r, a)?;
    if let Some(v) = hist {
        crate::report::plots::trend::for_view(&dir.join("plots"), v)?;
    }
    let index: Vec<PlotRow> = plots
        .iter()
        .flat_map(|p| p.series.iter().map(move |s| PlotRow { file: p.file.clone(), title: p.title.clone(), series: s.clone() }))
        .collect();
    write_csv(&dir.join("plots.csv"), &index, &["file", "title", "series"])?;
    let doc = crate::report::sections::document(r, a, &plots, hist);
    std::fs::write(dir.join("report.md"), crate::report::markdown::render(&doc))?;
    std::fs::write(dir.join("index.html"), crate::report::html::render(&doc))?;
    let images: Vec<String> = r.images.iter().map(|i| i.file.clone()).collect();
    let manifest =
        crate::report::manifest::make(dir, &r.cases_hash, r.env.seed, r.shard, r.items_total, &images).map_err(|e| anyhow::anyhow!(e))?;
    std::fs::write(dir.join("run.json"), serde_json::to_string_pretty(&RunFile { env: r.env.clone(), cases: r.cases.clone(), manifest })?)?;
    Ok(())
}

/// Write the report into the claimed folder `out`: into a temporary sibling, then swapped in.
pub fn write(out: &OutDir, r: &Results, base: Option<&crate::analysis::compare::Comparison>) -> anyhow::Result<Analysis> {
    write_recorded(out, r, base, None)
}

/// [`write`], and record the run in the history database `history` (when given): the run is
/// inserted, the report (with its History section) is written and swapped in, and only then
/// is the insertion committed. A failure or a kill anywhere before leaves the history as it was.
pub fn write_recorded(
    out: &OutDir,
    r: &Results,
    base: Option<&crate::analysis::compare::Comparison>,
    history: Option<&Path>,
) -> anyhow::Result<Analysis> {
    let a = Analysis::with_baseline(r, base);
    let files = |hist: Option<&crate::history::view::View>| -> Result<(), String> {
        let tmp = out.temp()?;
        if let Err(e) = write_files(&tmp, r, &a, hist).and_then(|_| out.replace(&tmp).map_err(|e| anyhow::anyhow!(e))) {
            out.abandon(Some(&tmp));
            return Err(e.to_string());
        }
        Ok(())
    };
    match history {
        None => files(None).map_err(|e| anyhow::anyhow!(e))?,
        #[cfg(not(feature = "history"))]
        Some(db) => anyhow::bail!(
            "{}: this surfbench was built without the `history` feature (SQLite); build it with the default features to record runs",
            db.display()
        ),
        #[cfg(feature = "history")]
        Some(db) => {
            let mut store = crate::history::Store::open(db).map_err(|e| anyhow::anyhow!(e))?;
            store
                .record_then(r, &a, |s| {
                    let v = crate::history::view::view(s, HISTORY_RUNS)?;
                    files(Some(&v))
                })
                .map_err(|e| anyhow::anyhow!(e))?;
        }
    }
    Ok(a)
}

/// Runs listed in the report's History section.
pub const HISTORY_RUNS: usize = 20;

/// Read `run.json` of a report folder.
pub fn read_run(dir: &Path) -> Result<RunFile, String> {
    let p = dir.join("run.json");
    let text =
        std::fs::read_to_string(&p).map_err(|e| format!("{}: {e} (is {} a surfbench report folder?)", p.display(), dir.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))
}

/// Read a report directory back (for `surfbench merge`), all but its check rows, which
/// [`check_rows`] reads as a stream. Every file is checked against the folder's manifest first.
pub fn read(dir: &Path) -> anyhow::Result<Results> {
    let expect = dir.join("expect.csv");
    let run = read_run(dir).map_err(|e| anyhow::anyhow!(e))?;
    crate::report::manifest::verify(dir, &run.manifest).map_err(|e| anyhow::anyhow!(e))?;
    Ok(Results {
        env: run.env,
        cases: run.cases,
        cases_hash: run.manifest.cases_hash.clone(),
        shard: run.manifest.shard,
        items_total: run.manifest.items_total,
        items: read_csv::<WorkItem>(&dir.join("work.csv"))?,
        expectations: if expect.exists() { read_csv::<Expectation>(&expect)? } else { vec![] },
        checks: Default::default(),
        timings: read_csv::<TimingRow>(&dir.join("timings.csv"))?,
        solvers: read_csv::<SolverRow>(&dir.join("solvers.csv"))?,
        embree: read_csv::<EmbreeRow>(&dir.join("embree.csv"))?,
        images: read_images(dir)?,
        // Older shards have no plugins.csv.
        plugin_output: if dir.join("plugins.csv").exists() { read_csv(&dir.join("plugins.csv"))? } else { vec![] },
        // In run.json's environment (`env.reference.by_source`).
        reference: vec![],
    })
}
