//! The Markdown rendering: the same sections, figures as links to `figures/ID.svg`, tables as
//! pipe tables.

use super::{Block, Document, Table};
use std::fmt::Write;

/// Renders the document as Markdown.
pub fn render(doc: &Document) -> String {
    let mut out = format!("# {}\n\n", doc.title);
    // Findings first, as in the HTML page.
    let (lead, rest) = doc.sections.split_at(usize::from(
        doc.sections
            .first()
            .is_some_and(|s| s.id == super::html::SUMMARY_ID),
    ));
    for s in lead {
        section(&mut out, s);
    }
    for (k, v) in &doc.header {
        let _ = writeln!(out, "- **{k}:** {v}");
    }
    out.push('\n');
    for s in rest {
        section(&mut out, s);
    }
    out
}

fn section(out: &mut String, s: &super::Section) {
    {
        let hashes = "#".repeat(usize::from(s.level.clamp(2, 4)));
        // An explicit anchor: the summary links to section ids, not to generated slugs.
        let _ = writeln!(out, "<a id=\"{}\"></a>\n\n{hashes} {}\n", s.id, s.title);
        for b in &s.blocks {
            match b {
                Block::Paragraph(p) => {
                    let _ = writeln!(out, "{p}\n");
                }
                Block::List(items) => {
                    for i in items {
                        let _ = writeln!(out, "- {i}");
                    }
                    out.push('\n');
                }
                Block::Preformatted(t) => {
                    let _ = writeln!(out, "```text\n{t}\n```\n");
                }
                Block::Table(t) => table(out, t),
                Block::Linked(items) => {
                    for i in items {
                        let lead = if i.lead.is_empty() {
                            String::new()
                        } else {
                            format!("**{}** ", i.lead)
                        };
                        let _ =
                            writeln!(out, "- {lead}{} ([{}](#{}))", i.text, i.link_text, i.target);
                    }
                    out.push('\n');
                }
                Block::Figure(f) => {
                    let _ = writeln!(
                        out,
                        "![{}: {}](figures/{}.svg)\n\n**{}** {}{}{}\n",
                        f.label,
                        f.caption,
                        f.id,
                        f.label,
                        f.caption,
                        if f.note.is_empty() { "" } else { " — " },
                        f.note
                    );
                }
            }
        }
    }
}

fn table(out: &mut String, t: &Table) {
    let cell = |c: &str| c.replace('|', "\\|").replace('\n', " ");
    let _ = writeln!(out, "*{}* ([CSV](data/{}.csv))\n", t.caption, t.id);
    let _ = writeln!(
        out,
        "| {} |",
        t.header
            .iter()
            .map(|h| cell(h))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(out, "|{}", "---|".repeat(t.header.len()));
    for r in &t.rows {
        let _ = writeln!(
            out,
            "| {} |",
            r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | ")
        );
    }
    out.push('\n');
}
