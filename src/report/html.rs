//! The HTML report: one self-contained page (inline CSS and SVG, no script, no external
//! resource) with the verdict, the checks and rule findings, the bridge and its modes, and
//! the plots of every load case, that prints as a calculation file.

use std::fmt::Write;

use super::contents::*;
use super::numbers::{mean_sd, percent, sig};
use super::plot::{self, Drawn, Limit, limits, signed};
use crate::assess::outcome::Outcome;
use crate::solve::results::FrequencyResponse;
use crate::vocab::{Method, Stat};

const DIGITS: i32 = 3;
const STYLE: &str = include_str!("html.css");

/// Escapes text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

pub fn render(report: &Report) -> String {
    let mut page = Page::default();
    page.header(report);
    page.warnings(report);
    page.outcomes(report);
    if let Some(v) = &report.variation {
        page.variation(v);
    }
    page.bridge(report);
    page.walkers(report);
    page.sweeps(report);
    page.crowds(report);
    page.attached(report);
    page.code_cases(report);
    page.provenance(&report.provenance);
    let title = escape(&report.title);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{title} — fbs report</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<main>\n{}\
         </main>\n</body>\n</html>\n",
        page.out
    )
}

/// The page being written, with its running figure number.
#[derive(Default)]
struct Page {
    out: String,
    figures: usize,
}

impl Page {
    fn push(&mut self, s: &str) {
        self.out.push_str(s);
    }

    /// A numbered figure: the plot (or why it could not be drawn) and its caption.
    fn figure(&mut self, plot: Drawn<String>, width: u32, caption: &str) {
        self.figures += 1;
        let share = 100.0 * width as f64 / plot::WIDTH as f64;
        let body = match plot {
            Ok(svg) => svg,
            Err(e) => format!(
                "<p class=\"error\">this plot could not be drawn: {}</p>",
                escape(&e.to_string())
            ),
        };
        let _ = write!(
            self.out,
            "<figure style=\"width: {share:.1}%\">\n{body}\n<figcaption><b>Figure {}.</b> {caption}</figcaption>\n</figure>\n",
            self.figures
        );
    }

    fn header(&mut self, report: &Report) {
        let v = &report.verdict;
        let word = match v.outcome {
            Outcome::Pass => "pass",
            Outcome::Fail => "fail",
            Outcome::Inconclusive | Outcome::Info => "inconclusive",
        };
        let _ = write!(
            self.out,
            "<header>\n<h1>{}</h1>\n<p class=\"scenario\">fbs report of <code>{}.fbs</code></p>\n\
             <div class=\"verdict {word}\">\n<p class=\"word\">{} {}</p>\n",
            escape(&report.title),
            escape(&report.scenario),
            symbol(v.outcome),
            word.to_uppercase()
        );
        let why = match v.outcome {
            Outcome::Pass => "every check and rule passes".to_owned(),
            Outcome::Fail => format!("failed: {}", reasons(&v.reasons)),
            _ => format!("could not be decided: {}", reasons(&v.reasons)),
        };
        let _ = writeln!(self.out, "<p class=\"reasons\">{why}</p>");
        if !v.marginal.is_empty() {
            let names: Vec<String> = v.marginal.iter().map(|n| escape(n)).collect();
            let _ = writeln!(
                self.out,
                "<p class=\"marginal\">⚠ marginal: {} could turn with another random sample (the \
                 limit lies inside its 95 % confidence interval)</p>",
                names.join(", ")
            );
        }
        self.push("</div>\n</header>\n");
    }

    fn provenance(&mut self, p: &Provenance) {
        let _ = write!(
            self.out,
            "<section id=\"provenance\">\n<h2>Provenance</h2>\n<p>{}; {}.</p>\n\
             <table class=\"inputs\">\n<thead><tr><th>input file</th><th>SHA-256</th></tr></thead>\n<tbody>\n",
            escape(&p.built()),
            escape(&p.steps())
        );
        for f in &p.inputs {
            let _ = writeln!(
                self.out,
                "<tr><td><code>{}</code></td><td><code>{}</code></td></tr>",
                escape(&f.file),
                f.sha256
            );
        }
        self.push("</tbody>\n</table>\n<ul>\n");
        for c in &p.crowds {
            let _ = writeln!(self.out, "<li>{}</li>", escape(&c.describe()));
        }
        for m in &p.load_models {
            let _ = writeln!(
                self.out,
                "<li>{}: {}</li>",
                escape(m.model),
                escape(m.source)
            );
        }
        self.push("</ul>\n<h3>References</h3>\n<ol class=\"references\">\n");
        for r in &p.references {
            let _ = writeln!(self.out, "<li>{}.</li>", escape(r.full));
        }
        self.push("</ol>\n</section>\n");
    }

