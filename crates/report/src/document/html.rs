//! The self-contained HTML page: inline SVG figures, inline CSS, one inline script and no
//! external reference that a browser would fetch (links to the data files are plain anchors).
//!
//! The script runs at the end of `<body>` and checks that every `<svg>` has a nonzero bounding
//! box, that every text in it prints at [`MIN_TEXT_PT`] or more when the figure is scaled to a
//! journal column ([`COLUMN_WIDTH_IN`]: the browser's computed font size in user units times
//! `72·COLUMN_WIDTH_IN / viewBox width`), and that no error event fired (a hook in `<head>`
//! records them); it writes `OK <count> smallest <pt> pt` or `FAIL <ids and errors>` into
//! `#render-check` and sets its `data-status` to `ok` or `fail`, which the headless-browser
//! check reads from the DOM.

use super::{Block, Document, Figure, Table};
use crate::figures::diagram::escape;
use crate::figures::style::COLUMN_WIDTH_IN;
use std::fmt::Write;

const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1000px;\
margin:0 auto;padding:1.5em;color:#222;line-height:1.45}\
h1{font-size:1.7em}h2{border-bottom:2px solid #1f4e79;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:1em 0;font-size:.9em}\
th,td{border:1px solid #bbb;padding:.3em .5em;vertical-align:top;text-align:left}\
th{background:#eef4fb}table.meta td:first-child{font-weight:600;white-space:nowrap}\
figure{margin:1.5em 0;padding:.5em;border:1px solid #ddd;border-radius:4px;background:#fff}\
figure svg{display:block;max-width:100%;height:auto;margin:0 auto}\
figcaption{margin-top:.5em;font-size:.92em}figcaption .note{display:block;color:#444;margin-top:.3em}\
.verdict-reproduced{background:#e6f4ea}.verdict-differs{background:#fff4e0}\
.verdict-contradicted{background:#fde8e8}pre{background:#f6f6f6;padding:.6em;overflow-x:auto}\
nav ol{columns:2}#render-check{color:#888;font-size:.8em}\
code{font-family:ui-monospace,monospace;font-size:.92em;background:#f3f3f3;padding:0 .2em}\
@media print{body{max-width:none;padding:0;font-size:10pt}nav,#render-check{display:none}\
figure,table,tr{break-inside:avoid}h2,h3{break-after:avoid}figure{border:none;padding:0}\
figure svg{max-width:4.5in}a{color:inherit;text-decoration:none}}";

/// The smallest text a figure may print at column width, pt (journals ask for 7–8 pt).
pub const MIN_TEXT_PT: f64 = 7.0;

/// Records every error event (script errors, failed resources) for the render check.
const ERROR_HOOK: &str = "window.__renderErrors=[];window.addEventListener('error',function(e){\
window.__renderErrors.push(String(e.message||(e.target&&e.target.tagName)||'error'));},true);";

const CHECK_SCRIPT: &str = "(function(){var s=document.querySelectorAll('svg'),bad=[],lo=1e9;\
for(var i=0;i<s.length;i++){var r=s[i].getBoundingClientRect(),f=s[i].closest('figure');\
var id=f?f.id:String(i);if(!(r.width>0&&r.height>0)){bad.push(id);}\
var vb=s[i].viewBox&&s[i].viewBox.baseVal,w=vb&&vb.width?vb.width:r.width;\
var t=s[i].querySelectorAll('text');for(var j=0;j<t.length;j++){\
if(!t[j].textContent.trim())continue;\
var pt=parseFloat(getComputedStyle(t[j]).fontSize)*COLUMN_PT/w;if(pt<lo)lo=pt;\
if(pt<MIN_PT){bad.push(id+' text \\''+t[j].textContent.slice(0,20)+'\\' prints at '+pt.toFixed(1)+' pt');break;}}}\
bad=bad.concat(window.__renderErrors||[]);var m=document.getElementById('render-check');\
m.setAttribute('data-status',bad.length?'fail':'ok');\
m.textContent=bad.length?'FAIL '+bad.join('; '):'OK '+s.length+' smallest '+lo.toFixed(2)+' pt';})();";

/// Plain text as HTML: escaped, runs of whitespace collapsed to one space, and `code` spans
/// (the Markdown convention of the text) set in `<code>` instead of showing their backticks.
pub fn text(t: &str) -> String {
    let mut t = t.to_string();
    if t.matches('`').count() % 2 == 1 {
        // An unpaired backtick (no closing one) is left out.
        if let Some(k) = t.rfind('`') {
            t.remove(k);
        }
    }
    let mut out = String::with_capacity(t.len());
    for (k, part) in t.split('`').enumerate() {
        if k > 0 {
            out.push_str(if k % 2 == 1 { "<code>" } else { "</code>" });
        }
        out += &escape(part);
    }
    out.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Renders the document as one HTML page.
pub fn render(doc: &Document) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{}</title><style>{STYLE}</style><script>{ERROR_HOOK}</script></head><body>\n<h1>{}</h1>\n",
        escape(&doc.title),
        escape(&doc.title)
    );
    // Findings first: a leading summary section comes before the header and contents.
    let (lead, rest) = doc.sections.split_at(usize::from(
        doc.sections.first().is_some_and(|s| s.id == SUMMARY_ID),
    ));
    for s in lead {
        section(&mut out, s);
    }
    out += "<table class=\"meta\">";
    for (k, v) in &doc.header {
        let _ = write!(out, "<tr><td>{}</td><td>{}</td></tr>", text(k), text(v));
    }
    out += "</table>\n<nav><h2>Contents</h2><ol>";
    for s in doc.sections.iter().filter(|s| s.level <= 2) {
        let _ = write!(
            out,
            "<li><a href=\"#{}\">{}</a></li>",
            escape(&s.id),
            escape(&s.title)
        );
    }
    out += "</ol></nav>\n";
    for s in rest {
        section(&mut out, s);
    }
    let _ = write!(
        out,
        "<p id=\"render-check\" data-status=\"pending\">render check pending</p>\
         <script>var COLUMN_PT={},MIN_PT={MIN_TEXT_PT};{CHECK_SCRIPT}</script>\n</body></html>\n",
        72.0 * COLUMN_WIDTH_IN
    );
    out
}

/// The id of the executive summary, drawn first when it is the first section.
pub const SUMMARY_ID: &str = "summary";

fn section(out: &mut String, s: &super::Section) {
    let level = s.level.clamp(2, 4);
    let _ = writeln!(
        out,
        "<h{level} id=\"{}\">{}</h{level}>",
        escape(&s.id),
        escape(&s.title)
    );
    for b in &s.blocks {
        block(out, b);
    }
}

fn block(out: &mut String, b: &Block) {
    match b {
        Block::Paragraph(p) => {
            let _ = writeln!(out, "<p>{}</p>", text(p));
        }
        Block::List(items) => {
            out.push_str("<ul>");
            for i in items {
                let _ = write!(out, "<li>{}</li>", text(i));
            }
            out.push_str("</ul>\n");
        }
        Block::Preformatted(t) => {
            let _ = writeln!(out, "<pre>{}</pre>", escape(t));
        }
        Block::Table(t) => table(out, t),
        Block::Figure(f) => figure(out, f),
        Block::Linked(items) => {
            out.push_str("<ul class=\"summary\">");
            for i in items {
                out.push_str("<li>");
                if !i.lead.is_empty() {
                    let _ = write!(out, "<b>{}</b> ", text(&i.lead));
                }
                let _ = write!(
                    out,
                    "{} <a href=\"#{}\">({})</a></li>",
                    text(&i.text),
                    escape(&i.target),
                    text(&i.link_text)
                );
            }
            out.push_str("</ul>\n");
        }
    }
}

fn table(out: &mut String, t: &Table) {
    let verdict_col = t
        .header
        .iter()
        .position(|h| h.eq_ignore_ascii_case("verdict"));
    let _ = write!(
        out,
        "<table id=\"{}\"><caption>{} <a href=\"data/{}.csv\">(CSV)</a></caption><tr>",
        escape(&t.id),
        text(&t.caption),
        escape(&t.id)
    );
    for h in &t.header {
        let _ = write!(out, "<th>{}</th>", text(h));
    }
    out.push_str("</tr>");
    for r in &t.rows {
        let class = verdict_col
            .and_then(|c| r.get(c))
            .map(|v| {
                // The verdict words before the reason: `not measured: …` → `verdict-not-measured`.
                let words = v.split(':').next().unwrap_or_default().trim();
                let class = words.split_whitespace().collect::<Vec<_>>().join("-");
                format!(" class=\"verdict-{}\"", escape(&class.to_ascii_lowercase()))
            })
            .unwrap_or_default();
        let _ = write!(out, "<tr{class}>");
        for c in r {
            let _ = write!(out, "<td>{}</td>", text(c));
        }
        out.push_str("</tr>");
    }
    out.push_str("</table>\n");
}

fn figure(out: &mut String, f: &Figure) {
    let _ = write!(
        out,
        "<figure id=\"{}\">{}<figcaption><b>{}</b> {}",
        escape(&f.id),
        strip_xml_prolog(&f.svg),
        text(&f.label),
        text(&f.caption)
    );
    if !f.note.is_empty() {
        let _ = write!(out, "<span class=\"note\">{}", text(&f.note));
        if !f.data.is_empty() {
            out.push_str(" Data:");
            for d in &f.data {
                let _ = write!(
                    out,
                    " <a href=\"data/{}\">{}</a>",
                    escape(&d.name),
                    escape(&d.name)
                );
            }
        }
        out.push_str("</span>");
    }
    out.push_str("</figcaption></figure>\n");
}

/// The SVG without an `<?xml …?>` prolog (not allowed inside HTML).
fn strip_xml_prolog(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

#[cfg(test)]
mod tests {
    use super::text;

    #[test]
    fn text_has_no_backticks_or_runs_of_spaces() {
        assert_eq!(
            text("Generated by `dualspin report`  from <x>"),
            "Generated by <code>dualspin report</code> from &lt;x&gt;"
        );
        assert_eq!(text("0.03435  vs\n  the paper's"), "0.03435 vs the paper's");
        assert_eq!(text("an unpaired ` tick"), "an unpaired tick");
    }
}
