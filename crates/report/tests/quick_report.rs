//! The `--quick` report end to end through the library: every figure the issue lists, each
//! with the paper's label and caption; every claim with a verdict; values checked against
//! independent numbers (the paper's printed design, docs/physics.md's eigenvalues). The verdict
//! threshold and the shared-actuator poles are computed by the audit crate and tested there
//! (`crates/audit/tests/audit_values.rs`).

use report::content::build::{ReportOptions, build_report};
use report::{Block, Document};
use scenario::Scenario;

/// The figures of the paper the report must regenerate (issue 6: Figs 2–3, 5–12, 14–15,
/// 17–21, 24–26, 29–32, 34–37, 39–42 computed; Figs 4, 13, 16, 22, 23, 27, 28, 33, 38
/// diagrams), typed from the issue, not from the report's own catalogue.
const LISTED: [std::ops::RangeInclusive<u32>; 9] = [
    2..=3,
    4..=4,
    5..=13,
    14..=15,
    16..=16,
    17..=22,
    23..=27,
    28..=33,
    34..=42,
];

/// A few captions as the paper prints them (subscripts written `_S`).
const CAPTIONS: [(u32, &str); 5] = [
    (5, "Root-Locus for θ_S-feedback with K_θ < 0"),
    (12, "Zoom for coalescent/breakaway point"),
    (21, "Root-Locus for p-feedback compensated gain margin"),
    (
        28,
        "Attitude Dynamics Simulation Diagram in Longitudinal Mode",
    ),
    (42, "Plot of ψ_S; input δe_ref; e = 0.2; 10 Periode"),
];

/// The quick report, built once for all tests (it runs the tuner and orbit simulations).
fn quick() -> &'static Document {
    static DOC: std::sync::OnceLock<Document> = std::sync::OnceLock::new();
    DOC.get_or_init(|| {
        let mut steps = Vec::new();
        let doc = build_report(
            &Scenario::paper_default(),
            &ReportOptions { quick: true },
            &mut |done, total, _| steps.push((done, total)),
        )
        .expect("the quick report builds");
        let total = report::content::build::STEPS.len();
        assert_eq!(
            steps.last(),
            Some(&(total, total)),
            "progress reaches the end"
        );
        assert!(
            steps.windows(2).all(|w| w[0].0 < w[1].0),
            "progress is monotonic"
        );
        doc
    })
}

#[test]
fn every_listed_figure_is_present_captioned_and_drawn() {
    let doc = quick();
    let figures: Vec<_> = doc.figures().collect();
    for n in LISTED.iter().cloned().flatten() {
        let id = format!("fig{n:02}");
        let f = figures
            .iter()
            .find(|f| f.id == id)
            .unwrap_or_else(|| panic!("Fig. {n} missing"));
        assert_eq!(f.label, format!("Fig. {n}"));
        assert!(!f.caption.is_empty() && !f.note.is_empty(), "Fig. {n}");
        assert!(
            f.svg.starts_with("<svg") && f.svg.ends_with("</svg>\n") || f.svg.ends_with("</svg>"),
            "Fig. {n}"
        );
        assert!(!f.data.is_empty(), "Fig. {n} has its data");
    }
    for (n, caption) in CAPTIONS {
        let f = figures
            .iter()
            .find(|f| f.id == format!("fig{n:02}"))
            .unwrap();
        assert_eq!(f.caption, caption);
    }
    let html = report::document::html::render(doc);
    assert!(
        !html.contains("http://")
            || html.matches("http://").count()
                == html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count(),
        "no network reference besides SVG namespaces"
    );
}

#[test]
fn every_claim_has_a_verdict_backed_by_a_number() {
    let doc = quick();
    let claims = doc
        .tables()
        .find(|t| t.id == "claims")
        .expect("claims table");
    assert!(claims.rows.len() >= 20, "{} claims", claims.rows.len());
    let verdict = claims.header.iter().position(|h| h == "verdict").unwrap();
    let measured = claims.header.iter().position(|h| h == "measured").unwrap();
    for r in &claims.rows {
        let v = &r[verdict];
        assert!(
            ["reproduced", "differs:", "contradicted:", "not measured:"]
                .iter()
                .any(|p| v.starts_with(p)),
            "{v}"
        );
        assert!(
            r[measured].chars().any(|c| c.is_ascii_digit()),
            "no number in {:?}",
            r
        );
    }
    // The lateral design leaves the slow divergence +1.17e-3 1/s (docs/physics.md §4.10).
    let lateral = claims
        .rows
        .iter()
        .find(|r| r[0].starts_with("5.2 (Eq. 8"))
        .expect("lateral design claim");
    assert!(lateral[verdict].starts_with("contradicted") && lateral[verdict].contains("0.001172"));
}

