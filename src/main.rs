//! The `surfbench` command line: arguments only. Each subcommand is a function in `cli/`
//! that calls the library and returns an exit status (0 ok, 1 a check failed, 2 bad input).

mod cli;

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// `surfbench run --reference`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Reference {
    Filtered,
    Exact,
}

#[derive(Parser)]
#[command(name = "surfbench", version, about = "Verify and benchmark the surface formulas of 'Surfaces I - The General Theory'")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
    /// Colour the PASS, FAIL, REGRESSION and EXPECTED FAILURE NOW PASSES words on stdout:
    /// `auto` when stdout is a terminal and NO_COLOR is unset or empty, `always`, `never`.
    #[arg(long, value_enum, default_value_t = clap::ColorChoice::Auto, global = true, value_name = "WHEN")]
    color: clap::ColorChoice,
}

/// How `run` and `merge` judge and announce the report.
#[derive(Args)]
struct ReportOpts {
    /// Compare with this baseline report (its summary.csv, timings.csv): regressions are in
    /// the verdict at the top of the report, in compare.md and compare.csv, and exit 1.
    #[arg(long, value_name = "DIR")]
    baseline: Option<PathBuf>,
    /// A max error grown more than this factor is a regression (with --baseline).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    error_factor: f64,
    /// A median intersection time grown more than this factor is a regression (rows of at
    /// least 16 rays only).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    time_factor: f64,
    /// What to print on stdout: a summary line per finding (text), or summary.json (json).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// Record the run in this history database (SQLite; created when absent) and add a
    /// History section to the report; `make report` uses reports/history.sqlite.
    #[arg(long, value_name = "FILE")]
    history: Option<PathBuf>,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Text,
    Json,
}

impl ReportOpts {
    fn into_args(self) -> cli::run::ReportArgs {
        cli::run::ReportArgs {
            baseline: self.baseline,
            error_factor: self.error_factor,
            time_factor: self.time_factor,
            json: self.format == Format::Json,
            history: self.history,
        }
    }
}

/// How `exercise ID` / `exercise check ID` checks an answer.
#[derive(Args)]
struct CheckOpts {
    /// The answer to check, in the checker's expression language (e.g. 'cross(dD(s), v)').
    #[arg(long, allow_hyphen_values = true)]
    answer: Option<String>,
    /// Print the reference answer, the equivalence and what is evaluated.
    #[arg(long)]
    explain: bool,
    /// Seed of the random instances (curves, points) the answer is evaluated on.
    #[arg(short, long, default_value_t = 0)]
    seed: u64,
}

/// `surfbench exercise …`.
#[derive(Subcommand)]
enum ExerciseCmd {
    /// List the exercises with their statements.
    #[command(after_help = "Example:\n  surfbench exercise list")]
    List,
    /// Check one answer (the same as `exercise ID --answer …`).
    #[command(
        after_help = "Examples:\n  surfbench exercise check 2 --answer 'cross(dD(s), v)'\n  surfbench exercise check 4 --explain\n  surfbench exercise check 1b"
    )]
    Check {
        /// The exercise id (`exercise list` lists them).
        id: String,
        #[command(flatten)]
        check: CheckOpts,
    },
    /// Grade a class: a CSV with columns student, exercise, answer; DIR gets grades.csv,
    /// gradescope/<student>.json and summary.md.
    #[command(
        after_help = "Example (class.csv: student,exercise,answer):\n  surfbench exercise grade class.csv -o grades && cat grades/summary.md"
    )]
    Grade {
        /// The submissions CSV (one row per line).
        file: PathBuf,
        /// The grades folder (replaced whole; never one that is not a grades folder).
        #[arg(short, long, value_name = "DIR", default_value = "grades")]
        out: PathBuf,
        /// Seed of the random instances the answers are evaluated on.
        #[arg(short, long, default_value_t = 0)]
        seed: u64,
    },
}

