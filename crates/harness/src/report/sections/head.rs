//! The top of the report, in the order a nightly reader needs it: the verdict (regressions
//! against the baseline, unexpected failures, expected failures that now pass), the counts
//! by area, and the environment.

use crate::analysis::Analysis;
use crate::report::doc::{bold, cell, code, prose, text, Block, Cell, Inline, Section, Table, Tone};
use crate::rows::Results;

/// The changes table (also `compare.md`): regressions in red, improvements in green, the
/// factor new/base with 3 significant digits, and a timing row's U-test p-value.
pub fn regression_table(regs: &[crate::analysis::compare::Change]) -> Table {
    let mut t = Table::new(&["kind", "case · formula · method · oracle · metric (or timing key)", "base", "new", "new/base", "p (U-test)"]);
    for r in regs {
        let tone = if r.kind.is_regression() { Tone::Bad } else { Tone::Good };
        let ratio = if r.ratio.is_nan() { "—".into() } else { crate::numeric::factor_text(r.ratio) };
        let p = if r.p_value.is_nan() { "—".into() } else { format!("{:.2e}", r.p_value) };
        t.row_cells(vec![
            vec![Inline::Status(tone, r.kind.name().into())],
            vec![code(r.key.to_string())],
            cell(&r.base),
            cell(&r.new),
            cell(ratio),
            cell(p),
        ]);
    }
    t
}

pub fn verdict(r: &Results, a: &Analysis) -> Section {
    let o = &a.outcome;
    let fails = r.checks.failed();
    let expected = a.expected.failing_as_declared;
    let status = if a.exit_code() == 0 { Inline::Status(Tone::Good, "PASS".into()) } else { Inline::Status(Tone::Bad, "FAIL".into()) };
    let mut s = Section::new("Verdict");
    let mut lead = vec![status];
    lead.extend(prose(&format!(" — {} checks, {fails} failing, {expected} of them declared in `expect_fail`.", r.checks.len())));
    s.push(Block::Para(lead));
    let count = |n: usize, bad: Tone| -> Cell {
        if n == 0 {
            vec![Inline::Status(Tone::Good, "none".into())]
        } else {
            vec![Inline::Status(bad, n.to_string())]
        }
    };
    let mut t = Table::new(&["what", "result"]);
    match &a.regressions {
        Some((dir, x)) => {
            t.row_cells(vec![prose(&format!("regressions against the baseline `{dir}`")), count(x.len(), Tone::Bad)]);
            let n = a.improvements.len();
            t.row_cells(vec![cell("improvements"), if n == 0 { cell("none") } else { vec![Inline::Status(Tone::Good, n.to_string())] }]);
        }
        None => t.row_cells(vec![cell("regressions"), prose("no baseline given (`--baseline DIR`)")]),
    }
    t.row_cells(vec![cell("unexpected failures"), count(o.unexpected_failures.len(), Tone::Bad)]);
    t.row_cells(vec![cell("expected failures that now pass"), count(o.unexpected_passes.len(), Tone::Warn)]);
    s.push(Block::Table(t));
    if let Some((dir, x)) = &a.regressions {
        if !x.is_empty() {
            s.push(Block::Para(prose(&format!("Regressions against `{dir}` (also `compare.md`, `compare.csv`):"))));
            s.push(Block::Table(regression_table(x)));
        }
        if !a.improvements.is_empty() {
            s.push(Block::Para(prose(&format!("Improvements against `{dir}`:"))));
            s.push(Block::Table(regression_table(&a.improvements)));
        }
    }
    if !o.unexpected_failures.is_empty() {
        s.push(Block::Para(vec![
            Inline::Status(Tone::Bad, "Unexpected failures".into()),
            text(" (the worst rows and the command that reproduces each are in "),
            Inline::Link { text: "Failing checks".into(), href: "#failing-checks".into() },
            text("):"),
        ]));
        s.push(Block::List(o.unexpected_failures.iter().map(|g| vec![text(g.to_string())]).collect()));
    }
    if !o.unexpected_passes.is_empty() {
        let mut p = vec![Inline::Status(Tone::Warn, "Expected failures that now pass".into())];
        p.extend(prose(" (declared in `expect_fail`, yet every check passes: remove the declaration, or find what changed):"));
        s.push(Block::Para(p));
        s.push(Block::List(o.unexpected_passes.iter().map(|g| vec![text(g.to_string())]).collect()));
    }
    if !o.stale.is_empty() {
        let mut p = vec![Inline::Status(Tone::Warn, "Expectations that match nothing".into())];
        p.extend(prose(" (an `expect_fail` entry no check row of this run falls under: a formula the case does not run, or a method with no judged rows; remove or correct it):"));
        s.push(Block::Para(p));
        s.push(Block::List(o.stale.iter().map(|g| vec![text(g.clone())]).collect()));
    }
    s
}

