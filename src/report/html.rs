//! `index.html`: the report for a browser, with the plots inline, no CSV reading needed.

use crate::report::plots::Plot;
use crate::report::{Outcome, SummaryRow};
use crate::run::Report;
use std::fmt::Write as _;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A report section written as Markdown (headings, paragraphs, lists, pipe tables, `code`
/// and **bold**) as HTML, so index.html and report.md show the same generated tables.
pub fn from_markdown(md: &str) -> String {
    let inline = |t: &str| {
        let mut out = String::new();
        let mut code = false;
        for (i, part) in esc(t).split('`').enumerate() {
            if i > 0 {
                out.push_str(if code { "</code>" } else { "<code>" });
                code = !code;
            }
            let mut bold = false;
            for (j, b) in part.split("**").enumerate() {
                if j > 0 {
                    out.push_str(if bold { "</b>" } else { "<b>" });
                    bold = !bold;
                }
                out.push_str(b);
            }
        }
        out
    };
    let mut s = String::new();
    let (mut table, mut list) = (false, false);
    for line in md.lines() {
        let l = line.trim();
        let is_row = l.starts_with('|');
        if table && !is_row {
            s.push_str("</table>");
            table = false;
        }
        if list && !l.starts_with("- ") {
            s.push_str("</ul>");
            list = false;
        }
        if is_row {
            if l.starts_with("|---") {
                continue;
            }
            let cells: Vec<&str> = l.trim_matches('|').split(" | ").collect();
            let tag = if table { "td" } else { "th" };
            if !table {
                s.push_str("<table>");
                table = true;
            }
            s.push_str("<tr>");
            for c in cells {
                let _ = write!(s, "<{tag}>{}</{tag}>", inline(c.trim()));
            }
            s.push_str("</tr>");
        } else if let Some(h) = l.strip_prefix("## ") {
            let _ = write!(s, "<h2>{}</h2>", inline(h));
        } else if let Some(item) = l.strip_prefix("- ") {
            if !list {
                s.push_str("<ul>");
                list = true;
            }
            let _ = write!(s, "<li>{}</li>", inline(item));
        } else if !l.is_empty() {
            let _ = write!(s, "<p>{}</p>", inline(l));
        }
    }
    if table {
        s.push_str("</table>");
    }
    if list {
        s.push_str("</ul>");
    }
    s
}

/// The whole page.
pub fn page(
    r: &Report,
    o: &Outcome,
    summary: &[SummaryRow],
    plots: &[Plot],
    derived: &crate::report::Derived,
) -> String {
    let mut s = String::from("<!doctype html><html><head><meta charset=\"utf-8\"><title>surfbench report</title><style>body{font-family:sans-serif;margin:2em;max-width:1200px}table{border-collapse:collapse;margin:1em 0;font-size:13px}td,th{border:1px solid #ccc;padding:3px 6px}th{background:#eee}.fails{color:#b00;font-weight:bold}.holds{color:#070}img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}</style></head><body><h1>surfbench report</h1>");
    let fails = r.checks.iter().filter(|c| !c.pass).count();
    let _ = write!(
        s,
        "<p>{} checks, {} fail; {} unexpected failures; {} expected failures that now pass.</p>",
        r.checks.len(),
        fails,
        o.unexpected_failures.len(),
        o.unexpected_passes.len()
    );
    s.push_str("<h2>Findings: printed formulas that fail</h2><table><tr><th>label</th><th>surface</th><th>point</th><th>printed</th><th>correct</th><th>printed/correct</th><th>correct form</th></tr>");
    for f in &r.findings {
        let _ = write!(s, "<tr><td>{}</td><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", esc(&f.label), esc(&f.surface), esc(&f.point), esc(&f.printed), esc(&f.correct), esc(&f.ratio), esc(&f.correct_form));
    }
    s.push_str("</table><h2>Lecture verdicts</h2><table><tr><th>label</th><th>statement</th><th>surface</th><th>verdict</th><th>max error</th></tr>");
    for v in &r.verdicts {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>",
            esc(&v.label),
            esc(&v.statement),
            esc(&v.surface),
            esc(&v.verdict),
            esc(&v.verdict),
            esc(&v.max_err)
        );
    }
    s.push_str("</table>");
    s.push_str(&from_markdown(&derived.sections()));
    if !r.images.is_empty() {
        s.push_str("<h2>Error images</h2><p>Per pixel, log10 of the relative t error of the nearest hit against the certified reference: <img src=\"images/legend.png\" alt=\"colour scale\" style=\"vertical-align:middle;width:256px;height:16px\"> −17 (left) … 0 (right); <span style=\"background:#f0f\">&nbsp;magenta&nbsp;</span> missed hit, <span style=\"background:#000;color:#fff\">&nbsp;black&nbsp;</span> spurious hit, white: no hit.</p><div style=\"display:flex;flex-wrap:wrap;gap:8px\">");
        for i in &r.images {
            let _ = write!(
                s,
                "<figure style=\"width:260px;margin:0\"><img src=\"images/{}.png\" alt=\"{}\" style=\"width:256px;image-rendering:pixelated\"><figcaption style=\"font-size:11px\">{}</figcaption></figure>",
                i.file,
                esc(&i.title),
                esc(&i.title)
            );
        }
        s.push_str("</div>");
    }
    s.push_str("<h2>Plots</h2>");
    for p in plots {
        let _ = write!(
            s,
            "<h3>{}</h3><img src=\"plots/{}.png\" alt=\"{}\">",
            esc(&p.title),
            p.file,
            esc(&p.title)
        );
    }
    s.push_str("<h2>Unexpected failures</h2><ul>");
    for (c, su, f) in &o.unexpected_failures {
        let _ = write!(s, "<li>{} / {} / {}</li>", esc(c), esc(su), esc(f));
    }
    s.push_str("</ul><h2>Expected failures that now pass</h2><ul>");
    for (c, su, f) in &o.unexpected_passes {
        let _ = write!(s, "<li>{} / {} / {}</li>", esc(c), esc(su), esc(f));
    }
    s.push_str("</ul><h2>Summary</h2><table><tr><th>case</th><th>formula</th><th>method</th><th>oracle</th><th>metric</th><th>n</th><th>fail</th><th>max</th><th>p99</th><th>median</th><th>worst input</th></tr>");
    for x in summary {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.2e}</td><td><code>{}</code></td></tr>",
            esc(&x.case), esc(&x.formula), esc(&x.method), esc(&x.oracle), esc(&x.metric), x.n, x.fail, x.err_max, x.err_p99, x.err_median, esc(&x.worst_input)
        );
    }
    s.push_str("</table>");
    if !r.solvers.is_empty() {
        s.push_str("<h2>Root solvers</h2><table><tr><th>family</th><th>solver</th><th>n</th><th>median ns</th><th>median err</th><th>p99 err</th><th>max err</th><th>wrong count</th><th>missed</th><th>spurious</th><th>front</th></tr>");
        for x in &r.solvers {
            let _ = write!(
                s,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.0}</td><td>{:.2e}</td><td>{:.2e}</td><td>{:.2e}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(&x.family), esc(&x.solver), x.n, x.ns_median, x.err_median, x.err_p99, x.err_max, x.wrong_count, x.missed, x.spurious, if x.pareto { "★" } else { "" }
            );
        }
        s.push_str("</table>");
    }
    if !r.timings.is_empty() {
        s.push_str("<h2>Intersection timings</h2><table><tr><th>case</th><th>formula</th><th>surface:method</th><th>n</th><th>median ns</th><th>p10</th><th>p90</th></tr>");
        for t in &r.timings {
            let _ = write!(s, "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.0}</td><td>{:.0}</td><td>{:.0}</td></tr>", esc(&t.case), esc(&t.formula), esc(&t.method), t.n, t.ns_median, t.ns_p10, t.ns_p90);
        }
        s.push_str("</table>");
    }
    s.push_str("<h2>What each case modelled</h2><table><tr><th>case</th><th>surface</th><th>representations</th></tr>");
    for i in &r.items {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&i.case),
            esc(&i.surface),
            esc(&i.modelled)
        );
    }
    s.push_str(
        "</table><h2>Tolerances</h2><table><tr><th>name</th><th>value</th><th>reason</th></tr>",
    );
    for t in crate::tolerance::TABLE {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{:e}</td><td>{}</td></tr>",
            t.name,
            t.value,
            esc(&t.reason.split_whitespace().collect::<Vec<_>>().join(" "))
        );
    }
    s.push_str("</table></body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    #[test]
    fn markdown_tables_lists_and_inline() {
        let h = super::from_markdown(
            "## T\n\nsee `a<b` **now**\n\n| x | y |\n|---|---|\n| 1 | 2 |\n\n- one\n- two\n",
        );
        assert_eq!(h, "<h2>T</h2><p>see <code>a&lt;b</code> <b>now</b></p><table><tr><th>x</th><th>y</th></tr><tr><td>1</td><td>2</td></tr></table><ul><li>one</li><li>two</li></ul>");
    }
}