    fn warnings(&mut self, report: &Report) {
        if report.warnings.is_empty() {
            return;
        }
        self.push(
            "<section id=\"warnings\">\n<h2>Warnings about the input</h2>\n\
             <p>The run ran regardless; each value is plausible only if it was meant.</p>\n<ul class=\"warnings\">\n",
        );
        for w in &report.warnings {
            let _ = writeln!(
                self.out,
                "<li><b>⚠ {}</b> <code>{}</code>: {}<br><span class=\"quiet\">{}</span></li>",
                escape(&w.code),
                escape(&w.place()),
                escape(&w.message),
                escape(&w.help)
            );
        }
        self.push("</ul>\n</section>\n");
    }

    fn outcomes(&mut self, report: &Report) {
        if report.checks.is_empty() && report.findings.is_empty() {
            return;
        }
        self.push("<section id=\"outcomes\">\n<h2>Checks and rules</h2>\n");
        if !report.checks.is_empty() {
            self.push(
                "<table class=\"outcomes\">\n<thead><tr><th></th><th>check</th><th class=\"num\">value</th>\
                 <th class=\"num\">limit</th><th class=\"num\">margin</th><th>governing place</th></tr></thead>\n<tbody>\n",
            );
            for c in &report.checks {
                let value = c
                    .value
                    .map_or("—".into(), |v| format!("{} {}", sig(v, DIGITS), c.unit));
                let mut margin = c.margin_percent.map_or(String::new(), |m| {
                    if m >= 0.0 {
                        format!("{m:.0} %")
                    } else {
                        format!("over by {:.0} %", -m)
                    }
                });
                if let Some(m) = &c.marginal {
                    margin.push_str(&format!(
                        "<br><span class=\"marginal\">⚠ {}</span>",
                        escape(&m.describe(c.unit))
                    ));
                }
                let place = c.place();
                let stat = if c.stat == Stat::Mean {
                    String::new()
                } else {
                    format!("{} ", c.stat)
                };
                let _ = writeln!(
                    self.out,
                    "<tr>{}<td>{}<br><span class=\"quiet\">{stat}{}</span></td><td class=\"num\">{value}</td>\
                     <td class=\"num\">{} {} {}</td><td class=\"num\">{margin}</td><td>{}</td></tr>",
                    outcome_cell(c.outcome),
                    escape(&c.name),
                    c.metric.phrase(),
                    escape(c.op.symbol()),
                    sig(c.limit, DIGITS),
                    c.unit,
                    escape(&place)
                );
            }
            self.push("</tbody>\n</table>\n");
        }
        if !report.findings.is_empty() {
            self.push(
                "<table class=\"outcomes\">\n<thead><tr><th></th><th>rule</th><th>finding</th>\
                 <th class=\"num\">value</th><th class=\"num\">limit</th><th>governing place</th></tr></thead>\n<tbody>\n",
            );
            for f in &report.findings {
                let num = |x: Option<f64>| {
                    x.map_or(String::new(), |v| format!("{} m/s²", sig(v, DIGITS)))
                };
                let (value, limit) = match f.metric {
                    Some(_) => (num(f.value), num(f.limit)),
                    None => (String::new(), String::new()),
                };
                let place = f.governing.as_ref().map_or(String::new(), |g| g.describe());
                let marginal = f.marginal.as_ref().map_or(String::new(), |m| {
                    format!(
                        "<br><span class=\"marginal\">⚠ {}</span>",
                        escape(&m.describe("m/s²"))
                    )
                });
                let _ = writeln!(
                    self.out,
                    "<tr>{}<td><code>{}</code></td><td>{}{marginal}</td><td class=\"num\">{value}</td>\
                     <td class=\"num\">{limit}</td><td>{}</td></tr>",
                    outcome_cell(f.outcome),
                    f.code,
                    escape(&f.message),
                    escape(&place)
                );
            }
            self.push("</tbody>\n</table>\n");
        }
        self.push("</section>\n");
    }

