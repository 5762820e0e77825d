//! The Bumerang-like example (`scenarios/bumerang-synthetic.fbs`, 38 sections) with its
//! walkers and crowd replaced by a design-code case of every guide, for tests and benches.
//! (The example itself gets them once the reports show code cases.)

use fbs::model::{Checked, Scenario};
use fbs::source::Sources;

/// One case of every model, as the language specification writes them.
pub const CODE_CASES: &str = "
code sparse   { setra class II }
code festival { setra class I  added mass class }
code busy     { hivoss traffic TC3 }
code groups   { ukna walkers class C }
code runners  { ukna joggers class C  path along C }
code crowd_uk { ukna crowd class C }

analysis {
  method bending, coupled, factors
  response at S22 points A, G, C
}
";

/// The tuned mass damper of `scenarios/bumerang-tmd.fbs`.
pub const TMD: &str = "
damper tmd {
  at S22 offset 2.19 m
  tuning den-hartog for V2 mass ratio 2 %
}
";

/// The Bumerang-like deck and mode with [`CODE_CASES`].
pub fn scenario() -> Checked<Scenario> {
    with("")
}

/// The same with the [`TMD`] on the deck.
pub fn with_tmd() -> Checked<Scenario> {
    with(TMD)
}

fn with(extra: &str) -> Checked<Scenario> {
    let text = include_str!("../../scenarios/bumerang-synthetic.fbs");
    let deck_and_modes = &text[..text
        .find("# The paper's three test subjects")
        .expect("layout")];
    let text = format!("{deck_and_modes}{extra}{CODE_CASES}");
    match fbs::check(Sources::in_memory("bumerang-code-cases.fbs", text)) {
        Ok(loaded) => loaded.output.scenario,
        Err(failure) => panic!("{}", failure.render(fbs::diag::Style::Plain)),
    }
}
