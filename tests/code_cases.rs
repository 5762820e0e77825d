//! The design-code cases on the Bumerang-like example: the sheets have the shape the JSON
//! report will take (issue 10, item 5), are reproducible, and the coupled method sees the
//! deck's torsion the way the paper's factors say it should.

use fbs::model::Method;
use fbs::solve::code::{Framework, Sheet, sheets};

#[path = "support/bumerang_code_cases.rs"]
mod bumerang_code_cases;

fn all() -> Vec<Sheet> {
    sheets(&bumerang_code_cases::scenario()).expect("solves")
}

fn governing(sheet: &Sheet, method: Method, point: &str) -> f64 {
    let g = sheet.governing.iter().find(|g| g.method == method).unwrap();
    let p = g.points.iter().find(|p| p.name == point).unwrap();
    p.peak_accel.expect("a required line")
}

#[test]
fn every_line_serialises_with_the_fields_of_the_report_contract() {
    let sheets = all();
    let models: Vec<&str> = sheets.iter().map(|s| s.model).collect();
    assert_eq!(
        models,
        [
            "setra",
            "setra",
            "hivoss",
            "ukna-walkers",
            "ukna-joggers",
            "ukna-crowd"
        ]
    );
    for sheet in &sheets {
        let json = serde_json::to_value(sheet).unwrap();
        assert_eq!(json["model"], sheet.model);
        for line in json["lines"].as_array().unwrap() {
            for key in [
                "mode",
                "framework",
                "mass",
                "load_case",
                "required",
                "frequency_hz",
                "load_amplitude",
                "modal_force",
                "modal_mass_kg",
                "modal_accel",
            ] {
                assert!(line.get(key).is_some(), "{}: lines[].{key}", sheet.model);
            }
            let result = &line["results"][0];
            assert!(result["method"].is_string() && result["section"].is_u64());
            assert!(
                result["points"][0]["peak_accel"].is_number()
                    || result["points"][0]["peak_accel"].is_object()
            );
        }
        let guide_terms: &[&str] = match sheet.model {
            "setra" => &["psi", "n_equivalent", "range"],
            "hivoss" => &["psi", "n_prime", "added_mass_ratio"],
            "ukna-walkers" | "ukna-joggers" => &["k", "gamma", "s_eff", "gamma_clamped"],
            _ => &["k", "gamma", "lambda"],
        };
        for key in guide_terms {
            assert!(
                json["lines"][0].get(key).is_some(),
                "{}: {key}",
                sheet.model
            );
        }
    }
}

#[test]
fn sheets_are_reproducible() {
    assert_eq!(all(), all());
}

#[test]
fn the_coupled_method_sees_the_torsion_of_the_bumerang_deck() {
    // The paper's Tables 5–6 give α_pos(C) = 1.54 and α_pos(A) = 0.55 at S22: the coupled
    // response is above the bending one at C and below it at A, for the guides' area loads as
    // for the crowd. The factors method estimates the coupled response from the bending one:
    // its α_pos is exact at the response section, so the ratio is the same at every point,
    // and α_tors is within a few per cent, as the paper's Table 4 (3 %). The UK NA crowd load
    // also depends on the field through λ, which the factors do not see:
    // w ∝ 1/√λ, so there they are low by √(λ_coupled/λ_bending).
    for sheet in all() {
        let (b, c, f) = (
            |p| governing(&sheet, Method::Bending, p),
            |p| governing(&sheet, Method::Coupled, p),
            |p| governing(&sheet, Method::Factors, p),
        );
        let at = |p| format!("{} at {p}: bending {}, coupled {}", sheet.name, b(p), c(p));
        assert!(
            c("C") > 1.4 * b("C") || sheet.model.starts_with("ukna-"),
            "{}",
            at("C")
        );
        assert!(c("C") > b("C"), "{}", at("C"));
        assert!(c("A") < 0.8 * b("A"), "{}", at("A"));
        let ratio = f("G") / c("G");
        for p in ["A", "C"] {
            assert!((f(p) / c(p) - ratio).abs() < 1e-9, "{}", at(p));
        }
        let expected = if sheet.model == "ukna-crowd" {
            let lambda = |framework| match sheet
                .lines
                .iter()
                .find(|l| l.framework == framework)
                .unwrap()
                .terms
            {
                fbs::solve::code::Terms::UknaCrowd(t) => t.lambda,
                _ => unreachable!(),
            };
            (lambda(Framework::Coupled) / lambda(Framework::Bending)).sqrt()
        } else {
            1.0
        };
        assert!(
            (ratio / expected - 1.0).abs() < 0.07,
            "{}: factors / coupled = {ratio}",
            sheet.name
        );
    }
}

