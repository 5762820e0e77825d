//! The checked scenario: what [`crate::model::check`] produces and every later stage consumes.
//!
//! Everything here is in SI units (m, s, Hz, kg, N, kg·m², damping as a ratio) with every
//! default filled in and every name resolved to an index, so the planner and the solvers never
//! parse, convert or look anything up by name.

use std::ops::Deref;

pub use crate::model::attached::{Damper, DenHartog, Interaction, WalkingModel, den_hartog};
pub use crate::model::code_cases::*;
pub use crate::vocab::{Method, Metric, Op, Stat};

/// A value that has passed [`crate::model::check`]. Only the model stage can build one, so a
/// `Checked<Scenario>` is proof that every rule of the language specification holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked<T>(T);

impl<T> Checked<T> {
    /// Wraps a value the model stage has validated.
    pub(crate) fn new(value: T) -> Self {
        Checked(value)
    }

    /// Gives up the proof and returns the value.
    pub fn into_inner(self) -> T {
        self.0
    }
}

impl Checked<Scenario> {
    /// The same scenario with every crowd case cut to at most `runs` (≥ 1) realisations per
    /// density: a quick preview of a long Monte Carlo study. It stays valid, since the only rule
    /// on `runs` is that it is at least 1.
    pub fn with_crowd_runs(mut self, runs: u32) -> Self {
        assert!(runs >= 1, "a crowd needs at least one run");
        for case in &mut self.0.cases {
            if let LoadCase::Crowd(crowd) = case {
                crowd.runs = crowd.runs.min(runs);
            }
        }
        self
    }
}

impl<T> Deref for Checked<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

/// One footbridge, its loading, the analysis wanted and what it must satisfy.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The `footbridge "…"` title.
    pub title: String,
    pub deck: Deck,
    /// Vertical modes in declaration order (at least one).
    pub modes: Vec<Mode>,
    /// Tuned mass dampers on the deck, in declaration order.
    pub dampers: Vec<Damper>,
    /// Load cases in declaration order; `Check::cases` index into this.
    pub cases: Vec<LoadCase>,
    pub analysis: Analysis,
    pub checks: Vec<Check>,
    pub rules: RuleSelection,
}

/// The rigid deck cross-sections along the walking axis (Section 3.2 of the reference paper).
#[derive(Debug, Clone, PartialEq)]
pub struct Deck {
    /// At least two sections, stations strictly increasing.
    pub sections: Vec<Section>,
    /// Names of the extra offset columns (e.g. `B` for the shear centre), in column order.
    /// `Section::offsets` holds their values.
    pub offset_names: Vec<String>,
    /// `walkway width`, m: the strip the design-code area loads act on, centred on the deck
    /// centreline (0 < b ≤ C − A at every section); `None`: the whole width from A to C.
    pub walkway_width: Option<f64>,
}

/// One deck cross-section: a lumped mass and rotational inertia at its centre of mass G.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    pub name: String,
    /// Position along the walking axis, m.
    pub station: f64,
    /// Lumped translational mass (tributary approach), kg; the diagonal of M_w.
    pub mass: f64,
    /// Mass moment of inertia about G, kg·m²; the diagonal of M_θ.
    pub inertia: f64,
    /// Offset of edge A (inner) from G, m; negative.
    pub a: f64,
    /// Offset of edge C (outer) from G, m; positive.
    pub c: f64,
    /// Extra named offsets from G, m, in the order of `Deck::offset_names`.
    pub offsets: Vec<f64>,
}

/// A vertical mode: an SDOF oscillator per Eq. (3) / Eq. (12).
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub name: String,
    /// Natural frequency, Hz (> 0).
    pub frequency: f64,
    /// Damping ratio ξ (0 < ξ < 0.2).
    pub damping: f64,
    /// Translational amplitude at G, one per deck section (dimensionless, as given).
    pub phi_w: Vec<f64>,
    /// Rotational amplitude per unit modal coordinate, 1/m, one per deck section.
    pub phi_theta: Vec<f64>,
}

/// A load case, in declaration order.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadCase {
    Pedestrian(Pedestrian),
    Crowd(Crowd),
    /// A design guide's equivalent load case (`code NAME { … }`).
    Code(CodeCase),
}

impl LoadCase {
    /// The walkers' bodies of the case, if they interact with the deck.
    pub fn interaction(&self) -> Option<&Interaction> {
        match self {
            LoadCase::Pedestrian(p) => p.interaction.as_ref(),
            LoadCase::Crowd(c) => c.interaction.as_ref(),
            // A guide's load model is a force on the bare structure.
            LoadCase::Code(_) => None,
        }
    }

