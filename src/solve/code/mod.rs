//! The design guides' equivalent load cases (`code NAME { … }`), computed as the calculation
//! sheet a checking engineer follows: per mode, mass hypothesis, load case and framework the
//! frequency, the guide's coefficients, the load, the modal force and mass, and the
//! acceleration at every response point by every method; then the governing value per point
//! and method. The formulas and their normative choices are those of
//! `shared/reference/code-load-models.md`; each guide has its module.
//!
//! Common to every guide ("Common modal model"): the mode is φ(x, y) = φ_w(x) + y φ_θ(x) over
//! the walkway ([`field`]), an area load follows the sign of φ everywhere, so its modal force
//! amplitude is F* = p ∫∫|φ| dA, and the resonant steady state is a_modal = F*/(2ξM), the
//! acceleration at a point P being a_modal |φ(P)|. The methods:
//!
//! - **bending** (the guides as usually applied, the paper's Section 2.1): φ = φ_w, M = M_w;
//! - **coupled** (Section 2.2): the full field and M* = M_w + M_θ, so the torsional part of a
//!   mode is loaded with the sign of φ across the width and responds at the edges;
//! - **factors** (Section 5): the bending value × α_tors × |α_pos(P)| (Eq. 18–19), with d the
//!   walkway centreline's offset from G (area loads) or the walking line's (UK NA groups), and
//!   the mass ratio of Eq. (18) that of the hypothesis (deck and pedestrians).
//!
//! Codes treat each mode separately: the governing value is the largest over modes, mass
//! hypotheses, load cases (and walking lines) that the guide requires; modes are not
//! superposed.

mod crossing;
pub mod damped;
pub mod field;
pub mod harmonic;
pub mod hivoss;
pub mod setra;
mod spline;
pub mod ukna;

use serde::Serialize;

use crate::model::{CodeCase, CodeModel, Deck, Group, LoadCase, Method, Mode, Response, Scenario};
use crate::plan::WalkPath;
use crate::solve::SolveError;
use crate::solve::attached::{Fixed, jobs};
use crate::solve::frameworks::NODE_FRACTION;
use crate::solve::results::{Factor, Undefined};
use field::{FieldIntegrals, Walkway};

/// The calculation sheet of one design-code case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sheet {
    /// Index into `Scenario::cases`; `None` for the guide's own case that a rule set's class
    /// asks for (`rules setra { class II }`) where the scenario declares none.
    pub case: Option<usize>,
    /// The case's name.
    pub name: String,
    /// `setra`, `hivoss`, `ukna-walkers`, `ukna-joggers` or `ukna-crowd`.
    pub model: &'static str,
    /// The class as the guide writes it: `II`, `TC3`, `C`.
    pub class: &'static str,
    /// The load model in words, with the clause it comes from.
    pub load_model: String,
    /// The numbers that hold for every line of the case.
    pub inputs: Inputs,
    /// One line per mode, framework, mass hypothesis, load case and walking line.
    pub lines: Vec<LoadLine>,
    /// The largest required value per method and response section, point by point; with
    /// dampers on the deck, the structure's with them ([`damped`]).
    pub governing: Vec<Governing>,
    /// With dampers on the deck: the governing values of the guide's sheet on the bare
    /// structure, for the comparison (not with `comparison off`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub without: Option<Vec<Governing>>,
    /// With dampers on the deck and the factors method asked, why its lines leave it out
    /// ([`crate::solve::attached::FACTORS_DO_NOT_APPLY`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub factors_not_applicable: Option<&'static str>,
    /// The guide's frequency coefficient against frequency, for the report's chart: Sétra's
    /// ψ of Figs 2.3 and 2.4, HIVOSS's ψ, UK NA's k(f) of Fig. NA.8.
    pub curves: Vec<Curve>,
}

/// A guide's coefficient as a function of frequency: which curve a sheet read, for the
/// report's chart to sample (the solver reads it only at the modes' frequencies).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Curve {
    /// Sétra ψ of Fig. 2.3 (load cases 1 and 2).
    SetraFirst,
    /// Sétra ψ of Fig. 2.4 (load case 3).
    SetraSecond,
    /// HIVOSS ψ of §4.5.1.
    Hivoss,
    /// UK NA k(f) of Fig. NA.8 for walkers (also the crowd's) or joggers.
    #[serde(serialize_with = "group_name")]
    Ukna(Group),
}

