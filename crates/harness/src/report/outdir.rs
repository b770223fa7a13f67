//! The report folder (`--out`) may only ever hold surfbench's own report.
//!
//! - Before any work, [`OutDir::claim`] refuses (`.`, `..`, a root, a symbolic link, a file,
//!   a device; a non-empty folder without surfbench's marker `.surfbench-report`; a folder
//!   that holds a case file being read), recovers what an interrupted run left, and locks
//!   the folder (`flock`), so a second run into it refuses instead of racing.
//! - [`OutDir::replace`] swaps the new report in with one `renameat2(RENAME_EXCHANGE)`, so the
//!   folder is never missing; where the file system cannot exchange, two renames, and the
//!   next run restores the previous report if a kill fell between them.
//!
//! Besides `--out`, only hidden siblings `.surfbench-tmp-<name>-<pid>` and
//! `.surfbench-old-<name>-<pid>` are created in its parent, each removed when done.

use std::fs::File;
use std::path::{Path, PathBuf};

/// The folder inside the new report where `surfbench run` spools the check rows of each work
/// item ([`crate::RunOptions::spool`]); gone once `checks.csv` is written.
pub const SPOOL: &str = ".rows";

/// The marker every report folder holds.
pub const MARKER: &str = ".surfbench-report";

/// What a claimed folder holds: a report (`run`, `merge`) or a class's grades
/// (`exercise grade`); each has its own marker and its own sibling names, so neither
/// replaces or recovers the other's folders.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FolderKind {
    /// `surfbench run` and `merge`.
    Report,
    /// `surfbench exercise grade`.
    Grades,
    /// `surfbench hunt --out`.
    Hunt,
}

impl FolderKind {
    /// The marker file inside the folder.
    pub fn marker(self) -> &'static str {
        match self {
            FolderKind::Report => MARKER,
            FolderKind::Grades => ".surfbench-grades",
            FolderKind::Hunt => ".surfbench-hunt",
        }
    }

    /// The prefix of the hidden siblings (`<prefix>-tmp-<name>-<pid>`).
    fn prefix(self) -> &'static str {
        match self {
            FolderKind::Report => ".surfbench",
            FolderKind::Grades => ".surfbench-grades",
            FolderKind::Hunt => ".surfbench-hunt",
        }
    }

    fn what(self) -> &'static str {
        match self {
            FolderKind::Report => "report",
            FolderKind::Grades => "grades folder",
            FolderKind::Hunt => "hunt folder",
        }
    }

    fn marker_text(self) -> String {
        match self {
            FolderKind::Report => format!("surfbench {} report folder: `surfbench run --out` replaces it\n", env!("CARGO_PKG_VERSION")),
            FolderKind::Grades => {
                format!("surfbench {} grades folder: `surfbench exercise grade --out` replaces it\n", env!("CARGO_PKG_VERSION"))
            }
            FolderKind::Hunt => format!("surfbench {} hunt folder: `surfbench hunt --out` replaces it\n", env!("CARGO_PKG_VERSION")),
        }
    }
}

/// A claimed (validated, locked) report folder.
pub struct OutDir {
    /// The folder.
    pub path: PathBuf,
    parent: PathBuf,
    stem: String,
    /// The locks: open handles of the folder and of the new report once it is swapped in,
    /// `flock`ed; released with the process.
    _lock: File,
    new_lock: std::cell::RefCell<Option<File>>,
    /// The temporary folder this run made (made once: the check rows spool into it while the
    /// run goes, the rest of the report joins them).
    tmp: std::cell::RefCell<Option<PathBuf>>,
    /// Whether this run created the (empty) folder, so a failed write removes it again.
    created: bool,
    kind: FolderKind,
}

fn canonical_or_self(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

fn has_marker(dir: &Path, kind: FolderKind) -> bool {
    dir.join(kind.marker()).is_file()
}

fn pid_alive(pid: u32) -> bool {
    Path::new(&format!("/proc/{pid}")).exists()
}

fn sibling(parent: &Path, folder: FolderKind, kind: &str, stem: &str, pid: u32) -> PathBuf {
    parent.join(format!("{}-{kind}-{stem}-{pid}", folder.prefix()))
}

/// The siblings an earlier run left: (kind, pid, path).
fn leftovers(parent: &Path, folder: FolderKind, stem: &str) -> Vec<(String, u32, PathBuf)> {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return vec![];
    };
    let mut out = vec![];
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        for kind in ["tmp", "old"] {
            let prefix = format!("{}-{kind}-{stem}-", folder.prefix());
            if let Some(pid) = name.strip_prefix(&prefix).and_then(|p| p.parse::<u32>().ok()) {
                out.push((kind.to_string(), pid, e.path()));
            }
        }
    }
    out
}