pub fn counts(a: &Analysis) -> Section {
    // [pass, fail expected, fail unexpected, checks, unconditioned] per area.
    let areas: Vec<(&str, [usize; 5])> =
        a.expected.areas.iter().map(|x| (x.area, [x.pass, x.fail_expected, x.fail_unexpected, x.n, x.unconditioned])).collect();
    let mut t = Table::new(&["area", "checks", "pass", "fail, expected", "fail, unexpected", "unconditioned"]);
    let mut total = [0usize; 5];
    for (a, e) in &areas {
        for k in 0..5 {
            total[k] += e[k];
        }
        let unexpected = if e[2] > 0 { vec![Inline::Status(Tone::Bad, e[2].to_string())] } else { cell("0") };
        t.row_cells(vec![
            cell(*a),
            cell(e[3].to_string()),
            cell(e[0].to_string()),
            cell(e[1].to_string()),
            unexpected,
            cell(e[4].to_string()),
        ]);
    }
    t.row_cells(vec![
        vec![bold("all")],
        vec![bold(total[3].to_string())],
        vec![bold(total[0].to_string())],
        vec![bold(total[1].to_string())],
        vec![bold(total[2].to_string())],
        vec![bold(total[4].to_string())],
    ]);
    Section::new("Counts")
        .block(Block::Table(t))
        .para(prose("Unconditioned: rows whose tolerance is not finite (the condition number of a multiple root, or one that overflowed), so they can neither pass nor fail; their errors are still in the tables."))
}

/// The environment block's line on the certified reference (issue #30).
fn reference_use(u: &crate::rows::env::ReferenceUse) -> String {
    let total = u.filtered + u.exact;
    // Mean time per polynomial on a path (unknown in reports written before it was timed).
    let per = |ns: u64, n: u64| {
        if n == 0 || (u.filtered_ns == 0 && u.exact_ns == 0) {
            String::new()
        } else {
            format!(", {} each", crate::numeric::ns_text(ns as f64 / n as f64))
        }
    };
    if u.exact_only {
        format!("exact path only (`--reference exact`): {} polynomials{}", u.exact, per(u.exact_ns, u.exact))
    } else if total == 0 {
        "filtered: no polynomial in this process".into()
    } else {
        let why: Vec<String> = u.undecided.named().iter().filter(|(_, n)| *n > 0).map(|(k, n)| format!("{k} {n}")).collect();
        format!(
            "filtered: {} of {total} polynomials decided by the filter ({:.2} %){}, {} by the exact path{} (mean wall time per polynomial, this process's threads){}",
            u.filtered,
            100.0 * u.filtered as f64 / total as f64,
            per(u.filtered_ns, u.filtered),
            u.exact,
            per(u.exact_ns, u.exact),
            if why.is_empty() { String::new() } else { format!("; left to the exact path: {}", why.join(", ")) }
        )
    }
}

/// The certified reference's use per input family, summed over the cases and surfaces
/// (`reference.csv` has them one by one).
fn reference_by_family(u: &crate::rows::env::ReferenceUse) -> Option<Table> {
    use crate::rows::env::SourceUse;
    let mut sums: Vec<SourceUse> = vec![];
    for r in &u.by_source {
        match sums.iter_mut().find(|x| x.source == r.source && x.family == r.family) {
            Some(x) => x.add(r),
            None => sums.push(r.clone()),
        }
    }
    if sums.is_empty() {
        return None;
    }
    sums.sort_by(|a, b| (a.source, &a.family).cmp(&(b.source, &b.family)));
    let mut t =
        Table::new(&["input", "family", "polynomials", "filter decided", "filtered, each", "exact path, each", "left to the exact path"]);
    let each = |ns: u64, n: u64| if n == 0 { "—".to_string() } else { crate::numeric::ns_text(ns as f64 / n as f64) };
    for x in sums {
        let why: Vec<String> = x.undecided.named().iter().filter(|(_, n)| *n > 0).map(|(k, n)| format!("{k} {n}")).collect();
        t.row(vec![
            x.source.name().into(),
            x.family.clone(),
            (x.filtered + x.exact).to_string(),
            x.share().map_or("—".into(), |s| format!("{:.2} %", 100.0 * s)),
            each(x.filtered_ns, x.filtered),
            each(x.exact_ns, x.exact),
            if why.is_empty() { "—".into() } else { why.join(", ") },
        ]);
    }
    Some(t)
}

pub fn environment(r: &Results) -> Section {
    let e = &r.env;
    let mut t = Table::new(&["what", "value"]);
    for (k, v) in [
        ("date (UTC)", e.date.clone()),
        ("commit", e.commit.clone()),
        ("branch", e.branch.clone()),
        ("seed", e.seed.to_string()),
        ("host", e.host.clone()),
        ("surfbench", e.version.clone()),
        ("threads", e.threads.to_string()),
        ("run time", format!("{:.1} s", e.run_seconds)),
        (
            "peak memory (RSS, the run)",
            if e.peak_rss_mb > 0.0 {
                format!("{:.0} MB for {} check rows", e.peak_rss_mb, r.checks.len())
            } else {
                "— (not recorded)".into()
            },
        ),
        ("certified reference", reference_use(&e.reference)),
        ("shard", e.shard.clone().unwrap_or_else(|| "— (unsharded)".into())),
        ("cases", r.cases.len().to_string()),
    ] {
        t.row(vec![k.into(), v]);
    }
    let s = Section::new("Environment").block(Block::Table(t));
    match reference_by_family(&e.reference) {
        Some(by) => s.block(Block::Details {
            summary: "the certified reference per input family".into(),
            blocks: vec![
                Block::Para(prose("Over every case and surface (one row per case and surface in reference.csv; plugin items' references run in their worker processes and are not counted):")),
                Block::Table(by),
            ],
        }),
        None => s,
    }
}
