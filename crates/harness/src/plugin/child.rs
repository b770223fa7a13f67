//! A child process that runs user code (a probe or a plugin worker): this executable again,
//! in its own process group, with its answer on its own descriptor ([`WIRE_FD`]) so that
//! whatever the plugin prints to stdout or stderr is captured beside it (the first
//! [`KEEP`] bytes of each), never mistaken for the answer. At the timeout the whole group
//! is killed, helpers the plugin started included.

use std::io::Read;
use std::os::fd::{FromRawFd, OwnedFd};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::Path;
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The descriptor a child writes its answer to.
pub const WIRE_FD: i32 = 3;

/// Bytes of a child's stdout and of its stderr kept (the rest is read and counted).
pub const KEEP: usize = 4096;

/// What a stream of the child said: its first [`KEEP`] bytes and its whole length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Captured {
    /// The first [`KEEP`] bytes.
    pub head: Vec<u8>,
    /// How many bytes in all.
    pub bytes: u64,
}

impl Captured {
    /// The kept bytes as text (lossy), with a note when more was said.
    pub fn text(&self) -> String {
        let mut s = String::from_utf8_lossy(&self.head).into_owned();
        if self.bytes > self.head.len() as u64 {
            s.push_str(&format!("\n[… {} bytes in all]", self.bytes));
        }
        s
    }
}

/// A finished child: its answer, its output, how it ended.
#[derive(Debug)]
pub struct Finished {
    /// The answer it wrote on its wire.
    pub wire: Vec<u8>,
    /// Its stdout.
    pub stdout: Captured,
    /// Its stderr.
    pub stderr: Captured,
    /// How it ended.
    pub status: ExitStatus,
}

impl Finished {
    /// Why the child gave no usable answer, if it did not: a signal, an exit status, or an
    /// exit before answering (`exit()` called in plugin code).
    pub fn failure(&self, who: &str) -> Option<String> {
        if let Some(sig) = self.status.signal() {
            return Some(format!("{who} died of {} (a crash in plugin code)", super::signal_name(sig)));
        }
        if !self.status.success() {
            let last = String::from_utf8_lossy(&self.stderr.head).lines().last().unwrap_or("").to_string();
            return Some(format!("{who} exited with {}: {last}", self.status));
        }
        if self.wire.is_empty() {
            return Some(format!("{who} exited with status 0 before it answered (exit() called in plugin code?)"));
        }
        None
    }
}

fn drain(mut r: impl Read + Send + 'static, keep: usize) -> std::thread::JoinHandle<Captured> {
    std::thread::spawn(move || {
        let mut c = Captured::default();
        let mut buf = [0u8; 8192];
        loop {
            match r.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => {
                    let room = keep.saturating_sub(c.head.len());
                    c.head.extend_from_slice(&buf[..n.min(room)]);
                    c.bytes += n as u64;
                }
            }
        }
        c
    })
}

/// Run `exe args` and wait at most `timeout`; Err when it could not start or timed out.
pub fn run(exe: &Path, args: &[&std::ffi::OsStr], timeout: Duration) -> Result<Finished, String> {
    let mut fds = [0i32; 2];
    // SAFETY: pipe2 fills two descriptors, both close-on-exec.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(format!("cannot make a pipe: {}", std::io::Error::last_os_error()));
    }
    // SAFETY: both descriptors are fresh and owned here.
    let (read_end, write_end) = unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) };
    let w = fds[1];
    let mut cmd = Command::new(exe);
    cmd.args(args).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).process_group(0);
    // SAFETY: between fork and exec only dup2, which is async-signal-safe; the new
    // descriptor 3 is not close-on-exec.
    unsafe {
        cmd.pre_exec(move || {
            if libc::dup2(w, WIRE_FD) < 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let mut child = cmd.spawn().map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
    drop(write_end);
    let wire = drain(std::fs::File::from(read_end), usize::MAX);
    let out = drain(child.stdout.take().ok_or("no stdout")?, KEEP);
    let err = drain(child.stderr.take().ok_or("no stderr")?, KEEP);
    let pid = child.id() as i32;
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if start.elapsed() > timeout {
            // SAFETY: a signal to the child's own process group.
            unsafe { libc::kill(-pid, libc::SIGKILL) };
            let _ = child.wait();
            return Err(format!("did not finish within the plugin timeout of {} s and was killed", timeout.as_secs_f64()));
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    // Helpers the plugin left behind hold the pipes open: end the group before reading on.
    // SAFETY: as above; the group may be gone already.
    unsafe { libc::kill(-pid, libc::SIGKILL) };
    Ok(Finished {
        wire: wire.join().unwrap_or_default().head,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
        status,
    })
}

/// The child's side: write the answer to [`WIRE_FD`] (never to stdout, which is the plugin's).
pub fn answer(bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    // SAFETY: the parent opened descriptor 3 for us; it is ours to write and close.
    let mut f = unsafe { std::fs::File::from_raw_fd(WIRE_FD) };
    f.write_all(bytes)?;
    f.flush()
}
