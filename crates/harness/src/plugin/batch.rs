//! Batch peers (`[[plugin]] command = [...]`): one process per batch of polynomials.
//!
//! Protocol: surfbench writes one polynomial per line to the command's stdin, its
//! coefficients highest power first, separated by spaces (shortest round-trip decimals), and
//! closes stdin. The peer writes, for each polynomial in order, one `re,im` line per root and
//! then one blank line. A polynomial it cannot solve gets the single line `error` (then the
//! blank line).
//!
//! The peer is a program, judged like a library: it is probed when its case is loaded
//! ([`BatchPeer::probe`]: it starts, answers x² − 3x + 2 in the protocol, within the plugin
//! timeout). Its output is parsed as it streams and capped ([`max_output`]); its answer is
//! complete when it exits (a helper it leaves holding stdout open is not waited for), and
//! the process group it runs in is killed then. A peer that cannot start, exits non-zero, is
//! killed, prints garbage or too much, or answers the wrong number of polynomials gives every
//! polynomial of the batch [`SolveError::Failed`] with the reason, which the solver checks
//! turn into a failed contract row.

use crate::solver::{Degrees, Roots, SolveError, Solver};
use std::io::{Read, Write};
use std::os::unix::process::CommandExt;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// A solver in another program.
pub struct BatchPeer {
    /// The solver's name.
    pub name: &'static str,
    /// The program and its arguments.
    pub argv: Vec<String>,
    /// Where it runs (the case file's folder).
    pub dir: PathBuf,
}

/// Bytes of output accepted for a batch: 256 per coefficient (a root line is at most ~50)
/// and 64 KiB besides. More is a failure, and the peer is killed.
pub fn max_output(polys: &[&[f64]]) -> u64 {
    65_536 + 256 * polys.iter().map(|c| c.len() as u64).sum::<u64>()
}

/// The probe polynomial x² − 3x + 2 (lowest power first, as solvers take it).
const PROBE: [f64; 3] = [2.0, -3.0, 1.0];

/// A peer's answer to one polynomial.
#[derive(Debug, Clone, PartialEq)]
enum Answer {
    Roots(Vec<(f64, f64)>),
    /// `error`: the peer declines this polynomial (allowed by the protocol).
    Declined,
    /// Not the protocol: a broken contract.
    Garbage(String),
}

/// The answers parsed so far from a peer's stdout.
#[derive(Default)]
struct Parsed {
    results: Vec<Answer>,
    cur: Vec<(f64, f64)>,
    bad: Option<Answer>,
    line: usize,
    partial: Vec<u8>,
    bytes: u64,
}

impl Parsed {
    fn feed(&mut self, chunk: &[u8]) {
        self.bytes += chunk.len() as u64;
        for &b in chunk {
            if b == b'\n' {
                let line = std::mem::take(&mut self.partial);
                self.line(&line);
            } else if self.partial.len() < 4096 {
                self.partial.push(b);
            }
        }
    }

    fn line(&mut self, raw: &[u8]) {
        self.line += 1;
        let text = String::from_utf8_lossy(raw);
        let line = text.trim();
        if line.is_empty() {
            let r = match self.bad.take() {
                Some(a) => a,
                None => Answer::Roots(std::mem::take(&mut self.cur)),
            };
            self.cur.clear();
            self.results.push(r);
            return;
        }
        if line == "error" {
            self.bad.get_or_insert(Answer::Declined);
            return;
        }
        let parsed = line.split_once(',').and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)));
        match parsed {
            Some(z) => self.cur.push(z),
            None => {
                let shown: String = line.chars().take(60).collect();
                // Garbage wins over an `error` of the same answer.
                if !matches!(self.bad, Some(Answer::Garbage(_))) {
                    self.bad = Some(Answer::Garbage(format!("output line {}: `{shown}` is not `re,im`", self.line)));
                }
            }
        }
    }
}

/// Send a signal to a process group, or to one process.
fn kill(pid: i32) {
    // SAFETY: a signal to a process (group) we started; it may be gone already.
    unsafe { libc::kill(pid, libc::SIGKILL) };
}