fn lock(dir: &Path, folder: FolderKind) -> Result<File, String> {
    use std::os::fd::AsRawFd;
    let f = File::open(dir).map_err(|e| format!("--out {}: cannot open: {e}", dir.display()))?;
    // SAFETY: flock on a file descriptor we own; no memory is shared.
    let r = unsafe { libc::flock(f.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r != 0 {
        return Err(format!(
            "--out {}: another surfbench run is writing this {}; wait for it, or use another --out",
            dir.display(),
            folder.what()
        ));
    }
    Ok(f)
}

/// Swap two paths atomically (Linux `renameat2(RENAME_EXCHANGE)`); false where unsupported.
fn exchange(a: &Path, b: &Path) -> std::io::Result<bool> {
    if std::env::var_os("SURFBENCH_NO_RENAME_EXCHANGE").is_some() {
        return Ok(false);
    }
    use std::os::unix::ffi::OsStrExt;
    let ca = std::ffi::CString::new(a.as_os_str().as_bytes()).map_err(std::io::Error::other)?;
    let cb = std::ffi::CString::new(b.as_os_str().as_bytes()).map_err(std::io::Error::other)?;
    // SAFETY: two valid NUL-terminated paths, relative to the current directory.
    let r = unsafe { libc::syscall(libc::SYS_renameat2, libc::AT_FDCWD, ca.as_ptr(), libc::AT_FDCWD, cb.as_ptr(), libc::RENAME_EXCHANGE) };
    if r == 0 {
        return Ok(true);
    }
    let e = std::io::Error::last_os_error();
    match e.raw_os_error() {
        Some(libc::EINVAL) | Some(libc::ENOSYS) | Some(libc::EOPNOTSUPP) => Ok(false),
        _ => Err(e),
    }
}

/// A pause for the tests of an interrupted replace (`SURFBENCH_TEST_HOOK=pause-in-replace`).
fn test_pause() {
    if std::env::var("SURFBENCH_TEST_HOOK").as_deref() == Ok("pause-in-replace") {
        eprintln!("surfbench: paused in the replace (test hook)");
        std::thread::sleep(std::time::Duration::from_secs(600));
    }
}

impl OutDir {
    /// Validate the report folder `out` against the case files `inputs`, recover an
    /// interrupted run, lock it.
    pub fn claim(out: &Path, inputs: &[PathBuf]) -> Result<OutDir, String> {
        OutDir::claim_kind(out, inputs, FolderKind::Report)
    }

    /// [`OutDir::claim`] for a folder of `kind`; `inputs` are the files the command reads.
    pub fn claim_kind(out: &Path, inputs: &[PathBuf], kind: FolderKind) -> Result<OutDir, String> {
        let shown = out.display();
        let stem = match out.file_name().and_then(|s| s.to_str()) {
            Some(s) if s != "." && s != ".." => s.to_string(),
            _ => return Err(format!("--out `{shown}`: accepted is a folder path that names the folder (not `.`, `..` or a root)")),
        };
        let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf();
        if let Ok(m) = std::fs::symlink_metadata(out) {
            if m.file_type().is_symlink() {
                return Err(format!("--out {shown} is a symbolic link; give the folder it points to"));
            }
            if !m.is_dir() {
                return Err(format!("--out {shown} exists and is not a folder (a file or a device); nothing was touched"));
            }
        }
        std::fs::create_dir_all(&parent).map_err(|e| format!("--out {shown}: cannot create {}: {e}", parent.display()))?;
        let mut o = OutDir {
            path: out.to_path_buf(),
            parent,
            stem,
            _lock: File::open("/dev/null").map_err(|e| e.to_string())?,
            new_lock: std::cell::RefCell::new(None),
            tmp: std::cell::RefCell::new(None),
            created: false,
            kind,
        };
        o.recover()?;
        if out.is_dir() {
            let canon = canonical_or_self(out);
            for f in inputs {
                if canonical_or_self(f).starts_with(&canon) {
                    return Err(format!(
                        "--out {shown} holds the {} {} this run reads; the {} would replace it. Use another folder",
                        if kind == FolderKind::Report { "case file" } else { "input file" },
                        f.display(),
                        kind.what()
                    ));
                }
            }
            let foreign = std::fs::read_dir(out).map_err(|e| format!("--out {shown}: {e}"))?.next().is_some() && !has_marker(out, kind);
            if foreign {
                return Err(format!(
                    "--out {shown} is a folder that is not a surfbench {} (no {}) and is not empty; surfbench replaces its --out, so it refuses. Use an empty or new folder",
                    kind.what(),
                    kind.marker()
                ));
            }
        } else {
            std::fs::create_dir(out).map_err(|e| format!("--out {shown}: cannot create: {e}"))?;
            std::fs::write(out.join(kind.marker()), kind.marker_text()).map_err(|e| format!("--out {shown}: {e}"))?;
            o.created = true;
        }
        o._lock = lock(out, kind)?;
        Ok(o)
    }

    /// Undo what an interrupted run left: restore the previous report when the folder is
    /// missing, remove stale temporary folders (of dead processes, holding the marker).
    fn recover(&self) -> Result<(), String> {
        for (kind, pid, p) in leftovers(&self.parent, self.kind, &self.stem) {
            if pid_alive(pid) && pid != std::process::id() {
                return Err(format!(
                    "--out {}: another surfbench run (pid {pid}) is replacing this report folder; wait for it, or use another --out",
                    self.path.display()
                ));
            }
            if !has_marker(&p, self.kind) {
                continue;
            }
            if kind == "old" && !self.path.exists() {
                std::fs::rename(&p, &self.path).map_err(|e| format!("restoring {} from {}: {e}", self.path.display(), p.display()))?;
                eprintln!("surfbench: restored the previous report {} (an earlier run was interrupted)", self.path.display());
            } else {
                std::fs::remove_dir_all(&p).map_err(|e| format!("removing {}: {e}", p.display()))?;
            }
        }
        Ok(())
    }

    /// The temporary folder beside the report, holding the marker: fresh on the first call,
    /// the same one after.
    pub fn temp(&self) -> Result<PathBuf, String> {
        if let Some(t) = self.tmp.borrow().clone().filter(|t| t.is_dir()) {
            return Ok(t);
        }
        let tmp = sibling(&self.parent, self.kind, "tmp", &self.stem, std::process::id());
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp).map_err(|e| e.to_string())?;
        }
        std::fs::create_dir(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::write(tmp.join(self.kind.marker()), self.kind.marker_text()).map_err(|e| e.to_string())?;
        // Held once it becomes the report, so no run can claim it while this one finishes.
        *self.new_lock.borrow_mut() = Some(lock(&tmp, self.kind)?);
        *self.tmp.borrow_mut() = Some(tmp.clone());
        Ok(tmp)
    }

    /// The folder the run spools its check rows into, inside the temporary folder
    /// ([`SPOOL`]).
    pub fn spool(&self) -> Result<PathBuf, String> {
        let d = self.temp()?.join(SPOOL);
        std::fs::create_dir_all(&d).map_err(|e| format!("{}: {e}", d.display()))?;
        Ok(d)
    }

    /// Put the finished report `tmp` in place of the folder.
    pub fn replace(&self, tmp: &Path) -> Result<(), String> {
        let err = |e: std::io::Error| format!("replacing {}: {e}", self.path.display());
        if exchange(tmp, &self.path).map_err(err)? {
            // `tmp` now holds the previous report.
            test_pause();
            std::fs::remove_dir_all(tmp).map_err(err)?;
            return Ok(());
        }
        let old = sibling(&self.parent, self.kind, "old", &self.stem, std::process::id());
        std::fs::rename(&self.path, &old).map_err(err)?;
        test_pause();
        std::fs::rename(tmp, &self.path).map_err(err)?;
        std::fs::remove_dir_all(&old).map_err(err)?;
        Ok(())
    }

    /// Give up: remove the temporary folder, and the folder itself if this run created it.
    pub fn abandon(&self, tmp: Option<&Path>) {
        if let Some(t) = tmp {
            let _ = std::fs::remove_dir_all(t);
        }
        if self.created && std::fs::read_dir(&self.path).map(|d| d.count() <= 1).unwrap_or(false) {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}
