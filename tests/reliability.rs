//! Regressions of issue 15: every input that `fbs check` once accepted and `fbs run` then got
//! wrong, could not finish or panicked on is now a located error at check time (E141 for the
//! physically impossible, E180 for work beyond the budget) or gives the right verdict.

use fbs::diag::{Code, Style};
use fbs::source::Sources;

/// A 30 m × 3 m deck (90 m²) with one mode, and `cases` and `checks` after it; `deck` and
/// `shape` replace the table bodies, `mode` the mode's frequency line.
struct Fixture {
    rows: String,
    frequency: &'static str,
    shape_scale: f64,
    rest: String,
}

impl Fixture {
    fn walker(walker_lines: &str) -> Fixture {
        Fixture::new(format!(
            "pedestrian w {{\n  {walker_lines}\n}}\ncheck: peak accel at C < 0.7 m/s^2\n"
        ))
    }

    fn crowd(crowd_lines: &str) -> Fixture {
        Fixture::new(format!(
            "crowd c {{\n  {crowd_lines}\n}}\ncheck: mean peak accel at C < 0.7 m/s^2\n"
        ))
    }

    fn new(rest: String) -> Fixture {
        Fixture {
            rows: "S0 0 1500 1.1 -1.5 1.5\n S1 15 1500 1.1 -1.5 1.5\n S2 30 1500 1.1 -1.5 1.5"
                .into(),
            frequency: "2.0 Hz",
            shape_scale: 1.0,
            rest,
        }
    }

    fn text(&self) -> String {
        let k = self.shape_scale;
        format!(
            "footbridge \"Regression\"\n\
             deck {{\n sections (station m, mass_per_length kg/m, radius_of_gyration m, A m, C m) {{\n {}\n }}\n}}\n\
             mode V1 {{\n frequency {}\n damping 0.5 %\n shape (phi_w, phi_theta 1/m) {{\n  S0 0 0\n  S1 {:e} {:e}\n  S2 0 0\n }}\n}}\n\
             analysis {{ method bending, coupled, factors  response at S1 points A, G, C }}\n{}",
            self.rows,
            self.frequency,
            k,
            0.08 * k,
            self.rest
        )
    }
}

/// What `fbs check` says: the scenario after the budget, on two threads.
fn check(text: &str) -> Result<fbs::diag::Warned<fbs::Loaded>, fbs::Failure> {
    fbs::check(Sources::in_memory("regression.fbs", text))
        .and_then(|loaded| fbs::budget::enforce(loaded, fbs::budget::Run::on(2), false))
}

/// The one error `text` gives: its code and the text under its span.
fn error(text: &str) -> (Code, String) {
    let failure = check(text).expect_err("the scenario must be refused");
    let d = &failure.diagnostics[0];
    let rendered = failure.render(Style::Plain);
    assert!(!d.help.is_empty(), "{rendered}");
    let range = d.span.range();
    assert!(range.end <= text.len() && !range.is_empty(), "{rendered}");
    (d.code, text[range].to_owned())
}

#[test]
fn shapes_scaled_by_1e160_give_the_same_verdict_and_values() {
    let run = |scale: f64| {
        let mut f = Fixture::walker("mass 75 kg\n speed 1.34 m/s\n path along C");
        f.shape_scale = scale;
        let loaded = check(&f.text()).unwrap_or_else(|e| panic!("{}", e.render(Style::Plain)));
        fbs::pipeline::run("r", &loaded, &[], Default::default()).expect("it runs")
    };
    let (one, huge, tiny) = (run(1.0), run(1e160), run(1e-160));
    let value = |r: &fbs::report::Report| r.checks[0].value.expect("a value");
    assert!(value(&one) > 0.01, "the walker excites the mode");
    for other in [&huge, &tiny] {
        assert_eq!(other.verdict.outcome, one.verdict.outcome);
        let relative = (value(other) - value(&one)).abs() / value(&one);
        assert!(relative < 1e-9, "{} vs {}", value(other), value(&one));
    }
}

#[test]
fn absurd_pacings_and_speeds_are_located_errors() {
    for (lines, under) in [
        (
            "mass 75 kg\n speed 1.34 m/s\n pacing 1e300 Hz\n path along C",
            "1e300 Hz",
        ),
        (
            "mass 75 kg\n speed 1.34 m/s\n pacing 5e-324 Hz\n path along C",
            "5e-324 Hz",
        ),
        ("mass 75 kg\n speed 1e-300 m/s\n path along C", "1e-300 m/s"),
        ("mass 75 kg\n speed 1e-6 m/s\n path along C", "1e-6 m/s"),
        // Eq. (5) at 9 m/s gives 10.4 Hz: outside the pacing range unless a pacing is given.
        ("mass 75 kg\n speed 9 m/s\n path along C", "9 m/s"),
    ] {
        assert_eq!(
            error(&Fixture::walker(lines).text()),
            (Code::OutOfRange, under.into())
        );
    }
}