fn group_name<S: serde::Serializer>(group: &Group, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match group {
        Group::Walkers => "walkers",
        Group::Joggers => "joggers",
    })
}

impl Curve {
    /// What it is and where it comes from: `ψ, Fig. 2.3 (cases 1, 2)`.
    pub fn label(self) -> &'static str {
        match self {
            Curve::SetraFirst => "ψ, Fig. 2.3 (cases 1, 2)",
            Curve::SetraSecond => "ψ, Fig. 2.4 (case 3)",
            Curve::Hivoss => "ψ, HIVOSS §4.5.1",
            Curve::Ukna(Group::Walkers) => "k(f), Fig. NA.8 (walkers)",
            Curve::Ukna(Group::Joggers) => "k(f), Fig. NA.8 (joggers)",
        }
    }

    /// The coefficient at `f` Hz, as the sheet's lines read it.
    pub fn at(self, f: f64) -> f64 {
        match self {
            Curve::SetraFirst => setra::psi_first(f),
            Curve::SetraSecond => setra::psi_second(f),
            Curve::Hivoss => hivoss::psi(f),
            Curve::Ukna(group) => ukna::k(group, f),
        }
    }

    /// The band around `f` in which the coefficient is positive, Hz: the pacing band in which
    /// the guide loads at all (see [`damped`]); `(f, f)` where it is not positive at `f`.
    pub fn band(self, f: f64) -> (f64, f64) {
        const STEP: f64 = 0.005;
        const DOMAIN: (f64, f64) = (0.0, 10.0);
        if self.at(f) <= 0.0 {
            return (f, f);
        }
        let edge = |direction: f64| {
            let mut inside = f;
            loop {
                let next = inside + direction * STEP;
                if next <= DOMAIN.0 || next >= DOMAIN.1 || self.at(next) <= 0.0 {
                    let mut outside = next.clamp(DOMAIN.0, DOMAIN.1);
                    for _ in 0..60 {
                        let middle = 0.5 * (inside + outside);
                        if self.at(middle) > 0.0 {
                            inside = middle;
                        } else {
                            outside = middle;
                        }
                    }
                    return inside;
                }
                inside = next;
            }
        };
        (edge(-1.0), edge(1.0))
    }
}

/// The coefficient curves a model reads.
fn curves(model: &CodeModel) -> Vec<Curve> {
    match model {
        CodeModel::Setra { class, .. } if setra::cases(*class).contains(&3) => {
            vec![Curve::SetraFirst, Curve::SetraSecond]
        }
        CodeModel::Setra { .. } => vec![Curve::SetraFirst],
        CodeModel::Hivoss { .. } => vec![Curve::Hivoss],
        CodeModel::UknaGroup { group, .. } => vec![Curve::Ukna(*group)],
        CodeModel::UknaCrowd { .. } => vec![Curve::Ukna(Group::Walkers)],
    }
}

/// The guide's numbers that do not depend on the mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Inputs {
    Setra(setra::Inputs),
    Hivoss(hivoss::Inputs),
    UknaGroup(ukna::GroupInputs),
    UknaCrowd(ukna::CrowdInputs),
}

/// The two modal frameworks a line is computed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Framework {
    /// φ = φ_w and M = M_w (the bending and factors methods).
    Bending,
    /// φ = φ_w + y φ_θ and M = M* (the coupled method).
    Coupled,
}

/// The mass of the deck in a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mass {
    /// The deck alone.
    Empty,
    /// The deck with the pedestrians' mass over the walkway.
    Loaded,
}

/// Where a UK NA group walks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WalkingLine {
    /// Along G.
    G,
    /// Along the walkway centreline.
    Centreline,
    /// Along the walkway edge on the A side.
    WalkwayEdgeA,
    /// Along the walkway edge on the C side.
    WalkwayEdgeC,
    /// The case's own `path`.
    Path(WalkPath),
}

