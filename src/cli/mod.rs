//! The subcommands: each returns the exit status (0 ok, 1 a check failed or a regression,
//! 2 bad input — reported on stderr, nothing written).

pub mod compare;
pub mod exercise;
#[cfg(feature = "history")]
pub mod history;
pub mod hunt;
pub mod misc;
pub mod run;
#[cfg(feature = "serve")]
pub mod serve;
pub mod solve;
pub mod worker;

use std::io::Write;

/// Text for a terminal: control characters (ANSI escapes among them) shown escaped, so
/// nothing from a case file or an answer can move the cursor or recolour the screen.
pub fn safe(s: &str) -> String {
    s.chars()
        .flat_map(|c| match c {
            '\n' | '\t' => vec![c],
            c if c.is_control() => c.escape_unicode().collect(),
            c => vec![c],
        })
        .collect()
}

/// Report an error and return exit status 2.
pub fn usage(msg: impl std::fmt::Display) -> u8 {
    eprintln!("error: {}", safe(&msg.to_string()));
    2
}

static COLOR: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Decide whether stdout's status words are coloured (`--color`; `auto`: a terminal, and
/// NO_COLOR unset or empty, as no-color.org asks).
pub fn set_color(when: clap::ColorChoice) {
    use std::io::IsTerminal;
    let on = match when {
        clap::ColorChoice::Always => true,
        clap::ColorChoice::Never => false,
        clap::ColorChoice::Auto => std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()),
    };
    COLOR.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// A line's leading status word in its colour (bold green PASS, bold red FAIL and
/// REGRESSION, bold yellow EXPECTED FAILURE NOW PASSES), after [`safe`]: the only escape
/// sequences surfbench writes are these.
fn paint(line: &str) -> String {
    const WORDS: [(&str, &str); 4] = [("PASS", "1;32"), ("FAIL", "1;31"), ("REGRESSION", "1;31"), ("EXPECTED FAILURE NOW PASSES", "1;33")];
    for (w, code) in WORDS {
        if let Some(rest) = line.strip_prefix(w) {
            if rest.is_empty() || rest.starts_with([' ', ':']) {
                return format!("\u{1b}[{code}m{w}\u{1b}[0m{rest}");
            }
        }
    }
    line.to_string()
}

/// Set once stdout is a closed pipe: nothing more is written to it.
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Write to stdout. A closed pipe (`surfbench … | head -1`) silences stdout for the rest of
/// the command, which goes on to its end: the exit status is still the verdict (a failing
/// run piped into `head` exits 1, not 0).
pub fn out(text: &str) {
    use std::sync::atomic::Ordering;
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut text = safe(text);
    if COLOR.load(Ordering::Relaxed) {
        text = text.split_inclusive('\n').map(paint).collect();
    }
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_all(text.as_bytes()).and_then(|_| o.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            return;
        }
        eprintln!("error: writing to stdout: {e}");
        std::process::exit(2);
    }
}

/// [`out`] with a newline.
pub fn outln(text: impl std::fmt::Display) {
    out(&format!("{text}\n"));
}

/// A progress reporter for (done, total, label): a bar on a terminal's stderr, a line per
/// item on any other stderr, nothing with `quiet`.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    quiet: bool,
}

impl Progress {
    pub fn new(quiet: bool) -> Progress {
        use std::io::IsTerminal;
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(0);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Progress { bar, quiet }
    }

    pub fn report(&self, done: usize, total: usize, label: &str) {
        if let Some(b) = &self.bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
            b.set_message(label.to_string());
        } else if !self.quiet {
            eprintln!("[{done}/{total}] {label}");
        }
    }

    /// Clear the bar (before the summary is printed).
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// The cases of `paths`, or every error printed (each naming its file and field) and exit
/// status 2; `nothing` says what was not done ("no case was run and no report was written").
pub fn load_cases(paths: &[std::path::PathBuf], nothing: &str) -> Result<Vec<surfbench::spec::Case>, u8> {
    match surfbench::load_cases(paths) {
        Ok(c) => Ok(c),
        Err(surfbench::Error::Cases(errors)) => {
            for e in errors {
                eprintln!("error: {}", safe(&e.to_string()));
            }
            eprintln!("{nothing}: fix the input above");
            Err(2)
        }
        Err(e) => Err(usage(e)),
    }
}