#[derive(Subcommand)]
enum Cmd {
    /// Run case files and write the report (the verdict first) into --out.
    ///
    /// The report folder gets index.html and report.md (the verdict
    /// first), summary.json, junit.xml, checks.csv, summary.csv, lecture.csv, findings.csv,
    /// timings.csv, solvers.csv, sweeps.csv, pareto.csv, embree.csv, images.csv, work.csv,
    /// expect.csv, plugins.csv (what plugins printed), reference.csv (the certified reference per input family), columns.csv (every column's unit), run.json, plots/ (indexed in plots.csv), images/, and with --baseline
    /// compare.md, compare.csv. An empty file .surfbench-report marks the folder as
    /// surfbench's: --out refuses a non-empty folder without it.
    ///
    /// Exit status: 0 when every check passes (declared expected failures excepted) and
    /// nothing regressed, 1 when a check fails, an expected failure starts passing or a
    /// baseline row regressed, 2 for invalid input or usage (then nothing is written).
    #[command(
        after_help = "Examples:\n  surfbench run                                   # every case in cases/, into reports/latest\n  surfbench run cases/lecture/torus.toml -o /tmp/torus\n  surfbench run --filter 'torus/*' -j 2 -q\n  surfbench run --baseline reports/baseline --format json > summary.json\n  surfbench run --shard 1/2 -o shard1 && surfbench run --shard 2/2 -o shard2"
    )]
    Run {
        /// Case files or directories (searched recursively for *.toml).
        #[arg(default_value = "cases")]
        paths: Vec<PathBuf>,
        /// Output directory, replaced atomically.
        #[arg(short, long, default_value = "reports/latest")]
        out: PathBuf,
        /// Seed mixed into every case's own seed.
        #[arg(short, long, default_value_t = 0)]
        seed: u64,
        /// Run a deterministic 1/N of the work items (K in 1..=N), e.g. 2/4.
        #[arg(long)]
        shard: Option<String>,
        /// Run only work items whose `case/surface` matches this glob, e.g. 'torus/*'.
        #[arg(long)]
        filter: Option<String>,
        /// Worker threads (default: all cores; at most 256, a larger number is capped with a warning).
        #[arg(short = 'j', long, allow_negative_numbers = true)]
        threads: Option<i64>,
        /// No progress output on stderr.
        #[arg(short, long)]
        quiet: bool,
        /// Seconds a work item of a case with [[plugin]]s may take (each runs in a worker
        /// process, killed past this and reported as a failed row).
        #[arg(long, default_value_t = 60.0, value_name = "SECONDS", allow_negative_numbers = true)]
        plugin_timeout: f64,
        /// The certified reference: `filtered` (floating-point candidates certified by exact
        /// signs, the exact path where that cannot decide) or `exact` (the exact path only, to
        /// cross-check; the same answers, slower).
        #[arg(long, value_enum, default_value_t = Reference::Filtered)]
        reference: Reference,
        #[command(flatten)]
        report: ReportOpts,
    },
    /// Search each surface × ray method for its worst ray; shrink failures to a repro.
    ///
    /// For every surface with [rays] and every ray method of the cases (plugins included),
    /// a search from the case's explicit rays and rays of every class maximises error /
    /// tolerance over the ray's own check rows against the certified reference (∞ for a
    /// wrong hit count or a broken plugin contract). A ray that fails (ratio > 1) is shrunk
    /// (fewest significand bits, zeros, exponents toward 1) while it still fails. --out gets
    /// hunt.csv, hunt.md, hunt.toml (the shrunk failures as explicit rays: `surfbench run
    /// hunt.toml` reproduces each) and plots/ (the worst ratio against evaluations). The
    /// result depends on --seed, not on --threads. Exit status: 0 when no item fails, 1 when
    /// one fails that its case does not declare in expect_fail, 2 for invalid input (then
    /// nothing is written).
    #[command(
        after_help = "Examples:\n  surfbench hunt cases/lecture/rays.toml -o hunt\n  surfbench hunt my-plugin.toml --budget 5000 --seed 3\n  surfbench run hunt/hunt.toml -o repro          # reproduce what it found\n  surfbench hunt cases --filter 'rays/ray-torus' --format json"
    )]
    Hunt {
        /// Case files or directories (searched recursively for *.toml).
        #[arg(default_value = "cases")]
        paths: Vec<PathBuf>,
        /// Output directory, replaced atomically.
        #[arg(short, long, default_value = "hunt")]
        out: PathBuf,
        /// Seed of every item's search (with the item's name).
        #[arg(short, long, default_value_t = 0)]
        seed: u64,
        /// Evaluations per work item (seeds included; the shrinking's are extra).
        #[arg(long, default_value_t = surfbench::hunt::DEFAULT_BUDGET)]
        budget: usize,
        /// Hunt only surfaces whose `case/surface` matches this glob, e.g. 'torus/*'.
        #[arg(long)]
        filter: Option<String>,
        /// Worker threads (default: all cores; the result does not depend on it).
        #[arg(short = 'j', long, allow_negative_numbers = true)]
        threads: Option<i64>,
        /// Seconds one plugin method's whole hunt may take (in its own child process).
        #[arg(long, default_value_t = 600.0, value_name = "SECONDS", allow_negative_numbers = true)]
        plugin_timeout: f64,
        /// What to print on stdout: the failures and a summary line (text), or JSON.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// No progress output on stderr.
        #[arg(short, long)]
        quiet: bool,
    },
    /// Join shard outputs (`run --shard K/N`) into one report, in the unsharded order.
    #[command(
        after_help = "Example:\n  surfbench merge shard1 shard2 -o merged --baseline reports/baseline --history reports/history.sqlite"
    )]
    Merge {
        /// Shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged report folder (the same rules as `run --out`: a new, empty or surfbench
        /// report folder, replaced whole).
        #[arg(short, long, value_name = "DIR")]
        out: PathBuf,
        #[command(flatten)]
        report: ReportOpts,
    },
    /// Compare a report with a baseline; write compare.md and compare.csv into NEW_DIR.
    ///
    /// Regressions: new failures, max errors grown past --error-factor, median
    /// intersection times grown past --time-factor (when the U-test on the rounds says so),
    /// and summary rows that disappeared. Improvements: fewer failures, errors shrunk past
    /// the factor, speedups past the factor. Exit status 1 on any regression, 2 on
    /// unreadable input.
    #[command(
        after_help = "Examples:\n  surfbench compare reports/baseline reports/latest\n  surfbench compare reports/baseline reports/latest --format md\n  surfbench compare old new --error-factor 4 --time-factor 2"
    )]
    Compare {
        /// The baseline report folder (its summary.csv; timings.csv when present).
        base_dir: PathBuf,
        /// The new report folder; compare.md and compare.csv are written into it.
        new_dir: PathBuf,
        /// A max error grown more than this factor is a regression.
        #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
        error_factor: f64,
        /// A median intersection time grown more than this factor is a regression, shrunk
        /// more an improvement (rows of at least 16 rays only, and only when the U-test on
        /// the rows' 8 round medians gives p < 0.05).
        #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
        time_factor: f64,
        /// What to print: an aligned plain-text table (text), compare.md (md), or the JSON
        /// of summary.json's `regressions` member (json).
        #[arg(long, value_enum, default_value_t = cli::compare::Format::Text)]
        format: cli::compare::Format,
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
    ///
    /// `surfbench exercise grade SUBMISSIONS.csv [--out DIR] [--seed N]` grades a class: the
    /// CSV has columns student, exercise, answer; DIR (default `grades`) gets grades.csv
    /// (student, exercise, verdict, score, feedback), gradescope/<student>.json (Gradescope's
    /// results.json) and summary.md (per exercise, the counts and the wrong answers grouped
    /// into classes with what each computes). A bad row is an `invalid` grade naming its line.
    #[command(
        args_conflicts_with_subcommands = true,
        after_help = "Examples:\n  surfbench exercise list\n  surfbench exercise 2 --answer 'cross(dD(s), v)'\n  surfbench exercise check 5a --answer '[0.5, 1, 2]'\n  surfbench exercise grade class.csv --out grades"
    )]
    Exercise {
        #[command(subcommand)]
        cmd: Option<ExerciseCmd>,
        /// The exercise id (as `exercise check ID`; `exercise list` lists them).
        id: Option<String>,
        #[command(flatten)]
        check: CheckOpts,
    },
    /// The run history: list, show, record, trend and steps over a history database.
    #[cfg(feature = "history")]
    #[command(
        after_help = "Examples:\n  surfbench history list\n  surfbench history show latest\n  surfbench history steps --filter '*torus*'\n  surfbench history trend -o reports/trend\n  surfbench history --db nightly.sqlite record reports/latest"
    )]
    History {
        /// The history database.
        #[arg(long, default_value = "reports/history.sqlite", value_name = "FILE", global = true)]
        db: PathBuf,
        #[command(subcommand)]
        cmd: HistoryCmd,
    },
    /// A web page where students check answers to the exercises, and its JSON API
    /// (`POST /api/check` with {"exercise","answer","seed"}, returning
    /// {"verdict","feedback","counterexample"}). Localhost only unless --bind says otherwise;
    /// bodies over 64 KiB get 413; each check is capped at 10 s, 4 run at once.
    #[cfg(feature = "serve")]
    #[command(
        after_help = "Examples:\n  surfbench serve                     # http://127.0.0.1:8080/\n  surfbench serve --port 0 --reveal\n  curl -s localhost:8080/api/check -d '{\"exercise\":\"2\",\"answer\":\"cross(dD(s), v)\"}' -H 'content-type: application/json'"
    )]
    Serve {
        /// The TCP port (0: any free port; the address is printed).
        #[arg(long, default_value_t = 8080)]
        port: u16,
        /// The address to listen on; beyond 127.0.0.1 the page is reachable from other
        /// machines (a warning is printed: there is no authentication).
        #[arg(long, default_value = "127.0.0.1")]
        bind: String,
        /// Show each exercise's reference answer with every verdict (default: only after a
        /// correct answer).
        #[arg(long)]
        reveal: bool,
    },
    /// Print the tolerance table with the reason for each entry.
    #[command(after_help = "Example:\n  surfbench tolerances | grep -i torus")]
    Tolerances,
    /// Print the registered root solvers, one name per line.
    #[command(after_help = "Example:\n  surfbench solvers")]
    Solvers,
    /// Solve a polynomial: `surfbench solve --solver NAME -- c_n ... c_0` (highest power first).
    ///
    /// Prints CSV `solver,re,im` on stdout, one row per root found (im = 0 for real roots).
    /// `--solver all` runs every solver that applies to the degree, each with at least one
    /// line: one that found no root gets `NAME,,` (empty re and im), one that fails gets
    /// `NAME,error,"message"`, and the others still run; and the exit status is 0
    /// whenever the input was valid. Exit status 2 for a non-numeric or non-finite
    /// coefficient, all-zero coefficients, a polynomial whose degree drops to 0 or exceeds
    /// 100, an unknown solver, or a solver that does not support the degree (nothing is
    /// printed); with one named solver, 1 when it gave up (it did not converge, or a root
    /// lies outside the f64 range): its reason is on stderr. A root is never printed as NaN
    /// or ±inf.
    #[command(
        after_help = "Examples:\n  surfbench solve --solver quartic-fast -- 1 0 -5 0 4      # x⁴ − 5x² + 4\n  surfbench solve --solver all -- 1 -3 3 -1\n  surfbench solve --solver sturm-bisect -- 0x1p0 -0x1.8p1 0x1p1"
    )]
    Solve {
        /// A name from `surfbench solvers`, or `all`.
        #[arg(long)]
        solver: String,
        /// Coefficients c_n ... c_0, highest power first: decimals (negative ones too) or hex
        /// floats (a negative hex float after `--`).
        #[arg(allow_negative_numbers = true, required = true, num_args = 1..)]
        coeffs: Vec<String>,
    },
    /// Print the JSON Schema of summary.json (also docs/summary.schema.json).
    #[command(after_help = "Example:\n  surfbench schema > summary.schema.json")]
    Schema,
    /// Print a shell completion script.
    #[command(
        after_help = "Examples:\n  surfbench completions bash > ~/.local/share/bash-completion/completions/surfbench\n  surfbench completions zsh > ~/.zfunc/_surfbench"
    )]
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Write the man pages (surfbench.1 and one per subcommand, e.g. surfbench-run.1) into a folder.
    #[command(after_help = "Examples:\n  surfbench man -o build/man && man build/man/surfbench-run.1\n  make man")]
    Man {
        /// The folder the pages are written into (created when absent).
        #[arg(short, long, value_name = "DIR", default_value = "build/man")]
        out: PathBuf,
    },
}

