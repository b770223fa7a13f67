//! The report as one document: sections of paragraphs, lists, tables, plots and images,
//! rendered to `report.md` ([`crate::report::markdown`]) and `index.html`
//! ([`crate::report::html`]). Text is plain: each renderer escapes it for its format.

/// How a piece of text is marked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tone {
    /// Ordinary text.
    Plain,
    /// Good news (a pass).
    Good,
    /// Bad news (a failure).
    Bad,
    /// A warning.
    Warn,
}

/// Inline text.
#[derive(Debug, Clone, PartialEq)]
pub enum Inline {
    /// Text.
    Text(String),
    /// Code (monospace).
    Code(String),
    /// Bold text.
    Bold(String),
    /// A link.
    Link {
        /// Its text.
        text: String,
        /// Its target.
        href: String,
    },
    /// A status word, coloured in HTML and bold in Markdown when not plain.
    Status(Tone, String),
}

/// A table cell: inline pieces.
pub type Cell = Vec<Inline>;

/// Text.
pub fn text(s: impl Into<String>) -> Inline {
    Inline::Text(s.into())
}

/// Code (monospace).
pub fn code(s: impl Into<String>) -> Inline {
    Inline::Code(s.into())
}

/// Bold text.
pub fn bold(s: impl Into<String>) -> Inline {
    Inline::Bold(s.into())
}

/// Prose with `code` spans marked by backticks, as inlines.
pub fn prose(s: &str) -> Vec<Inline> {
    s.split('`').enumerate().filter(|(_, p)| !p.is_empty()).map(|(i, p)| if i % 2 == 1 { code(p) } else { text(p) }).collect()
}

/// A cell of plain text.
pub fn cell(s: impl Into<String>) -> Cell {
    vec![text(s)]
}

#[derive(Debug, Clone, PartialEq)]
/// A table.
pub struct Table {
    /// The header cells.
    pub header: Vec<String>,
    /// The rows.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// An empty table with this header.
    pub fn new(header: &[&str]) -> Table {
        Table { header: header.iter().map(|s| s.to_string()).collect(), rows: vec![] }
    }

    /// Add a row of plain-text cells.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells.into_iter().map(cell).collect());
    }

    /// Add a row of inline cells.
    pub fn row_cells(&mut self, cells: Vec<Cell>) {
        self.rows.push(cells);
    }
}

/// A picture: a written file relative to the report directory, and its title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The picture's file.
    pub src: String,
    /// The SVG version, when there is one.
    pub svg: Option<String>,
    /// Its title.
    pub title: String,
}

#[derive(Debug, Clone, PartialEq)]
/// A block of a section.
pub enum Block {
    /// A paragraph.
    Para(Vec<Inline>),
    /// A bulleted list.
    List(Vec<Vec<Inline>>),
    /// A table.
    Table(Table),
    /// Full-width figures (plots).
    Figures(Vec<Figure>),
    /// Small figures side by side (error images).
    Gallery(Vec<Figure>),
    /// Content folded behind a summary line.
    Details {
        /// The line shown while folded.
        summary: String,
        /// The folded blocks.
        blocks: Vec<Block>,
    },
}

/// A section: a heading with an anchor, its blocks, and subsections.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Its title.
    pub title: String,
    /// Its anchor.
    pub id: String,
    /// Its blocks.
    pub blocks: Vec<Block>,
    /// Its subsections.
    pub subsections: Vec<Section>,
}

impl Section {
    /// An empty section (its anchor from the title).
    pub fn new(title: &str) -> Section {
        Section { title: title.into(), id: anchor(title), blocks: vec![], subsections: vec![] }
    }

    pub(crate) fn para(mut self, p: Vec<Inline>) -> Section {
        self.blocks.push(Block::Para(p));
        self
    }

    pub(crate) fn block(mut self, b: Block) -> Section {
        self.blocks.push(b);
        self
    }

    /// Add a block when there is one.
    pub fn blocks_opt(mut self, b: Option<Block>) -> Section {
        self.blocks.extend(b);
        self
    }

    /// Add a block.
    pub fn push(&mut self, b: Block) {
        self.blocks.push(b);
    }
}

/// The whole document.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Doc {
    /// The page's title.
    pub title: String,
    /// Paragraphs before the first section.
    pub lead: Vec<Block>,
    /// The sections.
    pub sections: Vec<Section>,
    /// How many sections come before the table of contents.
    pub toc_after: usize,
}

/// An anchor id from a title: lowercase letters, digits and `-`.
pub fn anchor(title: &str) -> String {
    let mut out = String::new();
    for ch in title.chars().flat_map(char::to_lowercase) {
        if ch.is_ascii_alphanumeric() {
            out.push(ch);
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

#[cfg(test)]
mod tests {
    #[test]
    fn anchors() {
        assert_eq!(super::anchor("Findings: printed formulas that fail"), "findings-printed-formulas-that-fail");
        assert_eq!(super::anchor("Root solvers (§3.1)"), "root-solvers-3-1");
    }
}
