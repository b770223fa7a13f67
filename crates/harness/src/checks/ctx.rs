//! [`CheckCtx`]: the context every check row is built in — the case, the subject (surface
//! or section), the seed, the case's tolerance overrides and formula filter. Rows get their
//! pass from their metric ([`Metric::passes`]).

use crate::geom::formula::Formula;
use crate::inputs::seed::rng_for;
use crate::rows::{Check, CheckTable, Input, Label, MethodId, Metric, Oracle, Subject, Value};
use crate::spec::names::SweepTag;
use crate::spec::Case;
use crate::tolerance::Tolerance;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

/// One measured value, before it becomes a row.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The `formula` column.
    pub label: Label,
    /// The `method` column.
    pub method: MethodId,
    /// The `oracle` column.
    pub oracle: Oracle,
    /// The sample's index.
    pub sample: usize,
    /// The metric.
    pub metric: Metric,
    /// The error in that metric.
    pub error: f64,
    /// The tolerance used (after the case's override, see [`CheckCtx::tol`]).
    pub tolerance: f64,
    /// The value measured.
    pub value: Value,
    /// The reference value.
    pub reference: Value,
    /// The sweep the input belongs to.
    pub sweep: Option<SweepTag>,
    /// The exact inputs.
    pub input: Input,
}

/// Which intersection methods a work item runs: all, only the built-in ones (the parent of
/// the plugin workers), or one plugin method alone (its worker).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Select {
    #[default]
    /// Every method.
    All,
    /// The built-in methods only.
    BuiltIn,
    /// One plugin method alone, by name.
    Only(String),
}

impl Select {
    /// Does the item run `m`?
    pub fn keeps(&self, m: &crate::intersect::Method) -> bool {
        match self {
            Select::All => true,
            Select::BuiltIn => m.plugin().is_none(),
            Select::Only(name) => m.name() == *name,
        }
    }

    /// Does the item run the built-in checks (formulas, Embree, images, vacuous families)?
    pub fn keeps_builtins(&self) -> bool {
        !matches!(self, Select::Only(_))
    }
}

/// The context of the checks of one work item.
pub struct CheckCtx<'a> {
    /// The case's name.
    pub case: &'a str,
    /// What the rows are about.
    pub subject: Subject,
    /// The run seed mixed with the case's seed.
    pub seed: u64,
    overrides: &'a BTreeMap<String, f64>,
    formulas: &'a [Formula],
    /// The case's `[[plugin]]` names (their methods join the ray defaults).
    pub plugins: &'a [String],
    /// Which intersection methods run.
    pub select: Select,
    /// Where the rows go: memory, or the work item's spool part ([`CheckCtx::spool_to`]).
    rows: CheckTable,
    /// The certified reference's use, per input family ([`CheckCtx::count_reference`]).
    reference: Vec<crate::rows::env::SourceUse>,
}

impl<'a> CheckCtx<'a> {
    /// The context of one work item of `case`, with its seed from the run's.
    pub fn new(case: &'a Case, subject: Subject, run_seed: u64) -> CheckCtx<'a> {
        CheckCtx {
            case: &case.name,
            subject,
            seed: run_seed ^ case.seed,
            overrides: &case.tolerances,
            formulas: &case.formulas,
            plugins: &case.plugin_names,
            select: Select::All,
            rows: CheckTable::in_memory(),
            reference: vec![],
        }
    }

    /// Count what the certified reference did for one input family of this item (summed
    /// with the family's earlier counts).
    pub fn count_reference(&mut self, source: crate::rows::env::SourceKind, family: String, t: &crate::solver::reference::Tally) {
        if t.calls() == 0 {
            return;
        }
        let row = crate::rows::env::SourceUse::new(self.case, &self.subject.to_string(), source, family, t);
        match self.reference.iter_mut().find(|r| r.source == row.source && r.family == row.family) {
            Some(r) => r.add(&row),
            None => self.reference.push(row),
        }
    }

    /// The counts of [`CheckCtx::count_reference`] so far (taken out).
    pub fn take_reference(&mut self) -> Vec<crate::rows::env::SourceUse> {
        std::mem::take(&mut self.reference)
    }

    /// Send this item's rows to the spool part `path` as they are made, instead of memory.
    pub fn spool_to(mut self, path: &std::path::Path) -> CheckCtx<'a> {
        self.rows = CheckTable::spooled(path);
        self
    }