#[cfg(feature = "history")]
#[derive(Subcommand)]
enum HistoryCmd {
    /// The recorded runs, newest first, with commit and totals.
    #[command(after_help = "Example:\n  surfbench history --db reports/history.sqlite list")]
    List,
    /// One run: its environment, totals and failing summary rows.
    #[command(after_help = "Examples:\n  surfbench history show latest\n  surfbench history show 12")]
    Show {
        /// A run id from `history list`, or `latest`.
        run: String,
    },
    /// Record a report folder (written by `run` or `merge`) as a run.
    #[command(after_help = "Example:\n  surfbench history --db nightly.sqlite record reports/latest")]
    Record {
        /// The report folder to record (written by `surfbench run` or `merge`).
        dir: PathBuf,
    },
    /// Plots (PNG and SVG) of max error and median time against run, one per (formula,
    /// method) and per timing key, with regressions (steps up) marked.
    #[command(
        after_help = "Examples:\n  surfbench history trend -o reports/trend\n  surfbench history trend -o /tmp/t --filter '*quartic*'"
    )]
    Trend {
        /// The folder the plots are written into.
        #[arg(short, long, value_name = "DIR")]
        out: PathBuf,
        /// Only series whose key (`case | formula | method | oracle | metric`, or `case |
        /// formula | surface | method | family` for times) matches this glob, e.g. '*torus*'.
        #[arg(long)]
        filter: Option<String>,
    },
    /// Step changes in every series (asv-style piecewise-constant fit with a penalty), the
    /// newest first, each with the first commit after it. Exit 1 when a step is up. A time
    /// must hold its new level for two runs (one slow run is a spike); an error, one.
    #[command(after_help = "Examples:\n  surfbench history steps\n  surfbench history steps --filter '*torus*'")]
    Steps {
        /// Only series whose key matches this glob (as for `trend`), e.g. '*torus*'.
        #[arg(long)]
        filter: Option<String>,
    },
}

