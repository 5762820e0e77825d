//! Dampers and human–structure interaction from the scenario text: what `damper` and
//! `interaction { … }` resolve to, and how the solver's results carry them.

use fbs::Loaded;
use fbs::diag::Warned;
use fbs::model::{Checked, LoadCase, Scenario, WalkingModel};
use fbs::source::Sources;

#[path = "support/walkers.rs"]
mod walkers;

/// The Bumerang-like example with `extra` items added before its load cases.
fn bumerang_with(extra: &str) -> Checked<Scenario> {
    let text = include_str!("../scenarios/bumerang-synthetic.fbs");
    let at = text
        .find("# The paper's three test subjects")
        .expect("layout");
    let text = format!("{}{extra}\n{}", &text[..at], &text[at..]);
    match fbs::check(Sources::in_memory("test.fbs", text)) {
        Ok(loaded) => loaded.output.scenario,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    }
}

#[test]
fn den_hartog_tuning_resolves_on_the_coupled_effective_mass_at_the_damper() {
    let s = bumerang_with(
        "damper tmd { at S22 offset 2.19 m  tuning den-hartog for V2 mass ratio 2 % }",
    );
    let d = &s.dampers[0];
    let mode = &s.modes[0];
    let z = d.section;
    assert_eq!(s.deck.sections[z].name, "S22");
    // ψ = φ_w + y φ_θ = 1 + 2.19 × 0.2485 at S22; M_eff = M*/ψ².
    let psi: f64 = 1.0 + 2.19 * 0.2485;
    let effective = mode.coupled_modal_mass(&s.deck) / (psi * psi);
    let t = d.tuning.expect("tuned");
    assert!((t.effective_mass / effective - 1.0).abs() < 1e-12);
    assert!((d.mass - 0.02 * effective).abs() < 1e-9);
    assert!((d.frequency - 3.38 / 1.02).abs() < 1e-12);
    let xi = (3.0 * 0.02 / (8.0 * 1.02f64.powi(3))).sqrt();
    assert!((d.damping - xi).abs() < 1e-12);
}

#[test]
fn a_given_damper_keeps_its_values_and_sits_at_g_without_an_offset() {
    let s = bumerang_with(
        "damper a { at S22  mass 300 kg  frequency 3.30 Hz  damping 8 % }
         damper b { at S21 offset -1 m  mass 0.2 t  frequency 3.2 Hz  damping 10 % }",
    );
    let [a, b] = &s.dampers[..] else {
        panic!("two dampers")
    };
    assert_eq!(
        (a.offset, a.mass, a.frequency, a.damping),
        (0.0, 300.0, 3.30, 0.08)
    );
    assert_eq!((b.offset, b.mass, b.damping), (-1.0, 200.0, 0.1));
    assert!(a.tuning.is_none());
}

#[test]
fn interaction_in_analysis_is_every_case_s_that_has_none_of_its_own() {
    let text = include_str!("../scenarios/bumerang-synthetic.fbs")
        .replace(
            "  path along C\n}\n\npedestrian subject_65",
            "  path along C\n  interaction { model shahabpoor-2016  frequency 2.6 Hz }\n}\n\npedestrian subject_65",
        )
        .replace(
            "  response at S22 points A, G, C\n",
            "  response at S22 points A, G, C\n  interaction { model shahabpoor-2016 }\n",
        );
    let s = match fbs::check(Sources::in_memory("test.fbs", text)) {
        Ok(loaded) => loaded.output.scenario,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    };
    let of = |name: &str| {
        *s.cases
            .iter()
            .find(|c| c.name() == name)
            .and_then(LoadCase::interaction)
            .expect("interaction")
    };
    let own = of("subject_50");
    assert_eq!((own.frequency, own.damping), (2.6, 0.2875));
    assert!(!own.within_identified_range());
    let default = of("flow");
    assert_eq!(default.model, WalkingModel::Shahabpoor2016);
    assert_eq!((default.frequency, default.damping), (2.875, 0.2875));
    assert!(default.within_identified_range());
    // Every walker and crowd; a guide's code case is a force on the bare structure.
    let walking = s.cases.iter().filter(|c| !matches!(c, LoadCase::Code(_)));
    assert!(walking.clone().count() > 1);
    assert!(walking.into_iter().all(|c| c.interaction().is_some()));
}