#[test]
fn crowds_that_cannot_stand_on_the_deck_are_located_errors() {
    const CROWD: &str = "runs 2\n speed normal(1.34 m/s, 0.26 m/s)\n duration 30 s";
    const MASS: &str = "mass lognormal(73.85 kg, 15.68 kg)";
    // 0.004 ped/m² on 90 m²: N = round(0.36) = 0.
    let f = Fixture::crowd(&format!("density 0.004 ped/m^2\n {CROWD}\n {MASS}"));
    assert_eq!(error(&f.text()), (Code::OutOfRange, "0.004 ped/m^2".into()));
    // A 0.3 m wide deck holds no crowd.
    let mut f = Fixture::crowd(&format!("density 0.5 ped/m^2\n {CROWD}\n {MASS}"));
    f.rows = f.rows.replace("-1.5 1.5", "-0.15 0.15");
    assert_eq!(error(&f.text()), (Code::OutOfRange, "0.5 ped/m^2".into()));
    // An edge 1e100 m from G.
    let mut f = Fixture::crowd(&format!("density 0.5 ped/m^2\n {CROWD}\n {MASS}"));
    f.rows = f.rows.replacen("-1.5 1.5", "-1.5 1e100", 1);
    assert_eq!(error(&f.text()), (Code::OutOfRange, "1e100".into()));
    // A standard deviation of the body mass of 1e301 kg.
    let f = Fixture::crowd(&format!(
        "density 0.5 ped/m^2\n {CROWD}\n mass lognormal(73.85 kg, 1e301 kg)"
    ));
    assert_eq!(error(&f.text()), (Code::OutOfRange, "1e301 kg".into()));
    // `C km` instead of `C m`: the edge is 1.5 km from G.
    let f = Fixture::crowd(&format!("density 0.5 ped/m^2\n {CROWD}\n {MASS}"));
    let text = f.text().replace("A m, C m", "A m, C km");
    assert_eq!(error(&text).0, Code::OutOfRange);
}

#[test]
fn modes_and_decks_beyond_the_model_are_located_errors() {
    let walker = "mass 75 kg\n speed 1.34 m/s\n path along C";
    for frequency in ["1e6 Hz", "10000 Hz"] {
        let mut f = Fixture::walker(walker);
        f.frequency = frequency;
        assert_eq!(error(&f.text()), (Code::OutOfRange, frequency.into()));
    }
    // A 10,000 km deck.
    let mut f = Fixture::walker(walker);
    f.rows = f.rows.replace("S2 30 ", "S2 1e7 ");
    assert_eq!(error(&f.text()), (Code::OutOfRange, "1e7".into()));
}

#[test]
fn work_beyond_the_budget_is_refused_with_its_estimate() {
    // 1000 densities × 100,000 runs.
    let f = Fixture::crowd(
        "density 0.001 to 1 step 0.001 ped/m^2\n runs 100000\n speed normal(1.34 m/s, 0.26 m/s)\n \
         mass lognormal(73.85 kg, 15.68 kg)\n duration 30 s",
    );
    let text = f.text().replace("density 0.001 to", "density 0.012 to");
    let failure = check(&text).expect_err("over budget");
    assert_eq!(failure.diagnostics[0].code, Code::OverBudget);
    let rendered = failure.render(Style::Plain);
    assert!(rendered.contains("100,000 runs"), "{rendered}");
}

/// The memory estimate of `text` run as `run` says, in bytes.
fn estimated_bytes(text: &str, run: fbs::budget::Run) -> f64 {
    let loaded = fbs::check(Sources::in_memory("regression.fbs", text)).expect("valid");
    fbs::budget::Estimate::for_run(&loaded.scenario, run).bytes()
}

#[test]
fn sweeps_and_many_points_keep_only_the_histories_that_are_drawn() {
    use fbs::budget::Run;
    use fbs::solve::Record;
    const MIB: f64 = 1024.0 * 1024.0;
    // The issue's six sweeps of (nearly) 1000 offsets: once 0.75 MB per walker job kept to the end (abort at
    // 3.7 GB); now each job's peaks, and one job's histories per sweep for the HTML report.
    let mut rest = String::new();
    for i in 0..6 {
        rest += &format!(
            "pedestrian w{i} {{ mass 75 kg  speed 1.34 m/s  path offset -1.4 to 1.4 step 0.0029 m }}\n"
        );
    }
    let sweeps = Fixture::new(rest).text();
    assert!(check(&sweeps).is_ok());
    let drawn = estimated_bytes(&sweeps, Run::on(2));
    let all = estimated_bytes(
        &sweeps,
        Run {
            record: Record::All,
            ..Run::on(2)
        },
    );
    assert!(drawn < 30.0 * MIB, "{drawn}");
    assert!(
        all > 2.0 * 1024.0 * MIB,
        "every history of 5,796 jobs: {all}"
    );
    // 203 response points on a 4 km deck: one walker, whose 609 point histories of 600,000
    // steps the HTML report would draw (2.7 GiB, refused); the other reports need none of them.
    let points: Vec<String> = (0..203)
        .map(|i| format!("point p{i} {:.3} m", -1.4 + 0.014 * i as f64))
        .collect();
    let mut f = Fixture::walker("mass 75 kg  speed 1.34 m/s  path offset 0 m");
    f.rows = f.rows.replace("S2 30 ", "S2 4000 ");
    let many = f.text().replace(
        "response at S1 points A, G, C",
        &format!("response at S1 points A, G, C, {}", points.join(", ")),
    );
    let many = many.replace("S1 15 ", "S1 2000 ");
    let plain = estimated_bytes(&many, Run::for_report(2, false));
    let html = estimated_bytes(&many, Run::for_report(2, true));
    assert!(plain < 200.0 * MIB, "{plain}");
    assert!(html > 2.0 * 1024.0 * MIB, "{html}");
    let loaded = fbs::check(Sources::in_memory("many.fbs", many.as_str())).expect("valid");
    assert!(fbs::budget::enforce(loaded, Run::for_report(2, false), false).is_ok());
    let loaded = fbs::check(Sources::in_memory("many.fbs", many.as_str())).expect("valid");
    let failure = fbs::budget::enforce(loaded, Run::for_report(2, true), false).expect_err("html");
    assert_eq!(failure.diagnostics[0].code, Code::OverBudget);
}

