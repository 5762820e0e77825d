//! The HTML report: its outline for every scenario is snapshotted (headings, verdict, table
//! rows, one `<svg>` per plot with its label and size, captions), it is self-contained, and
//! the example draws every plot the report promises, crowds included.

mod page;

use fbs::report::{self, Format};

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s
}

/// No URL, protocol-relative reference or script: the page opens and prints offline.
fn assert_self_contained(html: &str) {
    for needle in [
        "http:", "https:", "//", "<script", "<link", "@import", "url(", "src=",
    ] {
        assert!(!html.contains(needle), "the report contains `{needle}`");
    }
}

#[test]
fn every_scenario_has_the_html_outline_of_its_snapshot() {
    settings().bind(|| {
        insta::glob!("../scenarios", "*.fbs", |path| {
            let name = path.file_stem().unwrap().to_string_lossy();
            let html = report::render(&page::report(&name), Format::Html, false);
            assert_self_contained(&html);
            insta::assert_snapshot!("html", page::outline(&html));
        });
    });
}

#[test]
fn the_example_report_draws_every_plot() {
    let report = page::report("bumerang-synthetic");
    let html = report::render(&report, Format::Html, false);
    assert_self_contained(&html);
    let labels: Vec<&str> = page::svgs(&html)
        .iter()
        .map(|s| page::attribute(s, "aria-label").unwrap())
        .collect();
    let expected = vec![
        "deck in plan",
        "mode V2 shape",
        "acceleration history subject_50 S22",
        "acceleration history subject_65 S22",
        "acceleration history subject_75 S22",
        "peak acceleration over d and e sweep_65 S22",
        "relative difference over d and e sweep_65 S22",
        "acceleration history sweep_65 @ +2.19 m S22",
        "crowd peak acceleration against density flow S22",
        "walking speed against density flow",
        "code case sparse coefficient",
        "code case sparse per point",
        "code case busy coefficient",
        "code case busy per point",
        "code case groups coefficient",
        "code case groups per point",
    ];
    assert_eq!(labels, expected);
    // A walker's history holds the limits of the checks and rules that apply to it, not the
    // crowd check.
    let caption = html
        .lines()
        .find(|l| l.contains("<b>Figure 3.</b>"))
        .unwrap();
    assert!(
        caption.contains("Limit 0.700 m/s²: EN1990-A2-VERT, check “EN 1990 A2 vertical comfort”.")
    );
    assert!(
        caption.contains("Limit 1.00 m/s²: SETRA-COMFORT.") && !caption.contains("crowd, Setra")
    );
    // Each plot drew its data: lines, shapes or cells beyond the frame and the text.
    for svg in page::svgs(&html) {
        let shapes = svg.matches("<polyline").count()
            + svg.matches("<polygon").count()
            + svg.matches("<rect").count();
        assert!(
            shapes > 10,
            "{}",
            page::attribute(svg, "aria-label").unwrap()
        );
    }
}

#[test]
fn crowd_plots_show_figure_11_and_the_speed_against_weidmann() {
    let report = page::report("bumerang-synthetic");
    let html = report::render(&report, Format::Html, false);
    assert_self_contained(&html);
    let svgs = page::svgs(&html);
    let find = |label: &str| {
        *svgs
            .iter()
            .find(|s| page::attribute(s, "aria-label") == Some(label))
            .unwrap_or_else(|| panic!("no plot `{label}`"))
    };
    let figure = find("crowd peak acceleration against density flow S22");
    // One panel per point, each with a band and a line per plotted framework.
    for point in ["A", "G", "C"] {
        assert!(
            figure.contains(&format!(">\n{point}\n</text>")),
            "panel {point}"
        );
    }
    let bands = figure.matches("<polygon").count();
    assert!(bands >= 6, "± 1 sd bands: {bands}");
    // The crowd check on the mean at C sets a 1.0 m/s² limit and EN1990-A2-VERT 0.7 m/s²:
    // both are drawn to scale and named in the margin.
    assert!(figure.contains(">\n1.00\n</text>") && figure.contains(">\n0.700\n</text>"));
    assert!(html.contains("Limit 1.00 m/s²: SETRA-COMFORT, check “crowd, Setra mean comfort”."));
    let speeds = find("walking speed against density flow");
    assert!(speeds.contains("Weidmann (1993)"));
    // The table lists every density with its mean ± sd.
    assert!(html.contains("<td class=\"num\">1.50 ped/m²</td>"));
}

#[test]
fn code_cases_compare_bending_and_coupled_at_every_point() {
    let report = page::report("bumerang-synthetic");
    let html = report::render(&report, Format::Html, false);
    let svgs = page::svgs(&html);
    let figure = *svgs
        .iter()
        .find(|s| page::attribute(s, "aria-label") == Some("code case sparse per point"))
        .expect("the per-point chart of `sparse`");
    // Every method the case ran is in the legend, every point is named over its guide line.
    for method in [
        "bending only",
        "coupled bending–torsion",
        "multiplication factors",
    ] {
        assert!(
            figure.contains(&format!(">\n{method}\n</text>")),
            "{method}"
        );
    }
    for point in ["A", "G", "C"] {
        assert!(figure.contains(&format!(">\n{point}\n</text>")), "{point}");
    }
    // A marker per method and point: circles for bending, triangles and squares beside.
    let circles = figure.matches("<circle").count();
    assert!(circles >= 2 * 3, "{circles} circles");
    // The comfort limit of SETRA-COMFORT (mean, 1.0 m/s²) and EN1990-A2-VERT's 0.7 hold
    // for the whole deck; the caption names them.
    let caption = html
        .lines()
        .find(|l| l.contains("Code case <code>sparse</code>: the governing peak acceleration"))
        .expect("the caption");
    assert!(caption.contains("bending only, coupled bending–torsion, multiplication factors"));
    assert!(caption.contains("SETRA-COMFORT"), "{caption}");
    // Bending-only is flat across the width, coupled is not: the Bumerang deck twists.
    let sparse = report
        .cases
        .iter()
        .find_map(|c| match c {
            report::CaseReport::Code(c) if c.case == "sparse" => Some(c),
            _ => None,
        })
        .unwrap();
    let at = |method: fbs::vocab::Method, p: &str| {
        let r = sparse.results.iter().find(|r| r.method == method).unwrap();
        r.points.get(p).unwrap().peak_accel.unwrap()
    };
    use fbs::vocab::Method::{Bending, Coupled};
    assert_eq!(at(Bending, "A"), at(Bending, "C"));
    assert!(at(Coupled, "C") > 1.4 * at(Bending, "C"));
    assert!(at(Coupled, "A") < at(Bending, "A"));
}

#[test]
fn user_text_is_escaped() {
    let mut report = page::report("simply-supported");
    report.title = "Span <1> & \"2\"".into();
    let html = report::render(&report, Format::Html, false);
    assert!(html.contains("<h1>Span &lt;1&gt; &amp; &quot;2&quot;</h1>"));
    assert!(html.contains("<title>Span &lt;1&gt; &amp; &quot;2&quot; — fbs report</title>"));
    assert!(!html.contains("<1>"));
}