#[test]
fn the_zero_sweep_finds_the_papers_gain() {
    // Eq. 5 prints −29800 for the zero −0.498; the gain that maximises the smallest fast-mode
    // damping ratio on Fig. 10's locus lies within 1 % of it, and its ζ is at least the
    // design's: docs/physics.md's design poles −0.1208 ± 3.8977j have ζ = 0.1208/3.8996 = 0.03098.
    let set = report::content::rlocus_set::root_locus_figures(&Scenario::paper_default()).unwrap();
    let p = set.sweep.iter().find(|p| p.zero == -0.498).unwrap();
    assert!((p.best_k / -29800.0 - 1.0).abs() < 0.01, "{}", p.best_k);
    assert!(p.best_zeta >= 0.03098 - 1e-5, "{}", p.best_zeta);
    assert_eq!(set.sweep.len(), 5);
    let numbers: Vec<String> = set.figures.iter().map(|f| f.id.clone()).collect();
    assert_eq!(
        numbers,
        [
            "fig05", "fig06", "fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig17",
            "fig18", "fig19", "fig20", "fig21", "fig24", "fig25", "fig26"
        ]
    );
}

#[test]
fn the_document_has_the_three_parts_and_a_header() {
    let doc = quick();
    let ids: Vec<&str> = doc.sections.iter().map(|s| s.id.as_str()).collect();
    for id in ["part-1", "part-1-claims", "part-2", "part-3"] {
        assert!(ids.contains(&id), "{id}");
    }
    let keys: Vec<&str> = doc.header.iter().map(|(k, _)| k.as_str()).collect();
    for k in [
        "dualspin",
        "scenario",
        "physical parameters",
        "integrators",
        "tolerances",
    ] {
        assert!(keys.contains(&k), "{k}");
    }
    assert!(doc.sections.iter().any(|s| {
        s.blocks
            .iter()
            .any(|b| matches!(b, Block::Table(t) if t.id == "shared-actuator"))
    }));
}

/// Rust's debug forms and float noise that must never reach a reader (issue 15).
const DEBUG_FORMS: [&str; 10] = [
    "Some(",
    "None",
    "Dop853 {",
    "Magnus4 {",
    "Lvlh",
    "Equatorial",
    "Positive feedback",
    "Negative feedback",
    "PaperEq",
    "0000000000",
];

/// `html` without its `open`…`close` elements.
fn strip(html: &str, open: &str, close: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    while let Some(i) = rest.find(open) {
        out += &rest[..i];
        rest = rest[i..]
            .find(close)
            .map_or("", |j| &rest[i + j + close.len()..]);
    }
    out + rest
}

/// The text of an HTML page outside `<svg>`, `<script>` and `<style>` elements.
fn prose(html: &str) -> String {
    let a = strip(html, "<svg", "</svg>");
    let b = strip(&a, "<script", "</script>");
    strip(&b, "<style", "</style>")
}

#[test]
fn the_html_has_unique_ids_and_clean_text() {
    let doc = quick();
    let html = report::document::html::render(doc);
    let mut ids = std::collections::BTreeMap::new();
    for part in html.split(" id=\"").skip(1) {
        let id = &part[..part.find('"').unwrap()];
        *ids.entry(id.to_string()).or_insert(0) += 1;
    }
    let twice: Vec<_> = ids.iter().filter(|(_, n)| **n > 1).collect();
    assert!(twice.is_empty(), "ids used twice: {twice:?}");
    let text = prose(&html);
    assert!(!text.contains('`'), "a literal backtick in the HTML");
    if let Some(i) = text.find("  ") {
        panic!(
            "a run of spaces: {}",
            &text[i.saturating_sub(80)..(i + 40).min(text.len())]
        );
    }
    let md = report::document::markdown::render(doc);
    for form in DEBUG_FORMS {
        for (name, page) in [("HTML", &text), ("Markdown", &md)] {
            if let Some(i) = page.find(form) {
                panic!(
                    "{name} shows {form:?}: {}",
                    &page[i.saturating_sub(80)..(i + 40).min(page.len())]
                );
            }
        }
    }
}

