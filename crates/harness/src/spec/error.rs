//! Case-file errors: the file, the line (from the TOML document's spans), the field and what
//! is accepted, with a "did you mean" for misspelt keys.

use std::ops::Range;

/// A refused case file (exit status 2; nothing is run).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct CaseError {
    /// The case file.
    pub file: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// What is wrong and what is accepted.
    pub msg: String,
}

impl CaseError {
    fn render(&self) -> String {
        match self.line {
            Some(l) => format!("{}:{l}: {}", self.file, self.msg),
            None => format!("{}: {}", self.file, self.msg),
        }
    }
}

/// One step of a path to a value: a key, or an index into an array (of tables).
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// Parse `a.b[2].c` into steps.
pub fn path(p: &str) -> Vec<Step> {
    let mut out = vec![];
    for part in p.split('.') {
        let mut rest = part;
        if let Some(i) = rest.find('[') {
            if i > 0 {
                out.push(Step::Key(rest[..i].into()));
            }
            rest = &rest[i..];
            while let Some(r) = rest.strip_prefix('[') {
                let Some((n, tail)) = r.split_once(']') else { break };
                if let Ok(n) = n.parse() {
                    out.push(Step::Index(n));
                }
                rest = tail;
            }
        } else if !rest.is_empty() {
            out.push(Step::Key(rest.into()));
        }
    }
    out
}

/// Finds the line of a value from its path, in the document's spans.
pub struct Locator {
    text: String,
    doc: Option<toml_edit::ImDocument<String>>,
}

impl Locator {
    /// A locator over a case file's text.
    pub fn new(text: &str) -> Locator {
        Locator { text: text.to_string(), doc: toml_edit::ImDocument::parse(text.to_string()).ok() }
    }

    /// The span of the deepest key or value along `steps` that exists.
    pub fn span(&self, steps: &[Step]) -> Option<Range<usize>> {
        walk(Node::Item(self.doc.as_ref()?.as_item()), steps, None)
    }

    /// The 1-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())].matches('\n').count() + 1
    }

    /// The line of the value at `path` (a dotted path such as `surface[2].radius`).
    pub fn line(&self, path_text: &str) -> Option<usize> {
        self.span(&path(path_text)).map(|r| self.line_of(r.start))
    }
}

enum Node<'a> {
    Item(&'a toml_edit::Item),
    Table(&'a toml_edit::Table),
    Value(&'a toml_edit::Value),
}

fn walk(node: Node, steps: &[Step], best: Option<Range<usize>>) -> Option<Range<usize>> {
    use toml_edit::{Item, Value};
    let node = match node {
        Node::Item(Item::Value(v)) => Node::Value(v),
        Node::Item(Item::Table(t)) => Node::Table(t),
        n => n,
    };
    let Some((step, rest)) = steps.split_first() else {
        return best;
    };
    let (next, span) = match (step, node) {
        (Step::Key(k), Node::Table(t)) => match t.get_key_value(k) {
            Some((key, it)) => (Node::Item(it), key.span()),
            None => return best,
        },
        (Step::Key(k), Node::Value(Value::InlineTable(t))) => match t.get_key_value(k) {
            Some((key, v)) => (Node::Item(v), key.span()),
            None => return best,
        },
        (Step::Index(i), Node::Item(Item::ArrayOfTables(a))) => match a.get(*i) {
            Some(t) => (Node::Table(t), t.span()),
            None => return best,
        },
        (Step::Index(i), Node::Value(Value::Array(a))) => match a.get(*i) {
            Some(v) => (Node::Value(v), v.span()),
            None => return best,
        },
        _ => return best,
    };
    walk(next, rest, span.or(best))
}

/// Edit distance with adjacent transpositions (optimal string alignment), for "did you
/// mean" suggestions: `sampels` is one edit from `samples`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, x) in d[0].iter_mut().enumerate() {
        *x = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = (a[i - 1] != b[j - 1]) as usize;
            let mut v = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

/// The closest of `names` to `word`, when it is close: at most one edit per three
/// characters of `word` (at least one, at most three), so `vary` suggests nothing rather
/// than `name`.
pub fn closest<'a>(word: &str, names: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = word.chars().count().div_ceil(3).clamp(1, 3);
    names.into_iter().map(|n| (edit_distance(word, n), n)).filter(|(d, _)| *d <= limit).min_by_key(|(d, _)| *d).map(|(_, n)| n)
}

/// Plain words for serde's messages, and "did you mean `x`?" after "unknown field `y`,
/// expected one of `a`, `b`" (also for unknown variants).
pub fn suggest(msg: &str) -> String {
    let msg = msg
        .replace("expected usize", "expected a non-negative integer")
        .replace("expected u64", "expected a non-negative integer")
        .replace("expected u32", "expected a non-negative integer")
        .replace("expected f64", "expected a number")
        .replace("expected i32", "expected an integer");
    for what in ["unknown field `", "unknown variant `"] {
        let Some(rest) = msg.split(what).nth(1) else { continue };
        let Some((field, tail)) = rest.split_once('`') else { continue };
        let expected: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        if let Some(best) = closest(field, expected.iter().copied()) {
            return format!("{msg}\ndid you mean `{best}`?");
        }
        if what == "unknown field `" && crate::spec::schema::COMMON_KEYS.contains(&field) && !expected.contains(&field) {
            return format!("{msg}\n`{field}` is a key of each [[surface]] table");
        }
    }
    msg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_of_nested_values() {
        let text = "name = 'x'\nsamples = 3\n[[surface]]\nname = 'a'\nkind = 'sphere'\n[[surface]]\nname = 'b'\nradius = -1\ncenter = [0,\n  1, 2]\nvary = { kind = 'thin', exponents = [1, 2] }\n";
        let l = Locator::new(text);
        assert_eq!(l.line("samples"), Some(2));
        assert_eq!(l.line("surface[1].radius"), Some(8));
        assert_eq!(l.line("surface[1].center[2]"), Some(10));
        assert_eq!(l.line("surface[1].vary.exponents"), Some(11));
        assert_eq!(l.line("surface[1].nosuch"), Some(6), "falls back to the table");
        assert_eq!(path("a.b[2].c"), vec![Step::Key("a".into()), Step::Key("b".into()), Step::Index(2), Step::Key("c".into())]);
    }

    #[test]
    fn suggestions() {
        assert!(suggest("unknown field `sampels`, expected one of `name`, `samples`").contains("did you mean `samples`?"));
        assert_eq!(suggest("invalid type: string, expected f64"), "invalid type: string, expected a number");
    }
}
