//! The keys rows are matched by, typed: a summary row's [`GroupKey`], a timing row's
//! [`TimingKey`], and a [`SeriesKey`] (either one) for `compare` and the history. Each is
//! written as text only at the edge ([`std::fmt::Display`]: the `key` column of compare.csv,
//! the history's `--filter` glob, a plot title); nothing parses that text back.
//!
//! Keys order by their text, field by field, so every table keyed by them keeps the order
//! of the names users read (a metric by its name, not by its place in the enum).

use crate::geom::formula::Formula;
use crate::rows::{Label, MethodId, Metric, Oracle, RayFamily};
use crate::spec::names::SurfaceName;
use std::cmp::Ordering;

/// The key of a summary row and of the check groups it sums up: case, formula, method,
/// oracle and metric. A baseline and a recorded run hold each key once.
#[derive(Debug, Clone)]
pub struct GroupKey {
    /// The case.
    pub case: String,
    /// The `formula` column.
    pub label: Label,
    /// The `method` column.
    pub method: MethodId,
    /// The `oracle` column.
    pub oracle: Oracle,
    /// The metric.
    pub metric: Metric,
}

impl GroupKey {
    /// The key of a group of check rows.
    pub fn of_group(g: &crate::rows::table::Group) -> GroupKey {
        GroupKey { case: g.case.clone(), label: g.label, method: g.method.clone(), oracle: g.oracle, metric: g.metric }
    }

    /// The fields as their names, in order (what keys compare by).
    fn names(&self) -> (&str, String, String, &'static str, &'static str) {
        (&self.case, self.label.to_string(), self.method.to_string(), self.oracle.name(), self.metric.name())
    }
}

impl std::fmt::Display for GroupKey {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{} | {} | {} | {} | {}", self.case, self.label, self.method, self.oracle, self.metric)
    }
}

/// The key of a timing row: case, formula, surface, method, ray family, and which of the
/// rows with those five it is (a method timed beside each of several plugins, in the same
/// loop as each, has one row per item, in item order; the k-th is `occurrence` k, from 1).
#[derive(Debug, Clone)]
pub struct TimingKey {
    /// The case.
    pub case: String,
    /// The formula.
    pub formula: Formula,
    /// The surface.
    pub surface: SurfaceName,
    /// The ray method.
    pub method: String,
    /// The ray family.
    pub family: RayFamily,
    /// Which row of these five it is, from 1.
    pub occurrence: usize,
}

impl TimingKey {
    /// The key of the first row of these five fields.
    pub fn of_row(t: &crate::rows::TimingRow) -> TimingKey {
        TimingKey {
            case: t.case.clone(),
            formula: t.formula,
            surface: t.surface.clone(),
            method: t.method.clone(),
            family: t.family,
            occurrence: 1,
        }
    }

    /// The keys of `rows`, in order, each unique: the k-th row of the same five fields is
    /// occurrence k, so base and new are compared occurrence by occurrence and a repeated
    /// row can never stand in for another.
    pub fn of_rows(rows: &[crate::rows::TimingRow]) -> Vec<TimingKey> {
        let mut seen: std::collections::BTreeMap<TimingKey, usize> = Default::default();
        rows.iter()
            .map(|t| {
                let first = TimingKey::of_row(t);
                let n = seen.entry(first.clone()).or_default();
                *n += 1;
                TimingKey { occurrence: *n, ..first }
            })
            .collect()
    }

    fn names(&self) -> (&str, &'static str, String, &str, String, usize) {
        (&self.case, self.formula.label(), self.surface.to_string(), &self.method, self.family.to_string(), self.occurrence)
    }
}

impl std::fmt::Display for TimingKey {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{} | {} | {} | {} | {}", self.case, self.formula.label(), self.surface, self.method, self.family)?;
        if self.occurrence > 1 {
            write!(f, " #{}", self.occurrence)?;
        }
        Ok(())
    }
}

/// A summary row's key or a timing row's: what one line of compare.csv, or one series of
/// the history, is about.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum SeriesKey {
    /// A summary row's.
    Error(GroupKey),
    /// A timing row's.
    Time(TimingKey),
}

impl SeriesKey {
    /// The formula's column text and the method's, what `history trend` groups plots by.
    pub fn formula_method(&self) -> (String, String) {
        match self {
            SeriesKey::Error(k) => (k.label.to_string(), k.method.to_string()),
            SeriesKey::Time(k) => (k.formula.label().to_string(), k.method.clone()),
        }
    }

    /// The rest of the key, what names one series in a plot of one (formula, method):
    /// case, oracle and metric, or case, surface and family.
    pub fn series_name(&self) -> String {
        match self {
            SeriesKey::Error(k) => format!("{} {} {}", k.case, k.oracle, k.metric),
            SeriesKey::Time(k) => format!("{} {} {}", k.case, k.surface, k.family),
        }
    }
}

impl std::fmt::Display for SeriesKey {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            SeriesKey::Error(k) => k.fmt(f),
            SeriesKey::Time(k) => k.fmt(f),
        }
    }
}

/// Equality, hash and order by the fields' names (see the module's doc).
macro_rules! by_names {
    ($t:ty) => {
        impl PartialEq for $t {
            fn eq(&self, o: &Self) -> bool {
                self.names() == o.names()
            }
        }
        impl Eq for $t {}
        impl std::hash::Hash for $t {
            fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
                self.names().hash(h)
            }
        }
        impl PartialOrd for $t {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for $t {
            fn cmp(&self, o: &Self) -> Ordering {
                self.names().cmp(&o.names())
            }
        }
    };
}
by_names!(GroupKey);
by_names!(TimingKey);

#[cfg(test)]
mod tests {
    use super::*;

    fn key(method: &str, metric: Metric) -> GroupKey {
        GroupKey {
            case: "c".into(),
            label: Label::Formula(Formula::parse("3.1").unwrap()),
            method: MethodId::from(method),
            oracle: Oracle::Certified,
            metric,
        }
    }

    #[test]
    fn keys_are_written_once_and_order_by_their_names() {
        let k = key("quartic-fast", Metric::parse("rel").unwrap());
        assert_eq!(k.to_string(), "c | 3.1 | quartic-fast | certified | rel");
        // A method name that is a prefix of another sorts first, as in the text.
        assert!(key("a", Metric::parse("rel").unwrap()) < key("a-b", Metric::parse("rel").unwrap()));
        let mut names: Vec<&str> = Metric::ALL.iter().map(|m| m.name()).collect();
        names.sort();
        let mut keys: Vec<GroupKey> = Metric::ALL.iter().map(|m| key("m", *m)).collect();
        keys.sort();
        assert_eq!(keys.iter().map(|k| k.metric.name()).collect::<Vec<_>>(), names);
    }

    #[test]
    fn repeated_timing_rows_get_occurrences() {
        let row = crate::rows::TimingRow {
            case: "c".into(),
            formula: Formula::parse("3.1").unwrap(),
            surface: SurfaceName::plain("s"),
            method: "m".into(),
            n: 1,
            ns_median: 1.0,
            ns_p10: 1.0,
            ns_p90: 1.0,
            family: RayFamily::Random,
            rounds: [f64::NAN; crate::rows::timing::ROUNDS],
        };
        let keys = TimingKey::of_rows(&[row.clone(), row]);
        assert_eq!(keys[0].to_string(), "c | 3.1 | s | m | random");
        assert_eq!(keys[1].to_string(), "c | 3.1 | s | m | random #2");
        assert_ne!(keys[0], keys[1]);
    }
}
