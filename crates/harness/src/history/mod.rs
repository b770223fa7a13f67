//! The run history (`reports/history.sqlite`): every recorded run with its environment,
//! totals, summary rows and timing rows, in SQLite (rusqlite, bundled). A run is written in
//! one transaction, so an interrupted record leaves no half run; the schema is versioned
//! (`PRAGMA user_version`) and migrated forward on open ([`schema`]). [`steps`] finds step
//! changes in a series of runs. The store (and SQLite) is built with the feature `history`;
//! without it the types, the step detector and the report's rendering of a history remain.

pub mod schema;
mod series;
pub mod steps;
#[cfg(feature = "history")]
mod store;
pub mod view;

pub use series::{RunInfo, Series, SeriesKind};
#[cfg(feature = "history")]
pub use store::Store;
