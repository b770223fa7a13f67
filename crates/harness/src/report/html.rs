//! The document as one HTML page (`index.html`): a table of contents with anchors, tables
//! that scroll inside their box, figures inline. Every text and attribute is escaped.

use crate::report::doc::{Block, Doc, Figure, Inline, Section, Tone};
use std::fmt::Write as _;

/// Escape text for HTML content and attribute values.
pub fn esc(s: &str) -> String {
    escape(s, true)
}

/// Escape text for HTML content outside attributes (also Markdown's text): `&`, `<`, `>` and
/// control characters; quotes stay as they are.
pub fn text(s: &str) -> String {
    escape(s, false)
}

/// The one HTML escaper: `&`, `<`, `>`, the quotes when `quotes`, and control characters
/// other than line feed and tab as numeric references.
fn escape(s: &str, quotes: bool) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' if quotes => out.push_str("&quot;"),
            '\'' if quotes => out.push_str("&#39;"),
            c if c.is_control() && c != '\n' && c != '\t' => {
                let _ = write!(out, "&#x{:x};", c as u32);
            }
            c => out.push(c),
        }
    }
    out
}

/// A relative link target: only report-relative paths and anchors are kept.
fn href(h: &str) -> String {
    if h.contains("://") || h.starts_with("javascript:") || h.starts_with('/') {
        "#".into()
    } else {
        esc(&h.replace(' ', "%20"))
    }
}

fn tone(t: Tone) -> &'static str {
    match t {
        Tone::Plain => "",
        Tone::Good => "good",
        Tone::Bad => "bad",
        Tone::Warn => "warn",
    }
}

fn inline(parts: &[Inline]) -> String {
    parts
        .iter()
        .map(|p| match p {
            Inline::Text(t) => esc(t),
            Inline::Code(t) => format!("<code>{}</code>", esc(t)),
            Inline::Bold(t) => format!("<b>{}</b>", esc(t)),
            Inline::Link { text, href: h } => format!("<a href=\"{}\">{}</a>", href(h), esc(text)),
            Inline::Status(Tone::Plain, t) => esc(t),
            Inline::Status(k, t) => format!("<span class=\"{}\">{}</span>", tone(*k), esc(t)),
        })
        .collect()
}

/// Is a cell a number (right-aligned, tabular digits)? One text or code part that parses as
/// f64 (`inf` and `NaN` too), or "—", optionally with a unit (`ns`, `s`, `×`, `%`, `MB`).
/// Rows from which a table of three or more columns is sortable and filterable (tables.js).
pub const SORTABLE: usize = 8;
/// Rows beyond which a table scrolls in a box of its own height (its header sticks).
pub const LONG: usize = 30;

/// The sort and filter script, inlined at the end of the page (nothing is fetched).
const SCRIPT: &str = include_str!("../../assets/tables.js");

fn numeric(c: &[Inline]) -> bool {
    let [Inline::Text(t) | Inline::Code(t) | Inline::Bold(t) | Inline::Status(_, t)] = c else { return false };
    let t = t.trim();
    let bare = ["ns", "µs", "ms", "s", "×", "x", "%", "MB"].iter().find_map(|u| t.strip_suffix(u)).unwrap_or(t).trim();
    !bare.is_empty() && (bare == "—" || bare == "∞" || bare.parse::<f64>().is_ok())
}

fn figure(s: &mut String, f: &Figure, small: bool) {
    let class = if small { " class=\"small\"" } else { "" };
    // SVG first (it scales with the page, its text stays sharp), the PNG a link away.
    match &f.svg {
        Some(svg) => {
            let _ = write!(
                s,
                "<figure{class}><a href=\"{}\"><img src=\"{}\" alt=\"{}\" loading=\"lazy\"></a><figcaption>{} (<a href=\"{}\">PNG</a>)</figcaption></figure>",
                href(svg),
                href(svg),
                esc(&f.title),
                esc(&f.title),
                href(&f.src)
            );
        }
        None => {
            let _ = write!(
                s,
                "<figure{class}><img src=\"{}\" alt=\"{}\" loading=\"lazy\"><figcaption>{}</figcaption></figure>",
                href(&f.src),
                esc(&f.title),
                esc(&f.title)
            );
        }
    }
}

fn blocks(s: &mut String, bs: &[Block]) {
    for b in bs {
        match b {
            Block::Para(p) => {
                let _ = write!(s, "<p>{}</p>", inline(p));
            }
            Block::List(items) => {
                s.push_str("<ul>");
                for i in items {
                    let _ = write!(s, "<li>{}</li>", inline(i));
                }
                s.push_str("</ul>");
            }
            Block::Table(t) => {
                // Long tables scroll in a box of their own, so the sticky header stays in
                // view; tables of SORTABLE rows or more get the sort and filter script.
                let long = if t.rows.len() > LONG { " long" } else { "" };
                // (A two-column what/value table is a list, not data to sort.)
                let sortable = if t.rows.len() >= SORTABLE && t.header.len() > 2 { " class=\"sortable\"" } else { "" };
                let _ = write!(s, "<div class=\"scroll{long}\"><table{sortable}><thead><tr>");
                for h in &t.header {
                    let _ = write!(s, "<th>{}</th>", esc(h));
                }
                s.push_str("</tr></thead><tbody>");
                // A column is right-aligned when every cell of it is a number (or empty).
                let num: Vec<bool> = (0..t.header.len())
                    .map(|j| t.rows.iter().all(|r| r.get(j).is_none_or(|c| c.is_empty() || numeric(c))) && !t.rows.is_empty())
                    .collect();
                for r in &t.rows {
                    s.push_str("<tr>");
                    for (j, c) in r.iter().enumerate() {
                        let class = if num.get(j).copied().unwrap_or(false) { " class=\"num\"" } else { "" };
                        let _ = write!(s, "<td{class}>{}</td>", inline(c));
                    }
                    s.push_str("</tr>");
                }
                s.push_str("</tbody></table></div>");
            }
            Block::Figures(f) => {
                s.push_str("<div class=\"figs\">");
                for x in f {
                    figure(s, x, false);
                }
                s.push_str("</div>");
            }
            Block::Gallery(f) => {
                s.push_str("<div class=\"gallery\">");
                for x in f {
                    figure(s, x, true);
                }
                s.push_str("</div>");
            }
            Block::Details { summary, blocks: inner } => {
                let _ = write!(s, "<details><summary>{}</summary>", inline(&crate::report::doc::prose(summary)));
                blocks(s, inner);
                s.push_str("</details>");
            }
        }
    }
}