/// One line of the sheet: one mode in one framework under one hypothesis and load case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadLine {
    /// Index into `Scenario::modes`.
    pub mode: usize,
    pub framework: Framework,
    pub mass: Mass,
    /// Sétra's load case 1, 2 or 3; `None` for the other guides.
    pub load_case: Option<u8>,
    /// UK NA walkers and joggers: the line walked.
    pub walking_line: Option<WalkingLine>,
    /// Whether the guide requires this line (Sétra Table 2.5; HIVOSS: the frequency is in the
    /// critical range, ψ > 0; UK NA: k(f_v) > 0): only required lines govern.
    pub required: bool,
    /// The frequency of the mode under this hypothesis, Hz (Rayleigh, f √(M/(M + ΔM))).
    pub frequency_hz: f64,
    /// The guide's coefficients of this line.
    #[serde(flatten)]
    pub terms: Terms,
    /// The load amplitude: Sétra p = F N_eq ψ/S (§2.5), HIVOSS p = P n′ ψ (§4.5.1) and UK NA
    /// w = 1.8 (F₀/A) k √(γN/λ) (NA.2.44.5(1)), in N/m²; for the UK NA moving force
    /// F = F₀ k √(1 + γ(N − 1)) (NA.2.44.4(1)), in N.
    pub load_amplitude: f64,
    /// Modal force amplitude, N: F* = p ∫∫|φ| dA for area loads, the load following the sign
    /// of φ (code-load-models.md, "Common modal model"); F max|φ| along the line for the
    /// moving force.
    pub modal_force: f64,
    /// Modal mass of the line, kg: M_w = Σ m φ_w² or M* = M_w + Σ J φ_θ², plus
    /// `added_modal_mass_kg`.
    pub modal_mass_kg: f64,
    /// The pedestrians' modal mass ΔM = ρ_p ∫∫φ² dA, kg (0 on the empty deck): Sétra §1.4,
    /// HIVOSS's 70 kg per pedestrian.
    pub added_modal_mass_kg: f64,
    /// Peak modal acceleration per unit ordinate, m/s²: the resonant steady state F*/(2ξM)
    /// for area loads, or the peak of the time-domain response to the moving force
    /// ([`harmonic`]).
    pub modal_accel: f64,
    /// The methods this framework gives (bending: bending and factors; coupled: coupled), per
    /// response section; with dampers on the deck, the structure's with them, each point at
    /// its worst forcing frequency in `forcing_band_hz` ([`damped`]).
    pub results: Vec<MethodResult>,
    /// With dampers on the deck: the guide's values on the bare structure (not with
    /// `comparison off`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub without: Option<Vec<MethodResult>>,
    /// With dampers on the deck: the band of forcing frequencies searched, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forcing_band_hz: Option<[f64; 2]>,
    /// With dampers on the deck: each damper's largest stroke and force under the line's load.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dampers: Vec<DamperLoad>,
}

/// A damper's largest stroke and force under a line's load in its framework, each at its own
/// worst forcing frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamperLoad {
    /// Index into `Scenario::dampers`.
    pub damper: usize,
    /// Stroke amplitude (relative displacement), m.
    pub stroke_m: f64,
    pub stroke_frequency_hz: f64,
    /// Force amplitude on the deck, N.
    pub force_n: f64,
    pub force_frequency_hz: f64,
}

/// The coefficients a guide applies in a line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Terms {
    Setra(setra::Terms),
    Hivoss(hivoss::Terms),
    UknaGroup(ukna::GroupTerms),
    UknaCrowd(ukna::CrowdTerms),
}

/// One method's accelerations at the points of one response section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodResult {
    pub method: Method,
    /// Index into `Analysis::responses`.
    pub response: usize,
    /// Index into `Deck::sections`.
    pub section: usize,
    /// Factors method: α_tors of Eq. (18) at the section.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha_tors: Option<Factor>,
    /// The moment arm d of Eq. (18), m (factors method).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arm: Option<f64>,
    pub points: Vec<PointAccel>,
}

/// The acceleration of one method at one point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointAccel {
    /// `A`, `G`, `C`, a named offset or a `point`.
    pub name: String,
    /// Eccentricity from G, m.
    pub e: f64,
    /// The ordinate the modal acceleration is scaled by: φ_w(z) for bending and factors,
    /// φ_w(z) + e φ_θ(z) for coupled.
    pub ordinate: f64,
    /// Factors method: α_pos(P) of Eq. (19).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha_pos: Option<Factor>,
    /// Peak acceleration, m/s².
    pub peak_accel: Accel,
    /// With dampers on the deck: the forcing frequency at which this peak occurs, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forcing_hz: Option<f64>,
}

