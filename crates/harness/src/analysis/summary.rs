//! `summary.csv`: per (case, formula, method, oracle, metric) the counts and the error
//! statistics ([`crate::numeric::stats`]), in first-appearance order.

use crate::numeric::stats::summarize;
use crate::rows::summary::SummaryRow;
use crate::rows::table::Group;
use crate::rows::CheckTable;

/// Quote a word for a POSIX shell when it needs it.
pub fn shell(s: &str) -> String {
    if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=@:+,".contains(c)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// The command that reruns one work item (`case/surface`) of a case file with a seed.
pub fn repro(file: &str, case: &str, subject: &str, seed: u64) -> String {
    let filter = glob::Pattern::escape(&format!("{case}/{subject}"));
    format!("surfbench run {} --filter {} --seed {seed} --out repro", shell(file), shell(&filter))
}

/// The summary rows of `checks` (failing rows get a repro command when the case file is
/// known), from its group digests: a summary group is the digests of one (case, formula,
/// method, oracle, metric) over its surfaces, ordered by first row; its worst row is the
/// last of the largest errors, as over the rows themselves.
pub fn summary(checks: &CheckTable, r: &crate::rows::Results) -> Vec<SummaryRow> {
    checks
        .gathered(crate::rows::GroupKey::of_group)
        .into_iter()
        .map(|(k, g)| {
            let errs: Vec<f64> = g.iter().flat_map(|x| x.errors.iter().copied()).collect();
            let s = summarize(&errs);
            let worst = Group::worst_of(g.iter().copied()).expect("non-empty");
            let n: usize = g.iter().map(|x| x.n).sum();
            let pass: usize = g.iter().map(|x| x.pass).sum();
            let fail: usize = g.iter().map(|x| x.fail).sum();
            let repro = match r.cases.iter().find(|c| c.name == k.case) {
                Some(c) if fail > 0 => repro(&c.file, &k.case, &worst.subject.to_string(), r.env.seed),
                _ => String::new(),
            };
            SummaryRow {
                case: k.case,
                label: k.label,
                method: k.method,
                oracle: k.oracle,
                metric: k.metric,
                n,
                pass,
                fail,
                unconditioned: n - pass - fail,
                err_max: s.max,
                err_p99: s.p99,
                err_median: s.median,
                worst_input: worst.input_text(),
                worst_surface: worst.subject.to_string(),
                repro,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn repro_commands_quote_and_escape() {
        assert_eq!(super::shell("cases/a.toml"), "cases/a.toml");
        assert_eq!(super::shell("it's here"), "'it'\\''s here'");
        let r = super::repro("cases/solvers/families.toml", "solver-families", "[solvers]", 3);
        assert_eq!(r, "surfbench run cases/solvers/families.toml --filter 'solver-families/[[]solvers[]]' --seed 3 --out repro");
        assert!(glob::Pattern::new("solver-families/[[]solvers[]]").unwrap().matches("solver-families/[solvers]"));
    }
}