#[test]
fn the_budget_is_lifted_on_request() {
    let f = Fixture::crowd(
        "density 0.5 ped/m^2\n runs 100000\n speed normal(1.34 m/s, 0.26 m/s)\n \
         mass lognormal(73.85 kg, 15.68 kg)\n duration 600 s",
    );
    let loaded = fbs::check(Sources::in_memory("r.fbs", f.text())).expect("valid");
    let loaded = fbs::budget::enforce(loaded, fbs::budget::Run::on(2), true).expect("allowed");
    let cut = fbs::budget::enforce(
        loaded,
        fbs::budget::Run {
            runs: Some(20),
            ..fbs::budget::Run::on(2)
        },
        false,
    );
    assert!(cut.is_ok(), "20 runs per density fit the budget");
}

#[test]
fn a_diverged_realisation_makes_its_checks_inconclusive_and_keeps_the_others() {
    use fbs::plan::Job;
    use fbs::solve::crowd::SfmParams;
    use fbs::solve::crowd_study;

    let loaded = fbs::load(std::path::Path::new("scenarios/crowd-quick.fbs")).expect("valid");
    let scenario = loaded.scenario.clone().with_crowd_runs(2);
    let exploding = SfmParams {
        strength: f64::INFINITY,
        ..SfmParams::default()
    };
    let runs: Vec<_> = (fbs::plan::plan(&scenario).iter().enumerate())
        .map(|(k, job)| {
            let Job::Crowd(job) = job else { unreachable!() };
            let params = if k == 3 {
                exploding
            } else {
                SfmParams::default()
            };
            crowd_study::run(&scenario, job, &params, None).expect("no error")
        })
        .collect();
    let outputs = runs
        .into_iter()
        .map(fbs::solve::JobOutput::CrowdRun)
        .collect();
    let report = fbs::pipeline::finish(
        "r",
        &loaded,
        &[],
        fbs::pipeline::Options { max_runs: Some(2) },
        outputs,
    )
    .expect("a report");
    assert_eq!(
        report.verdict.outcome,
        fbs::assess::outcome::Outcome::Inconclusive
    );
    let fbs::report::CaseReport::Crowd(crowd) = &report.cases[0] else {
        panic!("a crowd")
    };
    let densities = &crowd.densities;
    assert_eq!(
        densities
            .iter()
            .map(|d| d.diverged_runs)
            .collect::<Vec<_>>(),
        [0, 1]
    );
    for check in &report.checks {
        let reason = check.reason.as_deref().unwrap_or_default();
        assert!(
            reason.contains("1 of 2 realisations at 0.8 ped/m² diverged"),
            "{reason}"
        );
    }
}

#[test]
fn markdown_reports_escape_html_and_strings_refuse_control_characters() {
    let mut f = Fixture::walker("mass 75 kg\n speed 1.34 m/s\n path along C");
    f.rest = f.rest.replace(
        "check: peak",
        "check \"<img src=x onerror=alert(1)> & co\": peak",
    );
    let loaded = check(&f.text()).unwrap_or_else(|e| panic!("{}", e.render(Style::Plain)));
    let report = fbs::pipeline::run("r", &loaded, &[], Default::default()).expect("it runs");
    let md = fbs::report::render(&report, fbs::report::Format::Markdown, false);
    assert!(!md.contains("<img"), "{md}");
    assert!(
        md.contains("&lt;img src=x onerror=alert(1)&gt; & co"),
        "{md}"
    );
    let escape = Fixture::walker("mass 75 kg\n speed 1.34 m/s\n path along C")
        .text()
        .replace("\"Regression\"", "\"Regression\u{1b}[2J\"");
    assert_eq!(error(&escape).0, Code::ControlCharacter);
}
