//! The run history (`reports/history.sqlite`): every recorded run with its environment,
//! totals, summary rows and timing rows, in SQLite (rusqlite, bundled). A run is written in
//! one transaction, so an interrupted record leaves no half run; the schema is versioned
//! (`PRAGMA user_version`) and migrated forward on open ([`schema`]). [`steps`] finds step
//! changes in a series of runs.

pub mod schema;
pub mod steps;
mod store;
pub mod view;

pub use store::{RunInfo, Series, SeriesKind, Store};
