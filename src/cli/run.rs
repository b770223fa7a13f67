//! `surfbench run` and `surfbench merge`.

use super::usage;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use surfbench::rows::Results;

pub struct RunArgs {
    pub paths: Vec<PathBuf>,
    pub out: PathBuf,
    pub seed: u64,
    pub shard: Option<String>,
    pub filter: Option<String>,
    pub threads: Option<usize>,
    pub quiet: bool,
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard `{s}`: accepted is K/N with 1 ≤ K ≤ N, e.g. 1/4");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

pub fn run(a: RunArgs) -> u8 {
    let shard = match a.shard.as_deref().map(parse_shard).transpose() {
        Ok(s) => s,
        Err(e) => return usage(e),
    };
    let filter = match a.filter.as_deref().map(glob::Pattern::new).transpose() {
        Ok(f) => f,
        Err(e) => return usage(format!("--filter: {e}")),
    };
    if a.threads == Some(0) {
        return usage("--threads 0: accepted is 1 or more");
    }
    let cases = match surfbench::load_cases(&a.paths) {
        Ok(c) => c,
        Err(surfbench::Error::Cases(errors)) => {
            for e in errors {
                eprintln!("error: {e}");
            }
            eprintln!("no case was run and no report was written: fix the input above");
            return 2;
        }
        Err(e) => return usage(e),
    };
    if let Some(n) = a.threads {
        if rayon::ThreadPoolBuilder::new().num_threads(n).build_global().is_err() {
            return usage("could not start the worker threads");
        }
    }
    let opt = surfbench::RunOptions {
        seed: a.seed,
        shard,
        filter,
    };
    let tty = std::io::stderr().is_terminal();
    let bar = (!a.quiet && tty).then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
        b
    });
    let progress = |done: usize, total: usize, label: &str| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
            b.set_message(label.to_string());
        } else if !a.quiet {
            eprintln!("[{done}/{total}] {label}");
        }
    };
    let result = surfbench::run::run(&cases, &opt, &progress);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    finish(&a.out, &result)
}

pub fn merge(dirs: &[PathBuf], out: &Path) -> u8 {
    match surfbench::report::merge(dirs) {
        Ok(r) => finish(out, &r),
        Err(e) => usage(e),
    }
}

fn finish(out: &Path, result: &Results) -> u8 {
    let outcome = match surfbench::write_report(out, result) {
        Ok(o) => o,
        Err(e) => return usage(e),
    };
    let fails = result.checks.iter().filter(|c| !c.pass).count();
    println!("{} checks, {} fail; report in {}", result.checks.len(), fails, out.display());
    for g in &outcome.unexpected_failures {
        println!("FAIL {g}");
    }
    for g in &outcome.unexpected_passes {
        println!("EXPECTED FAILURE NOW PASSES {g}");
    }
    outcome.exit_code() as u8
}