    pub fn name(&self) -> &str {
        match self {
            LoadCase::Pedestrian(p) => &p.name,
            LoadCase::Crowd(c) => &c.name,
            LoadCase::Code(c) => &c.name,
        }
    }
}

/// One walker crossing the deck (the specification's "Walk semantics").
#[derive(Debug, Clone, PartialEq)]
pub struct Pedestrian {
    pub name: String,
    /// Body weight G_p, N (`mass` × 9.81 m/s², or `weight` as given).
    pub weight: f64,
    /// Walking speed v_s, m/s.
    pub speed: f64,
    pub pacing: Pacing,
    pub path: Path,
    /// Lateral distance between the left and right footfall lines, m; 0 when not given.
    pub step_width: f64,
    /// Index of the section where the first heel strike lands.
    pub start: usize,
    /// Index of the section the walk ends at; `end < start` walks towards lower stations.
    pub end: usize,
    /// The walker's body on the deck (its own `interaction`, or the analysis's).
    pub interaction: Option<Interaction>,
}

/// Where the pacing frequency comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pacing {
    /// Bruno & Venuti, Eq. (5), from the walking speed.
    FromSpeed,
    /// `pacing 1.9 Hz`.
    Given(f64),
}

/// Pacing (step) frequency f_s in Hz of a pedestrian walking at `speed` m/s, Eq. (5) (Bruno &
/// Venuti 2008): f_s = 0.35 v³ − 1.59 v² + 2.93 v.
pub fn pacing_from_speed(speed: f64) -> f64 {
    ((0.35 * speed - 1.59) * speed + 2.93) * speed
}

/// The walker's path across the deck.
#[derive(Debug, Clone, PartialEq)]
pub enum Path {
    /// Along a deck line, moved `inset` metres towards the centreline (0 for G and centreline).
    Along { line: DeckLine, inset: f64 },
    /// A constant offset from the G axis, m.
    Offset(f64),
    /// `offset … to … step …`: one load case per offset, m, in increasing order.
    Sweep(Vec<f64>),
}

/// A line along the deck, interpolated between sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeckLine {
    A,
    C,
    G,
    /// Midway between A and C.
    Centreline,
}

/// A Social Force crowd kept at constant density on the whole deck (Section 4.2).
#[derive(Debug, Clone, PartialEq)]
pub struct Crowd {
    pub name: String,
    /// Densities to study, ped/m², in the order written (a range is increasing).
    pub densities: Vec<f64>,
    /// Independent realisations per density (≥ 1).
    pub runs: u32,
    /// Desired free-flow speeds, m/s.
    pub speed: Normal,
    /// Body masses, kg: mean and sd of the mass itself (not of its logarithm).
    pub mass: LogNormal,
    /// Analysed time after the warm-up, s.
    pub duration: f64,
    /// Warm-up before the analysed window, s (default 20 s).
    pub warmup: f64,
    pub seed: u64,
    pub direction: Direction,
    /// Every pedestrian's body on the deck (its own `interaction`, or the analysis's).
    pub interaction: Option<Interaction>,
}

/// N = round(ρ × area): the pedestrians of a crowd held at `density` ped/m² on `area` m² (the
/// checker makes it at least 1 for every density of a crowd).
pub fn crowd_size(density: f64, area: f64) -> usize {
    (density * area).round() as usize
}

/// A normal distribution, by mean and standard deviation (sd > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normal {
    pub mean: f64,
    pub sd: f64,
}

/// A log-normal distribution given by the mean and standard deviation of the variable itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogNormal {
    pub mean: f64,
    pub sd: f64,
}

/// Walking directions in a crowd.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Direction {
    /// Everybody walks towards increasing station (default).
    Forward,
    /// `both 50 %`: this fraction (0..1) walks towards decreasing station.
    Both { reverse_fraction: f64 },
}

/// What to compute and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Methods to run, no duplicates, in the canonical order bending, coupled, factors.
    pub methods: Vec<Method>,
    /// Response sections with their points (at least one).
    pub responses: Vec<Response>,
    /// Integration time step, s (default 5 ms).
    pub time_step: f64,
    /// The axes of a parameter study (`vary …`), in the order written; empty without one.
    /// The variants are their cartesian product, the first axis varying slowest.
    pub variation: Vec<Vary>,
    /// Whether a job with dampers or interaction also runs on the bare structure, for the
    /// reports' side-by-side comparison (`comparison on`, the default); `comparison off` runs
    /// only the structure with them, saving the bare integration (not the crowd simulation).
    pub comparison: bool,
}