/// An acceleration, or why the method has none.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Accel {
    Value(f64),
    Undefined { undefined: Undefined },
}

impl Accel {
    pub fn value(self) -> Option<f64> {
        match self {
            Accel::Value(v) => Some(v),
            Accel::Undefined { .. } => None,
        }
    }
}

/// The governing values of one method at one response section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Governing {
    pub method: Method,
    /// Index into `Analysis::responses`.
    pub response: usize,
    /// Index into `Deck::sections`.
    pub section: usize,
    pub points: Vec<GoverningPoint>,
}

/// The largest required acceleration at a point, and the line it comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoverningPoint {
    pub name: String,
    pub e: f64,
    /// m/s²; `None` when no line is required (or every required one is undefined).
    pub peak_accel: Option<f64>,
    /// Index into `Sheet::lines` of the governing line.
    pub line: Option<usize>,
    /// Required lines whose value is undefined (factors at a node of a mode): the governing
    /// value may be missing their contribution.
    pub undefined: Vec<usize>,
}

/// The sheets of every design-code case of the scenario, in case order.
pub fn sheets(scenario: &Scenario) -> Result<Vec<Sheet>, SolveError> {
    let context = Context::new(scenario);
    scenario
        .cases
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c {
            LoadCase::Code(code) => Some(context.sheet(Some(i), code)),
            _ => None,
        })
        .collect()
}

/// The sheet of one design-code case, `case` its index in `Scenario::cases` (`None` for a
/// rule set's own case).
pub fn sheet(
    scenario: &Scenario,
    case: Option<usize>,
    code: &CodeCase,
) -> Result<Sheet, SolveError> {
    Context::new(scenario).sheet(case, code)
}

/// What every case of a scenario shares: the walkway and each mode's integrals in both
/// frameworks.
pub(crate) struct Context<'a> {
    pub scenario: &'a Scenario,
    pub walkway: Walkway,
    /// The walkway area S, m².
    pub area: f64,
    /// The walkway centreline's offset from G per section, m.
    pub centreline: Vec<f64>,
    /// Per mode: bending, coupled (see [`Context::field`]).
    modes: Vec<[ModeField; 2]>,
    /// The scenario's dampers of mass, fixed to the deck.
    pub dampers: Vec<Fixed>,
}

/// One mode in one framework.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ModeField {
    pub field: FieldIntegrals,
    /// M_w or M*, kg.
    pub modal_mass: f64,
}

impl<'a> Context<'a> {
    pub fn new(scenario: &'a Scenario) -> Self {
        let deck = &scenario.deck;
        let walkway = Walkway::of(deck);
        let zeros = vec![0.0; deck.sections.len()];
        let modes = scenario
            .modes
            .iter()
            .map(|m| {
                [
                    ModeField {
                        field: field::integrals(deck, &walkway, &m.phi_w, &zeros),
                        modal_mass: m.modal_mass(deck),
                    },
                    ModeField {
                        field: field::integrals(deck, &walkway, &m.phi_w, &m.phi_theta),
                        modal_mass: m.coupled_modal_mass(deck),
                    },
                ]
            })
            .collect();
        let mut dampers = jobs::dampers(scenario);
        dampers.retain(|d| d.oscillator.mass > 0.0);
        Context {
            scenario,
            area: walkway.area(deck),
            centreline: walkway.centreline(),
            walkway,
            modes,
            dampers,
        }
    }

    pub fn deck(&self) -> &Deck {
        &self.scenario.deck
    }

    /// Mode `mode` in `framework`.
    pub fn field(&self, mode: usize, framework: Framework) -> &ModeField {
        let k = match framework {
            Framework::Bending => 0,
            Framework::Coupled => 1,
        };
        &self.modes[mode][k]
    }

    /// The frameworks the analysis methods need, in order.
    pub fn frameworks(&self) -> Vec<Framework> {
        let runs = |m| self.scenario.analysis.methods.contains(&m);
        let mut out = Vec::new();
        if runs(Method::Bending) || runs(Method::Factors) {
            out.push(Framework::Bending);
        }
        if runs(Method::Coupled) {
            out.push(Framework::Coupled);
        }
        out
    }

