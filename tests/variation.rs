//! Parameter studies against their definition, with real numbers: a variant is the scenario
//! hand-edited to its values, bit for bit; the nominal variant is the unvaried run; and a
//! damping variant scales a closed-form resonant response as 1/ξ.

use fbs::diag::Style;
use fbs::model::{Checked, Scenario};
use fbs::pipeline::{self, Options};
use fbs::plan;
use fbs::solve::{self, Control, JobOutput};
use fbs::source::Sources;

const SPAN: &str = include_str!("../scenarios/simply-supported.fbs");

fn load(text: &str) -> fbs::diag::Warned<fbs::Loaded> {
    fbs::check(Sources::in_memory("study.fbs", text))
        .unwrap_or_else(|f| panic!("{}", f.render(Style::Plain)))
}

/// The simply supported span with only its resonant walker `centre`, and `extra` in analysis.
fn span(analysis_extra: &str) -> String {
    let start = SPAN.find("pedestrian edge").unwrap();
    let end = SPAN.find("analysis {").unwrap();
    let text = format!("{}{}", &SPAN[..start], &SPAN[end..]);
    text.replace(
        "  time step 5 ms\n",
        &format!("  time step 5 ms\n{analysis_extra}"),
    )
}

fn outputs(scenario: &Checked<Scenario>) -> Vec<(usize, JobOutput)> {
    let jobs = plan::plan(scenario);
    // Every history kept, so that the comparisons below cover them too (by default only the
    // nominal variant's drawn histories are kept).
    let control = Control {
        record: solve::Record::All,
        ..Control::default()
    };
    let out = solve::outputs(scenario, &jobs, control).unwrap();
    jobs.iter().map(|j| j.variant()).zip(out).collect()
}

#[test]
fn a_frequency_variant_is_the_scenario_with_that_frequency_bit_for_bit() {
    let study = load(&span("  vary frequency of V1 -5 % to +5 % step 2.5 %\n"));
    let scenario = &study.scenario;
    assert_eq!(scenario.variant_count(), 5);
    assert_eq!(scenario.nominal_variant(), 2);
    let varied = outputs(scenario);
    for (variant, change) in [(0, -0.05), (3, 0.025), (4, 0.05)] {
        let f = 2.0 * (1.0 + change);
        assert_eq!(scenario.variant(variant).modes[0].frequency, f);
        // `{f}` is the shortest text that reads back to the same bits.
        let edited = load(&span("").replace("frequency 2.0 Hz", &format!("frequency {f} Hz")));
        assert_eq!(edited.scenario.modes[0].frequency, f);
        let expected: Vec<JobOutput> = outputs(&edited.scenario)
            .into_iter()
            .map(|(_, o)| o)
            .collect();
        let got: Vec<JobOutput> = (varied.iter())
            .filter(|(v, _)| *v == variant)
            .map(|(_, o)| o.clone())
            .collect();
        assert_eq!(got, expected, "variant {variant}");
        let bits = |o: &[JobOutput]| serde_json::to_string(o).unwrap();
        assert_eq!(bits(&got), bits(&expected));
    }
}

#[test]
fn the_nominal_variant_is_the_unvaried_run_and_its_report_the_unvaried_one() {
    let text =
        span("  vary frequency of V1 -5 % to +5 % step 5 %\n  vary damping of V1 [0.5 %, 2 %]\n");
    let study = load(&text);
    let plain = load(&span(""));
    // 3 frequencies × (0.5 %, 1 % added as the nominal, 2 %).
    assert_eq!(study.scenario.variant_count(), 9);
    let nominal = study.scenario.nominal_variant();
    assert_eq!(nominal, 4);
    let got: Vec<JobOutput> = (outputs(&study.scenario).into_iter())
        .filter(|(v, _)| *v == nominal)
        .map(|(_, o)| o)
        .collect();
    let expected: Vec<JobOutput> = outputs(&plain.scenario)
        .into_iter()
        .map(|(_, o)| o)
        .collect();
    assert_eq!(got, expected);
    let report = |loaded: &fbs::diag::Warned<fbs::Loaded>| {
        let layers = [pipeline::scenario_layer(&loaded.scenario.rules)];
        pipeline::run("study", loaded, &layers, Options::default()).unwrap()
    };
    let (varied, unvaried) = (report(&study), report(&plain));
    // The cases are the nominal variant's, byte for byte.
    assert_eq!(
        serde_json::to_string(&varied.cases).unwrap(),
        serde_json::to_string(&unvaried.cases).unwrap()
    );
    let v = varied.variation.as_ref().unwrap();
    assert_eq!(v.nominal, 4);
    assert!(v.variants[4].nominal && v.variants.iter().filter(|x| x.nominal).count() == 1);
    assert_eq!(v.parameters[1].values, [0.005, 0.01, 0.02]);
}

