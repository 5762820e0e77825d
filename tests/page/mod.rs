//! Shared by the HTML tests: the example's report, a hand-made crowd study to draw until the
//! crowd simulator produces one, and a readable outline of a page.

// Each test crate uses part of this module.
#![allow(dead_code)]

use std::path::Path;

use fbs::assess::observations::Stats;
use fbs::report::{
    CaseReport, CrowdReport, DensityReport, MethodReport, Ordered, PointReport, Report,
};
use fbs::solve::weidmann::weidmann;

/// The report of `scenarios/NAME.fbs`, as `fbs run` builds it.
pub fn report(name: &str) -> Report {
    let path = format!("scenarios/{name}.fbs");
    let loaded = fbs::load(Path::new(&path))
        .unwrap_or_else(|f| panic!("{}", f.render(fbs::diag::Style::Plain)));
    let layers = [fbs::pipeline::scenario_layer(&loaded.scenario.rules)];
    fbs::pipeline::run(name, &loaded.scenario, &layers).expect("solves")
}

/// A crowd study shaped like the paper's Figure 11 at the example's response section S22:
/// the mean peak rises to 0.9 ped/m² and falls beyond, coupled above bending at C and below
/// at A, sd shrinking with density; speeds follow Weidmann's law less 2 %.
pub fn synthetic_crowd() -> CrowdReport {
    let points = [("A", -1.81, 0.62), ("G", 0.0, 0.97), ("C", 2.19, 1.45)];
    let densities = (2..=15)
        .map(|k| {
            let rho = k as f64 / 10.0;
            let hump = 1.3 * rho / 0.9 * (1.0 - rho / 0.9).exp();
            let stats = |mean: f64| Stats {
                mean,
                sd: mean * (0.26 - 0.1 * rho),
                p95: mean * 1.3,
                max: mean * 1.6,
            };
            let method = |name: &'static str, scale: &dyn Fn(f64) -> f64| MethodReport {
                method: name,
                section: "S22".into(),
                points: points
                    .iter()
                    .map(|&(p, e, c)| {
                        let mean = hump * scale(c);
                        let point = PointReport {
                            e_m: e,
                            peak_accel: Some(stats(mean)),
                            rms_accel: Some(stats(0.6 * mean)),
                            peak_velocity: None,
                            peak_displacement: None,
                            peak_accel_vs_coupled: None,
                        };
                        (p.to_owned(), point)
                    })
                    .collect::<Ordered<_>>(),
                excluded_modes: Vec::new(),
            };
            DensityReport {
                density_ped_m2: rho,
                n_pedestrians: (rho * 283.6).round() as usize,
                mean_speed_m_s: 0.98 * weidmann(rho),
                weidmann_speed_m_s: weidmann(rho),
                mean_pacing_hz: 1.9 - 0.2 * rho,
                results: vec![
                    method("bending", &|_| 1.0),
                    method("coupled", &|c| c),
                    method("factors", &|c| c * 1.001),
                ],
            }
        })
        .collect();
    CrowdReport {
        case: "flow".into(),
        runs: 150,
        factors: Vec::new(),
        densities,
    }
}

/// The example's report with the hand-made crowd study in place of its (not yet computed)
/// crowd results.
pub fn report_with_crowd() -> Report {
    let mut report = report("bumerang-synthetic");
    if !report
        .cases
        .iter()
        .any(|c| matches!(c, CaseReport::Crowd(_)))
    {
        report.cases.push(CaseReport::Crowd(synthetic_crowd()));
    }
    report
}

/// Every inline `<svg>` element of `html`, whole.
pub fn svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(start) = rest.find("<svg") {
        let end = rest[start..]
            .find("</svg>")
            .map_or(rest.len(), |e| start + e + "</svg>".len());
        out.push(&rest[start..end]);
        rest = &rest[end..];
    }
    out
}

/// The value of attribute `name` in the first tag of `element`.
pub fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let tag = &element[..element.find('>')?];
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    let end = start + tag[start..].find('"')?;
    Some(&tag[start..end])
}

/// A readable outline of a page: headings, the verdict, table rows, figures with their
/// plot's label and size, and captions; SVG content and CSS left out.
pub fn outline(html: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    // Drop the style sheet and the SVG bodies, keeping each SVG's opening tag.
    let mut text = String::new();
    if let (Some(a), Some(b)) = (rest.find("<style>"), rest.find("</style>")) {
        text.push_str(&rest[..a]);
        rest = &rest[b + "</style>".len()..];
    }
    while let Some(start) = rest.find("<svg") {
        text.push_str(&rest[..start]);
        let open_end = start + rest[start..].find('>').unwrap() + 1;
        text.push_str(&rest[start..open_end]);
        let close = rest[start..]
            .find("</svg>")
            .map_or(rest.len(), |e| start + e + "</svg>".len());
        rest = &rest[close..];
    }
    text.push_str(rest);
    for line in text.lines() {
        let line = line.trim();
        let heading = ["<h1>", "<h2>", "<h3>"]
            .iter()
            .position(|h| line.starts_with(h));
        if let Some(level) = heading {
            out.push_str(&format!("{} {}\n", "#".repeat(level + 1), plain(line)));
        } else if line.starts_with("<p class=\"word\">")
            || line.starts_with("<p class=\"reasons\">")
        {
            out.push_str(&format!("verdict: {}\n", plain(line)));
        } else if line.starts_with("<p class=\"case\">") {
            out.push_str(&format!("  ({})\n", plain(line)));
        } else if line.contains("<tr") {
            for row in line.split("<tr").skip(1) {
                out.push_str(&format!("  | {} |\n", cells(row).join(" | ")));
            }
        } else if line.starts_with("<svg") {
            let label = attribute(line, "aria-label").unwrap_or("?");
            let view = attribute(line, "viewBox").unwrap_or("?");
            out.push_str(&format!("  [svg: {label}; {view}]\n"));
        } else if line.starts_with("<caption>") {
            out.push_str(&format!("  {}:\n", plain(line)));
        } else if line.starts_with("<figcaption>") {
            out.push_str(&format!("  {}\n", plain(line)));
        }
    }
    out
}

/// The text of each `<td>` and `<th>` cell of one table row.
fn cells(row: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = row;
    while let Some(start) = [rest.find("<td"), rest.find("<th")]
        .into_iter()
        .flatten()
        .min()
    {
        let open = start + rest[start..].find('>').map_or(0, |i| i + 1);
        let close = rest[open..].find("</t").map_or(rest.len(), |i| open + i);
        out.push(plain(&rest[open..close]));
        rest = &rest[close..];
        rest = rest.get(3..).unwrap_or("");
    }
    out
}

/// Text without tags, with the entities the report writes decoded.
fn plain(s: &str) -> String {
    let mut out = String::new();
    let mut in_tag = false;
    for c in s.replace("<br>", " · ").chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
        .trim()
        .to_owned()
}
