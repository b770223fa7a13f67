//! Capturing the [`Environment`] of a run (reads git and the host name; writes nothing).

use crate::rows::env::{rfc3339, Environment};
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let o = Command::new("git").args(args).stderr(std::process::Stdio::null()).output().ok()?;
    let s = String::from_utf8(o.stdout).ok()?.trim().to_string();
    (o.status.success() && !s.is_empty()).then_some(s)
}

fn env(k: &str) -> Option<String> {
    std::env::var(k).ok().filter(|v| !v.is_empty())
}

fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| env("HOSTNAME"))
        .unwrap_or_else(|| "unknown".into())
}

/// The peak resident set of this process so far, MB (`getrusage`).
pub fn peak_rss_mb() -> f64 {
    // SAFETY: a zeroed rusage is a valid value, which getrusage fills for this process.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: a pointer to our own local.
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) } != 0 {
        return f64::NAN;
    }
    u.ru_maxrss as f64 / 1024.0
}

/// The environment at the start of a run.
pub fn capture(seed: u64, shard: Option<(usize, usize)>) -> Environment {
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    Environment {
        date: rfc3339(now),
        commit: env("SURFBENCH_COMMIT")
            .or_else(|| env("GITHUB_SHA"))
            .or_else(|| git(&["rev-parse", "HEAD"]))
            .unwrap_or_else(|| "unknown".into()),
        branch: env("SURFBENCH_BRANCH")
            .or_else(|| env("GITHUB_REF_NAME"))
            .or_else(|| git(&["rev-parse", "--abbrev-ref", "HEAD"]))
            .unwrap_or_else(|| "unknown".into()),
        host: host(),
        version: env!("CARGO_PKG_VERSION").into(),
        seed,
        threads: rayon::current_num_threads(),
        run_seconds: 0.0,
        shard: shard.map(|(k, n)| format!("{k}/{n}")),
        peak_rss_mb: 0.0,
        reference: Default::default(),
        run_id: crate::rows::env::new_run_id(),
    }
}