impl BatchPeer {
    fn shown(&self) -> String {
        self.argv.join(" ")
    }

    /// Run the peer on `polys`: the roots of each, `Err(why)` for a polynomial it answered
    /// `error` or garbage to; the outer `Err` when the peer as a whole failed. `timeout`:
    /// None inside a plugin worker (its parent kills the worker's group at the timeout).
    fn run(&self, polys: &[&[f64]], timeout: Option<Duration>) -> Result<Vec<Answer>, String> {
        let own_group = !super::in_worker();
        let mut cmd = std::process::Command::new(&self.argv[0]);
        cmd.args(&self.argv[1..])
            .current_dir(&self.dir)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped());
        if own_group {
            cmd.process_group(0);
        }
        let mut child = cmd.spawn().map_err(|e| format!("cannot start `{}`: {e}", self.shown()))?;
        let pid = child.id() as i32;
        // Kill the peer and, in its own group, whatever it started: on every way out.
        let target = if own_group { -pid } else { pid };
        let mut stdin = child.stdin.take().ok_or("no stdin")?;
        let text: String = polys.iter().map(|c| c.iter().rev().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(" ") + "\n").collect();
        // Write from a thread: the peer may answer before it has read everything.
        let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
        let cap = max_output(polys);
        use std::sync::atomic::{AtomicBool, Ordering};
        let (exited, over) = (std::sync::Arc::new(AtomicBool::new(false)), std::sync::Arc::new(AtomicBool::new(false)));
        let mut out = child.stdout.take().ok_or("no stdout")?;
        let reader = {
            let (exited, over) = (exited.clone(), over.clone());
            std::thread::spawn(move || -> Parsed {
                let mut p = Parsed::default();
                read_until_exit(&mut out, &exited, &mut |chunk| {
                    p.feed(chunk);
                    let ok = p.bytes <= cap;
                    if !ok {
                        over.store(true, Ordering::SeqCst);
                    }
                    ok
                });
                p
            })
        };
        let stderr_reader = {
            let exited = exited.clone();
            let mut e = child.stderr.take().ok_or("no stderr")?;
            std::thread::spawn(move || -> Vec<u8> {
                let mut kept = vec![];
                read_until_exit(&mut e, &exited, &mut |chunk| {
                    let room = super::child::KEEP.saturating_sub(kept.len());
                    kept.extend_from_slice(&chunk[..chunk.len().min(room)]);
                    true
                });
                kept
            })
        };
        let start = Instant::now();
        let status = loop {
            match child.try_wait() {
                Ok(Some(s)) => break Ok(s),
                Ok(None) => {}
                Err(e) => break Err(e.to_string()),
            }
            if over.load(Ordering::SeqCst) {
                kill(target);
                let _ = child.wait();
                break Err(format!("`{}` printed more than {cap} bytes for {} polynomials and was killed", self.shown(), polys.len()));
            }
            if timeout.is_some_and(|t| start.elapsed() > t) {
                kill(target);
                let _ = child.wait();
                break Err(format!(
                    "`{}` did not finish within the plugin timeout of {} s and was killed",
                    self.shown(),
                    timeout.map_or(0.0, |t| t.as_secs_f64())
                ));
            }
            std::thread::sleep(Duration::from_millis(1));
        };
        exited.store(true, Ordering::SeqCst);
        if own_group {
            kill(-pid);
        }
        let parsed = reader.join().map_err(|_| "the output reader panicked".to_string())?;
        let stderr = stderr_reader.join().unwrap_or_default();
        // A writer still blocked (a helper holds stdin and does not read) is left behind.
        if writer.is_finished() {
            let _ = writer.join();
        }
        let status = status?;
        if parsed.bytes > cap {
            return Err(format!("`{}` printed more than {cap} bytes for {} polynomials", self.shown(), polys.len()));
        }
        if !status.success() {
            let last = String::from_utf8_lossy(&stderr).lines().last().unwrap_or("").to_string();
            let how = match std::os::unix::process::ExitStatusExt::signal(&status) {
                Some(sig) => format!("died of {}", super::signal_name(sig)),
                None => format!("exited with {status}"),
            };
            return Err(format!("`{}` {how}{}{last}", self.shown(), if last.is_empty() { "" } else { ": " }));
        }
        if parsed.results.len() != polys.len() {
            return Err(format!(
                "`{}` answered {} polynomials of {} (one blank line ends each answer)",
                self.shown(),
                parsed.results.len(),
                polys.len()
            ));
        }
        Ok(parsed.results)
    }

    /// The load-time probe: the peer starts, and answers x² − 3x + 2 in the protocol (roots,
    /// or `error`) within `timeout`. Its numbers are not judged here.
    pub fn probe(&self, timeout: Duration) -> Result<(), String> {
        let said = |e: String| format!("the probe (x^2 - 3x + 2): {e}");
        match self.run(&[&PROBE], Some(timeout)).map_err(said)?.pop() {
            Some(Answer::Garbage(why)) => Err(said(why)),
            _ => Ok(()),
        }
    }
}