#[test]
fn the_summary_comes_first_and_links_into_the_report() {
    let doc = quick();
    assert_eq!(doc.sections[0].id, "summary");
    let ids: Vec<String> = doc
        .sections
        .iter()
        .map(|s| s.id.clone())
        .chain(doc.figures().map(|f| f.id.clone()))
        .collect();
    let Block::Linked(items) = &doc.sections[0].blocks[0] else {
        panic!("the summary is a linked list");
    };
    for i in items {
        assert!(
            ids.contains(&i.target),
            "{} links to a missing {}",
            i.text,
            i.target
        );
    }
    let all: String = items
        .iter()
        .map(|i| format!("{} {}\n", i.lead, i.text))
        .collect();
    // The claims counts agree with the claims table; the lateral loop's +1.172e-3 1/s
    // divergence (docs/physics.md §4.10) and the shared actuator are stated.
    let claims = doc.tables().find(|t| t.id == "claims").unwrap();
    let v = claims.header.iter().position(|h| h == "verdict").unwrap();
    let contradicted = claims
        .rows
        .iter()
        .filter(|r| r[v].starts_with("contradicted"))
        .count();
    assert!(
        all.contains(&format!("{contradicted} contradicted")),
        "{all}"
    );
    assert_eq!(
        all.matches("Contradicted, C").count(),
        contradicted,
        "{all}"
    );
    assert!(all.contains("lateral loop 0.001172 1/s"), "{all}");
    assert!(
        all.contains("single actuator δe (Eq. 6) are unstable"),
        "{all}"
    );
    assert_eq!(all.matches("Corrected, ").count(), 3, "{all}");
}

/// The Floquet section charts the paper's loops and Part 3's re-tuned loops (Figures F1, F2),
/// tables both with each loop's verdict and where it loses stability, names each paper loop's
/// Section 6 simulation claims, and links to Part 1's claims and Part 3's flights; Part 1's
/// simulations and claims link back. Every link of the document resolves to a section or figure.
#[test]
fn the_floquet_section_charts_both_designs_and_links_both_ways() {
    let doc = quick();
    let ids: Vec<String> = doc
        .sections
        .iter()
        .map(|s| s.id.clone())
        .chain(doc.figures().map(|f| f.id.clone()))
        .collect();
    for f in ["floquet-chart", "floquet-chart-tuned"] {
        assert!(ids.iter().any(|i| i == f), "missing figure {f}");
    }
    let paper = doc.tables().find(|t| t.id == "floquet-verdicts").unwrap();
    let tuned = doc
        .tables()
        .find(|t| t.id == "floquet-tuned-verdicts")
        .unwrap();
    assert_eq!(paper.rows.len(), 3);
    assert_eq!(tuned.rows.len(), 3);
    let claims_col = paper.header.len() - 1;
    // Section 6.1's claims judge the longitudinal loop (simulations from C16), 6.2 the lateral
    // (from C21), 6.3 the directional (C11, a design claim of 6.3.1, and simulations from C24):
    // audit::claims' ids, typed here.
    for (row, id) in paper
        .rows
        .iter()
        .zip(["C16 (6.1.1)", "C21 (6.2.1)", "C24 (6.3.1)"])
    {
        assert!(row[claims_col].contains(id), "{row:?}");
    }
    let loses = tuned
        .header
        .iter()
        .position(|h| h == "loses stability")
        .unwrap();
    for row in &tuned.rows {
        assert_eq!(row[1], "physical");
        assert!(
            row[loses].starts_with("e ≈ ")
                || row[loses].ends_with("up to e = 0.2")
                || row[loses] == "unstable already at e = 0",
            "{row:?}"
        );
    }
    let mut links_to_floquet = 0;
    for s in &doc.sections {
        for b in &s.blocks {
            if let Block::Linked(items) = b {
                for i in items {
                    assert!(ids.contains(&i.target), "{}: missing {}", s.id, i.target);
                    if i.target == "floquet" && s.id != "floquet" {
                        links_to_floquet += 1;
                    }
                }
            }
        }
    }
    assert!(
        links_to_floquet >= 2,
        "Part 1's simulations and claims link to the section"
    );
    let fl = doc.sections.iter().find(|s| s.id == "floquet").unwrap();
    let targets: Vec<&str> = fl
        .blocks
        .iter()
        .filter_map(|b| match b {
            Block::Linked(items) => Some(items.iter().map(|i| i.target.as_str())),
            _ => None,
        })
        .flatten()
        .collect();
    assert!(targets.contains(&"part-1-claims") && targets.contains(&"part-3"));
}
