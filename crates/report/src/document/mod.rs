//! Documents: sections of paragraphs, tables and figures, rendered to one self-contained HTML
//! page ([`html`]) and a Markdown file ([`markdown`]), and written atomically with the data
//! behind every figure and table ([`writer`]).

pub mod html;
pub mod markdown;
pub mod writer;

use serde::Serialize;

/// A file of data behind a figure (CSV or JSON), written under `data/`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DataFile {
    /// File name (no directory), e.g. `fig05.json`.
    pub name: String,
    /// The contents.
    pub contents: String,
}

/// A figure: its SVG, the paper's label and caption, our note and its data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// Unique identifier: the HTML anchor and the SVG file stem (`fig05`, `fig11`, `audit-1`).
    pub id: String,
    /// Label, e.g. `Fig. 5`.
    pub label: String,
    /// The caption (the paper's, for reproduced figures).
    pub caption: String,
    /// What we computed and how it compares.
    pub note: String,
    /// The standalone SVG document.
    pub svg: String,
    /// Data behind the figure.
    pub data: Vec<DataFile>,
}

impl Figure {
    /// The SVG as a file of its own: the label and caption in `<title>`, the note in `<desc>`
    /// (what a figure dropped into a paper or read by a screen reader carries with it).
    pub fn standalone_svg(&self) -> String {
        let esc = crate::figures::diagram::escape;
        let meta = format!(
            "<title>{}: {}</title><desc>{}</desc>",
            esc(&self.label),
            esc(&self.caption),
            esc(&self.note)
        );
        match self
            .svg
            .find("<svg")
            .and_then(|i| self.svg[i..].find('>').map(|j| i + j + 1))
        {
            Some(k) => format!("{}{meta}{}", &self.svg[..k], &self.svg[k..]),
            None => self.svg.clone(),
        }
    }
}

/// A table with a header row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Unique identifier: the HTML anchor and the CSV file stem.
    pub id: String,
    /// Caption above the table.
    pub caption: String,
    /// Column headings.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// The table as CSV (RFC 4180 quoting).
    pub fn to_csv(&self) -> String {
        let line = |cells: &[String]| {
            cells
                .iter()
                .map(|c| {
                    if c.contains([',', '"', '\n']) {
                        format!("\"{}\"", c.replace('"', "\"\""))
                    } else {
                        c.clone()
                    }
                })
                .collect::<Vec<_>>()
                .join(",")
        };
        let mut out = line(&self.header) + "\n";
        for r in &self.rows {
            out += &line(r);
            out.push('\n');
        }
        out
    }
}

/// One item of a [`Block::Linked`] list: plain text and a link to a section or figure of the
/// same document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkedItem {
    /// A bold lead-in (may be empty), e.g. `Contradicted`.
    pub lead: String,
    /// The text.
    pub text: String,
    /// The anchor linked to (a section, table or figure id), without `#`.
    pub target: String,
    /// The link's text, e.g. `Part 2`.
    pub link_text: String,
}

/// A block of a section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Block {
    /// A paragraph of plain text.
    Paragraph(String),
    /// A bulleted list of plain-text items.
    List(Vec<String>),
    /// Monospaced text.
    Preformatted(String),
    /// A table.
    Table(Table),
    /// A figure.
    Figure(Box<Figure>),
    /// A bulleted list whose items link into the document (the executive summary).
    Linked(Vec<LinkedItem>),
}

/// A section with a heading.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    /// Heading level: 2 for parts, 3 for subsections.
    pub level: u8,
    /// Unique anchor.
    pub id: String,
    /// Heading text.
    pub title: String,
    /// Contents.
    pub blocks: Vec<Block>,
}

impl Section {
    /// An empty section.
    pub fn new(level: u8, id: &str, title: &str) -> Self {
        Self {
            level,
            id: id.to_string(),
            title: title.to_string(),
            blocks: Vec::new(),
        }
    }

    /// Appends a paragraph.
    pub fn paragraph(&mut self, text: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Paragraph(text.into()));
        self
    }

    /// Appends a figure.
    pub fn figure(&mut self, figure: Figure) -> &mut Self {
        self.blocks.push(Block::Figure(Box::new(figure)));
        self
    }

    /// Appends a table.
    pub fn table(&mut self, table: Table) -> &mut Self {
        self.blocks.push(Block::Table(table));
        self
    }
}

/// A whole document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Document {
    /// Title.
    pub title: String,
    /// Key–value lines of the header (version, scenario, parameters, integrators, tolerances).
    pub header: Vec<(String, String)>,
    /// The sections, in order.
    pub sections: Vec<Section>,
}

impl Document {
    /// Every figure, in document order.
    pub fn figures(&self) -> impl Iterator<Item = &Figure> {
        self.sections.iter().flat_map(|s| {
            s.blocks.iter().filter_map(|b| match b {
                Block::Figure(f) => Some(f.as_ref()),
                _ => None,
            })
        })
    }

    /// Every table, in document order.
    pub fn tables(&self) -> impl Iterator<Item = &Table> {
        self.sections.iter().flat_map(|s| {
            s.blocks.iter().filter_map(|b| match b {
                Block::Table(t) => Some(t),
                _ => None,
            })
        })
    }
}
