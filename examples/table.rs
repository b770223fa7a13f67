//! The root-solver comparison on every family, printed (what `[solvers]` writes to
//! solvers.csv): `cargo run --release --example table`.

use surfbench::spec::names::{Named, SolverFamily};
#[allow(unused_imports)]
use Named as _;

fn main() {
    let (rows, _) = surfbench::checks::solvers::table(&SolverFamily::ALL, 2000, 1, surfbench::solver::registry());
    for r in rows {
        println!(
            "{:14} {:16} ns {:8.1} med {:9.2e} p99 {:9.2e} max {:9.2e} wrong {:4} miss {:4} spur {:4} nom {:9.2e} {}",
            r.family,
            r.solver,
            r.ns_median,
            r.err_median,
            r.err_p99,
            r.err_max,
            r.wrong_count,
            r.missed,
            r.spurious,
            r.nominal_err_max,
            if r.pareto { "*" } else { "" }
        );
    }
}
