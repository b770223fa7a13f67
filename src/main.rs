//! The `surfbench` command line.

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use surfbench::{spec as case, report, tolerance};

#[derive(Parser)]
#[command(
    name = "surfbench",
    version,
    about = "Verify and benchmark the surface formulas of 'Surfaces I - The General Theory'"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run case files and write checks.csv, summary.csv, lecture.csv, findings.csv,
    /// timings.csv, solvers.csv, sweeps.csv, pareto.csv, embree.csv, images.csv, work.csv,
    /// plots/, images/, report.md and index.html into DIR.
    ///
    /// Exit status: 0 when every check passes (declared expected failures excepted),
    /// 1 when a check fails or an expected failure starts passing, 2 for invalid input
    /// or usage (then nothing is written).
    Run {
        /// Case files or directories (searched recursively for *.toml).
        #[arg(default_value = "cases")]
        paths: Vec<PathBuf>,
        /// Output directory, replaced atomically.
        #[arg(long, default_value = "reports/latest")]
        out: PathBuf,
        /// Seed mixed into every case's own seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Run a deterministic 1/N of the work items (K in 1..=N), e.g. 2/4.
        #[arg(long)]
        shard: Option<String>,
        /// Run only work items whose `case/surface` matches this glob, e.g. 'torus/*'.
        #[arg(long)]
        filter: Option<String>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// No progress output on stderr.
        #[arg(long)]
        quiet: bool,
    },
    /// Join shard outputs (`run --shard K/N`) into one report, in the unsharded order.
    Merge {
        /// Shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Compare a report with a baseline; write compare.md and compare.csv into NEW_DIR.
    ///
    /// Regressions: new failures, max errors grown past --error-factor, median
    /// intersection times grown past --time-factor, and summary rows that disappeared.
    /// Exit status 1 on any regression, 2 on unreadable input.
    Compare {
        base_dir: PathBuf,
        new_dir: PathBuf,
        #[arg(long, default_value_t = 10.0)]
        error_factor: f64,
        #[arg(long, default_value_t = 20.0)]
        time_factor: f64,
    },
    /// Check a student's answer to one of the lecture's exercises (`exercise list` lists them).
    ///
    /// `surfbench exercise ID --answer 'EXPR'` prints `correct` (exit 0) or `incorrect`
    /// with one counterexample (exit 1); an answer that cannot be parsed or uses an unknown
    /// name exits 2 with the position and the allowed names. `--explain` prints the
    /// reference, the equivalence and what is evaluated. For the "show that" exercises 1b
    /// and 6 no answer is needed: the statement is tested as printed (exit 0 if it holds,
    /// 1 if it fails). Expressions: + - * / ^, unary minus, parentheses, [a, b, c], cross,
    /// dot, norm, sqrt, sin, cos, tan, exp, ln, pi; at most 2000 characters and 64 levels.
    Exercise {
        /// Exercise id, or `list`.
        id: String,
        #[arg(long, allow_hyphen_values = true)]
        answer: Option<String>,
        #[arg(long)]
        explain: bool,
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
    /// Print the tolerance table with the reason for each entry.
    Tolerances,
    /// Print the registered root solvers, one name per line.
    Solvers,
    /// Solve a polynomial: `surfbench solve --solver NAME -- c_n ... c_0` (highest power first).
    ///
    /// Prints CSV `solver,re,im` on stdout, one row per root found (im = 0 for real roots).
    /// `--solver all` runs every solver that applies to the degree. Exit status 2 for a
    /// non-numeric or non-finite coefficient, all-zero coefficients, a polynomial whose
    /// degree drops to 0, an unknown solver, or a solver that does not support the degree.
    Solve {
        /// A name from `surfbench solvers`, or `all`.
        #[arg(long)]
        solver: String,
        /// Coefficients c_n ... c_0, highest power first (after `--`).
        #[arg(allow_hyphen_values = true, required = true, num_args = 1..)]
        coeffs: Vec<String>,
    },
}

fn solve_cmd(solver: &str, coeffs: &[String]) -> ExitCode {
    use surfbench::solver::{by_name, registry, trim};
    let mut c = vec![];
    for (i, s) in coeffs.iter().enumerate() {
        match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => c.push(v),
            Ok(v) => {
                eprintln!("error: coefficient #{} (`{s}`) is not finite ({v}); accepted are finite numbers", i + 1);
                return ExitCode::from(2);
            }
            Err(_) => {
                eprintln!("error: coefficient #{} (`{s}`) is not a number; accepted are finite decimal numbers such as -1.5e3", i + 1);
                return ExitCode::from(2);
            }
        }
    }
    c.reverse(); // lowest power first
    let trimmed = match trim(&c) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if trimmed.len() == 1 {
        eprintln!("error: the leading coefficients are zero and the degree drops to 0 (a non-zero constant has no roots)");
        return ExitCode::from(2);
    }
    let degree = trimmed.len() - 1;
    let chosen: Vec<&dyn surfbench::solver::Solver> = if solver == "all" {
        registry()
            .iter()
            .copied()
            .filter(|s| s.supports(degree))
            .collect()
    } else {
        match by_name(solver) {
            Some(s) => vec![s],
            None => {
                let names: Vec<&str> = registry().iter().map(|s| s.name()).collect();
                eprintln!(
                    "error: unknown solver `{solver}`; accepted: all, {}",
                    names.join(", ")
                );
                return ExitCode::from(2);
            }
        }
    };
    if chosen.is_empty() {
        eprintln!("error: no registered solver supports degree {degree}");
        return ExitCode::from(2);
    }
    let mut out = String::from("solver,re,im\n");
    for s in chosen {
        match s.solve(trimmed) {
            Ok(r) => {
                for x in &r.real {
                    out.push_str(&format!("{},{x:e},0\n", s.name()));
                }
                for (re, im) in &r.complex {
                    out.push_str(&format!("{},{re:e},{im:e}\n", s.name()));
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
    }
    print!("{out}");
    ExitCode::SUCCESS
}

fn collect(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    fn walk(p: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| format!("{}: cannot read directory: {e}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .collect();
            entries.sort();
            for e in entries {
                if e.is_dir() || e.extension().is_some_and(|x| x == "toml") {
                    walk(&e, out)?;
                }
            }
            Ok(())
        } else if p.is_file() {
            out.push(p.to_path_buf());
            Ok(())
        } else {
            Err(format!("{}: no such file or directory", p.display()))
        }
    }
    let mut out = vec![];
    for p in paths {
        walk(p, &mut out)?;
    }
    Ok(out)
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard `{s}`: accepted is K/N with 1 ≤ K ≤ N, e.g. 1/4");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

#[allow(clippy::too_many_arguments)]
fn run(
    paths: &[PathBuf],
    out: &Path,
    seed: u64,
    shard: Option<String>,
    filter: Option<String>,
    threads: Option<usize>,
    quiet: bool,
) -> ExitCode {
    let usage = |m: String| {
        eprintln!("error: {m}");
        ExitCode::from(2)
    };
    let shard = match shard.as_deref().map(parse_shard).transpose() {
        Ok(s) => s,
        Err(e) => return usage(e),
    };
    let filter = match filter.as_deref().map(glob::Pattern::new).transpose() {
        Ok(f) => f,
        Err(e) => return usage(format!("--filter: {e}")),
    };
    if threads == Some(0) {
        return usage("--threads 0: accepted is 1 or more".into());
    }
    let files = match collect(paths) {
        Ok(f) => f,
        Err(e) => return usage(e),
    };
    let mut cases: Vec<case::Case> = vec![];
    let mut bad = false;
    let mut surfaces: std::collections::BTreeMap<String, String> = Default::default();
    for f in &files {
        match case::load(f) {
            Ok(c) => {
                if let Some(prev) = cases.iter().find(|p| p.name == c.name) {
                    eprintln!(
                        "error: {}: duplicate case name `{}` (also in {})",
                        f.display(),
                        c.name,
                        prev.file.display()
                    );
                    bad = true;
                    continue;
                }
                for m in &c.surfaces {
                    if let Some(other) = surfaces.insert(m.name.clone(), c.name.clone()) {
                        eprintln!("error: {}: surface name `{}` is also used by case `{other}`; surface names key lecture.csv and must be unique in a run", f.display(), m.name);
                        bad = true;
                    }
                }
                cases.push(c);
            }
            Err(e) => {
                eprintln!("error: {e}");
                bad = true;
            }
        }
    }
    if bad {
        eprintln!("no case was run and no report was written: fix the input above");
        return ExitCode::from(2);
    }
    if cases.is_empty() {
        return usage(format!("no case files found in {paths:?}"));
    }
    if let Some(n) = threads {
        if rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .is_err()
        {
            return usage("could not start the worker threads".into());
        }
    }
    let opt = surfbench::run::RunOptions {
        seed,
        shard,
        filter,
    };
    let tty = std::io::stderr().is_terminal();
    let bar = (!quiet && tty).then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let progress = |done: usize, total: usize, label: &str| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
            b.set_message(label.to_string());
        } else if !quiet {
            eprintln!("[{done}/{total}] {label}");
        }
    };
    let result = surfbench::run::run(&cases, &opt, &progress);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    finish(out, &result)
}

fn finish(out: &Path, result: &surfbench::run::Report) -> ExitCode {
    let outcome = match report::write(out, result) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: writing {}: {e}", out.display());
            return ExitCode::from(2);
        }
    };
    let fails = result.checks.iter().filter(|c| !c.pass).count();
    println!(
        "{} checks, {} fail; {} findings; report in {}",
        result.checks.len(),
        fails,
        result.findings.len(),
        out.display()
    );
    for (c, s, f) in &outcome.unexpected_failures {
        println!("FAIL {c} / {s} / {f}");
    }
    for (c, s, f) in &outcome.unexpected_passes {
        println!("EXPECTED FAILURE NOW PASSES {c} / {s} / {f}");
    }
    ExitCode::from(outcome.exit_code() as u8)
}