    fn bridge(&mut self, report: &Report) {
        self.push("<section id=\"bridge\">\n<h2>The bridge</h2>\n");
        let deck = &report.deck;
        if deck.sections.len() >= 2 {
            let length = deck.sections[deck.sections.len() - 1].station - deck.sections[0].station;
            let responses: Vec<String> = deck
                .responses
                .iter()
                .map(|r| {
                    let p: Vec<String> = r
                        .points
                        .iter()
                        .map(|(n, e)| format!("{n} {}", signed(*e)))
                        .collect();
                    format!(
                        "{} at {} m ({})",
                        r.section,
                        sig(r.station, 4),
                        p.join(", ")
                    )
                })
                .collect();
            let caption = format!(
                "The deck in plan, developed along its {} sections over {} m: the edges A and C, \
                 the axis of mass centres G from which every offset is measured, the centreline midway \
                 between the edges, and the response sections {}.",
                deck.sections.len(),
                sig(length, 4),
                escape(&responses.join("; "))
            );
            self.figure(plot::deck::plan(deck), plot::WIDTH, &caption);
        }
        self.push(
            "<table>\n<thead><tr><th>mode</th><th class=\"num\">frequency</th><th class=\"num\">damping</th>\
             <th class=\"num\">modal mass M (Eq. 3)</th><th class=\"num\">coupled M* (Eq. 13)</th>\
             <th class=\"num\">M*/M</th></tr></thead>\n<tbody>\n",
        );
        for m in &report.modes {
            let _ = writeln!(
                self.out,
                "<tr><td>{}</td><td class=\"num\">{} Hz</td><td class=\"num\">{} %</td><td class=\"num\">{} kg</td>\
                 <td class=\"num\">{} kg</td><td class=\"num\">{}</td></tr>",
                escape(&m.name),
                sig(m.frequency_hz, DIGITS),
                sig(100.0 * m.damping_ratio, 2),
                thousands(m.modal_mass_kg),
                thousands(m.modal_mass_coupled_kg),
                sig(m.modal_mass_coupled_kg / m.modal_mass_kg, 4)
            );
        }
        self.push("</tbody>\n</table>\n");
        if deck.sections.len() >= 2 {
            for m in &report.modes {
                let caption = format!(
                    "Mode {} at {} Hz: the vertical amplitude φ_w at G and the rotation φ_θ at each \
                     section, as given; a point at e from G moves by φ_w + e φ_θ.",
                    escape(&m.name),
                    sig(m.frequency_hz, DIGITS)
                );
                self.figure(plot::modes::shape(m, deck), plot::WIDTH, &caption);
            }
        }
        self.push("</section>\n");
    }

    fn walkers(&mut self, report: &Report) {
        let singles: Vec<&WalkerReport> = walker_groups(report)
            .into_iter()
            .filter(|g| g.1.len() == 1)
            .map(|g| g.1[0])
            .collect();
        if singles.is_empty() {
            return;
        }
        self.push("<section id=\"walkers\">\n<h2>Single walkers</h2>\n");
        for section in walker_sections(&singles) {
            let _ = writeln!(
                self.out,
                "<h3>Peak and RMS acceleration at {}</h3>",
                escape(&section)
            );
            self.walker_table(&singles, &section, WalkerReport::label);
        }
        for w in singles {
            let _ = writeln!(self.out, "<h3>{}</h3>", escape(&w.label()));
            self.histories(report, w, "");
        }
        self.push("</section>\n");
    }

    /// The pacing line and one history figure per response section of walker `w`.
    fn histories(&mut self, report: &Report, w: &WalkerReport, note: &str) {
        let extrapolated = if w.dlf_extrapolated {
            " — outside Li et al.'s 1.6–2.4 Hz: the DLF lines were extrapolated"
        } else {
            ""
        };
        let _ = writeln!(
            self.out,
            "<p class=\"case\">pacing {} Hz, step length {} m{extrapolated}</p>",
            sig(w.pacing_hz, DIGITS),
            sig(w.step_length_m, DIGITS),
        );
        let slowest = report
            .modes
            .iter()
            .map(|m| m.frequency_hz)
            .fold(f64::INFINITY, f64::min);
        // Two periods of the slowest mode: one could fall between two peaks.
        let window = if slowest.is_finite() && slowest > 0.0 {
            2.0 / slowest
        } else {
            0.0
        };
        for section in sections_of(&w.results) {
            let methods = plot::plotted_methods(
                w.results
                    .iter()
                    .filter(|r| r.section == section)
                    .map(|r| r.method),
            );
            let panels = panels(report, &w.case, &section, &methods, false);
            let caption = format!(
                "{}: vertical acceleration against time at the response points of {}, {}. Each curve is \
                 the running envelope of the record, its minimum and maximum within {} s (two periods \
                 of the slowest mode), so every peak is kept; markers at the largest |a|.{note}{}",
                escape(&w.label()),
                escape(&section),
                methods_sentence(&methods),
                sig(window, 2),
                limit_sentence(panels.iter().map(|p| &p.limits))
            );
            let plot = plot::history::figure(w, &section, &panels, &methods, window);
            self.figure(plot, plot::WIDTH, &caption);
        }
    }

