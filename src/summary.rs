//! The one-screen summary `fbs check` prints for a valid scenario: what the tool understood,
//! with the bending modal mass M (Eq. 3) and coupled modal mass M* (Eq. 13) of every mode,
//! and the model's notes on the defaults it applied.

use std::fmt::Write as _;

use crate::catalogue;
use crate::diag::{Code, Severity, Warned};
use crate::load::Loaded;
use crate::model::{CodeCase, CodeModel, DeckLine, LoadCase, Path, RuleSelection, Scenario};
use crate::report::numbers::{self, Minus};

/// The summary of a valid scenario, ending in `ok`.
pub fn summary(loaded: &Warned<Loaded>) -> String {
    let s: &Scenario = &loaded.scenario;
    let mut out = String::new();
    let _ = writeln!(out, "{}: {}", loaded.sources.scenario().name, s.title);
    row(&mut out, "deck", &deck(s));
    for (i, m) in modes(s).iter().enumerate() {
        row(&mut out, if i == 0 { "modes" } else { "" }, m);
    }
    for (i, d) in dampers(s).iter().enumerate() {
        row(&mut out, if i == 0 { "dampers" } else { "" }, d);
    }
    row(&mut out, "loads", &loads(s));
    for (i, c) in code_cases(s).iter().enumerate() {
        row(&mut out, if i == 0 { "code" } else { "" }, c);
    }
    if let Some(line) = interaction(s) {
        row(&mut out, "bodies", &line);
    }
    row(&mut out, "analysis", &analysis(s));
    if let Some(line) = variants(s) {
        row(&mut out, "variants", &line);
    }
    row(&mut out, "checks", &checks(s));
    for note in notes(loaded) {
        row(&mut out, "note", note);
    }
    out.push_str("ok\n");
    out
}

fn row(out: &mut String, label: &str, text: &str) {
    let _ = writeln!(out, "  {label:<9} {text}");
}

/// A number with a real minus sign (−), as in the reports.
fn num(x: f64, decimals: usize) -> String {
    numbers::fixed(x, decimals, Minus::True)
}

fn signed(x: f64, decimals: usize) -> String {
    numbers::signed(x, decimals, Minus::True)
}