    fn sheet(&self, case: Option<usize>, code: &CodeCase) -> Result<Sheet, SolveError> {
        let (inputs, lines) = match &code.model {
            CodeModel::Setra { class, added_mass } => {
                let (i, l) = setra::lines(self, *class, *added_mass);
                (Inputs::Setra(i), l)
            }
            CodeModel::Hivoss { traffic } => {
                let (i, l) = hivoss::lines(self, *traffic);
                (Inputs::Hivoss(i), l)
            }
            CodeModel::UknaGroup { group, class, path } => {
                let (i, l) =
                    ukna::group_lines(self, *group, *class, path.as_ref()).map_err(|e| {
                        SolveError::Case {
                            case: code.name.clone(),
                            source: Box::new(e),
                        }
                    })?;
                (Inputs::UknaGroup(i), l)
            }
            CodeModel::UknaCrowd { class } => {
                let (i, l) = ukna::crowd_lines(self, *class);
                (Inputs::UknaCrowd(i), l)
            }
        };
        if let Some(bad) = lines.iter().find(|l| !line_is_finite(l)) {
            return Err(SolveError::Case {
                case: code.name.clone(),
                source: Box::new(SolveError::NonFinite {
                    mode: self.scenario.modes[bad.mode].name.clone(),
                }),
            });
        }
        let damped = !self.dampers.is_empty();
        let compared = damped && self.scenario.analysis.comparison;
        let without = compared.then(|| {
            governing(self.scenario, &lines, |l| {
                l.without.as_deref().unwrap_or(&l.results)
            })
        });
        Ok(Sheet {
            case,
            name: code.name.clone(),
            model: code.model.keyword(),
            class: code.model.class(),
            load_model: load_model(&code.model, &inputs),
            inputs,
            governing: governing(self.scenario, &lines, |l| &l.results),
            without,
            factors_not_applicable: (damped
                && self.scenario.analysis.methods.contains(&Method::Factors))
            .then_some(crate::solve::attached::FACTORS_DO_NOT_APPLY),
            curves: curves(&code.model),
            lines,
        })
    }
}

/// The load model of a case in words, citing the clause its formula comes from.
fn load_model(model: &CodeModel, inputs: &Inputs) -> String {
    match (model, inputs) {
        (CodeModel::Setra { class, .. }, Inputs::Setra(i)) => {
            let cases: Vec<String> = setra::cases(*class).iter().map(u8::to_string).collect();
            format!(
                "Sétra/AFGC (2006) §2.5 and Table 2.5, class {}: load cases {} (harmonic area load \
                 F·N_eq·ψ/S at the mode's frequency, d = {} ped/m²), empty deck and deck + {} kg/m²",
                class.name(),
                cases.join(", "),
                i.density,
                i.added_mass_per_area
            )
        }
        (CodeModel::Hivoss { traffic }, _) => format!(
            "HIVOSS (2008) §4.5.1, traffic class {}: harmonic area load P·n′·ψ at the mode's \
             frequency, + 70 kg per pedestrian where that exceeds 5 % of the modal mass",
            traffic.name()
        ),
        (CodeModel::UknaGroup { group, class, .. }, Inputs::UknaGroup(i)) => format!(
            "UK NA to BS EN 1991-2, NA.2.44.4, class {}: a group of {} {} as one pulsating force \
             F₀·k(f)·√(1 + γ(N − 1)) crossing at {} m/s, integrated in time",
            class.name(),
            i.group_size,
            match group {
                crate::model::Group::Walkers => "walkers",
                crate::model::Group::Joggers => "joggers",
            },
            i.speed
        ),
        (CodeModel::UknaCrowd { class }, _) => format!(
            "UK NA to BS EN 1991-2, NA.2.44.5, class {}: the crowd's steady-state area load \
             1.8·(F₀/A)·k(f)·√(γN/λ)",
            class.name()
        ),
        _ => model.written(),
    }
}

fn line_is_finite(l: &LoadLine) -> bool {
    [
        l.frequency_hz,
        l.load_amplitude,
        l.modal_force,
        l.modal_mass_kg,
        l.modal_accel,
    ]
    .iter()
    .all(|x| x.is_finite())
        && l.results
            .iter()
            .flat_map(|r| &r.points)
            .all(|p| p.peak_accel.value().is_none_or(f64::is_finite))
}

