//! The document as Markdown (`report.md`). Every table cell is escaped (`|`, line breaks),
//! so each row has as many cells as its header; text outside code spans has `<`, `>` and
//! `&` as entities, so a name holding HTML is shown, never rendered.

use crate::report::doc::{Block, Doc, Inline, Section, Table, Tone};
use std::fmt::Write as _;

fn esc(s: &str) -> String {
    visible(s).replace('\\', "\\\\").replace('|', "\\|")
}

/// On one line, and with every other control character (an ESC from an environment
/// variable, say) shown escaped (`\u{1b}`), so nothing in report.md can drive a terminal
/// that prints it.
fn visible(s: &str) -> String {
    s.chars()
        .flat_map(|c| match c {
            '\n' | '\r' => vec![' '],
            c if c.is_control() && c != '\t' => c.escape_unicode().collect(),
            c => vec![c],
        })
        .collect()
}

/// Text outside code spans: HTML's three specials as entities ([`html::text`], the one
/// escaper), on one line.
fn plain(s: &str) -> String {
    crate::report::html::text(&visible(s))
}

fn inline(parts: &[Inline], in_table: bool) -> String {
    let code = |s: &str| if in_table { esc(s) } else { visible(s) };
    let e = |s: &str| if in_table { esc(&plain(s)) } else { plain(s) };
    parts
        .iter()
        .map(|p| match p {
            Inline::Text(t) => e(t),
            Inline::Code(t) => {
                let t = code(t);
                let fence = if t.contains('`') { "`` " } else { "`" };
                format!("{fence}{t}{}", fence.chars().rev().collect::<String>())
            }
            Inline::Bold(t) => format!("**{}**", e(t)),
            Inline::Link { text, href } => format!("[{}]({})", e(text), href.replace(' ', "%20")),
            Inline::Status(Tone::Plain, t) => e(t),
            Inline::Status(_, t) => format!("**{}**", e(t)),
        })
        .collect()
}

fn table(s: &mut String, t: &Table) {
    let _ = writeln!(s, "| {} |", t.header.iter().map(|h| esc(&plain(h))).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(s, "|{}", "---|".repeat(t.header.len()));
    for r in &t.rows {
        let cells: Vec<String> = (0..t.header.len()).map(|i| r.get(i).map(|c| inline(c, true)).unwrap_or_default()).collect();
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
}

fn blocks(s: &mut String, bs: &[Block]) {
    for b in bs {
        match b {
            Block::Para(p) => {
                let _ = writeln!(s, "{}\n", inline(p, false));
            }
            Block::List(items) => {
                for i in items {
                    let _ = writeln!(s, "- {}", inline(i, false));
                }
                s.push('\n');
            }
            Block::Table(t) => {
                table(s, t);
                s.push('\n');
            }
            Block::Figures(f) | Block::Gallery(f) => {
                for x in f {
                    let svg = x.svg.as_ref().map(|v| format!(" ([SVG]({v}))")).unwrap_or_default();
                    let _ = writeln!(s, "- [{}]({}){svg}", esc(&plain(&x.title)), x.src);
                }
                s.push('\n');
            }
            Block::Details { summary, blocks: inner } => {
                let _ = writeln!(s, "<details><summary>{}</summary>\n", crate::report::html::esc(summary));
                blocks(s, inner);
                s.push_str("</details>\n\n");
            }
        }
    }
}

fn section(s: &mut String, x: &Section, level: usize) {
    let _ = writeln!(s, "<a id=\"{}\"></a>\n\n{} {}\n", x.id, "#".repeat(level), plain(&x.title));
    blocks(s, &x.blocks);
    for sub in &x.subsections {
        section(s, sub, level + 1);
    }
}

/// Render the document.
pub fn render(d: &Doc) -> String {
    let mut s = format!("# {}\n\n", plain(&d.title));
    blocks(&mut s, &d.lead);
    for (i, x) in d.sections.iter().enumerate() {
        if i == d.toc_after {
            s.push_str("**Contents:** ");
            let links: Vec<String> = d.sections[i..].iter().map(|x| format!("[{}](#{})", esc(&plain(&x.title)), x.id)).collect();
            s.push_str(&links.join(" · "));
            s.push_str("\n\n");
        }
        section(&mut s, x, 2);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::doc::{cell, code, Block, Section};

    #[test]
    fn cells_are_escaped_so_rows_keep_their_width() {
        let mut t = Table::new(&["a", "b"]);
        t.row_cells(vec![vec![code("x | y")], cell("p|q\nr")]);
        t.row_cells(vec![vec![code("a\u{1b}[31mred")], cell("b\u{1b}]0;title\u{7}")]);
        let d = Doc { title: "t".into(), lead: vec![], toc_after: 0, sections: vec![Section::new("S").block(Block::Table(t))] };
        let md = render(&d);
        let row = md.lines().find(|l| l.contains("x ")).unwrap();
        assert_eq!(row, "| `x \\| y` | p\\|q r |");
        // A raw ESC (or BEL) reaches no line of report.md.
        assert!(!md.contains('\u{1b}') && !md.contains('\u{7}'), "{md}");
        assert!(md.contains("u{1b}[31mred"), "the ESC is shown escaped: {md}");
    }
}