fn section(s: &mut String, x: &Section, level: usize) {
    let _ = write!(s, "<section id=\"{}\"><h{level}>{}</h{level}>", esc(&x.id), esc(&x.title));
    blocks(s, &x.blocks);
    for sub in &x.subsections {
        section(s, sub, level + 1);
    }
    s.push_str("</section>");
}

fn toc(s: &mut String, d: &Doc) {
    s.push_str("<nav class=\"toc\"><b>Contents</b><ol>");
    for x in &d.sections[d.toc_after.min(d.sections.len())..] {
        let _ = write!(s, "<li><a href=\"#{}\">{}</a>", esc(&x.id), esc(&x.title));
        if !x.subsections.is_empty() {
            s.push_str("<ol>");
            for sub in &x.subsections {
                let _ = write!(s, "<li><a href=\"#{}\">{}</a></li>", esc(&sub.id), esc(&sub.title));
            }
            s.push_str("</ol>");
        }
        s.push_str("</li>");
    }
    s.push_str("</ol></nav>");
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;margin:0 auto;padding:1em;max-width:1200px;line-height:1.4;color:#222}\
h1{margin-top:0}h2{border-bottom:1px solid #ddd;padding-bottom:.2em;margin-top:1.6em}\
.scroll{overflow-x:auto;max-width:100%;margin:.8em 0}table{border-collapse:collapse;font-size:13px}\
td,th{border:1px solid #ccc;padding:3px 6px;text-align:left;vertical-align:top}th{background:#eee;position:sticky;top:0;z-index:1}\
.scroll.long{max-height:75vh;overflow:auto}th.sort{cursor:pointer}th[aria-sort=ascending]::after{content:\" \\25B2\"}th[aria-sort=descending]::after{content:\" \\25BC\"}\
.tablebar{margin:.6em 0 -.4em;font-size:13px}.tablebar input{font:inherit;padding:2px 6px;width:min(22em,100%)}.tablebar .count{margin-left:.6em;color:#555}\
code{font-size:12px}p code,li code{overflow-wrap:anywhere}td code{white-space:nowrap}td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}.good{color:#070;font-weight:600}.bad{color:#b00;font-weight:700}.warn{color:#a60;font-weight:600}\
figure{margin:.4em 0}.figs{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(440px,100%),1fr));gap:10px}figure img{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:12px;color:#555}\
.gallery{display:flex;flex-wrap:wrap;gap:8px}.gallery figure.small{width:260px;margin:0}.gallery img{width:256px;image-rendering:pixelated}\
.toc{background:#f6f6f6;border:1px solid #ddd;padding:.5em 1em;font-size:14px}.toc ol{margin:.2em 0;padding-left:1.4em}\
.pair{display:flex;flex-wrap:wrap;gap:0 2.5em}.pair>section{flex:1 1 360px;min-width:0}details{margin:.6em 0}summary{cursor:pointer;font-weight:600}@media(max-width:600px){body{padding:.5em}td,th{font-size:12px}}";

/// Render the document as a page.
pub fn render(d: &Doc) -> String {
    let mut s = format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{STYLE}</style></head><body><h1>{}</h1>",
        esc(&d.title),
        esc(&d.title)
    );
    blocks(&mut s, &d.lead);
    // The head's sections after the first (counts, environment) side by side when wide.
    let pair = 1..d.toc_after.min(d.sections.len());
    for (i, x) in d.sections.iter().enumerate() {
        if pair.len() > 1 && i == pair.start {
            s.push_str("<div class=\"pair\">");
        }
        if i == d.toc_after {
            if pair.len() > 1 {
                s.push_str("</div>");
            }
            toc(&mut s, d);
        }
        section(&mut s, x, 2);
    }
    if s.contains("<table class=\"sortable\">") {
        let _ = write!(s, "<script>{SCRIPT}</script>");
    }
    s.push_str("</body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::doc::{cell, Section, Table};

    #[test]
    fn everything_is_escaped() {
        let mut t = Table::new(&["<th>"]);
        t.row(vec!["<script>alert(1)</script>".into()]);
        let d = Doc {
            title: "a\"b".into(),
            lead: vec![],
            toc_after: 0,
            sections: vec![Section::new("<s>").block(Block::Table(t)).block(Block::Figures(vec![Figure {
                src: "plots/x\".png".into(),
                svg: None,
                title: "t\"".into(),
            }]))],
        };
        let h = render(&d);
        assert!(!h.contains("<script>") && !h.contains("<s>") && !h.contains("x\".png"), "{h}");
        assert!(h.contains("&lt;script&gt;") && h.contains("<meta name=\"viewport\""));
        let _ = cell("");
    }
}