    /// Peak and RMS acceleration per walker and method at `section`, walkers named by `name`.
    fn walker_table(
        &mut self,
        walkers: &[&WalkerReport],
        section: &str,
        name: fn(&WalkerReport) -> String,
    ) {
        let points: Vec<String> = first_points(
            walkers
                .iter()
                .flat_map(|w| w.results.iter())
                .filter(|r| r.section == section),
        );
        let mut head = String::from("<tr><th>case</th><th>method</th>");
        for p in &points {
            let _ = write!(head, "<th class=\"num\">peak {}</th>", escape(p));
        }
        for p in &points {
            let _ = write!(head, "<th class=\"num\">rms {}</th>", escape(p));
        }
        head.push_str("<th class=\"num\">factors vs coupled</th></tr>");
        let _ = write!(
            self.out,
            "<table class=\"results\">\n<thead>{head}</thead>\n<tbody>\n"
        );
        for w in walkers {
            let rows: Vec<&MethodReport<f64>> =
                w.results.iter().filter(|r| r.section == section).collect();
            for (i, r) in rows.iter().enumerate() {
                let first = if i == 0 {
                    format!("<td rowspan=\"{}\">{}</td>", rows.len(), escape(&name(w)))
                } else {
                    String::new()
                };
                let mut cells = String::new();
                let value = |p: &str, pick: fn(&PointReport<f64>) -> Option<f64>| {
                    r.points
                        .get(p)
                        .and_then(pick)
                        .map_or("—".into(), |v| sig(v, DIGITS))
                };
                for p in &points {
                    let _ = write!(
                        cells,
                        "<td class=\"num\">{}</td>",
                        value(p, |x| x.peak_accel)
                    );
                }
                for p in &points {
                    let _ = write!(
                        cells,
                        "<td class=\"num\">{}</td>",
                        value(p, |x| x.rms_accel)
                    );
                }
                let vs = r
                    .points
                    .iter()
                    .filter_map(|(_, x)| x.peak_accel_vs_coupled)
                    .max_by(|a, b| a.abs().total_cmp(&b.abs()))
                    .map_or(String::new(), |d| percent(100.0 * d));
                let class = if i + 1 == rows.len() {
                    " class=\"last\""
                } else {
                    ""
                };
                let _ = writeln!(
                    self.out,
                    "<tr{class}>{first}<td>{}</td>{cells}<td class=\"num\">{vs}</td></tr>",
                    r.method
                );
            }
        }
        self.push("</tbody>\n</table>\n");
    }

    /// Peak acceleration per path offset: one row per offset, one column per method and point.
    fn sweep_table(&mut self, walkers: &[&WalkerReport], section: &str) {
        let first: Vec<&MethodReport<f64>> = walkers[0]
            .results
            .iter()
            .filter(|r| r.section == section)
            .collect();
        let mut methods = String::new();
        let mut points = String::new();
        for r in &first {
            let _ = write!(
                methods,
                "<th class=\"num group\" colspan=\"{}\">{}</th>",
                r.points.0.len(),
                r.method
            );
            for (p, _) in r.points.iter() {
                let _ = write!(points, "<th class=\"num\">{}</th>", escape(p));
            }
        }
        let _ = write!(
            self.out,
            "<p class=\"case\">peak acceleration at {}, m/s²</p>\n<table class=\"results\">\n<thead><tr><th rowspan=\"2\">path offset d</th>{methods}</tr>\n<tr>{points}</tr></thead>\n<tbody>\n",
            escape(section)
        );
        for w in walkers {
            let mut row = format!(
                "<tr><td>{} m</td>",
                w.offset_m.map_or(String::new(), signed)
            );
            for r in w.results.iter().filter(|r| r.section == section) {
                for (_, p) in r.points.iter() {
                    let _ = write!(
                        row,
                        "<td class=\"num\">{}</td>",
                        p.peak_accel.map_or("—".into(), |v| sig(v, DIGITS))
                    );
                }
            }
            row.push_str("</tr>\n");
            self.push(&row);
        }
        self.push("</tbody>\n</table>\n");
    }

    fn sweeps(&mut self, report: &Report) {
        let sweeps: Vec<(String, Vec<&WalkerReport>)> = walker_groups(report)
            .into_iter()
            .filter(|g| g.1.len() > 1)
            .collect();
        if sweeps.is_empty() {
            return;
        }
        self.push("<section id=\"sweeps\">\n<h2>Offset sweeps</h2>\n");
        for (case, walkers) in &sweeps {
            let _ = writeln!(
                self.out,
                "<h3>{}: {} paths</h3>",
                escape(case),
                walkers.len()
            );
            for section in sections_of(&walkers[0].results) {
                self.sweep_table(walkers, &section);
                let Some(grid) =
                    plot::sweep::SweepMap::of(walkers, &section, response_points(report, &section))
                else {
                    continue;
                };
                let (d0, d1) = (grid.d[0], grid.d[grid.d.len() - 1]);
                let caption = format!(
                    "{} at {} (as Figure 9a of the reference paper, cited under Provenance): peak vertical acceleration over the walker's path \
                     offset d from G, {} to {} m in {} paths, and the eccentricity e of the response across \
                     the section from A to C, on one colour scale. Bending only does not depend on d or e.",
                    escape(case),
                    escape(&section),
                    signed(d0),
                    signed(d1),
                    grid.d.len()
                );
                let width = grid.peaks.len() as u32 * 370 + 180;
                self.figure(plot::sweep::peaks(&grid, case), width, &caption);
                if let Some(z) = grid.relative_difference() {
                    let caption = format!(
                        "{} at {} (as Figure 9b of the reference paper): how much bending only misses, (coupled − bending) / \
                         bending; white and the black contour where the two agree.",
                        escape(case),
                        escape(&section)
                    );
                    self.figure(plot::sweep::difference(&grid, case, &z), 550, &caption);
                }
            }
            let shown = worst(walkers);
            let _ = writeln!(self.out, "<h3>{}</h3>", escape(&shown.label()));
            let note = format!(
                " The path with the largest peak of the {} in the sweep.",
                walkers.len()
            );
            self.histories(report, shown, &note);
        }
        self.push("</section>\n");
    }

