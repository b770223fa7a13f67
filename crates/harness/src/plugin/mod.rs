//! User code as plugins (`[[plugin]]` of a case): a shared library with the C ABI of
//! `plugins/surfbench_plugin.h` becomes the solver and/or the intersector `plugin:NAME`,
//! and a `command` becomes a batch peer solver (one process per batch, text protocol).
//!
//! A library is probed ([`probe`]) when its case is loaded: its ABI version, the degrees its
//! `surfbench_solve` accepts and the kinds its `surfbench_intersect` accepts. With a worker
//! executable set ([`set_worker`], the CLI sets its own binary), the probe and every work
//! item of a case with plugins run in a child process, so a plugin that crashes or hangs
//! costs only its own rows (see `run::worker`).

mod abi;
mod batch;
pub mod child;
pub mod fpenv;

pub use abi::{
    empty_intersectors, empty_solver, empty_solvers, judge_intersect, judge_solve, probe_here as abi_probe, probe_intersect, probe_load,
    probe_solve, Exports, Loaded, PluginIntersector, PluginSolver, ProbeCall, ABI_VERSION, PROBE_DEGREES, PROBE_KINDS,
};
pub use batch::BatchPeer;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Where a plugin's code is.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A shared library (the C ABI), resolved against the case file's folder.
    Library(PathBuf),
    /// A batch peer: argv, run in the case file's folder.
    Command {
        /// The program and its arguments.
        argv: Vec<String>,
        /// The folder it runs in.
        dir: PathBuf,
    },
}

/// One `[[plugin]]` of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct PluginSpec {
    /// The plugin's name.
    pub name: String,
    /// Where it comes from.
    pub source: Source,
}

thread_local! {
    /// The contract violations of this thread's plugin calls since the last
    /// [`take_violations`] (FP environment changed, a count out of range).
    static VIOLATIONS: std::cell::RefCell<Vec<String>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Record a violation of the plugin contract by the current call on this thread.
pub fn violation(why: String) {
    VIOLATIONS.with(|v| v.borrow_mut().push(why));
}

/// The violations recorded on this thread since the last call (the checks take them right
/// after each plugin call, on the thread that made it).
pub fn take_violations() -> Vec<String> {
    VIOLATIONS.with(|v| std::mem::take(&mut *v.borrow_mut()))
}

static WORKER: OnceLock<PathBuf> = OnceLock::new();

/// Run probes and plugin work items in child processes of this executable (the CLI passes
/// its own path; it must understand the hidden `__worker` and `__probe` subcommands).
pub fn set_worker(exe: PathBuf) {
    let _ = WORKER.set(exe);
}

/// The worker executable, when one is set.
pub fn worker() -> Option<&'static Path> {
    WORKER.get().map(PathBuf::as_path)
}

/// The name of a signal, for rows and messages.
pub fn signal_name(sig: i32) -> String {
    let name = match sig {
        4 => "SIGILL",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        13 => "SIGPIPE",
        15 => "SIGTERM",
        _ => "",
    };
    if name.is_empty() {
        format!("signal {sig}")
    } else {
        format!("signal {sig} ({name})")
    }
}

/// Seconds each probe child may take (loading the library, or one probe call) unless the
/// run sets its plugin timeout ([`set_timeout`]).
pub const PROBE_TIMEOUT: f64 = 10.0;

static TIMEOUT: OnceLock<std::time::Duration> = OnceLock::new();

/// The plugin timeout of this run (`--plugin-timeout`): each load-time probe and each batch
/// peer run outside a worker gets it.
pub fn set_timeout(t: std::time::Duration) {
    let _ = TIMEOUT.set(t);
}

/// The plugin timeout ([`PROBE_TIMEOUT`] unless set).
pub fn timeout() -> std::time::Duration {
    TIMEOUT.get().copied().unwrap_or(std::time::Duration::from_secs_f64(PROBE_TIMEOUT))
}