#[test]
fn dampers_and_interaction_format_in_the_canonical_layout() {
    let text = "damper   tmd {at S22   offset 2.19 m\n tuning   den-hartog for V2 mass ratio 2 % }\n\
                pedestrian w { mass 75 kg speed 1.34 m/s path along C\n interaction {model shahabpoor-2016\n damping 25 %} }\n";
    let formatted = fbs::syntax::fmt::format_source(text).expect("parses");
    assert_eq!(
        formatted,
        "damper tmd {\n  at S22 offset 2.19 m\n  tuning den-hartog for V2 mass ratio 2 %\n}\n\n\
         pedestrian w {\n  mass 75 kg\n  speed 1.34 m/s\n  path along C\n  \
         interaction { model shahabpoor-2016  damping 25 % }\n}\n"
    );
    assert_eq!(
        fbs::syntax::fmt::format_source(&formatted).unwrap(),
        formatted
    );
}

/// The example with a damper and interaction, cut to a short crowd at one density.
fn short_example() -> Warned<Loaded> {
    short_example_with("")
}

/// [`short_example`] with `analysis` added to its analysis block.
fn short_example_with(analysis: &str) -> Warned<Loaded> {
    let response = "response at S22 points A, G, C";
    let text = include_str!("../scenarios/bumerang-tmd.fbs")
        .replace(response, &format!("{response}\n  {analysis}"))
        .replace("density 0.7, 1.1 ped/m^2", "density 0.7 ped/m^2")
        .replace("duration 120 s", "duration 15 s\n  warmup 10 s")
        .replace("runs 150", "runs 3");
    match fbs::check(Sources::in_memory("short.fbs", text)) {
        Ok(loaded) => loaded,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    }
}

#[test]
fn crowds_with_bodies_and_a_damper_report_the_same_on_any_number_of_threads() {
    let loaded = short_example();
    let layers = [fbs::pipeline::scenario_layer(&loaded.scenario.rules)];
    let json = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let report = pool
            .install(|| fbs::pipeline::run("short", &loaded, &layers, Default::default()))
            .expect("solves");
        fbs::report::json(&report)
    };
    let one = json(1);
    assert_eq!(one, json(3));
    // The comparison is there: the crowd without its bodies and the damper.
    let report: serde_json::Value = serde_json::from_str(&one).unwrap();
    let crowd = (report["cases"].as_array().unwrap().iter())
        .find(|c| c["kind"] == "crowd")
        .unwrap();
    let attached = &crowd["densities"][0]["attached"];
    // Without oscillators the factor method applies again.
    assert_eq!(
        attached["without"].as_array().unwrap().len(),
        3,
        "bending, coupled, factors"
    );
    assert!(attached["factors_not_applicable"].is_string());
    assert_eq!(attached["bodies"].as_array().unwrap().len(), 2);
    assert_eq!(crowd["interaction"]["model"], "shahabpoor-2016");
}

#[test]
fn the_den_hartog_damper_brings_the_resonant_walker_within_setra_maximum_comfort() {
    let loaded = short_example();
    let scenario = &loaded.scenario;
    let w = walker(&loaded);
    let a = w.attached.as_ref().expect("a damper is attached");
    let peak_at_c = |results: &[fbs::solve::results::MethodResult<f64>]| {
        let coupled = results
            .iter()
            .find(|r| r.method == fbs::model::Method::Coupled)
            .unwrap();
        coupled.points[2].metrics.unwrap().peak_accel
    };
    let (without, with) = (
        peak_at_c(a.without.as_deref().expect("compared")),
        peak_at_c(&w.analysed.results),
    );
    assert!(
        without > 0.5,
        "fails Sétra's maximum comfort without: {without}"
    );
    assert!(with < 0.5 && with < 0.25 * without, "{with} vs {without}");
    // The damper's stroke and force are reported, per framework.
    assert_eq!(a.dampers.len(), 2);
    assert!(
        a.dampers
            .iter()
            .all(|d| d.peaks.stroke > 0.0 && d.peaks.force > 0.0)
    );
    // F = k r + c ṙ: the force is at least the spring's on the largest stroke, roughly.
    let d = &scenario.dampers[0];
    let k = d.mass * (std::f64::consts::TAU * d.frequency).powi(2);
    let coupled = &a.dampers[1].peaks;
    assert!(coupled.force > 0.5 * k * coupled.stroke && coupled.force < 2.0 * k * coupled.stroke);
}

