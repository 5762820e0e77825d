//! The paper's Table 3 on the Bumerang-like example, through the real front end.

use fbs::model::Method;

#[path = "support/walkers.rs"]
mod walkers;

#[test]
fn bumerang_walkers_match_table_3_within_one_percent() {
    let loaded = fbs::load(std::path::Path::new("scenarios/bumerang-synthetic.fbs"))
        .unwrap_or_else(|f| panic!("{}", f.render(fbs::diag::Style::Plain)));
    let results = walkers::solve(&loaded.scenario);
    // (case, coupled peak at C, bending-only peak at G), m/s², Table 3.
    let table_3 = [
        ("subject_50", 0.0406, 0.0183),
        ("subject_65", 0.0528, 0.0238),
        ("subject_75", 0.0609, 0.0274),
    ];
    for (case, coupled_c, bending_g) in table_3 {
        let walker = (results.iter())
            .find(|w| w.name == case)
            .expect("case solved");
        let peak = |method: Method, point: &str| {
            let result = walker
                .analysed
                .results
                .iter()
                .find(|r| r.method == method)
                .unwrap();
            let point = result.points.iter().find(|p| p.name == point).unwrap();
            point.metrics.unwrap().peak_accel
        };
        let (c, g) = (peak(Method::Coupled, "C"), peak(Method::Bending, "G"));
        assert!(
            (c / coupled_c - 1.0).abs() < 0.01,
            "{case}: coupled at C {c} vs {coupled_c}"
        );
        assert!(
            (g / bending_g - 1.0).abs() < 0.01,
            "{case}: bending at G {g} vs {bending_g}"
        );
        assert!((walker.pacing - 1.91).abs() < 0.005 && (walker.step_length - 0.70).abs() < 0.005);
    }
}
