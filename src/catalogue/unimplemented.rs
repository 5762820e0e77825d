//! The design models fbs does not implement, and why: `fbs explain` answers for them by
//! name, `fbs rules` lists them, so an engineer looking for one learns it is missing rather
//! than guessing. None has a source in the project's references that gives its numbers
//! (`code-load-models.md`, "Not covered by any source found"), and fbs does not invent them.

use serde::Serialize;

/// A model that is not implemented.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Unimplemented {
    /// What it is called, e.g. `ISO 10137`.
    pub name: &'static str,
    /// Names `fbs explain` recognises it by, compared without case, spaces, `-` or `.`.
    pub names: &'static [&'static str],
    /// Why it is not implemented, and what fbs does instead.
    pub why: &'static str,
}

pub const UNIMPLEMENTED: &[Unimplemented] = &[
    Unimplemented {
        name: "ISO 10137",
        names: &["ISO 10137", "ISO10137", "ISO", "ISO 10137 Annex C"],
        why: "ISO 10137:2007, Annex C (vibration criteria for walkways and footbridges): not \
              implemented, because no source available to the project gives its base curves \
              or multipliers, and fbs does not recall numbers it cannot cite. Hold the \
              responses to the standard's limits with your own `check` items.",
    },
    Unimplemented {
        name: "UK NA acceleration limits",
        names: &[
            "UK NA limits",
            "UKNA",
            "UK NA",
            "NA.2.44.6",
            "UKNA-COMFORT",
            "UKNA acceleration limit",
        ],
        why: "UK NA to BS EN 1991-2, NA.2.44.6 (a_limit = 1.0 k1 k2 k3 k4 m/s², between 0.5 \
              and 2.0): not implemented, because no source available to the project gives \
              the factors k1–k4 (site usage, route redundancy, height, exposure). fbs computes \
              the NA's load cases (`code NAME { ukna walkers class C }`, joggers and crowd, \
              NA.2.44.4 and NA.2.44.5) with every method, and holds them only to your `check` \
              items: write the a_limit of your site as `check \"UK NA\": peak accel at C for \
              NAME < 1.0 m/s^2`.",
    },
    Unimplemented {
        name: "lateral vibration",
        names: &[
            "lateral",
            "lateral vibration",
            "lock-in",
            "SETRA-LATERAL",
            "HIVOSS-LATERAL",
        ],
        why: "Lateral (horizontal) vibration: not implemented. fbs models vertical modes with \
              their torsion only (the reference paper's framework), and no source available \
              to the project gives the Sétra lateral acceleration ranges, the HIVOSS lateral \
              comfort classes or a lock-in criterion it could cite. EN1990-A2-FREQ's \
              explanation names the lateral frequencies that call for a check; the lateral \
              response itself must be checked by other means.",
    },
    Unimplemented {
        name: "HIVOSS response-spectrum method",
        names: &["response spectrum", "response-spectrum", "HIVOSS spectrum"],
        why: "HIVOSS §4.5.2 (response-spectrum method): not implemented, because no source \
              available to the project gives its constants. fbs runs the HIVOSS harmonic load \
              model of §4.5.1 (`code NAME { hivoss traffic TC3 }`, and HIVOSS-COMFORT).",
    },
];

/// The unimplemented model `name` refers to, compared without case, spaces, `-` or `.`.
pub fn find(name: &str) -> Option<&'static Unimplemented> {
    let key = |s: &str| -> String {
        s.chars()
            .filter(|c| c.is_alphanumeric())
            .flat_map(char::to_lowercase)
            .collect()
    };
    let wanted = key(name);
    UNIMPLEMENTED
        .iter()
        .find(|u| u.names.iter().chain([&u.name]).any(|n| key(n) == wanted))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_models_the_references_do_not_cover_are_found_by_their_names() {
        assert_eq!(find("iso-10137").unwrap().name, "ISO 10137");
        assert_eq!(find("NA.2.44.6").unwrap().name, "UK NA acceleration limits");
        assert_eq!(find("Lateral").unwrap().name, "lateral vibration");
        assert!(find("SETRA-COMFORT").is_none());
        for u in UNIMPLEMENTED {
            assert!(u.why.contains("not implemented"), "{}", u.name);
            assert!(u.why.contains("because") || u.why.contains("no source"));
        }
    }

    #[test]
    fn no_name_is_also_a_rule_code() {
        for u in UNIMPLEMENTED {
            for n in u.names {
                assert!(
                    !super::super::RULES
                        .iter()
                        .any(|r| r.code.eq_ignore_ascii_case(n)),
                    "{n}"
                );
            }
        }
    }
}