#[test]
fn ukna_groups_take_the_worst_of_four_walking_lines() {
    let sheets = all();
    let walkers = sheets.iter().find(|s| s.model == "ukna-walkers").unwrap();
    let coupled: Vec<_> = walkers
        .lines
        .iter()
        .filter(|l| l.framework == Framework::Coupled)
        .collect();
    assert_eq!(coupled.len(), 4, "G, centreline and the two walkway edges");
    let at_c = |l: &fbs::solve::code::LoadLine| {
        let r = l
            .results
            .iter()
            .find(|r| r.method == Method::Coupled)
            .unwrap();
        r.points[2].peak_accel.value().unwrap()
    };
    let worst = coupled.iter().map(|l| at_c(l)).fold(0.0, f64::max);
    assert_eq!(governing(walkers, Method::Coupled, "C"), worst);
    // Walking along the C edge excites the torsion most at C.
    let edge = at_c(coupled[3]);
    assert_eq!(edge, worst);
}

#[test]
fn the_warren_example_reproduces_the_published_accelerations() {
    // Sétra A.5.1.1: 2.91 / 3.53 / 8.55 m/s² for classes III / II / I, within 1 % with the
    // class crowd as added mass (the deck mass 1456 kg/m is inferred).
    let text = include_str!("../scenarios/setra-warren.fbs");
    let scenario = match fbs::check(fbs::source::Sources::in_memory("setra-warren.fbs", text)) {
        Ok(loaded) => loaded.output.scenario,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    };
    let sheets = sheets(&scenario).expect("solves");
    for (sheet, published) in sheets.iter().zip([2.91, 3.53, 8.55]) {
        for method in Method::ALL {
            let a = governing(sheet, method, "G");
            assert!(
                (a - published).abs() < 0.01 * published,
                "{} by {method:?}: {a} vs {published}",
                sheet.name
            );
        }
    }
}

/// The Warren example with its `rules` line replaced by `rules`, and without its code cases
/// when `declared` is false, run through the whole pipeline.
fn warren_report(rules: &str, declared: bool) -> fbs::report::Report {
    let text = include_str!("../scenarios/setra-warren.fbs");
    let mut text = text[..text.find("rules setra").expect("layout")].to_owned();
    if !declared {
        let (start, end) = (
            text.find("code class_III").unwrap(),
            text.find("analysis").unwrap(),
        );
        text.replace_range(start..end, "");
    }
    text.push_str(rules);
    let loaded = match fbs::check(fbs::source::Sources::in_memory("setra-warren.fbs", text)) {
        Ok(loaded) => loaded,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    };
    let layer = fbs::pipeline::scenario_layer(&loaded.scenario.rules);
    fbs::pipeline::run("setra-warren", &loaded, &[layer], Default::default()).expect("solves")
}

fn finding<'a>(report: &'a fbs::report::Report, code: &str) -> &'a fbs::report::FindingReport {
    report.findings.iter().find(|f| f.code == code).expect(code)
}

#[test]
fn setra_comfort_holds_the_guides_class_cases_not_a_crowd() {
    use fbs::assess::outcome::Outcome;
    // Sétra A.5.1.1: class I gives 8.55 m/s², unacceptable; class III 2.91 (2.887 here,
    // within 1 %), minimum comfort, which misses the required mean comfort too.
    for (class, published, level) in [("I", 8.55, "unacceptable"), ("III", 2.91, "unacceptable")] {
        let report = warren_report(&format!("rules setra {{ class {class} }}\n"), true);
        let f = finding(&report, "SETRA-COMFORT");
        let value = f.value.expect("a value");
        assert!((value - published).abs() < 0.01 * published, "{value}");
        assert_eq!(f.outcome, Outcome::Fail);
        assert!(f.message.contains(level), "{}", f.message);
        assert!(
            f.message
                .contains(&format!("the Sétra class {class} load cases")),
            "the finding names its load model: {}",
            f.message
        );
        assert_eq!(
            f.governing.as_ref().unwrap().case,
            format!("class_{class}"),
            "the declared case stands for the rule set's own"
        );
    }
}

#[test]
fn without_a_code_case_the_rule_set_computes_the_guides_own() {
    use fbs::assess::outcome::Outcome;
    use fbs::report::CaseReport;
    // No `code` case: `rules setra { class I }` computes Sétra's class I cases itself with the
    // default 70 kg/m², which gives 8.55 m/s² too (code-load-models.md).
    let report = warren_report("rules setra { class I }\n", false);
    let f = finding(&report, "SETRA-COMFORT");
    assert_eq!(f.outcome, Outcome::Fail);
    assert!((f.value.unwrap() - 8.55).abs() < 0.01 * 8.55);
    assert!(
        f.message.contains("computed for the rule set"),
        "{}",
        f.message
    );
    let own: Vec<&fbs::report::CodeReport> = report
        .cases
        .iter()
        .filter_map(|c| match c {
            CaseReport::Code(c) => Some(c),
            _ => None,
        })
        .collect();
    assert_eq!(own.len(), 1);
    assert!(!own[0].declared);
    assert_eq!(own[0].case, "setra class I");
    assert_eq!(finding(&report, "SETRA-DENSITY").outcome, Outcome::Pass);
    // HIVOSS TC4 is Sétra class I case 2 on ψ's plateau; at 2.04–2.16 Hz both read ψ = 1 on
    // the loaded deck, so the rule set's own HIVOSS case agrees within the ψ difference.
    let report = warren_report("rules hivoss { traffic TC4 }, HIVOSS-COMFORT\n", false);
    let f = finding(&report, "HIVOSS-COMFORT");
    assert_eq!(f.outcome, Outcome::Fail);
    assert!(
        f.message.contains("the HIVOSS TC4 load case"),
        "{}",
        f.message
    );
}