/// Read `r` into `f` until EOF, `f` returning false, or — once `exited` is set — until the
/// pipe holds nothing more: what the peer wrote before it exited is in the pipe by then, and
/// a helper that keeps the pipe open is not waited for.
fn read_until_exit(r: &mut (impl Read + std::os::fd::AsRawFd), exited: &std::sync::atomic::AtomicBool, f: &mut dyn FnMut(&[u8]) -> bool) {
    let fd = r.as_raw_fd();
    let mut buf = vec![0u8; 65_536];
    loop {
        let done = exited.load(std::sync::atomic::Ordering::SeqCst);
        let mut pfd = libc::pollfd { fd, events: libc::POLLIN, revents: 0 };
        // SAFETY: one pollfd on a descriptor we own, for 10 ms.
        let ready = unsafe { libc::poll(&mut pfd, 1, if done { 0 } else { 10 }) };
        if ready < 0 {
            return;
        }
        if ready == 0 {
            if done {
                return;
            }
            continue;
        }
        match r.read(&mut buf) {
            Ok(0) | Err(_) => return,
            Ok(n) => {
                if !f(&buf[..n]) {
                    return;
                }
            }
        }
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
        if ok.is_empty() {
            return trimmed.into_iter().map(|r| r.map(|_| Roots::default())).collect();
        }
        let timeout = (!super::in_worker()).then(super::timeout);
        let mut answers = match self.run(&ok, timeout) {
            Ok(a) => a.into_iter(),
            Err(why) => {
                return trimmed
                    .into_iter()
                    .map(|r| r.and_then(|_| Err(SolveError::Failed { solver: self.name.into(), why: why.clone() })))
                    .collect()
            }
        };
        trimmed
            .into_iter()
            .map(|r| {
                r.and_then(|_| match answers.next() {
                    Some(Answer::Roots(z)) => Ok(Roots::from_complex(&z)),
                    Some(Answer::Declined) => {
                        Err(SolveError::NoConvergence { solver: self.name.into(), why: "the peer answered `error`".into() })
                    }
                    Some(Answer::Garbage(why)) => Err(SolveError::Failed { solver: self.name.into(), why }),
                    None => Err(SolveError::Zero),
                })
            })
            .collect()
    }
    fn timing_note(&self) -> Option<&'static str> {
        Some("process, not comparable")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parser_reads_answers_and_names_the_first_bad_line() {
        let mut p = Parsed::default();
        p.feed(b"1.0,0.0\n2.0,0\n\nerror\n\n0.5,0.5\nnonsense\n\n");
        assert_eq!(p.results.len(), 3);
        assert_eq!(p.results[0], Answer::Roots(vec![(1.0, 0.0), (2.0, 0.0)]));
        assert_eq!(p.results[1], Answer::Declined);
        assert_eq!(p.results[2], Answer::Garbage("output line 7: `nonsense` is not `re,im`".into()));
        // Split across chunks, and CRLF.
        let mut p = Parsed::default();
        p.feed(b"3.0,");
        p.feed(b"1.5\r\n\r\n");
        assert_eq!(p.results, vec![Answer::Roots(vec![(3.0, 1.5)])]);
    }
}
