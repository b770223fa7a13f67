//! Batch peers (`[[plugin]] command = [...]`): one process per batch of polynomials.
//!
//! Protocol: surfbench writes one polynomial per line to the command's stdin, its
//! coefficients highest power first, separated by spaces (shortest round-trip decimals), and
//! closes stdin. The peer writes, for each polynomial in order, one `re,im` line per root and
//! then one blank line. A polynomial it cannot solve gets the single line `error` (then the
//! blank line).

use crate::solver::{Degrees, Roots, SolveError, Solver};
use std::io::{BufRead, Write};
use std::path::PathBuf;

/// A solver in another program.
pub struct BatchPeer {
    pub name: &'static str,
    pub argv: Vec<String>,
    /// Where it runs (the case file's folder).
    pub dir: PathBuf,
}

impl BatchPeer {
    fn run(&self, polys: &[&[f64]]) -> Result<Vec<Result<Roots, SolveError>>, String> {
        let mut child = std::process::Command::new(&self.argv[0])
            .args(&self.argv[1..])
            .current_dir(&self.dir)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start `{}`: {e}", self.argv.join(" ")))?;
        let mut stdin = child.stdin.take().ok_or("no stdin")?;
        let text: String = polys.iter().map(|c| c.iter().rev().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(" ") + "\n").collect();
        // Write from a thread: the peer may answer before it has read everything.
        let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
        let out = child.wait_with_output().map_err(|e| e.to_string())?;
        let _ = writer.join();
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            return Err(format!("`{}` exited with {}: {}", self.argv.join(" "), out.status, err.lines().last().unwrap_or("")));
        }
        let fail = |why: String| SolveError::NoConvergence { solver: self.name.into(), why };
        let mut results = vec![];
        let mut cur: Vec<(f64, f64)> = vec![];
        let mut bad: Option<String> = None;
        for (i, line) in out.stdout.lines().enumerate() {
            let line = line.map_err(|e| e.to_string())?;
            let line = line.trim();
            if line.is_empty() {
                results.push(match bad.take() {
                    Some(why) => Err(fail(why)),
                    None => Ok(Roots::from_complex(&cur)),
                });
                cur.clear();
                continue;
            }
            if line == "error" {
                bad = Some("the peer answered `error`".into());
                continue;
            }
            let parsed = line.split_once(',').and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)));
            match parsed {
                Some(z) => cur.push(z),
                None => bad = Some(format!("output line {}: `{line}` is not `re,im`", i + 1)),
            }
        }
        if results.len() != polys.len() {
            return Err(format!(
                "`{}` answered {} polynomials of {} (one blank line ends each answer)",
                self.argv.join(" "),
                results.len(),
                polys.len()
            ));
        }
        Ok(results)
    }
}

impl Solver for BatchPeer {
    fn name(&self) -> &'static str {
        self.name
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn solve_exact_degree(&self, c: &[f64]) -> Roots {
        self.try_solve_exact_degree(c).unwrap_or_default()
    }
    fn try_solve_exact_degree(&self, c: &[f64]) -> Result<Roots, SolveError> {
        self.solve_batch(&[c]).pop().unwrap_or(Err(SolveError::Zero))
    }
    fn solve_batch(&self, polys: &[&[f64]]) -> Vec<Result<Roots, SolveError>> {
        // The checks of `solve` (finite coefficients, trimmed degree) first, here.
        let trimmed: Vec<Result<&[f64], SolveError>> = polys.iter().map(|c| crate::solver::trim(c)).collect();
        let ok: Vec<&[f64]> = trimmed.iter().filter_map(|r| r.as_ref().ok().copied()).collect();
        let mut answers = match self.run(&ok) {
            Ok(a) => a.into_iter(),
            Err(why) => {
                return polys.iter().map(|_| Err(SolveError::NoConvergence { solver: self.name.into(), why: why.clone() })).collect()
            }
        };
        trimmed.into_iter().map(|r| r.and_then(|_| answers.next().unwrap_or(Err(SolveError::Zero)))).collect()
    }
    fn timing_note(&self) -> Option<&'static str> {
        Some("process, not comparable")
    }
}
