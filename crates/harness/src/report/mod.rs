//! The report: the directory of CSV files, plots, `report.md` and `index.html` ([`dir`]);
//! one document model ([`doc`], built by [`sections`]) rendered to Markdown and HTML; plots.

pub mod columns;
pub mod dir;
pub mod doc;
pub mod html;
pub mod hunt;
pub mod json;
pub mod machine;
pub mod manifest;
pub mod markdown;
pub mod merge;
pub mod outdir;
pub mod plots;
pub mod sections;

pub use dir::{read, write};
pub use merge::merge;
pub use outdir::{FolderKind, OutDir};