/// One `vary` line: a parameter and the values it takes, nominal included.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub parameter: Parameter,
    /// The parameter's values in SI units (Hz, a damping ratio, a factor on the deck's mass),
    /// in the order written; one of them is exactly the scenario's own value.
    pub values: Vec<f64>,
    /// Index into `values` of the scenario's own value.
    pub nominal: usize,
}

/// What a `vary` line changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// The natural frequency of a mode (index into `Scenario::modes`), Hz.
    Frequency(usize),
    /// The damping ratio of a mode.
    Damping(usize),
    /// A factor on every section's mass and rotational inertia (the mode shapes and the
    /// dampers stay as given).
    DeckMass,
}

impl Parameter {
    /// `frequency of V2`, `mass of deck`.
    pub fn describe(&self, modes: &[Mode]) -> String {
        match *self {
            Parameter::Frequency(m) => format!("frequency of {}", modes[m].name),
            Parameter::Damping(m) => format!("damping of {}", modes[m].name),
            Parameter::DeckMass => "mass of deck".to_owned(),
        }
    }
}

impl Vary {
    /// The value at `step` as the reports write it: `3.042 Hz (−10 %)` for a frequency,
    /// `0.4 %` for a damping ratio, `×0.9 (−10 %)` for the deck mass; the scenario's own
    /// value is marked `nominal`.
    pub fn label(&self, step: usize) -> String {
        let trim = |x: f64, decimals: usize| {
            let t = format!("{x:.decimals$}");
            let t = if t.contains('.') {
                t.trim_end_matches('0').trim_end_matches('.').to_owned()
            } else {
                t
            };
            if t == "-0" {
                "0".to_owned()
            } else {
                t.replace('-', "−")
            }
        };
        let v = self.values[step];
        let change = v / self.values[self.nominal] - 1.0;
        let change = if step == self.nominal {
            "nominal".to_owned()
        } else if change > 0.0 {
            format!("+{} %", trim(100.0 * change, 2))
        } else {
            format!("{} %", trim(100.0 * change, 2))
        };
        match self.parameter {
            Parameter::Frequency(_) => format!("{} Hz ({change})", trim(v, 3)),
            Parameter::Damping(_) if step == self.nominal => {
                format!("{} % (nominal)", trim(100.0 * v, 3))
            }
            Parameter::Damping(_) => format!("{} %", trim(100.0 * v, 3)),
            Parameter::DeckMass => format!("×{} ({change})", trim(v, 3)),
        }
    }
}

impl Scenario {
    /// Whether anything of mass is attached to the deck: a damper of mass, or a pedestrian or
    /// crowd case whose walkers interact. Only then do the jobs run with and without them.
    pub fn attaches(&self) -> bool {
        self.dampers.iter().any(|d| d.mass > 0.0)
            || self.cases.iter().any(|c| c.interaction().is_some())
    }

    /// Variants of the parameter study: the product of the axes' lengths, 1 without `vary`.
    pub fn variant_count(&self) -> usize {
        self.analysis
            .variation
            .iter()
            .map(|v| v.values.len())
            .product()
    }

    /// The index into each axis's values of variant `index` (the first axis varies slowest).
    pub fn variant_steps(&self, index: usize) -> Vec<usize> {
        let mut rest = index;
        let mut steps = vec![0; self.analysis.variation.len()];
        for (k, axis) in self.analysis.variation.iter().enumerate().rev() {
            steps[k] = rest % axis.values.len();
            rest /= axis.values.len();
        }
        steps
    }

    /// The variant in which every parameter has the scenario's own value.
    pub fn nominal_variant(&self) -> usize {
        (self.analysis.variation.iter())
            .fold(0, |index, axis| index * axis.values.len() + axis.nominal)
    }

    /// The scenario of variant `index` ([`Checked::variant`] for a checked one), without
    /// `vary`: each parameter set to its value there. A parameter at its nominal step is
    /// left untouched, so the nominal variant is the scenario itself, bit for bit.
    pub fn varied(&self, index: usize) -> Scenario {
        let mut s = self.clone();
        let steps = s.variant_steps(index);
        let variation = std::mem::take(&mut s.analysis.variation);
        for (axis, step) in variation.iter().zip(steps) {
            if step == axis.nominal {
                continue;
            }
            let value = axis.values[step];
            match axis.parameter {
                Parameter::Frequency(m) => s.modes[m].frequency = value,
                Parameter::Damping(m) => s.modes[m].damping = value,
                Parameter::DeckMass => {
                    for section in &mut s.deck.sections {
                        section.mass *= value;
                        section.inertia *= value;
                    }
                }
            }
        }
        s
    }
}

