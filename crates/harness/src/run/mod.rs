//! The runner: cases → work items ([`plan`]), run in parallel with rayon in a deterministic
//! order, each inside `catch_unwind` so one failing item never stops the others
//! ([`execute`]); the rows are then judged against the expectations ([`expect`]).

pub mod env;
pub mod execute;
pub mod expect;
pub mod in_worker;
pub mod load;
pub mod output;
pub mod plan;
pub mod worker;

pub use expect::{outcome, Group, Outcome};
pub use load::load;
pub use plan::RunOptions;

use crate::rows::Results;
use crate::spec::Case;

/// Run the cases. `progress` is called with (done, total, label) as items finish.
pub fn run(cases: &[Case], opt: &RunOptions, progress: &(dyn Fn(usize, usize, &str) + Sync)) -> Results {
    let start = std::time::Instant::now();
    let before = crate::solver::reference::total();
    let env = env::capture(opt.seed, opt.shard);
    let all = plan::all(cases);
    let items_total = all.len();
    let jobs = plan::select(all, opt);
    let mut r = execute::execute(jobs, opt.seed, opt.plugin_timeout(), opt.spool.as_deref(), progress);
    r.expectations = cases.iter().flat_map(|c| c.expect_fail.iter().cloned()).collect();
    r.items_total = items_total;
    r.shard = opt.shard;
    r.cases_hash = {
        use sha2::Digest;
        let mut h = sha2::Sha256::new();
        for c in cases {
            h.update(c.name.as_bytes());
            h.update([0]);
            h.update(c.source_hash.as_bytes());
        }
        crate::numeric::hexfloat::bytes_hex(&h.finalize())
    };
    r.cases = cases.iter().map(|c| crate::rows::CaseRef { name: c.name.clone(), file: c.file.display().to_string() }).collect();
    let t = crate::solver::reference::total().since(&before);
    let by_source = std::mem::take(&mut r.reference);
    let reference = crate::rows::env::ReferenceUse {
        exact_only: crate::solver::reference::path() == crate::solver::reference::Path::Exact,
        filtered: t.decided,
        exact: t.exact,
        filtered_ns: t.decided_ns,
        exact_ns: t.exact_ns,
        undecided: crate::rows::env::Undecided::from_counts(&t.why),
        by_source,
    };
    r.env = crate::rows::env::Environment { run_seconds: start.elapsed().as_secs_f64(), peak_rss_mb: env::peak_rss_mb(), reference, ..env };
    r
}