/// The one walker job of `loaded`, solved.
fn walker(loaded: &Warned<Loaded>) -> fbs::solve::results::WalkerResult {
    let [w] = &walkers::solve(&loaded.scenario)[..] else {
        panic!("one walker")
    };
    w.clone()
}

#[test]
fn comparison_off_gives_the_same_walker_with_the_damper_bit_for_bit_and_no_bare_run() {
    let on = walker(&short_example());
    let off = walker(&short_example_with("comparison off"));
    // The response with the damper, the damper's stroke and force: the same bits.
    assert_eq!(on.analysed, off.analysed);
    assert_eq!(on.profiles, off.profiles);
    let (a_on, a_off) = (on.attached.unwrap(), off.attached.unwrap());
    assert_eq!(a_on.dampers, a_off.dampers);
    assert!(a_on.dampers.iter().all(|d| d.peaks.stroke > 0.0));
    assert_eq!(a_on.factors_dropped, a_off.factors_dropped);
    // The bare crossing ran with the comparison only: its coupled peak at C is another number.
    let bare = a_on.without.expect("compared");
    assert!(a_off.without.is_none());
    let coupled_c = |results: &[fbs::solve::results::MethodResult<f64>]| {
        let r = (results.iter())
            .find(|r| r.method == fbs::model::Method::Coupled)
            .unwrap();
        r.points[2].metrics.unwrap().peak_accel
    };
    assert!(coupled_c(&bare) > 4.0 * coupled_c(&off.analysed.results));
    // `comparison on` is the default, written or not.
    assert_eq!(
        walker(&short_example_with("comparison on")),
        walker(&short_example())
    );
}

#[test]
fn without_the_comparison_every_report_shows_the_responses_with_the_oscillators_alone() {
    let loaded = short_example_with("comparison off");
    let layers = [fbs::pipeline::scenario_layer(&loaded.scenario.rules)];
    let report = fbs::pipeline::run("short", &loaded, &layers, Default::default()).expect("solves");
    let json: serde_json::Value = serde_json::from_str(&fbs::report::json(&report)).unwrap();
    let said = json["comparison_not_run"].as_str().expect("said once");
    assert!(said.contains("`comparison off`"), "{said}");
    let cases = json["cases"].as_array().unwrap();
    let walker = cases.iter().find(|c| c["kind"] == "pedestrian").unwrap();
    let crowd = cases.iter().find(|c| c["kind"] == "crowd").unwrap();
    for attached in [&walker["attached"], &crowd["densities"][0]["attached"]] {
        assert!(
            attached.is_object() && attached.get("without").is_none(),
            "{attached}"
        );
        assert!(!attached["dampers"].as_array().unwrap().is_empty());
    }
    assert_eq!(
        crowd["densities"][0]["attached"]["bodies"]
            .as_array()
            .unwrap()
            .len(),
        2
    );
    // The frequency response has the damped curve only.
    assert!(
        report
            .frf
            .iter()
            .all(|f| f.without.is_none() && !f.with.is_empty())
    );
    for format in [
        fbs::report::Format::Text,
        fbs::report::Format::Markdown,
        fbs::report::Format::Html,
    ] {
        let page = fbs::report::render(&report, format, false);
        assert_eq!(
            page.matches("`comparison off` in the").count(),
            1,
            "{format:?}"
        );
        assert!(page.contains("walkers with dampers / interaction, at the point"));
        assert!(
            !page.contains("with and without dampers / interaction"),
            "{format:?}"
        );
    }
    // `fbs check` says so too, on its analysis line.
    let summary = fbs::summary::summary(&loaded);
    let analysis = (summary.lines()).find(|l| l.contains("time step")).unwrap();
    assert!(
        analysis.ends_with("no bare comparison (`comparison off`)"),
        "{analysis}"
    );
    assert!(!fbs::summary::summary(&short_example()).contains("comparison"));
    let html = fbs::report::render(&report, fbs::report::Format::Html, false);
    assert!(html.contains("with the dampers (the bare structure's is not computed"));
    assert!(!html.contains("without dampers"));
}

#[test]
fn comparison_formats_in_the_canonical_layout() {
    let text = "analysis {method bending\n comparison   off  }\n";
    let formatted = fbs::syntax::fmt::format_source(text).expect("parses");
    assert_eq!(
        formatted,
        "analysis {\n  method bending\n  comparison off\n}\n"
    );
    assert_eq!(
        fbs::syntax::fmt::format_source(&formatted).unwrap(),
        formatted
    );
}