fn exercise_cmd(id: &str, answer: Option<&str>, explain: bool, seed: u64) -> ExitCode {
    use surfbench::exercise::{check, explain as explain_text, Verdict, EXERCISES};
    if id == "list" {
        for (i, s) in EXERCISES {
            println!("{i}\t{s}");
        }
        return ExitCode::SUCCESS;
    }
    if explain {
        return match explain_text(id) {
            Some(t) => {
                println!("{t}");
                ExitCode::SUCCESS
            }
            None => {
                eprintln!(
                    "error: unknown exercise `{id}`; accepted: {}",
                    EXERCISES.iter().map(|e| e.0).collect::<Vec<_>>().join(", ")
                );
                ExitCode::from(2)
            }
        };
    }
    match check(id, answer, seed) {
        Ok(Verdict::Correct) => {
            println!("correct");
            ExitCode::SUCCESS
        }
        Ok(Verdict::Incorrect {
            point,
            expected,
            got,
        }) => {
            println!(
                "incorrect\ncounterexample: {point}\nexpected: {expected}\nstudent's value: {got}"
            );
            ExitCode::from(1)
        }
        Ok(Verdict::Statement { holds, report }) => {
            println!("{}\n{report}", if holds { "holds" } else { "fails" });
            ExitCode::from(if holds { 0 } else { 1 })
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn compare_cmd(base: &Path, new: &Path, ef: f64, tf: f64) -> ExitCode {
    if !(ef >= 1.0 && tf >= 1.0) {
        eprintln!("error: --error-factor and --time-factor must be numbers ≥ 1");
        return ExitCode::from(2);
    }
    let regs = match surfbench::analysis::compare::compare(base, new, ef, tf) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let md = surfbench::analysis::compare::markdown(base, new, &regs, ef, tf);
    let write = || -> anyhow::Result<()> {
        std::fs::write(new.join("compare.md"), &md)?;
        let mut w = csv::Writer::from_path(new.join("compare.csv"))?;
        w.write_record(["kind", "key", "base", "new"])?;
        for r in &regs {
            w.serialize(r)?;
        }
        w.flush()?;
        Ok(())
    };
    if let Err(e) = write() {
        eprintln!("error: writing into {}: {e}", new.display());
        return ExitCode::from(2);
    }
    print!("{md}");
    if regs.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli.cmd {
        Cmd::Run {
            paths,
            out,
            seed,
            shard,
            filter,
            threads,
            quiet,
        } => run(&paths, &out, seed, shard, filter, threads, quiet),
        Cmd::Merge { dirs, out } => match report::merge(&dirs) {
            Ok(r) => finish(&out, &r),
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
        Cmd::Compare {
            base_dir,
            new_dir,
            error_factor,
            time_factor,
        } => compare_cmd(&base_dir, &new_dir, error_factor, time_factor),
        Cmd::Exercise {
            id,
            answer,
            explain,
            seed,
        } => exercise_cmd(&id, answer.as_deref(), explain, seed),
        Cmd::Solvers => {
            for s in surfbench::solver::registry() {
                println!("{}", s.name());
            }
            ExitCode::SUCCESS
        }
        Cmd::Solve { solver, coeffs } => solve_cmd(&solver, &coeffs),
        Cmd::Tolerances => {
            for t in tolerance::TABLE {
                println!(
                    "{}\t{:e}\t{}",
                    t.name,
                    t.value,
                    t.reason.split_whitespace().collect::<Vec<_>>().join(" ")
                );
            }
            ExitCode::SUCCESS
        }
    }
}