/// An area load line before the modal response: what the guide decides.
pub(crate) struct AreaLoad {
    pub mode: usize,
    pub framework: Framework,
    pub mass: Mass,
    pub load_case: Option<u8>,
    pub required: bool,
    pub frequency_hz: f64,
    pub terms: Terms,
    /// p, N/m².
    pub load_amplitude: f64,
    /// ΔM of the framework, kg.
    pub added_modal_mass_kg: f64,
    /// M*_h of the same hypothesis, kg (for the factors method).
    pub coupled_mass_kg: f64,
    /// The pedestrians' mass per walkway area of the hypothesis, kg/m² (0 on the empty
    /// deck): ΔM = this × ∫∫φ² dA, for every mode of the structure with dampers.
    pub added_per_area: f64,
    /// The guide's coefficient of the load case, whose positive band around the line's
    /// frequency is the forcing band with dampers.
    pub curve: Curve,
}

/// The frequency of a mode with ΔM added to M, Hz (Rayleigh quotient, shape unchanged); the
/// mode's own where the framework has no mass (a pure torsion mode seen by bending).
pub(crate) fn loaded_frequency(frequency: f64, modal_mass: f64, added: f64) -> f64 {
    if modal_mass + added > 0.0 {
        frequency * (modal_mass / (modal_mass + added)).sqrt()
    } else {
        frequency
    }
}

/// The resonant steady-state peak F*/(2ξM) per unit ordinate, m/s²; 0 where the framework
/// has no mass (its modal force is 0 too).
pub(crate) fn steady_state(modal_force: f64, damping: f64, modal_mass: f64) -> f64 {
    if modal_mass > 0.0 {
        modal_force / (2.0 * damping * modal_mass)
    } else {
        0.0
    }
}