    /// Dampers and walkers' bodies: what is attached, the responses with and without, and the
    /// frequency-response functions with and without the dampers.
    fn attached(&mut self, report: &Report) {
        let notes = super::attached::notes(report);
        if notes.is_empty() {
            return;
        }
        self.push(
            "<section id=\"attached\">\n<h2>Dampers and human–structure interaction</h2>\n<ul>\n",
        );
        for note in notes {
            let _ = writeln!(self.out, "<li>{}</li>", escape(&note));
        }
        self.push("</ul>\n");
        for comparison in super::attached::comparisons(report) {
            let _ = writeln!(
                self.out,
                "<h3>{}</h3>\n<table>\n<tr>",
                escape(&comparison.title)
            );
            for h in &comparison.header {
                let _ = write!(self.out, "<th>{}</th>", escape(h));
            }
            self.push("</tr>\n");
            for row in &comparison.rows {
                self.push("<tr>");
                for (i, cell) in row.iter().enumerate() {
                    let class = if comparison.numeric.contains(&i) {
                        " class=\"num\""
                    } else {
                        ""
                    };
                    let _ = write!(self.out, "<td{class}>{}</td>", escape(cell));
                }
                self.push("</tr>\n");
            }
            self.push("</table>\n");
        }
        // Per response section, the point that moves most without the dampers (with them
        // when the comparison did not run).
        let mut shown: Vec<&FrequencyResponse> = Vec::new();
        for frf in &report.frf {
            let peak = |f: &FrequencyResponse| {
                (f.without.as_ref().unwrap_or(&f.with).iter().copied()).fold(0.0, f64::max)
            };
            match shown.iter_mut().find(|s| s.response == frf.response) {
                Some(s) if peak(s) < peak(frf) => *s = frf,
                Some(_) => {}
                None => shown.push(frf),
            }
        }
        for frf in shown {
            let section = &report.deck.sections[frf.section].name;
            let caption = format!(
                "The structure's accelerance at {} {} per unit force there ({} framework), {}.",
                escape(section),
                escape(&frf.point),
                frf.method,
                if frf.without.is_some() {
                    "without and with the dampers"
                } else {
                    "with the dampers (the bare structure's is not computed: `comparison off`)"
                }
            );
            self.figure(plot::frf::accelerance(frf, section), 600, &caption);
        }
        self.push("</section>\n");
    }

    fn code_cases(&mut self, report: &Report) {
        let cases = super::code_html::cases(report);
        if cases.is_empty() {
            return;
        }
        self.push("<section id=\"code-cases\">\n<h2>Design-code load cases</h2>\n");
        for case in cases {
            self.push(&super::code_html::sheet(case));
            let caption = super::code_html::caption(case);
            self.figure(plot::coefficient::figure(case), plot::WIDTH, &caption);
            self.code_points(report, case);
        }
        self.push("</section>\n");
    }

    /// A code case's governing peak acceleration per response point, bending-only against
    /// coupled (and the factors where they ran), with the limits that hold there.
    fn code_points(&mut self, report: &Report, case: &CodeReport) {
        let methods = plot::code_points::methods(case);
        let sections: Vec<plot::code_points::Section> =
            distinct_sections(case.results.iter().map(|r| &r.section))
                .into_iter()
                .map(|name| plot::code_points::Section {
                    points: panels(report, &case.case, &name, &methods, false),
                    name,
                })
                .collect();
        if sections.is_empty() || methods.is_empty() {
            return;
        }
        let missing = case
            .results
            .iter()
            .flat_map(|r| r.points.iter())
            .any(|(_, p)| p.peak_accel.is_none());
        let caption = format!(
            "Code case <code>{}</code>: the governing peak acceleration at each response point \
             (the largest over modes, mass hypotheses and required load cases), {}. The bending-only \
             method ignores the deck's rotation, so its value is the same across the width; the \
             coupled method adds the rotation of each mode, largest at the edges.{}{}",
            escape(&case.case),
            methods_sentence(&methods),
            if missing {
                " A point without a marker has no value (no required load case, or the factors \
                 undefined at a node of a mode)."
            } else {
                ""
            },
            limit_sentence(
                sections
                    .iter()
                    .flat_map(|s| s.points.iter().map(|p| &p.limits))
            )
        );
        self.figure(
            plot::code_points::figure(case, &sections),
            plot::WIDTH,
            &caption,
        );
    }