    /// The RNG of one input stream of this subject (`stream` is `""` for its samples).
    pub fn rng(&self, stream: &str) -> ChaCha8Rng {
        let case = if stream.is_empty() { self.case.to_string() } else { format!("{}/{stream}", self.case) };
        rng_for(self.seed, &case, &self.subject.to_string())
    }

    /// The value of tolerance `t`, or the case's override of it.
    pub fn tol(&self, t: Tolerance) -> f64 {
        crate::spec::tol(self.overrides, t).value
    }

    /// Does the case check `f` (all formulas when it lists none)?
    pub fn wants(&self, f: Formula) -> bool {
        self.formulas.is_empty() || self.formulas.contains(&f)
    }

    /// Add a row; its pass follows its metric.
    pub fn push(&mut self, m: Measured) {
        self.rows.push(Check {
            case: self.case.to_string(),
            subject: self.subject.clone(),
            label: m.label,
            method: m.method,
            oracle: m.oracle,
            sample: m.sample,
            metric: m.metric,
            error: m.error,
            tolerance: m.tolerance,
            pass: m.metric.judge(m.error, m.tolerance),
            value: m.value,
            reference: m.reference,
            sweep: m.sweep,
            input: m.input,
        });
    }

    /// A row saying this work item (or part of it) could not run, with the reason.
    pub fn failed(&mut self, why: String) {
        self.failed_with("panic", why)
    }

    /// A failed row for the whole item: `what` says what failed (`panic`, `worker`).
    pub fn failed_with(&mut self, what: &str, why: String) {
        self.push(Measured {
            label: Label::Run,
            method: MethodId::None,
            oracle: Oracle::None,
            sample: 0,
            metric: Metric::Panic,
            error: f64::INFINITY,
            tolerance: 0.0,
            value: Value::Text(format!("{what}: {why}")),
            reference: Value::text(""),
            sweep: None,
            input: Input::None,
        });
    }

    /// A failed row for one method of the item (a plugin whose worker crashed, hung or exited).
    pub fn method_failed(&mut self, label: Label, method: &str, why: String) {
        self.push(Measured {
            label,
            method: MethodId::named(method.to_string()),
            oracle: Oracle::None,
            sample: 0,
            metric: Metric::Panic,
            error: f64::INFINITY,
            tolerance: 0.0,
            value: Value::Text(format!("worker: {why}")),
            reference: Value::text(""),
            sweep: None,
            input: Input::None,
        });
    }

    /// A row saying a bounded search or iteration gave up, with why.
    pub fn gave_up(&mut self, label: Label, why: String) {
        self.push(Measured {
            label,
            method: MethodId::None,
            oracle: Oracle::None,
            sample: 0,
            metric: Metric::GaveUp,
            error: f64::INFINITY,
            tolerance: 0.0,
            value: Value::Text(format!("gave up: {why}")),
            reference: Value::text(""),
            sweep: None,
            input: Input::None,
        });
    }

    /// A row saying nothing the case asks for applies to this subject.
    pub fn nothing_checked(&mut self, why: String) {
        self.push(Measured {
            label: Label::Run,
            method: MethodId::None,
            oracle: Oracle::None,
            sample: 0,
            metric: Metric::NothingChecked,
            error: f64::INFINITY,
            tolerance: 0.0,
            value: Value::Text(why),
            reference: Value::text(""),
            sweep: None,
            input: Input::None,
        });
    }

    /// Add rows built elsewhere.
    pub fn extend(&mut self, rows: Vec<Check>) {
        rows.into_iter().for_each(|c| self.rows.push(c));
    }

    /// The rows built.
    pub fn rows(self) -> CheckTable {
        self.rows
    }

    /// How many rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// No rows yet.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}