impl Context<'_> {
    /// An area load over the walkway with the sign of φ everywhere (code-load-models.md,
    /// "Common modal model"): F* = p ∫∫|φ| dA and the resonant steady state F*/(2ξM) with
    /// M = M_w or M* plus ΔM; the factors method's d is the walkway centreline.
    pub fn area_line(&self, load: AreaLoad) -> LoadLine {
        let m = self.field(load.mode, load.framework);
        let damping = self.scenario.modes[load.mode].damping;
        let modal_force = load.load_amplitude.abs() * m.field.abs;
        let modal_mass = m.modal_mass + load.added_modal_mass_kg;
        let line = LoadLine {
            mode: load.mode,
            framework: load.framework,
            mass: load.mass,
            load_case: load.load_case,
            walking_line: None,
            required: load.required,
            frequency_hz: load.frequency_hz,
            terms: load.terms,
            load_amplitude: load.load_amplitude,
            modal_force,
            modal_mass_kg: modal_mass,
            added_modal_mass_kg: load.added_modal_mass_kg,
            modal_accel: steady_state(modal_force, damping, modal_mass),
            results: Vec::new(),
            without: None,
            forcing_band_hz: None,
            dampers: Vec::new(),
        };
        let line = self.finish(line, load.coupled_mass_kg, |z| self.centreline[z]);
        if self.dampers.is_empty() {
            line
        } else {
            self.damp(line, &load)
        }
    }

    /// The line with the dampers on the deck ([`damped`]): its results become the
    /// structure's with them, each point at its worst forcing frequency of the band, the
    /// guide's values move to `without`, and the factors method is left out (it does not
    /// apply with oscillators on the deck, [`crate::solve::attached::FACTORS_DO_NOT_APPLY`]).
    ///
    /// The guide's values are the closed form the line is built from, not a separate run of
    /// the bare structure, so `comparison off` saves nothing here; it drops them all the same,
    /// so that every report of that scenario has the one column "with".
    fn damp(&self, mut line: LoadLine, load: &AreaLoad) -> LoadLine {
        self.set_bare_aside(&mut line);
        // No load, no response: every value stays 0, at no particular frequency.
        if line.modal_force == 0.0 {
            return line;
        }
        let structure =
            damped::Structure::new(self, load.framework, load.added_per_area, &self.dampers);
        let band = load.curve.band(load.frequency_hz);
        let peaks = |outputs: &[damped::Output]| {
            structure.peaks(load.mode, band, load.frequency_hz, outputs)
        };
        for result in &mut line.results {
            let outputs: Vec<damped::Output> = (result.points.iter())
                .map(|p| {
                    damped::Output::Point(self.point_shape(load.framework, p.e, result.section))
                })
                .collect();
            for (p, peak) in result.points.iter_mut().zip(peaks(&outputs)) {
                p.peak_accel = Accel::Value(line.modal_force * peak.value);
                p.forcing_hz = Some(peak.frequency_hz);
            }
        }
        let outputs: Vec<damped::Output> = (0..self.dampers.len())
            .flat_map(|i| [damped::Output::Stroke(i), damped::Output::Force(i)])
            .collect();
        let found = peaks(&outputs);
        line.dampers = (found.chunks(2).enumerate())
            .map(|(i, pair)| DamperLoad {
                damper: self.damper_index(i),
                stroke_m: line.modal_force * pair[0].value,
                stroke_frequency_hz: pair[0].frequency_hz,
                force_n: line.modal_force * pair[1].value,
                force_frequency_hz: pair[1].frequency_hz,
            })
            .collect();
        line.forcing_band_hz = Some([band.0.min(load.frequency_hz), band.1.max(load.frequency_hz)]);
        line
    }

    /// The shape per scenario mode of the point at lateral offset `e` of section `z`: φ_w in
    /// the bending framework, φ_w + e φ_θ in the coupled one (Eq. 16–17).
    pub(crate) fn point_shape(&self, framework: Framework, e: f64, z: usize) -> Vec<f64> {
        (self.scenario.modes.iter())
            .map(|m| match framework {
                Framework::Bending => m.phi_w[z],
                Framework::Coupled => m.phi_w[z] + e * m.phi_theta[z],
            })
            .collect()
    }

    /// With dampers on the deck: the line's values so far, the guide's on the bare structure,
    /// go to `without` (unless `comparison off`), and the factors method is left out.
    pub(crate) fn set_bare_aside(&self, line: &mut LoadLine) {
        let bare = line.results.clone();
        line.results.retain(|r| r.method != Method::Factors);
        line.without = self.scenario.analysis.comparison.then_some(bare);
    }

    /// The index in `Scenario::dampers` of the `i`-th damper of mass.
    fn damper_index(&self, i: usize) -> usize {
        let name = &self.dampers[i].name;
        (self.scenario.dampers.iter())
            .position(|d| &d.name == name)
            .unwrap_or(i)
    }

    /// Completes a line with its methods at every response section; `arm(section)` is d of
    /// Eq. (18) there and `coupled_mass` the coupled modal mass M*_h of the same hypothesis,
    /// for the factors method.
    pub fn finish(
        &self,
        mut line: LoadLine,
        coupled_mass: f64,
        arm: impl Fn(usize) -> f64,
    ) -> LoadLine {
        let mode = &self.scenario.modes[line.mode];
        let methods: Vec<Method> = self
            .scenario
            .analysis
            .methods
            .iter()
            .copied()
            .filter(|m| match line.framework {
                Framework::Bending => *m != Method::Coupled,
                Framework::Coupled => *m == Method::Coupled,
            })
            .collect();
        let mut results = Vec::new();
        for (r, response) in self.scenario.analysis.responses.iter().enumerate() {
            for &method in &methods {
                let d = arm(response.section);
                results.push(method_result(
                    &line,
                    mode,
                    method,
                    r,
                    response,
                    d,
                    coupled_mass,
                ));
            }
        }
        line.results = results;
        line
    }
}