#[test]
fn checks_apply_to_code_cases() {
    use fbs::assess::outcome::Outcome;
    let text = include_str!("../scenarios/setra-warren.fbs");
    let text = format!(
        "{}check \"class III\": peak accel at G for class_III < 3.0 m/s^2\n\
         check \"every case\": peak accel at C < 0.7 m/s^2\n",
        &text[..text.find("rules setra").unwrap()]
    );
    let loaded = match fbs::check(fbs::source::Sources::in_memory("w.fbs", text)) {
        Ok(loaded) => loaded,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    };
    let report = fbs::pipeline::run("w", &loaded, &[], Default::default()).expect("solves");
    let (iii, every) = (&report.checks[0], &report.checks[1]);
    assert_eq!(iii.outcome, Outcome::Pass);
    assert!((iii.value.unwrap() - 2.887).abs() < 0.001);
    assert_eq!(every.outcome, Outcome::Fail);
    assert_eq!(every.governing.as_ref().unwrap().case, "class_I");
    assert!((every.value.unwrap() - 8.545).abs() < 0.001);
}

#[test]
fn with_the_tmd_every_code_case_carries_it() {
    // The TMD of bumerang-tmd.fbs (Den Hartog, μ = 2 %, under C at S22).
    let bare = all();
    let damped = sheets(&bumerang_code_cases::with_tmd()).expect("solves");
    for (b, d) in bare.iter().zip(&damped) {
        match d.model {
            "ukna-walkers" | "ukna-joggers" => {
                // `without` is the bare crossing, bit for bit; with the damper, the crossing
                // in time through the modes and the damper is lower where the bare one
                // governs.
                assert_eq!(d.without.as_ref(), Some(&b.governing), "{}", d.name);
                for method in [Method::Bending, Method::Coupled] {
                    for point in ["A", "G", "C"] {
                        let (without, with) =
                            (governing(b, method, point), governing(d, method, point));
                        assert!(with < without, "{} {method:?} {point}", d.name);
                    }
                }
            }
            _ => {
                // `without` is the guide's sheet on the bare structure, bit for bit.
                assert_eq!(d.without.as_ref(), Some(&b.governing), "{}", d.name);
                for method in [Method::Bending, Method::Coupled] {
                    for point in ["A", "G", "C"] {
                        let (without, with) =
                            (governing(b, method, point), governing(d, method, point));
                        assert!(with < 0.25 * without, "{}: {with} vs {without}", d.name);
                    }
                }
                // The worst forcing frequency is off the bare mode's, inside the line's band.
                for l in d.lines.iter().filter(|l| l.modal_force > 0.0) {
                    let [lo, hi] = l.forcing_band_hz.unwrap();
                    for p in l.results.iter().flat_map(|r| &r.points) {
                        let f = p.forcing_hz.unwrap();
                        assert!(
                            lo <= f && f <= hi && (f - l.frequency_hz).abs() > 0.03,
                            "{f} in [{lo}, {hi}], mode at {}",
                            l.frequency_hz
                        );
                    }
                    assert_eq!(l.dampers.len(), 1);
                }
            }
        }
    }
    // Sétra class II (`sparse`) fails mean comfort at C without the damper (> 1 m/s²) and
    // gives maximum comfort with it (≤ 0.5 m/s²).
    let (b, d) = (&bare[0], &damped[0]);
    assert!(governing(b, Method::Coupled, "C") > 1.0);
    assert!(governing(d, Method::Coupled, "C") < 0.5);
}

#[test]
fn with_comparison_off_the_code_cases_keep_their_values_with_the_tmd_and_drop_the_guide_s() {
    let on = sheets(&bumerang_code_cases::with_tmd()).expect("solves");
    let mut scenario = bumerang_code_cases::with_tmd().into_inner();
    scenario.analysis.comparison = false;
    let off = sheets(&scenario).expect("solves");
    for (a, b) in on.iter().zip(&off) {
        assert_eq!(a.governing, b.governing, "{}", a.name);
        assert!(b.without.is_none(), "{}", b.name);
        for (l, m) in a.lines.iter().zip(&b.lines) {
            assert_eq!(
                (&l.results, &l.dampers, l.forcing_band_hz),
                (&m.results, &m.dampers, m.forcing_band_hz)
            );
            assert!(m.without.is_none());
        }
        // Every case compared, the moving groups too.
        assert!(a.without.is_some(), "{}", a.name);
    }
}
