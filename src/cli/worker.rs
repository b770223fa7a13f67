//! The hidden subcommands a plugin runs under (see `surfbench::run::worker`). Both answer
//! on descriptor 3 (`plugin::child::WIRE_FD`), never on stdout, which is the plugin's own:
//! `__probe LIB` loads a library and says what it exports; `__probe LIB --solve N` and
//! `__probe LIB --intersect K` make one probe call each; `__worker --case FILE --item K
//! --seed S [--method NAME]` runs one work item (or one plugin method of it). They run user
//! code: they are children of `surfbench run`, so a crash ends only them.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use surfbench::plugin::child::answer;

/// Run a hidden subcommand if argv names one; its exit status.
pub fn hidden(argv: &[OsString]) -> Option<u8> {
    match argv.get(1)?.to_str()? {
        "__probe" => Some(probe(&argv[2..])),
        "__worker" => Some(worker(&argv[2..])),
        "__hunt" => Some(hunt(&argv[2..])),
        _ => None,
    }
}

fn reply(r: Result<String, String>) -> u8 {
    match r {
        Ok(json) => match answer(json.as_bytes()) {
            Ok(()) => 0,
            Err(e) => {
                eprintln!("cannot answer on descriptor 3: {e}");
                2
            }
        },
        Err(e) => {
            eprintln!("{e}");
            2
        }
    }
}

fn probe(args: &[OsString]) -> u8 {
    use surfbench::plugin::{probe_intersect, probe_load, probe_solve, Loaded};
    let Some(lib) = args.first().map(Path::new) else {
        eprintln!("__probe: usage: __probe LIB [--solve N | --intersect K]");
        return 2;
    };
    let what = args.get(1).and_then(|s| s.to_str());
    let k: Option<i64> = args.get(2).and_then(|s| s.to_str()).and_then(|s| s.parse().ok());
    reply((|| -> Result<String, String> {
        let json = |v: Result<String, serde_json::Error>| v.map_err(|e| e.to_string());
        match (what, k) {
            (None, _) => json(serde_json::to_string(&probe_load(lib)?)),
            (Some("--solve"), Some(n)) if n > 0 => {
                let l = Loaded::open(lib)?;
                json(serde_json::to_string(&probe_solve(&l, n as usize).ok_or("no surfbench_solve")?))
            }
            (Some("--intersect"), Some(k)) => {
                let l = Loaded::open(lib)?;
                json(serde_json::to_string(&probe_intersect(&l, k as i32).ok_or("no surfbench_intersect, or no such kind")?))
            }
            _ => Err("__probe: usage: __probe LIB [--solve N | --intersect K]".into()),
        }
    })())
}

fn worker(args: &[OsString]) -> u8 {
    let (mut case, mut item, mut seed, mut method) = (None, None, 0u64, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = it.next().and_then(|v| v.to_str().map(str::to_string));
        match (a.to_str(), v) {
            (Some("--case"), Some(v)) => case = Some(PathBuf::from(v)),
            (Some("--item"), Some(v)) => item = v.parse::<usize>().ok(),
            (Some("--seed"), Some(v)) => seed = v.parse().unwrap_or(0),
            (Some("--method"), Some(v)) => method = Some(v),
            _ => {
                eprintln!("__worker: usage: __worker --case FILE --item K --seed S [--method NAME]");
                return 2;
            }
        }
    }
    let (Some(case), Some(item)) = (case, item) else {
        eprintln!("__worker: --case and --item are required");
        return 2;
    };
    reply(surfbench::run::in_worker::serve(&case, item, seed, method))
}

/// `__hunt --case FILE (--surface K --method NAME | --family F --solver S) --seed S --budget N`:
/// hunt one plugin item (a ray method on a surface, or a solver on a family).
fn hunt(args: &[OsString]) -> u8 {
    let (mut case, mut surface, mut method, mut seed, mut budget) = (None, None, None, 0u64, surfbench::hunt::DEFAULT_BUDGET);
    let (mut family, mut solver) = (None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v = it.next().and_then(|v| v.to_str().map(str::to_string));
        match (a.to_str(), v) {
            (Some("--case"), Some(v)) => case = Some(PathBuf::from(v)),
            (Some("--surface"), Some(v)) => surface = v.parse::<usize>().ok(),
            (Some("--method"), Some(v)) => method = Some(v),
            (Some("--seed"), Some(v)) => seed = v.parse().unwrap_or(0),
            (Some("--budget"), Some(v)) => budget = v.parse().unwrap_or(budget),
            (Some("--family"), Some(v)) => family = Some(v),
            (Some("--solver"), Some(v)) => solver = Some(v),
            _ => {
                eprintln!("__hunt: usage: __hunt --case FILE (--surface K --method NAME | --family F --solver S) --seed S --budget N");
                return 2;
            }
        }
    }
    if let (Some(case), Some(family), Some(solver)) = (&case, &family, &solver) {
        return reply(surfbench::run::in_worker::serve_poly_hunt(case, family, solver, seed, budget));
    }
    let (Some(case), Some(surface), Some(method)) = (case, surface, method) else {
        eprintln!("__hunt: --case, --surface and --method are required");
        return 2;
    };
    reply(surfbench::run::in_worker::serve_hunt(&case, surface, &method, seed, budget))
}