/// One method's accelerations at the points of response `r`; `d` and `coupled_mass` are the
/// factors method's arm and M*_h.
fn method_result(
    line: &LoadLine,
    mode: &Mode,
    method: Method,
    r: usize,
    response: &Response,
    d: f64,
    coupled_mass: f64,
) -> MethodResult {
    let z = response.section;
    let (w, theta) = (mode.phi_w[z], mode.phi_theta[z]);
    let a = line.modal_accel;
    let point = |p: &crate::model::Point, ordinate: f64, alpha_pos, peak_accel| PointAccel {
        name: p.name.clone(),
        e: p.e,
        ordinate,
        alpha_pos,
        peak_accel,
        forcing_hz: None,
    };
    match method {
        Method::Bending | Method::Coupled => MethodResult {
            method,
            response: r,
            section: z,
            alpha_tors: None,
            arm: None,
            points: response
                .points
                .iter()
                .map(|p| {
                    let ordinate = if method == Method::Coupled {
                        w + p.e * theta
                    } else {
                        w
                    };
                    point(p, ordinate, None, Accel::Value(a * ordinate.abs()))
                })
                .collect(),
        },
        Method::Factors => {
            let scale = mode.phi_w.iter().fold(0.0f64, |m, p| m.max(p.abs()));
            let undefined = if scale == 0.0 {
                Some(Undefined::PureTorsion)
            } else if w.abs() <= NODE_FRACTION * scale {
                Some(Undefined::NodeAtSection)
            } else {
                None
            };
            // φ_θ/φ_w at the section, or why it has no value. With no load there is
            // nothing to scale: every method gives 0.
            let ratio = match undefined {
                Some(_) if line.load_amplitude == 0.0 => Ok(0.0),
                Some(undefined) => Err(undefined),
                None => Ok(theta / w),
            };
            let factor = |value: Result<f64, Undefined>| match value {
                Ok(v) => Factor::Value(v),
                Err(undefined) => Factor::Undefined { undefined },
            };
            // Eq. (18) with the hypothesis' masses: (1 + φ_θ/φ_w d) M_w,h / M*_h.
            let tors = ratio.map(|r| (1.0 + r * d) * line.modal_mass_kg / coupled_mass);
            let points = response
                .points
                .iter()
                .map(|p| {
                    // Eq. (19): α_pos = 1 + φ_θ/φ_w e.
                    let pos = ratio.map(|r| 1.0 + r * p.e);
                    // A peak is a magnitude: |α_tors α_pos| (α_tors < 0 where 1 + φ_θ/φ_w d < 0).
                    let accel = match tors.and_then(|t| pos.map(|q| (t * q).abs())) {
                        Ok(scale) => Accel::Value(a * w.abs() * scale),
                        Err(undefined) => Accel::Undefined { undefined },
                    };
                    point(p, w, Some(factor(pos)), accel)
                })
                .collect();
            let alpha_tors = factor(tors);
            MethodResult {
                method,
                response: r,
                section: z,
                alpha_tors: Some(alpha_tors),
                arm: Some(d),
                points,
            }
        }
    }
}

/// The largest required value per method, response and point, of the `results` of each line;
/// a method that no line gives (the factors with dampers) has none.
fn governing<'l>(
    scenario: &Scenario,
    lines: &'l [LoadLine],
    results: impl Fn(&'l LoadLine) -> &'l [MethodResult],
) -> Vec<Governing> {
    let mut out = Vec::new();
    for (r, response) in scenario.analysis.responses.iter().enumerate() {
        for &method in &scenario.analysis.methods {
            // The factors are left out of the lines with dampers on the deck.
            let given = |l: &'l LoadLine| results(l).iter().any(|x| x.method == method);
            if !lines.is_empty() && !lines.iter().any(given) {
                continue;
            }
            let points = response
                .points
                .iter()
                .enumerate()
                .map(|(p, point)| {
                    let mut best: Option<(f64, usize)> = None;
                    let mut undefined = Vec::new();
                    for (i, line) in lines.iter().enumerate().filter(|(_, l)| l.required) {
                        let Some(result) = results(line)
                            .iter()
                            .find(|x| x.method == method && x.response == r)
                        else {
                            continue;
                        };
                        match result.points[p].peak_accel {
                            Accel::Value(v) => {
                                if best.is_none_or(|(b, _)| v > b) {
                                    best = Some((v, i));
                                }
                            }
                            Accel::Undefined { .. } => undefined.push(i),
                        }
                    }
                    GoverningPoint {
                        name: point.name.clone(),
                        e: point.e,
                        peak_accel: best.map(|b| b.0),
                        line: best.map(|b| b.1),
                        undefined,
                    }
                })
                .collect();
            out.push(Governing {
                method,
                response: r,
                section: response.section,
                points,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests;
