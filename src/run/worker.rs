//! Work items of cases with plugins run in a worker: this executable re-run as
//! `__worker --case FILE --item K --seed S` (K: the item's position among its case's items).
//! The worker loads the case, runs the item exactly as the parent would (the same code and
//! timing loops), and writes its rows as JSON on descriptor 3 (its stdout and stderr are the
//! plugin's, captured). The parent waits at most the plugin timeout; a worker that crashes,
//! hangs, exits or answers garbage costs only the plugin method it ran: that becomes a
//! failed row that says what happened (the signal, the timeout).

use crate::rows::image::{Image, ImageRow};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Duration;

/// The rows of one item, as they cross the pipe: each table as its CSV text.
#[derive(Serialize, Deserialize, Default)]
pub struct Wire {
    pub checks: String,
    pub timings: String,
    pub solvers: String,
    pub embree: String,
    pub images: Vec<(ImageRow, String)>,
}

fn csv_text<T: Serialize>(rows: &[T]) -> Result<String, String> {
    let mut w = csv::Writer::from_writer(vec![]);
    for r in rows {
        w.serialize(r).map_err(|e| e.to_string())?;
    }
    String::from_utf8(w.into_inner().map_err(|e| e.to_string())?).map_err(|e| e.to_string())
}

fn csv_rows<T: for<'de> Deserialize<'de>>(text: &str) -> Result<Vec<T>, String> {
    csv::Reader::from_reader(text.as_bytes()).deserialize().map(|r| r.map_err(|e| e.to_string())).collect()
}

fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

fn unhex(s: &str) -> Result<Vec<u8>, String> {
    (0..s.len() / 2)
        .map(|i| u8::from_str_radix(s.get(2 * i..2 * i + 2).ok_or("odd hex")?, 16).map_err(|e| e.to_string()))
        .collect()
}

impl Wire {
    pub fn pack(o: &super::execute::Output) -> Result<Wire, String> {
        Ok(Wire {
            checks: csv_text(o.checks.all().ok_or("a worker keeps its rows in memory")?)?,
            timings: csv_text(&o.timings)?,
            solvers: csv_text(&o.solvers)?,
            embree: csv_text(&o.embree)?,
            images: o.images.iter().map(|i| (ImageRow::from(i), hex(&i.png))).collect(),
        })
    }

    /// The item's check rows, and the rest of its output (its `checks` left empty).
    pub fn unpack(self) -> Result<(Vec<crate::rows::Check>, super::execute::Output), String> {
        let mut images = vec![];
        for (r, png) in self.images {
            images.push(Image {
                case: r.case,
                surface: r.surface,
                camera: r.camera,
                file: r.file,
                title: r.title,
                png: unhex(&png)?,
            });
        }
        let checks = csv_rows(&self.checks)?;
        Ok((checks, super::execute::Output {
            checks: Default::default(),
            timings: csv_rows(&self.timings)?,
            solvers: csv_rows(&self.solvers)?,
            embree: csv_rows(&self.embree)?,
            images,
            plugin_output: vec![],
        }))
    }
}

/// The worker's side: load the case, run its K-th item (only the plugin method `method`
/// when given, else only its built-in methods' rows are left to the parent), return the
/// JSON of its rows.
pub fn serve(case_file: &Path, k: usize, seed: u64, method: Option<String>) -> Result<String, String> {
    let case = crate::spec::load(case_file).map_err(|e| e.to_string())?;
    let cases = [case];
    let (item, job) = super::plan::all(&cases).into_iter().nth(k).ok_or_else(|| format!("{} has no work item {k}", case_file.display()))?;
    let select = method.map_or(crate::checks::ctx::Select::All, crate::checks::ctx::Select::Only);
    let out = super::execute::one(&item, job, seed, None, &select);
    serde_json::to_string(&Wire::pack(&out)?).map_err(|e| e.to_string())
}

/// What a worker printed to its stdout and stderr (the plugin's own output).
#[derive(Debug, Clone, Default)]
pub struct Said {
    pub stdout: crate::plugin::child::Captured,
    pub stderr: crate::plugin::child::Captured,
}

/// The parent's side: run item K of `case_file` (or its plugin method `method` alone) in a
/// worker; its check rows and the rest of its output, or Err saying why it gave none, with
/// what the worker printed either way.
pub fn call(exe: &Path, case_file: &Path, k: usize, seed: u64, timeout: Duration, method: Option<&str>) -> (Result<(Vec<crate::rows::Check>, super::execute::Output), String>, Said) {
    let (k, seed) = (k.to_string(), seed.to_string());
    let mut args: Vec<&std::ffi::OsStr> = vec!["__worker".as_ref(), "--case".as_ref(), case_file.as_os_str(), "--item".as_ref(), k.as_ref(), "--seed".as_ref(), seed.as_ref()];
    if let Some(m) = method {
        args.extend(["--method".as_ref(), std::ffi::OsStr::new(m)]);
    }
    let f = match crate::plugin::child::run(exe, &args, timeout) {
        Ok(f) => f,
        Err(e) => return (Err(format!("the plugin worker {e}")), Said::default()),
    };
    let said = Said { stdout: f.stdout.clone(), stderr: f.stderr.clone() };
    if let Some(why) = f.failure("the plugin worker") {
        return (Err(why), said);
    }
    let r = serde_json::from_slice::<Wire>(&f.wire).map_err(|e| format!("the plugin worker's answer is not readable: {e}")).and_then(Wire::unpack);
    (r, said)
}
