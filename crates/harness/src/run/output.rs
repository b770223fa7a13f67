//! What one work item produces ([`Output`]), and its wire form between a plugin worker and
//! the parent ([`Wire`]: each table as its CSV text, PNG bytes in hex).

use crate::numeric::hexfloat::{bytes_hex, hex_bytes};
use crate::rows::image::{Image, ImageRow};
use crate::rows::{CheckTable, PluginOutput, TimingRow};
use serde::{Deserialize, Serialize};

/// What one work item produced.
#[derive(Default)]
pub struct Output {
    /// The check rows.
    pub checks: CheckTable,
    /// The intersection timings.
    pub timings: Vec<TimingRow>,
    /// The root-solver rows.
    pub solvers: Vec<crate::rows::solver::SolverRow>,
    /// The Embree oracle's rows.
    pub embree: Vec<crate::rows::embree::EmbreeRow>,
    /// The error images.
    pub images: Vec<crate::rows::image::Image>,
    /// What plugins printed.
    pub plugin_output: Vec<PluginOutput>,
    /// The certified reference's use per input family (this process's calls only).
    pub reference: Vec<crate::rows::env::SourceUse>,
}

/// The rows of one item, as they cross the pipe: each table as its CSV text.
#[derive(Serialize, Deserialize, Default)]
pub struct Wire {
    /// `checks.csv`'s rows, as CSV.
    pub checks: String,
    /// `timings.csv`'s rows, as CSV.
    pub timings: String,
    /// `solvers.csv`'s rows, as CSV.
    pub solvers: String,
    /// `embree.csv`'s rows, as CSV.
    pub embree: String,
    /// The images: their rows and their PNGs in base64.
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

impl Wire {
    pub(crate) fn pack(o: &Output) -> Result<Wire, String> {
        Ok(Wire {
            checks: csv_text(o.checks.all().ok_or("a worker keeps its rows in memory")?)?,
            timings: csv_text(&o.timings)?,
            solvers: csv_text(&o.solvers)?,
            embree: csv_text(&o.embree)?,
            images: o.images.iter().map(|i| (ImageRow::from(i), bytes_hex(&i.png))).collect(),
        })
    }

    /// The item's check rows, and the rest of its output (its `checks` left empty).
    pub fn unpack(self) -> Result<(Vec<crate::rows::Check>, Output), String> {
        let mut images = vec![];
        for (r, png) in self.images {
            images.push(Image { case: r.case, surface: r.surface, camera: r.camera, file: r.file, title: r.title, png: hex_bytes(&png)? });
        }
        let checks = csv_rows(&self.checks)?;
        Ok((
            checks,
            Output {
                checks: Default::default(),
                timings: csv_rows(&self.timings)?,
                solvers: csv_rows(&self.solvers)?,
                embree: csv_rows(&self.embree)?,
                images,
                plugin_output: vec![],
                reference: vec![],
            },
        ))
    }
}
