//! Work items of cases with plugins run in a worker: this executable re-run as
//! `__worker --case FILE --item K --seed S` (K: the item's position among its case's items).
//! The worker loads the case, runs the item exactly as the parent would (the same code and
//! timing loops), and prints its rows as JSON on stdout. The parent waits at most the
//! plugin timeout; a worker that crashes, hangs or answers garbage costs that item only: it
//! becomes a failed row that says what happened (the signal, the timeout).

use crate::rows::image::{Image, ImageRow};
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::Path;
use std::time::{Duration, Instant};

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
        }))
    }
}

/// The worker's side: load the case, run its K-th item, return the JSON to print.
pub fn serve(case_file: &Path, k: usize, seed: u64) -> Result<String, String> {
    let case = crate::spec::load(case_file).map_err(|e| e.to_string())?;
    let cases = [case];
    let (item, job) = super::plan::all(&cases).into_iter().nth(k).ok_or_else(|| format!("{} has no work item {k}", case_file.display()))?;
    let out = super::execute::one(&item, job, seed, None);
    serde_json::to_string(&Wire::pack(&out)?).map_err(|e| e.to_string())
}

/// The parent's side: run item K of `case_file` in a worker; its check rows and the rest of
/// its output, or Err saying why it gave none.
pub fn call(exe: &Path, case_file: &Path, k: usize, seed: u64, timeout: Duration) -> Result<(Vec<crate::rows::Check>, super::execute::Output), String> {
    use std::os::unix::process::ExitStatusExt;
    let mut child = std::process::Command::new(exe)
        .arg("__worker")
        .arg("--case")
        .arg(case_file)
        .args(["--item", &k.to_string(), "--seed", &seed.to_string()])
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the plugin worker ({}): {e}", exe.display()))?;
    let mut stdout = child.stdout.take().ok_or("no stdout")?;
    let mut stderr = child.stderr.take().ok_or("no stderr")?;
    let reader = std::thread::spawn(move || {
        let mut v = vec![];
        let _ = stdout.read_to_end(&mut v);
        v
    });
    let err_reader = std::thread::spawn(move || {
        let mut v = vec![];
        let _ = stderr.read_to_end(&mut v);
        v
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("the plugin worker did not finish within the plugin timeout of {} s and was killed", timeout.as_secs_f64()));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let out = reader.join().unwrap_or_default();
    let err = err_reader.join().unwrap_or_default();
    if let Some(sig) = status.signal() {
        return Err(format!("the plugin worker died of {} (a crash in plugin code)", crate::plugin::signal_name(sig)));
    }
    if !status.success() {
        let last = String::from_utf8_lossy(&err).lines().last().unwrap_or("").to_string();
        return Err(format!("the plugin worker exited with {status}: {last}"));
    }
    let wire: Wire = serde_json::from_slice(&out).map_err(|e| format!("the plugin worker's answer is not readable: {e}"))?;
    wire.unpack()
}