static IN_WORKER: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// This process is a plugin worker: the processes it starts stay in its process group,
/// which its parent kills at the timeout and when it ends.
pub fn set_in_worker() {
    IN_WORKER.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Is this process a plugin worker?
pub fn in_worker() -> bool {
    IN_WORKER.load(std::sync::atomic::Ordering::SeqCst)
}

/// Probe a library: in child processes when a worker is set (one to load it, then one per
/// degree and kind, so a crash or hang on one costs only that one), else here.
pub fn probe(lib: &Path) -> Result<Exports, String> {
    let Some(exe) = worker() else {
        return abi::probe_here(lib);
    };
    let timeout = self::timeout();
    let call = |extra: &[&str]| -> Result<Vec<u8>, String> {
        let mut args: Vec<&std::ffi::OsStr> = vec!["__probe".as_ref(), lib.as_os_str()];
        args.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
        let f = child::run(exe, &args, timeout).map_err(|e| format!("the probe {e}"))?;
        match f.failure("the probe") {
            Some(why) => Err(why),
            None => Ok(f.wire),
        }
    };
    let mut ex: Exports = serde_json::from_slice(&call(&[]).map_err(|e| format!("{e} while loading the library"))?)
        .map_err(|e| format!("the probe's answer is not readable: {e}"))?;
    if ex.abi != ABI_VERSION {
        return Ok(ex);
    }
    let (solve, intersect) = (ex.solve, ex.intersect);
    let mut crashed = vec![];
    let mut each = |what: &str, k: String, judge: &dyn Fn(&ProbeCall) -> Result<bool, String>| -> Result<bool, String> {
        match call(&[what, &k]) {
            Err(why) => {
                crashed.push(format!("{} {k}: {why}", if what == "--solve" { "degree" } else { "kind" }));
                Ok(true)
            }
            Ok(w) => {
                let c: ProbeCall = serde_json::from_slice(&w).map_err(|e| format!("the probe's answer is not readable: {e}"))?;
                judge(&c)
            }
        }
    };
    let mut degrees = vec![];
    let mut kinds = vec![];
    if solve {
        for n in PROBE_DEGREES {
            if each("--solve", n.to_string(), &|c| judge_solve(n, c).map_err(|e| format!("surfbench_solve {e}")))? {
                degrees.push(n);
            }
        }
    }
    if intersect {
        for k in PROBE_KINDS {
            if each("--intersect", k.to_string(), &|c| judge_intersect(k, c).map_err(|e| format!("surfbench_intersect {e}")))? {
                kinds.push(k);
            }
        }
    }
    ex.degrees = degrees;
    ex.kinds = kinds;
    ex.crashed = crashed;
    Ok(ex)
}

/// The plugins declared in this process, in order.
static DECLARED: std::sync::Mutex<Vec<PluginSpec>> = std::sync::Mutex::new(Vec::new());

/// Has `p` (this name from this source) been declared in this process?
pub fn is_declared(p: &PluginSpec) -> bool {
    DECLARED.lock().unwrap_or_else(|e| e.into_inner()).iter().any(|x| x == p)
}

/// Register a case's plugin: probe it and add its solver and/or intersector under
/// `plugin:NAME`. The same name declared again with the same source is the same plugin.
/// Called while a case is loaded (`run::load`), never while it is parsed.
pub fn declare(p: &PluginSpec) -> Result<(), String> {
    let name = format!("plugin:{}", p.name);
    let mut declared = DECLARED.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(prev) = declared.iter().find(|x| x.name == p.name) {
        if prev.source == p.source {
            return Ok(());
        }
        return Err(format!(
            "plugin `{}` is already declared with another source ({:?}); give each plugin its own name",
            p.name, prev.source
        ));
    }
    let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
    match &p.source {
        Source::Library(lib) => {
            if !lib.is_file() {
                return Err(format!(
                    "library {}: no such file (build it first; the shipped peers and examples are built by `make plugins`)",
                    lib.display()
                ));
            }
            let ex = probe(lib).map_err(|e| format!("library {}: {e}", lib.display()))?;
            if ex.abi != ABI_VERSION {
                return Err(format!(
                    "library {}: ABI version {} (surfbench_abi_version returned {}); accepted is {ABI_VERSION}",
                    lib.display(),
                    ex.abi,
                    ex.abi
                ));
            }
            if !ex.solve && !ex.intersect {
                return Err(format!(
                    "library {}: exports neither surfbench_solve nor surfbench_intersect; a plugin exports at least one",
                    lib.display()
                ));
            }
            if ex.degrees.is_empty() && ex.kinds.is_empty() {
                return Err(format!(
                    "library {}: answered −1 (not supported) to every probe{}{}: a listed plugin that checks nothing is refused",
                    lib.display(),
                    if ex.solve { format!(" of surfbench_solve (degrees {PROBE_DEGREES:?})") } else { String::new() },
                    if ex.intersect { format!(" of surfbench_intersect (kinds {PROBE_KINDS:?})") } else { String::new() },
                ));
            }
            if ex.solve && ex.degrees.is_empty() {
                eprintln!(
                    "warning: library {}: surfbench_solve answered −1 to every probe degree; plugin:{} is an intersector only",
                    lib.display(),
                    p.name
                );
            }
            let loaded: &'static OnceLock<Result<Loaded, String>> = Box::leak(Box::new(OnceLock::new()));
            if ex.solve {
                let s: &'static PluginSolver =
                    Box::leak(Box::new(PluginSolver { name: leak(name.clone()), lib: lib.clone(), degrees: ex.degrees.clone(), loaded }));
                crate::solver::register(s)?;
            }
            if ex.intersect {
                let x: &'static PluginIntersector =
                    Box::leak(Box::new(PluginIntersector { name: leak(name.clone()), lib: lib.clone(), kinds: ex.kinds.clone(), loaded }));
                crate::intersect::external::register(x)?;
            }
        }
        Source::Command { argv, dir } => {
            let peer = BatchPeer { name: leak(name), argv: argv.clone(), dir: dir.clone() };
            peer.probe(timeout()).map_err(|e| format!("command `{}`: {e}", argv.join(" ")))?;
            crate::solver::register(Box::leak(Box::new(peer)))?;
        }
    }
    declared.push(p.clone());
    Ok(())
}
