//! Work items of cases with plugins run in a worker: this executable re-run as
//! `__worker --case FILE --item K --seed S` (K: the item's position among its case's items).
//! The worker ([`super::in_worker`]) loads the case, runs the item exactly as the parent would
//! (the same code and timing loops), and writes its rows as JSON on descriptor 3 (its stdout and stderr are the
//! plugin's, captured). The parent waits at most the plugin timeout; a worker that crashes,
//! hangs, exits or answers garbage costs only the plugin method it ran: that becomes a
//! failed row that says what happened (the signal, the timeout).

use super::output::{Output, Wire};
use std::path::Path;
use std::time::Duration;

/// What a worker printed to its stdout and stderr (the plugin's own output).
#[derive(Debug, Clone, Default)]
pub struct Said {
    /// Its stdout.
    pub stdout: crate::plugin::child::Captured,
    /// Its stderr.
    pub stderr: crate::plugin::child::Captured,
}

/// The parent's side: run item K of `case_file` (or its plugin method `method` alone) in a
/// worker; its check rows and the rest of its output, or Err saying why it gave none, with
/// what the worker printed either way.
pub fn call(
    exe: &Path,
    case_file: &Path,
    k: usize,
    seed: u64,
    timeout: Duration,
    method: Option<&str>,
) -> (Result<(Vec<crate::rows::Check>, Output), String>, Said) {
    let (k, seed) = (k.to_string(), seed.to_string());
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "__worker".as_ref(),
        "--case".as_ref(),
        case_file.as_os_str(),
        "--item".as_ref(),
        k.as_ref(),
        "--seed".as_ref(),
        seed.as_ref(),
    ];
    if let Some(m) = method {
        args.extend(["--method".as_ref(), std::ffi::OsStr::new(m)]);
    }
    let f = match crate::plugin::child::run(exe, &args, timeout) {
        Ok(f) => f,
        Err(e) => return (Err(format!("the plugin worker {e}")), Said::default()),
    };
    let said = Said { stdout: f.stdout.clone(), stderr: f.stderr.clone() };
    if let Some(why) = f.failure("the plugin worker") {
        return (Err(why), said);
    }
    let r = serde_json::from_slice::<Wire>(&f.wire)
        .map_err(|e| format!("the plugin worker's answer is not readable: {e}"))
        .and_then(Wire::unpack);
    (r, said)
}