fn main() -> ExitCode {
    // The hidden subcommands of plugin isolation (`__worker`, `__probe`), not in --help.
    let argv: Vec<std::ffi::OsString> = std::env::args_os().collect();
    if let Some(code) = cli::worker::hidden(&argv) {
        return ExitCode::from(code);
    }
    if let Ok(exe) = std::env::current_exe() {
        surfbench::plugin::set_worker(exe);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    cli::set_color(cli.color);
    let status = match cli.cmd {
        Cmd::Run { paths, out, seed, shard, filter, threads, quiet, plugin_timeout, reference, report } => {
            if reference == Reference::Exact {
                // Before any thread or worker process starts: the workers inherit it.
                std::env::set_var(surfbench::solver::reference::REFERENCE_ENV, "exact");
                surfbench::solver::reference::set_path(surfbench::solver::reference::Path::Exact);
            }
            cli::run::run(cli::run::RunArgs { plugin_timeout, paths, out, seed, shard, filter, threads, quiet, report: report.into_args() })
        }
        Cmd::Merge { dirs, out, report } => cli::run::merge(&dirs, &out, report.into_args()),
        Cmd::Hunt { paths, out, seed, budget, filter, threads, plugin_timeout, format, quiet } => cli::hunt::hunt(cli::hunt::HuntArgs {
            paths,
            out,
            seed,
            budget,
            filter,
            threads,
            plugin_timeout,
            json: format == Format::Json,
            quiet,
        }),
        Cmd::Compare { base_dir, new_dir, error_factor, time_factor, format } => {
            cli::compare::compare(&base_dir, &new_dir, error_factor, time_factor, format)
        }
        Cmd::Exercise { cmd, id, check } => match (cmd, id) {
            (Some(ExerciseCmd::List), _) => cli::exercise::exercise("list", None, false, 0),
            (Some(ExerciseCmd::Check { id, check: c }), _) => cli::exercise::exercise(&id, c.answer.as_deref(), c.explain, c.seed),
            (Some(ExerciseCmd::Grade { file, out, seed }), _) => cli::exercise::grade(&file, &out, seed),
            (None, Some(id)) => cli::exercise::exercise(&id, check.answer.as_deref(), check.explain, check.seed),
            (None, None) => cli::usage("exercise: give an exercise id, or one of list, check, grade (`surfbench exercise --help`)"),
        },
        Cmd::Solvers => cli::solve::list(),
        Cmd::Solve { solver, coeffs } => cli::solve::solve(&solver, &coeffs),
        Cmd::Tolerances => cli::misc::tolerances(),
        Cmd::Schema => cli::misc::schema(),
        Cmd::Completions { shell } => cli::misc::completions(shell, &mut <Cli as clap::CommandFactory>::command()),
        Cmd::Man { out } => cli::misc::man(&<Cli as clap::CommandFactory>::command(), &out),
        #[cfg(feature = "serve")]
        Cmd::Serve { port, bind, reveal } => cli::serve::serve(&bind, port, reveal),
        #[cfg(feature = "history")]
        Cmd::History { db, cmd } => match cmd {
            HistoryCmd::List => cli::history::list(&db),
            HistoryCmd::Show { run } => cli::history::show(&db, &run),
            HistoryCmd::Record { dir } => cli::history::record(&db, &dir),
            HistoryCmd::Trend { out, filter } => cli::history::trend(&db, &out, filter.as_deref()),
            HistoryCmd::Steps { filter } => cli::history::steps(&db, filter.as_deref()),
        },
    };
    ExitCode::from(status)
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    /// Every subcommand and every argument says what it does in `--help` (issue #34).
    #[test]
    fn every_subcommand_and_argument_has_help() {
        fn walk(c: &clap::Command, path: &str, missing: &mut Vec<String>) {
            for a in c.get_arguments() {
                if a.get_id() == "help" || a.get_id() == "version" {
                    continue;
                }
                if a.get_help().is_none() && a.get_long_help().is_none() {
                    missing.push(format!("{path} {}", a.get_id()));
                }
            }
            for s in c.get_subcommands() {
                if s.get_name() == "help" {
                    continue;
                }
                let p = format!("{path} {}", s.get_name());
                if s.get_about().is_none() && s.get_long_about().is_none() {
                    missing.push(p.clone());
                }
                walk(s, &p, missing);
            }
        }
        let mut missing = vec![];
        walk(&super::Cli::command(), "surfbench", &mut missing);
        assert!(missing.is_empty(), "no help text: {missing:#?}");
    }
}
