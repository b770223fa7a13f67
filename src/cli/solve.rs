//! `surfbench solve` and `surfbench solvers`.

pub fn solve(solver: &str, coeffs: &[String]) -> u8 {
    use surfbench::solver::{by_name, registry, trim};
    let mut c = vec![];
    for (i, s) in coeffs.iter().enumerate() {
        // Decimal, or a hex float as reports print worst inputs (`0x1.8p+1`, `-0x1p-3`).
        let parsed = surfbench::numeric::hexfloat::parse_hex(s.trim()).map(Ok).unwrap_or_else(|| s.trim().parse::<f64>());
        match parsed {
            Ok(v) if v.is_finite() => c.push(v),
            Ok(v) => {
                eprintln!("error: coefficient #{} (`{s}`) is not finite ({v}); accepted are finite numbers", i + 1);
                return 2;
            }
            Err(_) => {
                eprintln!(
                    "error: coefficient #{} (`{s}`) is not a number; accepted are finite decimal numbers such as -1.5e3, or hex floats such as 0x1.8p+1",
                    i + 1
                );
                return 2;
            }
        }
    }
    c.reverse(); // lowest power first
    let trimmed = match trim(&c) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {}", super::safe(&e.to_string()));
            return 2;
        }
    };
    if trimmed.len() == 1 {
        eprintln!("error: the leading coefficients are zero and the degree drops to 0 (a non-zero constant has no roots)");
        return 2;
    }
    let degree = trimmed.len() - 1;
    let cap = registry().iter().map(|s| s.max_degree()).max().unwrap_or(surfbench::solver::MAX_DEGREE);
    if degree > cap {
        eprintln!(
            "error: degree {degree}: accepted are degrees up to {cap} (aberth and sturm-bisect; the others up to {})",
            surfbench::solver::MAX_DEGREE
        );
        return 2;
    }
    let chosen: Vec<&dyn surfbench::solver::Solver> = if solver == "all" {
        registry().iter().copied().filter(|s| s.supports(degree)).collect()
    } else {
        match by_name(solver) {
            Some(s) => vec![s],
            None => {
                let names: Vec<&str> = registry().iter().map(|s| s.name()).collect();
                eprintln!("error: unknown solver `{solver}`; accepted: all, {}", names.join(", "));
                return 2;
            }
        }
    };
    if chosen.is_empty() {
        eprintln!("error: no registered solver supports degree {degree}");
        return 2;
    }
    let mut out = String::from("solver,re,im\n");
    let mut gave_up = false;
    let all = solver == "all";
    for s in chosen {
        match s.solve(trimmed) {
            Ok(r) => {
                // With `all`, a solver that found no root still has its line: empty re and im.
                if all && r.real.is_empty() && r.complex.is_empty() {
                    out.push_str(&format!("{},,\n", s.name()));
                }
                for x in &r.real {
                    out.push_str(&format!("{},{x:e},0\n", s.name()));
                }
                for (re, im) in &r.complex {
                    out.push_str(&format!("{},{re:e},{im:e}\n", s.name()));
                }
            }
            Err(e) if e.is_input_error() && !all => {
                eprintln!("error: {}", super::safe(&e.to_string()));
                return 2;
            }
            // With `all`, a solver that fails is a line of its own; the others still run.
            Err(e) if all => {
                let msg = super::safe(&e.to_string()).replace(['\n', '\r'], " ");
                out.push_str(&format!("{},error,\"{}\"\n", s.name(), msg.replace('"', "\"\"")));
            }
            Err(e) => {
                eprintln!("error: {}", super::safe(&e.to_string()));
                gave_up = true;
            }
        }
    }
    super::out(&out);
    // `all`: the input was valid, so 0 whatever the solvers did; one solver that failed: 1.
    if gave_up {
        1
    } else {
        0
    }
}

pub fn list() -> u8 {
    for s in surfbench::solver::registry() {
        super::outln(s.name().to_string());
    }
    0
}
