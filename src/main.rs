//! The `surfbench` command line.

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use surfbench::{case, report, tolerance};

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
    /// Run case files and write checks.csv, lecture.csv, findings.csv and report.md.
    ///
    /// Exit status: 0 when every check passes (declared expected failures excepted),
    /// 1 when a check fails or an expected failure starts passing, 2 for invalid input.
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
        /// No progress lines on stderr.
        #[arg(long)]
        quiet: bool,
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

fn run(paths: &[PathBuf], out: &Path, seed: u64, quiet: bool) -> ExitCode {
    let files = match collect(paths) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut cases = vec![];
    let mut bad = false;
    for f in &files {
        match case::load(f) {
            Ok(c) => {
                if let Some(prev) = cases.iter().find(|p: &&case::Case| p.name == c.name) {
                    eprintln!(
                        "error: {}: duplicate case name `{}` (also in {})",
                        f.display(),
                        c.name,
                        prev.file.display()
                    );
                    bad = true;
                } else {
                    cases.push(c);
                }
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
        eprintln!("error: no case files found in {paths:?}");
        return ExitCode::from(2);
    }
    let tty = std::io::stderr().is_terminal();
    let mut log = |msg: &str| {
        if !quiet {
            if tty {
                eprint!("\r\x1b[2K{msg}");
            } else {
                eprintln!("{msg}");
            }
        }
    };
    let result = report::run(&cases, seed, &mut log);
    if tty && !quiet {
        eprintln!();
    }
    if let Err(e) = report::write(out, &result) {
        eprintln!("error: writing {}: {e}", out.display());
        return ExitCode::from(2);
    }
    let fails = result.checks.iter().filter(|c| !c.pass).count();
    println!(
        "{} checks, {} fail; {} findings; report in {}",
        result.checks.len(),
        fails,
        result.findings.len(),
        out.display()
    );
    for (c, s, f) in &result.unexpected_failures {
        println!("FAIL {c} / {s} / {f}");
    }
    for (c, s, f) in &result.unexpected_passes {
        println!("EXPECTED FAILURE NOW PASSES {c} / {s} / {f}");
    }
    ExitCode::from(result.exit_code() as u8)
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
            quiet,
        } => run(&paths, &out, seed, quiet),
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