#[test]
fn a_damping_variant_scales_the_resonant_closed_form_as_one_over_damping() {
    // Sétra's class I crowd: N_eq = 1.85 √N does not depend on ξ, so the steady resonant
    // acceleration a = F / (2 ξ M) (Sétra/AFGC 2006 §2.5) is exactly inversely proportional
    // to the damping ratio.
    let text = span("  vary damping of V1 0.5 %, 1 %, 2 %, 4 %\n")
        .replace("analysis {", "code dense { setra class I }\n\nanalysis {");
    let study = load(&text);
    let layers = [pipeline::scenario_layer(&study.scenario.rules)];
    let report = pipeline::run("study", &study, &layers, Options::default()).unwrap();
    let v = report.variation.unwrap();
    let dense: Vec<_> = v.responses.iter().filter(|r| r.case == "dense").collect();
    assert!(!dense.is_empty());
    for r in dense {
        let a: Vec<f64> = r.values.iter().map(|x| x.unwrap()).collect();
        for (k, xi) in [0.005, 0.01, 0.02, 0.04].iter().enumerate() {
            let expected = a[0] * 0.005 / xi;
            assert!(
                (a[k] - expected).abs() <= 1e-5 * expected,
                "{} {}: {a:?}",
                r.method,
                r.point
            );
        }
        assert_eq!(r.governing, Some(0), "the least damping governs");
    }
}

/// The acceptance study of issue 14: the Bumerang-like deck with V2's frequency ±10 % in nine
/// steps, two walkers and a crowd of ten realisations per variant.
#[test]
fn the_bumerang_frequency_study_reports_its_governing_variants_and_draws_them() {
    let loaded = fbs::load(std::path::Path::new("scenarios/bumerang-vary.fbs")).unwrap();
    let layers = [pipeline::scenario_layer(&loaded.scenario.rules)];
    let mut report = pipeline::run("bumerang-vary", &loaded, &layers, Options::default()).unwrap();
    report.provenance.git_commit = Some("<commit>".into());
    let v = report.variation.as_ref().unwrap();
    assert_eq!((v.variants.len(), v.nominal), (9, 4));
    assert_eq!(v.parameters[0].values[0], 3.042);
    // Each check's result is its worst variant's, named in its place.
    for (check, varied) in report.checks.iter().zip(&v.checks) {
        let worst = (0..9)
            .max_by(|&a, &b| {
                varied.values[a]
                    .unwrap()
                    .total_cmp(&varied.values[b].unwrap())
            })
            .unwrap();
        assert_eq!(varied.governing, worst, "{}", check.name);
        assert_eq!(check.value, varied.values[worst]);
        let at = check.governing.as_ref().unwrap().variant.as_ref().unwrap();
        assert_eq!(at.index, worst);
    }
    let html = fbs::report::render(&report, fbs::report::Format::Html, false);
    let study = &html[html.find("id=\"variation\"").unwrap()..];
    let study = &study[..study.find("</section>").unwrap()];
    // Bending and coupled at A, G and C: six figures against the frequency.
    assert_eq!(study.matches("<figure").count(), 6);
    assert!(study.contains("against the frequency of V2"));
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        let text = fbs::report::render(&report, fbs::report::Format::Text, false);
        insta::assert_snapshot!("variation@bumerang-vary-runs-10", text);
        let json = serde_json::to_string_pretty(&report.variation).unwrap();
        insta::assert_snapshot!("variation-json@bumerang-vary-runs-10", json);
    });
}