    /// The parameter study: its tables, then the response against each varied parameter per
    /// point and method, every load case in one figure with the checks' limits.
    fn variation(&mut self, v: &VariationReport) {
        self.push(
            "<section id=\"variation\">\n<h2>Parameter study</h2>\n<p>Every load case runs on every \
             variant; each check's result above is its governing variant's, and the verdict is the \
             worst over the variants. Every variant walks the same crowds (common random numbers), \
             so the differences between variants are the parameters' effect, not Monte Carlo \
             noise. The load cases' details below are the nominal variant's.</p>\n",
        );
        for (caption, sheet) in super::variation::tables(v) {
            self.push(&super::code_html::table(&caption, &sheet));
        }
        for axis in 0..v.parameters.len() {
            if plot::variation::slice(v, axis).len() < 2 {
                continue;
            }
            let mut groups: Vec<(Method, &str, &str)> = Vec::new();
            for r in &v.responses {
                let key = (r.method, r.section.as_str(), r.point.as_str());
                if !groups.contains(&key) {
                    groups.push(key);
                }
            }
            for (method, section, point) in groups {
                let series: Vec<&VariedResponse> = (v.responses.iter())
                    .filter(|r| {
                        (r.method, r.section.as_str(), r.point.as_str()) == (method, section, point)
                    })
                    .collect();
                let others = if v.parameters.len() > 1 {
                    ", the other parameters at their nominal values"
                } else {
                    ""
                };
                let caption = format!(
                    "Peak acceleration at {section} {point} by the {method} method against the {}{others}; the dashed grey line is the nominal value, the black lines the checks' limits.",
                    v.parameters[axis].parameter
                );
                self.figure(
                    plot::variation::responses(v, axis, &series),
                    plot::WIDTH,
                    &escape(&caption),
                );
            }
        }
        self.push("</section>\n");
    }

    fn crowds(&mut self, report: &Report) {
        let crowds: Vec<&CrowdReport> = report
            .cases
            .iter()
            .filter_map(|c| match c {
                CaseReport::Crowd(c) => Some(c),
                CaseReport::Pedestrian(_) | CaseReport::Code(_) => None,
            })
            .collect();
        if crowds.is_empty() {
            return;
        }
        self.push("<section id=\"crowds\">\n<h2>Crowds</h2>\n");
        for crowd in crowds {
            let n = crowd.densities.len();
            let _ = writeln!(
                self.out,
                "<h3>{}: {n} {}, {} {} each</h3>",
                escape(&crowd.case),
                if n == 1 { "density" } else { "densities" },
                crowd.runs,
                if crowd.runs == 1 { "run" } else { "runs" }
            );
            let Some(first) = crowd.densities.first() else {
                continue;
            };
            self.crowd_table(crowd);
            for section in sections_of(&first.results) {
                let methods = plot::plotted_methods(
                    first
                        .results
                        .iter()
                        .filter(|r| r.section == section)
                        .map(|r| r.method),
                );
                let panels = panels(report, &crowd.case, &section, &methods, true);
                let caption = format!(
                    "Crowd {} at {} (as Figure 11a of the reference paper, cited under Provenance): the mean over {} runs of the peak vertical \
                     acceleration against density, the 95 % confidence interval of the mean shaded (an error bar at a single density), {}.{}",
                    escape(&crowd.case),
                    escape(&section),
                    crowd.runs,
                    methods_sentence(&methods),
                    limit_sentence(panels.iter().map(|p| &p.limits))
                );
                self.figure(
                    plot::crowd::accelerations(crowd, &section, &panels, &methods),
                    plot::WIDTH,
                    &caption,
                );
                self.crowd_with_and_without(report, crowd, &section, &panels, &methods);
            }
            let caption = format!(
                "Crowd {}: the mean walking speed of the simulated pedestrians at each density against \
                 Weidmann's (1993) law v(ρ) = 1.34 (1 − exp(−1.913 (1/ρ − 1/5.4))) m/s, which the crowd \
                 model is calibrated to.",
                escape(&crowd.case)
            );
            self.figure(
                plot::crowd::speeds(crowd, &report.weidmann_curve),
                600,
                &caption,
            );
        }
        self.push("</section>\n");
    }

