//! The hidden subcommands a plugin runs under (see `surfbench::run::worker`):
//! `__probe LIB` prints what a library exports, as JSON; `__worker --case FILE --item K
//! --seed S` runs one work item and prints its rows. Both run user code: they are children
//! of `surfbench run`, so a crash ends only them.

use std::ffi::OsString;
use std::path::PathBuf;

/// Run a hidden subcommand if argv names one; its exit status.
pub fn hidden(argv: &[OsString]) -> Option<u8> {
    match argv.get(1)?.to_str()? {
        "__probe" => Some(probe(argv.get(2)?)),
        "__worker" => Some(worker(&argv[2..])),
        _ => None,
    }
}

fn probe(lib: &OsString) -> u8 {
    match surfbench::plugin::abi_probe(std::path::Path::new(lib)) {
        Ok(ex) => {
            println!("{}", serde_json::to_string(&ex).unwrap_or_default());
            0
        }
        Err(e) => {
            eprintln!("{e}");
            2
        }
    }
}

fn worker(args: &[OsString]) -> u8 {
    let (mut case, mut item, mut seed) = (None, None, 0u64);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = it.next().and_then(|v| v.to_str().map(str::to_string));
        match (a.to_str(), v) {
            (Some("--case"), Some(v)) => case = Some(PathBuf::from(v)),
            (Some("--item"), Some(v)) => item = v.parse::<usize>().ok(),
            (Some("--seed"), Some(v)) => seed = v.parse().unwrap_or(0),
            _ => {
                eprintln!("__worker: usage: __worker --case FILE --item K --seed S");
                return 2;
            }
        }
    }
    let (Some(case), Some(item)) = (case, item) else {
        eprintln!("__worker: --case and --item are required");
        return 2;
    };
    match surfbench::run::worker::serve(&case, item, seed) {
        Ok(json) => {
            use std::io::Write;
            let mut o = std::io::stdout().lock();
            if o.write_all(json.as_bytes()).and_then(|_| o.flush()).is_err() {
                return 2;
            }
            0
        }
        Err(e) => {
            eprintln!("{e}");
            2
        }
    }
}