impl Checked<Scenario> {
    /// Variant `index` of the parameter study as a checked scenario of its own
    /// ([`Scenario::varied`]).
    pub fn variant(&self, index: usize) -> Checked<Scenario> {
        // Every value passed the bounds of its parameter in `model::variation`.
        Checked(self.0.varied(index))
    }
}

/// Largest relative error (ωh)²/12 allowed for the linear interpolation of the footfall force
/// between integration nodes, at the highest mode's frequency (see [`Analysis::max_step`]).
pub const FORCE_INTERPOLATION_TOLERANCE: f64 = 1e-3;

impl Analysis {
    /// The largest integration step: the analysis time step, shortened when needed so that
    /// (ω_max h)²/12 ≤ [`FORCE_INTERPOLATION_TOLERANCE`]. The default 5 ms is kept up to
    /// 3.49 Hz; the checker's limits on the time step and the frequencies keep it between
    /// 0.17 ms and 50 ms, and `fbs check` shows it.
    pub fn max_step(&self, modes: &[Mode]) -> f64 {
        let omega = modes.iter().map(Mode::omega).fold(0.0, f64::max);
        let accurate = (12.0 * FORCE_INTERPOLATION_TOLERANCE).sqrt() / omega;
        self.time_step.min(accurate)
    }
}

/// `response at SECTION points …`.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Index into `Deck::sections`.
    pub section: usize,
    /// Points of that section, in the order written.
    pub points: Vec<Point>,
}

/// A response point on a section.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// `A`, `G`, `C`, a named offset column or a `point NAME` name.
    pub name: String,
    /// Eccentricity e from G at the response section, m (Eq. 17).
    pub e: f64,
}

/// `check [NAME]: [STAT] METRIC at POINT [at SECTION] [for CASE] [by METHOD] OP LIMIT`.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// The given name, or the check's own text when it has none.
    pub name: String,
    /// The statistic over crowd realisations; walkers have one value and ignore it.
    pub stat: Stat,
    pub metric: Metric,
    /// The point name; every section in `sections` has a response point of this name.
    pub point: String,
    /// Indices into `Analysis::responses` that the check looks at (one with `at SECTION`).
    pub responses: Vec<usize>,
    /// Indices into `Scenario::cases` (all cases without `for`).
    pub cases: Vec<usize>,
    /// The method whose results are checked (`coupled` without `by`).
    pub method: Method,
    pub op: Op,
    /// The limit in SI units of the metric.
    pub limit: f64,
}

/// The built-in design-code rules selected by the scenario's `rules` item.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RuleSelection {
    /// Selectors in the order written: a set name (`setra`), a code (`SETRA-COMFORT`) or a
    /// code prefix ending at a dash boundary (`SETRA`, `EN1990-A2`), each known to the rule
    /// registry.
    pub select: Vec<String>,
    /// Selectors to leave out (`ignore …`).
    pub ignore: Vec<String>,
    /// Options per rule set, e.g. `setra { class II  comfort mean }` gives
    /// `("setra", [("class", "II"), ("comfort", "mean")])`; each option is known to the registry.
    pub options: Vec<(String, Vec<(String, String)>)>,
}

/// Where a station falls between two sections: `section` is the index of the section at or
/// before it and `t` ∈ [0, 1] the linear weight of the next one (Eq. 15's interpolation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Between {
    pub section: usize,
    pub t: f64,
}

impl Between {
    /// Linear interpolation of a per-section quantity at this place.
    pub fn of(self, values: &[f64]) -> f64 {
        let k = self.section;
        if self.t == 0.0 {
            values[k]
        } else {
            values[k] + self.t * (values[k + 1] - values[k])
        }
    }
}

impl Deck {
    /// Station of the first section, m.
    pub fn start(&self) -> f64 {
        self.sections[0].station
    }

    /// Station of the last section, m.
    pub fn end(&self) -> f64 {
        self.sections[self.sections.len() - 1].station
    }

    /// Deck length along the walking axis, m.
    pub fn length(&self) -> f64 {
        self.end() - self.start()
    }