    /// Figure 11 with the crowd's oscillators (interaction, the dampers) and without, in the
    /// coupled framework when it ran, if the crowd ran with any.
    fn crowd_with_and_without(
        &mut self,
        report: &Report,
        crowd: &CrowdReport,
        section: &str,
        panels: &[plot::Panel],
        methods: &[Method],
    ) {
        // Nothing to compare: no oscillators, or the bare structure not run (`comparison off`).
        if (crowd.densities.iter()).all(|d| d.attached.as_ref().is_none_or(|a| a.without.is_none()))
        {
            return;
        }
        let Some(&method) = (methods.iter())
            .find(|&&m| m == Method::Coupled)
            .or(methods.first())
        else {
            return;
        };
        let with = match (crowd.interaction.is_some(), !report.dampers.is_empty()) {
            (true, true) => "with interaction and dampers",
            (true, false) => "with interaction",
            _ => "with dampers",
        };
        let caption = format!(
            "Crowd {} at {} ({} framework): Figure 11 {with} and on the bare structure (the same \
             realisations, people as moving forces only), the mean over {} runs of the peak \
             vertical acceleration against density, the 95 % confidence interval of the mean shaded (an error bar at a single density).{}",
            escape(&crowd.case),
            escape(section),
            method,
            crowd.runs,
            limit_sentence(panels.iter().map(|p| &p.limits))
        );
        self.figure(
            plot::crowd::with_and_without(crowd, section, panels, method, with),
            plot::WIDTH,
            &caption,
        );
    }

    /// The crowd's conditions per density, then one narrow table per response point with
    /// every method's mean ± sd of the peak acceleration, side by side where the page allows.
    fn crowd_table(&mut self, crowd: &CrowdReport) {
        let Some(first) = crowd.densities.first() else {
            return;
        };
        self.push(
            "<div class=\"tables\">\n<table class=\"results\">\n<caption>crowd at each density</caption>\n\
             <thead><tr><th class=\"num\">density</th><th class=\"num\">N</th>\
             <th class=\"num\">speed (Weidmann)</th><th class=\"num\">pacing</th></tr></thead>\n<tbody>\n",
        );
        for d in &crowd.densities {
            let _ = writeln!(
                self.out,
                "<tr><td class=\"num\">{:.2} ped/m²</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{:.2} ({:.2}) m/s</td><td class=\"num\">{:.2} Hz</td></tr>",
                d.density_ped_m2,
                d.n_pedestrians,
                d.mean_speed_m_s,
                d.weidmann_speed_m_s,
                d.mean_pacing_hz
            );
        }
        self.push("</tbody>\n</table>\n");
        let columns = first.columns();
        let mut places: Vec<(&str, &str)> = Vec::new();
        for c in &columns {
            if !places.contains(&(c.section, c.point)) {
                places.push((c.section, c.point));
            }
        }
        for (section, point) in places {
            let methods: Vec<Method> = columns
                .iter()
                .filter(|c| (c.section, c.point) == (section, point))
                .map(|c| c.method)
                .collect();
            let _ = write!(
                self.out,
                "<table class=\"results\">\n<caption>peak acceleration at {} {}, m/s²: mean ± sd [95 % confidence interval of the mean]</caption>\n\
                 <thead><tr><th class=\"num\">density</th>",
                escape(section),
                escape(point)
            );
            for m in &methods {
                let _ = write!(self.out, "<th class=\"num\">{m}</th>");
            }
            self.push("</tr></thead>\n<tbody>\n");
            for d in &crowd.densities {
                let mut row = format!("<tr><td class=\"num\">{:.2}</td>", d.density_ped_m2);
                for m in &methods {
                    let v = d
                        .results
                        .iter()
                        .find(|r| r.method == *m && r.section == section)
                        .and_then(|r| r.points.get(point))
                        .and_then(|x| x.peak_accel)
                        .map_or("—".into(), |st| mean_sd(&st));
                    let _ = write!(row, "<td class=\"num\">{v}</td>");
                }
                row.push_str("</tr>\n");
                self.push(&row);
            }
            self.push("</tbody>\n</table>\n");
        }
        self.push("</div>\n");
    }
}

fn symbol(outcome: Outcome) -> &'static str {
    match outcome {
        Outcome::Pass => "✓",
        Outcome::Fail => "✗",
        Outcome::Inconclusive => "?",
        Outcome::Info => "ℹ",
    }
}

fn outcome_cell(outcome: Outcome) -> String {
    let word = match outcome {
        Outcome::Pass => "pass",
        Outcome::Fail => "fail",
        Outcome::Inconclusive => "inconclusive",
        Outcome::Info => "info",
    };
    format!(
        "<td class=\"outcome {word}\">{} {word}</td>",
        symbol(outcome)
    )
}

