//! The work items of a run (`work.csv`, for `merge`) and the declared expectations
//! (`expect.csv`).

use crate::geom::surface::Modelled;
use crate::rows::fields::Subject;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// What one work item checks.
#[derive(Debug, Clone, PartialEq)]
pub enum WorkKind {
    /// One surface of a case, with the representations the case built for it.
    Surface {
        /// What the item is about.
        subject: Subject,
        /// The forms it models.
        modelled: Modelled,
    },
    /// A case's `[solvers]` section.
    Solvers,
    /// A case's `[[answer]]` list.
    Exercises,
}

/// One unit of work.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkItem {
    /// Position in the unsharded order.
    pub index: usize,
    /// The case.
    pub case: String,
    /// What kind of item it is.
    pub kind: WorkKind,
}

impl WorkItem {
    /// The `surface` column of the item's rows.
    pub fn subject(&self) -> Subject {
        match &self.kind {
            WorkKind::Surface { subject, .. } => subject.clone(),
            WorkKind::Solvers => Subject::Solvers,
            WorkKind::Exercises => Subject::Exercises,
        }
    }

    /// `case/surface`, what `--filter` matches.
    pub fn label(&self) -> String {
        format!("{}/{}", self.case, self.subject())
    }
}

pub(crate) const WORK_COLUMNS: [&str; 4] = ["index", "case", "surface", "modelled"];

#[derive(Serialize, Deserialize)]
struct Raw {
    index: usize,
    case: String,
    surface: String,
    modelled: String,
}

impl Serialize for WorkItem {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let modelled = match &self.kind {
            WorkKind::Surface { modelled, .. } => modelled.to_string(),
            WorkKind::Solvers => "solver families".into(),
            WorkKind::Exercises => "exercise checker".into(),
        };
        Raw { index: self.index, case: self.case.clone(), surface: self.subject().to_string(), modelled }.serialize(s)
    }
}

impl<'de> Deserialize<'de> for WorkItem {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<WorkItem, D::Error> {
        use serde::de::Error;
        let r = Raw::deserialize(d)?;
        let kind = match r.surface.parse::<Subject>().map_err(D::Error::custom)? {
            Subject::Solvers => WorkKind::Solvers,
            Subject::Exercises => WorkKind::Exercises,
            subject => WorkKind::Surface { subject, modelled: r.modelled.parse().map_err(D::Error::custom)? },
        };
        Ok(WorkItem { index: r.index, case: r.case, kind })
    }
}

pub(crate) const EXPECT_COLUMNS: [&str; 4] = ["case", "formula", "surface", "method"];