fn mass(kg: f64) -> String {
    if kg >= 1000.0 {
        format!("{} t", num(kg / 1000.0, 1))
    } else {
        format!("{} kg", num(kg, 0))
    }
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

fn deck(s: &Scenario) -> String {
    let d = &s.deck;
    // G's offset from the centreline, positive towards C: 0 − (A + C)/2.
    let g = d.column(|x| -(x.a + x.c) / 2.0);
    let lo = g.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = g.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let offset = if num(lo, 2) == num(hi, 2) {
        format!("{} m", num(lo, 2))
    } else {
        format!("{} … {} m", num(lo, 2), num(hi, 2))
    };
    let walkway = d
        .walkway_width
        .map_or(String::new(), |b| format!(", walkway {} m", num(b, 2)));
    format!(
        "{}, {} m, {} m², G offset from centreline {offset}{walkway}",
        plural(d.sections.len(), "section", "sections"),
        num(d.length(), 2),
        num(d.area(), 1),
    )
}

fn modes(s: &Scenario) -> Vec<String> {
    let width = s
        .modes
        .iter()
        .map(|m| m.name.chars().count())
        .max()
        .unwrap_or(0);
    s.modes
        .iter()
        .map(|m| {
            let bending = m.modal_mass(&s.deck);
            let coupled = m.coupled_modal_mass(&s.deck);
            let torsion = if bending > 0.0 {
                format!(
                    "torsion {} %",
                    num(100.0 * m.rotational_modal_mass(&s.deck) / bending, 1)
                )
            } else {
                "torsion only".to_owned()
            };
            format!(
                "{:<width$}  {} Hz  ξ {} %  M {}  M* {}  ({torsion})",
                m.name,
                num(m.frequency, 2),
                num(100.0 * m.damping, 2),
                mass(bending),
                mass(coupled),
            )
        })
        .collect()
}

/// One line per damper: where, its mass, frequency and damping, and how they were derived.
fn dampers(s: &Scenario) -> Vec<String> {
    s.dampers
        .iter()
        .map(|d| {
            let section = &s.deck.sections[d.section].name;
            let at = if d.offset == 0.0 {
                format!("{section} G")
            } else {
                format!("{section} {} m", signed(d.offset, 2))
            };
            let tuned = d.tuning.map_or(String::new(), |t| {
                format!(
                    "  (den-hartog for {}, μ {} % of M*/ψ² {})",
                    s.modes[t.mode].name,
                    num(100.0 * t.mass_ratio, 1),
                    mass(t.effective_mass)
                )
            });
            format!(
                "{} at {at}: {}  {} Hz  ξ {} %{tuned}",
                d.name,
                mass(d.mass),
                num(d.frequency, 3),
                num(100.0 * d.damping, 2)
            )
        })
        .collect()
}

/// The walkers' bodies (human–structure interaction), if any case has them.
fn interaction(s: &Scenario) -> Option<String> {
    let with: Vec<_> = s
        .cases
        .iter()
        .filter_map(|c| c.interaction().map(|i| (c.name(), i)))
        .collect();
    let (_, first) = with.first()?;
    let same = with.iter().all(|(_, i)| i == first);
    let describe = |i: &crate::model::Interaction| {
        format!(
            "{}  {} Hz  ξ {} %{}",
            i.model.keyword(),
            num(i.frequency, 3),
            num(100.0 * i.damping, 2),
            if i.within_identified_range() {
                ""
            } else {
                " (outside the model's identified range)"
            }
        )
    };
    let cases = with.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ");
    Some(if same {
        format!("{} on {cases}", describe(first))
    } else {
        (with.iter())
            .map(|(n, i)| format!("{n}: {}", describe(i)))
            .collect::<Vec<_>>()
            .join("; ")
    })
}

fn path(p: &Path) -> String {
    let line = |l: DeckLine| match l {
        DeckLine::A => "A",
        DeckLine::C => "C",
        DeckLine::G => "G",
        DeckLine::Centreline => "centreline",
    };
    match p {
        Path::Along { line: l, inset } if *inset > 0.0 => {
            format!("along {} inset {} m", line(*l), num(*inset, 2))
        }
        Path::Along { line: l, .. } => format!("along {}", line(*l)),
        Path::Offset(o) => format!("offset {} m", signed(*o, 2)),
        Path::Sweep(o) => format!(
            "offsets {} … {} m, {} paths",
            signed(o[0], 2),
            signed(o[o.len() - 1], 2),
            o.len()
        ),
    }
}

fn loads(s: &Scenario) -> String {
    let mut paths: Vec<String> = Vec::new();
    let mut walkers = 0;
    let mut crowds = Vec::new();
    let mut codes = 0;
    for c in &s.cases {
        match c {
            LoadCase::Pedestrian(p) => {
                walkers += 1;
                let d = path(&p.path);
                if !paths.contains(&d) {
                    paths.push(d);
                }
            }
            LoadCase::Crowd(c) => crowds.push(format!(
                "{} × {}, seed {}",
                plural(c.densities.len(), "density", "densities"),
                plural(c.runs as usize, "run", "runs"),
                c.seed
            )),
            LoadCase::Code(_) => codes += 1,
        }
    }
    let mut parts = Vec::new();
    if walkers > 0 {
        parts.push(format!(
            "{} ({})",
            plural(walkers, "walker", "walkers"),
            paths.join("; ")
        ));
    }
    if !crowds.is_empty() {
        parts.push(format!(
            "{} ({})",
            plural(crowds.len(), "crowd", "crowds"),
            crowds.join("; ")
        ));
    }
    if codes > 0 {
        parts.push(plural(codes, "code case", "code cases"));
    }
    if parts.is_empty() {
        "no load cases".to_owned()
    } else {
        parts.join(", ")
    }
}

/// One line per design-code case: its name and model, names aligned.
fn code_cases(s: &Scenario) -> Vec<String> {
    let cases: Vec<&CodeCase> = s
        .cases
        .iter()
        .filter_map(|c| match c {
            LoadCase::Code(c) => Some(c),
            _ => None,
        })
        .collect();
    let width = cases
        .iter()
        .map(|c| c.name.chars().count())
        .max()
        .unwrap_or(0);
    cases
        .iter()
        .map(|c| format!("{:<width$}  {}", c.name, code_case(&c.model)))
        .collect()
}

/// A design-code case as written, with what it leaves to defaults: `setra class II, loaded
/// deck +70 kg/m²`, `ukna walkers class C, worst line`.
fn code_case(m: &CodeModel) -> String {
    let detail = match m {
        CodeModel::Setra { added_mass, class } => format!(", {}", added_mass.describe(*class)),
        CodeModel::UknaGroup { path: Some(p), .. } => format!(", {}", path(p)),
        CodeModel::UknaGroup { path: None, .. } => ", worst line".to_owned(),
        CodeModel::Hivoss { .. } | CodeModel::UknaCrowd { .. } => String::new(),
    };
    format!("{}{detail}", m.written())
}

fn analysis(s: &Scenario) -> String {
    let a = &s.analysis;
    let methods: Vec<&str> = a.methods.iter().map(|m| m.keyword()).collect();
    let responses: Vec<String> = a
        .responses
        .iter()
        .map(|r| {
            let points: Vec<String> = r
                .points
                .iter()
                .map(|p| {
                    if p.e == 0.0 {
                        p.name.clone()
                    } else {
                        format!("{} {} m", p.name, signed(p.e, 2))
                    }
                })
                .collect();
            format!(
                "{} ({})",
                s.deck.sections[r.section].name,
                points.join(", ")
            )
        })
        .collect();
    // `comparison off` changes what runs only when something is attached (else W111).
    let alone = if !s.analysis.comparison && s.attaches() {
        "; with the dampers and bodies only, no bare comparison (`comparison off`)"
    } else {
        ""
    };
    format!(
        "{} at {}, time step {}{alone}",
        methods.join(", "),
        responses.join(", "),
        time_step(s)
    )
}

/// `27 variants (9 × 3): frequency of V2 3.042 Hz (−10 %) … 3.718 Hz (+10 %), damping of V2
/// 0.4 % … 1.5 %; every load case on each`, or `None` without a parameter study.
fn variants(s: &Scenario) -> Option<String> {
    let axes = &s.analysis.variation;
    if axes.is_empty() {
        return None;
    }
    let lengths: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
    let ranges: Vec<String> = axes
        .iter()
        .map(|a| {
            let last = a.values.len() - 1;
            format!(
                "{} {} … {}",
                a.parameter.describe(&s.modes),
                a.label(0),
                a.label(last)
            )
        })
        .collect();
    let count = s.variant_count();
    let product = if axes.len() > 1 {
        format!(" ({})", lengths.join(" × "))
    } else {
        String::new()
    };
    Some(format!(
        "{count} variant{}{product}: {}; every load case on each",
        if count == 1 { "" } else { "s" },
        ranges.join(", ")
    ))
}

/// `5 ms`, or `5 ms, 0.17 ms for V9 at 100 Hz` when the highest mode shortens the step
/// ([`crate::model::Analysis::max_step`]).
fn time_step(s: &Scenario) -> String {
    let ms = |h: f64, decimals| {
        let text = num(h * 1000.0, decimals);
        let text = text.trim_end_matches('0').trim_end_matches('.').to_owned();
        format!("{text} ms")
    };
    let given = s.analysis.time_step;
    let used = s.analysis.max_step(&s.modes);
    if used >= given {
        return ms(given, 1);
    }
    let highest = s.modes.iter().fold(
        &s.modes[0],
        |h, m| if m.frequency > h.frequency { m } else { h },
    );
    format!(
        "{}, {} for {} at {} Hz",
        ms(given, 1),
        ms(used, 2),
        highest.name,
        num(highest.frequency, 2)
    )
}

/// The rules a selection runs, per set in registry order: `en1990 (2), setra (3)`.
fn rule_counts(r: &RuleSelection) -> String {
    let ignored: Vec<&str> = r
        .ignore
        .iter()
        .flat_map(|i| catalogue::select(i))
        .map(|x| x.code)
        .collect();
    let mut chosen: Vec<&str> = r
        .select
        .iter()
        .flat_map(|s| catalogue::select(s))
        .map(|x| x.code)
        .filter(|c| !ignored.contains(c))
        .collect();
    chosen.sort_unstable();
    chosen.dedup();
    let parts: Vec<String> = catalogue::SETS
        .iter()
        .filter_map(|set| {
            let n = chosen
                .iter()
                .filter(|c| catalogue::rule(c).is_some_and(|x| x.set == set.name))
                .count();
            (n > 0).then(|| format!("{} ({n})", set.name))
        })
        .collect();
    if parts.is_empty() {
        "no rules".to_owned()
    } else {
        format!("rules {}", parts.join(", "))
    }
}

fn checks(s: &Scenario) -> String {
    format!(
        "{}, {}",
        plural(s.checks.len(), "check", "checks"),
        rule_counts(&s.rules)
    )
}

/// The model's notes on the defaults it applied, except those whose choice the `analysis`
/// line already shows: the time step and the points of every response section.
fn notes(loaded: &Warned<Loaded>) -> impl Iterator<Item = &str> {
    loaded
        .of(Severity::Note)
        .filter(|n| !matches!(n.code, Code::DefaultTimeStep | Code::DefaultPoints))
        .map(|n| n.message.as_str())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::Sources;

    const SCENARIO: &str = "footbridge \"notes\"
deck {
  sections (station m, mass kg, inertia kg*m^2, A m, C m) {
    S0   0  2500  2500  -1.5  1.5
    S1  10  5000  5000  -1.5  1.5
    S2  20  2500  2500  -1.5  1.5
  }
}
mode V1 {
  frequency 2.0 Hz
  damping 0.5 %
  shape (phi_w, phi_theta 1/m) {
    S0  0  0
    S1  1  0.1
    S2  0  0
  }
}
crowd flow {
  density 0.5 ped/m^2
  runs 2
  speed normal(1.34 m/s, 0.26 m/s)
  mass lognormal(73.85 kg, 15.68 kg)
  duration 10 s
}
";

    #[test]
    fn the_defaults_are_notes_from_the_model_and_the_summary_lists_the_unshown_ones() {
        let loaded = crate::check(Sources::in_memory("notes.fbs", SCENARIO)).unwrap();
        let codes: Vec<&str> = loaded.of(Severity::Note).map(|n| n.code.id()).collect();
        // The crowd comes first in the file; the analysis defaults point at its end.
        assert_eq!(codes, ["N104", "N100", "N103", "N101"]);
        assert_eq!(loaded.of(Severity::Warning).count(), 0);
        let text = summary(&loaded);
        let notes: Vec<&str> = text.lines().filter(|l| l.starts_with("  note")).collect();
        assert_eq!(
            notes,
            [
                "  note      crowd `flow` has no `seed`: using seed 0",
                "  note      no `method`: running bending, coupled and factors",
                "  note      no `response`: S1 has the largest |φ_w| of mode V1; points A, G, C",
            ]
        );
        assert!(text.contains("time step 5 ms"));
        let with = SCENARIO.to_owned()
            + "analysis {\n  method coupled\n  response at S1\n  time step 2.5 ms\n}\n";
        let loaded = crate::check(Sources::in_memory("notes.fbs", with)).unwrap();
        let codes: Vec<&str> = loaded.of(Severity::Note).map(|n| n.code.id()).collect();
        assert_eq!(codes, ["N104", "N102"]);
        assert!(!summary(&loaded).contains("points A, G, C"));
    }
}