    /// Walkable area ∫ (C − A) ds, m², with the width linear between sections.
    pub fn area(&self) -> f64 {
        self.sections
            .windows(2)
            .map(|w| 0.5 * ((w[0].c - w[0].a) + (w[1].c - w[1].a)) * (w[1].station - w[0].station))
            .sum()
    }

    /// Locates a station; stations outside the deck are clamped to its ends.
    pub fn locate(&self, station: f64) -> Between {
        let s = &self.sections;
        let last = s.len() - 1;
        if station <= s[0].station {
            return Between { section: 0, t: 0.0 };
        }
        if station >= s[last].station {
            return Between {
                section: last,
                t: 0.0,
            };
        }
        // First section strictly beyond the station; the one before it starts the segment.
        let next = s.partition_point(|x| x.station <= station);
        let k = next - 1;
        let t = (station - s[k].station) / (s[next].station - s[k].station);
        Between { section: k, t }
    }

    /// The per-section values of a quantity, e.g. `deck.column(|s| s.a)`.
    pub fn column(&self, f: impl Fn(&Section) -> f64) -> Vec<f64> {
        self.sections.iter().map(f).collect()
    }
}

impl Mode {
    /// Bending modal mass M_j = φ_wᵀ M_w φ_w, kg (Eq. 3).
    pub fn modal_mass(&self, deck: &Deck) -> f64 {
        deck.sections
            .iter()
            .zip(&self.phi_w)
            .map(|(s, p)| s.mass * p * p)
            .sum()
    }

    /// Rotational part φ_θᵀ M_θ φ_θ of the coupled modal mass, kg (Eq. 13).
    pub fn rotational_modal_mass(&self, deck: &Deck) -> f64 {
        deck.sections
            .iter()
            .zip(&self.phi_theta)
            .map(|(s, p)| s.inertia * p * p)
            .sum()
    }

    /// Coupled modal mass M*_j = φ_wᵀ M_w φ_w + φ_θᵀ M_θ φ_θ, kg (Eq. 13).
    pub fn coupled_modal_mass(&self, deck: &Deck) -> f64 {
        self.modal_mass(deck) + self.rotational_modal_mass(deck)
    }

    /// Circular frequency ω_j = 2π f_j, rad/s.
    pub fn omega(&self) -> f64 {
        std::f64::consts::TAU * self.frequency
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(name: &str, station: f64, mass: f64, inertia: f64, a: f64, c: f64) -> Section {
        Section {
            name: name.into(),
            station,
            mass,
            inertia,
            a,
            c,
            offsets: vec![],
        }
    }

    fn deck() -> Deck {
        Deck {
            sections: vec![
                section("S0", 0.0, 500.0, 400.0, -1.5, 1.5),
                section("S1", 10.0, 1000.0, 800.0, -1.5, 1.5),
                section("S2", 30.0, 500.0, 600.0, -2.0, 2.0),
            ],
            offset_names: vec![],
            walkway_width: None,
        }
    }

    #[test]
    fn length_and_trapezoidal_area() {
        let d = deck();
        assert_eq!(d.length(), 30.0);
        assert!((d.area() - (3.0 * 10.0 + 3.5 * 20.0)).abs() < 1e-12);
    }

    #[test]
    fn locate_interpolates_linearly_and_clamps() {
        let d = deck();
        let b = d.locate(15.0);
        assert_eq!(b.section, 1);
        assert!((b.t - 0.25).abs() < 1e-15);
        assert!((b.of(&d.column(|s| s.c)) - 1.625).abs() < 1e-15);
        assert_eq!(d.locate(10.0), Between { section: 1, t: 0.0 });
        assert_eq!(d.locate(-1.0), Between { section: 0, t: 0.0 });
        assert_eq!(d.locate(30.0), Between { section: 2, t: 0.0 });
        assert_eq!(d.locate(99.0).of(&d.column(|s| s.a)), -2.0);
    }

    #[test]
    fn modal_masses_follow_eq_3_and_eq_13() {
        let d = deck();
        let m = Mode {
            name: "V1".into(),
            frequency: 2.0,
            damping: 0.01,
            phi_w: vec![0.0, 1.0, 0.5],
            phi_theta: vec![0.0, 0.1, 0.2],
        };
        assert!((m.modal_mass(&d) - (1000.0 + 0.25 * 500.0)).abs() < 1e-9);
        assert!((m.rotational_modal_mass(&d) - (0.01 * 800.0 + 0.04 * 600.0)).abs() < 1e-9);
        assert!((m.coupled_modal_mass(&d) - 1157.0).abs() < 1e-9);
    }
}