fn reasons(reasons: &[String]) -> String {
    reasons
        .iter()
        .map(|r| format!("<b>{}</b>", escape(r)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `40 912` for a mass in kg: whole units, thin-space thousands.
fn thousands(x: f64) -> String {
    let digits = format!("{:.0}", x.abs());
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push('\u{202F}');
        }
        out.push(c);
    }
    if x < 0.0 { format!("−{out}") } else { out }
}

/// The walker cases in order, each with its reports (one per offset for a sweep).
fn walker_groups(report: &Report) -> Vec<(String, Vec<&WalkerReport>)> {
    let mut groups: Vec<(String, Vec<&WalkerReport>)> = Vec::new();
    for case in &report.cases {
        if let CaseReport::Pedestrian(w) = case {
            match groups.iter_mut().find(|g| g.0 == w.case) {
                Some(g) => g.1.push(w),
                None => groups.push((w.case.clone(), vec![w])),
            }
        }
    }
    groups
}

/// The sweep offset whose largest peak acceleration over methods and points is largest: of
/// those whose histories the run kept (`solve::Record::Drawn` keeps the governing path's
/// alone, picked from the unrounded peaks), else of all.
fn worst<'a>(walkers: &[&'a WalkerReport]) -> &'a WalkerReport {
    let recorded: Vec<&WalkerReport> = (walkers.iter().copied())
        .filter(|w| !w.histories.is_empty())
        .collect();
    if !recorded.is_empty() && recorded.len() < walkers.len() {
        return largest_peak(&recorded);
    }
    largest_peak(walkers)
}

fn largest_peak<'a>(walkers: &[&'a WalkerReport]) -> &'a WalkerReport {
    let largest = |w: &WalkerReport| {
        w.results
            .iter()
            .flat_map(|r| r.points.iter().filter_map(|(_, p)| p.peak_accel))
            .fold(0.0, f64::max)
    };
    walkers
        .iter()
        .copied()
        .max_by(|a, b| largest(a).total_cmp(&largest(b)))
        .unwrap_or(walkers[0])
}

/// The response sections `walkers` were computed at, in order of appearance.
fn walker_sections(walkers: &[&WalkerReport]) -> Vec<String> {
    distinct_sections(
        walkers
            .iter()
            .flat_map(|w| w.results.iter().map(|r| &r.section)),
    )
}

fn sections_of<V>(results: &[MethodReport<V>]) -> Vec<String> {
    distinct_sections(results.iter().map(|r| &r.section))
}

fn distinct_sections<'a>(names: impl Iterator<Item = &'a String>) -> Vec<String> {
    let mut sections: Vec<String> = Vec::new();
    for name in names {
        if !sections.contains(name) {
            sections.push(name.clone());
        }
    }
    sections
}

/// The point names of the first result, in order.
fn first_points<'a>(mut results: impl Iterator<Item = &'a MethodReport<f64>>) -> Vec<String> {
    results
        .next()
        .map(|r| r.points.iter().map(|(p, _)| p.to_owned()).collect())
        .unwrap_or_default()
}

/// One panel per response point of `section`, with the limits that hold there for `case`
/// (a crowd's mean, or a walker's peak) by any of `methods`.
fn panels(
    report: &Report,
    case: &str,
    section: &str,
    methods: &[Method],
    crowd: bool,
) -> Vec<plot::Panel> {
    response_points(report, section)
        .into_iter()
        .map(|(name, e)| {
            let place = limits::Place {
                case,
                section,
                point: &name,
                crowd,
            };
            let limits = limits::peak_accel(report, place, methods);
            plot::Panel { name, e, limits }
        })
        .collect()
}

/// The response points of `section` and their eccentricities, from the deck geometry.
fn response_points(report: &Report, section: &str) -> Vec<(String, f64)> {
    report
        .deck
        .responses
        .iter()
        .find(|r| r.section == section)
        .map(|r| r.points.iter().map(|(n, e)| (n.to_owned(), *e)).collect())
        .unwrap_or_default()
}

fn methods_sentence(methods: &[Method]) -> String {
    let names: Vec<&str> = methods.iter().map(|&m| plot::method_label(m)).collect();
    match names.as_slice() {
        [one] => one.to_string(),
        [a, b] => format!("{a} against {b}"),
        many => many.join(", "),
    }
}

/// `Limit 0.700 m/s²: check “…”, EN1990-A2-VERT.` for each distinct limit of the panels.
fn limit_sentence<'a>(panels: impl Iterator<Item = &'a Vec<Limit>>) -> String {
    let mut merged: Vec<Limit> = Vec::new();
    for l in panels.flatten() {
        match merged.iter_mut().find(|m| m.value == l.value) {
            Some(m) => {
                for s in &l.sources {
                    if !m.sources.contains(s) {
                        m.sources.push(s.clone());
                    }
                }
            }
            None => merged.push(l.clone()),
        }
    }
    merged
        .iter()
        .map(|l| {
            format!(
                " Limit {} m/s²: {}.",
                sig(l.value, DIGITS),
                escape(&l.sources.join(", "))
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_for_content_and_attributes() {
        assert_eq!(
            escape(r#"<a href="x">R&D's</a>"#),
            "&lt;a href=&quot;x&quot;&gt;R&amp;D&#39;s&lt;/a&gt;"
        );
    }

    #[test]
    fn masses_group_thousands() {
        assert_eq!(thousands(40_912.4), "40\u{202F}912");
        assert_eq!(thousands(950.0), "950");
        assert_eq!(thousands(1_234_567.0), "1\u{202F}234\u{202F}567");
    }
}
