//! The [`Report`]: everything a reader needs, rounded, in the JSON contract's shape.
//! Every renderer reads only this.

use serde::Serialize;

use super::ordered::Ordered;
use crate::assess::outcome::{Governing, Outcome};
use crate::solve::results::{FrequencyResponse, SpeedAtDensity, Stats};
use crate::vocab::{Method, Metric, Op, Stat};

/// Version of the JSON contract; bump it on any breaking change.
pub const SCHEMA: u32 = 1;

/// A whole report (JSON `schema` 1, documented in the README).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub schema: u32,
    /// The scenario's file stem, e.g. `bumerang-synthetic`.
    pub scenario: String,
    pub title: String,
    /// Implausible input (W1xx), each where it was written; the run ran regardless.
    pub warnings: Vec<WarningReport>,
    pub modes: Vec<ModeReport>,
    /// The tuned mass dampers on the deck (absent without dampers).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dampers: Vec<DamperSpec>,
    /// With `comparison off` and something attached: that the bare structure was not run,
    /// so the cases' `attached` hold no `without` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison_not_run: Option<String>,
    pub cases: Vec<CaseReport>,
    pub checks: Vec<CheckReport>,
    pub findings: Vec<FindingReport>,
    pub verdict: VerdictReport,
    /// The parameter study (`vary` lines), when there is one: the cases above are its nominal
    /// variant, the checks and findings each at its governing variant, the verdict the worst
    /// over the variants.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub variation: Option<VariationReport>,
    /// What the calculation rests on: version, inputs and their hashes, steps, seeds, runs,
    /// load models and their sources.
    pub provenance: Provenance,
    /// Deck geometry for plots; not part of the JSON contract.
    #[serde(skip)]
    pub deck: DeckGeometry,
    /// Weidmann's speed–density law up to the densest crowd studied (empty without crowds),
    /// for plots; not part of the JSON contract.
    #[serde(skip)]
    pub weidmann_curve: Vec<SpeedAtDensity>,
    /// The structure's frequency-response functions with and without the dampers (empty
    /// without dampers), for plots; not part of the JSON contract.
    #[serde(skip)]
    pub frf: Vec<FrequencyResponse>,
}

/// A tuned mass damper as the scenario gives or derives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DamperSpec {
    pub name: String,
    pub section: String,
    /// Offset from G, m, towards C.
    pub offset_m: f64,
    pub mass_kg: f64,
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    /// How mass, frequency and damping were derived, when they were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tuning: Option<TuningReport>,
}

/// `tuning den-hartog for MODE mass ratio μ`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuningReport {
    /// `den-hartog`.
    pub rule: &'static str,
    pub mode: String,
    pub mass_ratio: f64,
    /// The mode's effective mass at the damper, M*/ψ², kg.
    pub effective_mass_kg: f64,
}

/// The walking-human model of a case's human–structure interaction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InteractionReport {
    /// `shahabpoor-2016`.
    pub model: &'static str,
    pub source: &'static str,
    pub validity: &'static str,
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    /// Whether frequency and damping lie in the model's identified ranges.
    pub within_identified_range: bool,
}

/// What the dampers and the walkers' bodies changed: the same case without them, and what
/// they did. Walkers give numbers, crowds statistics over the runs of a density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttachedReport<V> {
    /// The responses on the bare structure, in the shape of the case's `results`; absent
    /// with `comparison off`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub without: Option<Vec<MethodReport<V>>>,
    /// Why the factor method is not among the results with oscillators, when it was asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub factors_not_applicable: Option<String>,
    /// Each damper's largest stroke (relative displacement) and force, per framework.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dampers: Vec<OscillatorReport<V>>,
    /// The walkers' bodies' largest stroke and contact force over every body, per framework.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<OscillatorReport<V>>,
    /// The modes of the occupied structure (dampers, and bodies at their mean places).
    pub effective_modes: Vec<EffectiveModeReport<V>>,
}

/// An oscillator's largest stroke and force in one framework.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OscillatorReport<V> {
    /// The damper's name; `bodies` for the walkers' bodies.
    pub name: String,
    pub method: Method,
    pub stroke_m: V,
    pub force_n: V,
}

/// A mode of the structure with what is attached to it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EffectiveModeReport<V> {
    pub mode: String,
    pub method: Method,
    pub frequency_hz: V,
    pub damping_ratio: V,
}

/// Everything a checker needs to reproduce the report and know what it rests on. It holds
/// no time stamp, so that the same input gives the same bytes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Provenance {
    /// The version of fbs that computed the report.
    pub fbs_version: String,
    /// `git describe` of the source fbs was built from (`-modified` when it had uncommitted
    /// changes); absent when it was not built from a git checkout.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub git_commit: Option<String>,
    /// Every file read: the scenario first, then each imported table, with its SHA-256.
    pub inputs: Vec<InputFile>,
    /// The integration time step used, s: the analysis's, shortened for the highest mode.
    pub time_step_s: f64,
    /// The Social Force Model's time step, s, when there are crowds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sfm_step_s: Option<f64>,
    /// Per crowd case: its seed and the Monte Carlo runs asked for and run.
    pub crowds: Vec<CrowdProvenance>,
    /// The load models used, each with its source.
    pub load_models: Vec<LoadModelReport>,
    /// The full reference of every source named in the report, in `docs/references.md`'s order.
    pub references: Vec<ReferenceReport>,
}

impl Provenance {
    /// `fbs 0.1.0 (git 8ddbd85a1b2c)`.
    pub fn built(&self) -> String {
        match &self.git_commit {
            Some(c) => format!("fbs {} (git {c})", self.fbs_version),
            None => format!("fbs {}", self.fbs_version),
        }
    }

    /// `time step 5 ms; Social Force step 50 ms`.
    pub fn steps(&self) -> String {
        let ms = |s: f64| {
            let text = format!("{:.3}", s * 1000.0);
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        };
        match self.sfm_step_s {
            Some(sfm) => format!(
                "time step {} ms; Social Force step {} ms",
                ms(self.time_step_s),
                ms(sfm)
            ),
            None => format!("time step {} ms", ms(self.time_step_s)),
        }
    }
}

impl CrowdProvenance {
    /// `crowd flow: seed 7, 3 densities × 150 runs` (with `, cut from 150 by --runs`).
    pub fn describe(&self) -> String {
        let densities = if self.densities == 1 {
            "1 density".to_owned()
        } else {
            format!("{} densities", self.densities)
        };
        let cut = if self.capped_by_runs_option {
            format!(" (cut from {} by --runs)", self.runs_requested)
        } else {
            String::new()
        };
        format!(
            "crowd {}: seed {}, {densities} × {} runs{cut}",
            self.case, self.seed, self.runs_run
        )
    }
}

/// A file the report was computed from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputFile {
    /// As the command line named it (imports: relative to it).
    pub file: String,
    /// SHA-256 of its bytes, lowercase hex, as `sha256sum` prints it.
    pub sha256: String,
}

/// A crowd case's random sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrowdProvenance {
    pub case: String,
    /// The seed of the case's random streams (one per density and run derives from it).
    pub seed: u64,
    /// Densities studied.
    pub densities: usize,
    /// Runs per density the scenario asks for.
    pub runs_requested: u32,
    /// Runs per density actually run.
    pub runs_run: u32,
    /// Whether `fbs run --runs` cut the study short.
    pub capped_by_runs_option: bool,
}

/// A load model, by what it models and the short key of its source.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadModelReport {
    pub model: &'static str,
    pub source: &'static str,
}

/// A cited work.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceReport {
    pub key: &'static str,
    pub full: &'static str,
}

/// A warning about the input, where it was written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WarningReport {
    /// The stable code, `W102`.
    pub code: String,
    pub message: String,
    /// The file (the scenario or an imported table) as the command line named it, and the
    /// 1-based line and column of the value.
    pub file: String,
    pub line: usize,
    pub column: usize,
    /// What to check or write instead.
    pub help: String,
}

impl WarningReport {
    /// `file:line:column`.
    pub fn place(&self) -> String {
        format!("{}:{}:{}", self.file, self.line, self.column)
    }
}

/// The deck in plan, for plots.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DeckGeometry {
    pub sections: Vec<SectionGeometry>,
    pub responses: Vec<ResponseGeometry>,
}

/// A deck section in plan.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionGeometry {
    pub name: String,
    /// Station along the walking axis, m.
    pub station: f64,
    /// Offsets of edges A and C from G, m.
    pub a: f64,
    pub c: f64,
}

/// A response section in plan: its points with their eccentricity from G, m.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseGeometry {
    /// The deck section's name.
    pub section: String,
    /// Its station, m.
    pub station: f64,
    pub points: Ordered<f64>,
}

/// A mode with its modal masses for the shapes as given (Eq. 3 and 13).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeReport {
    pub name: String,
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    pub modal_mass_kg: f64,
    pub modal_mass_coupled_kg: f64,
    /// φ_w and φ_θ per deck section, for plots; not part of the JSON contract.
    #[serde(skip)]
    pub phi_w: Vec<f64>,
    #[serde(skip)]
    pub phi_theta: Vec<f64>,
}

/// One load case result; a sweep gives one per offset.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind")]
pub enum CaseReport {
    #[serde(rename = "pedestrian")]
    Pedestrian(WalkerReport),
    #[serde(rename = "crowd")]
    Crowd(CrowdReport),
    #[serde(rename = "code")]
    Code(CodeReport),
}

/// A design-code load case's calculation sheet: the governing values, then every line (mode,
/// mass hypothesis, load case, walking line) as the guide computes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodeReport {
    /// The case's name; a rule set's own case is named as written, `setra class I`.
    pub case: String,
    /// Whether the scenario declares the case; `false` for the guide's own case that `rules
    /// setra { class … }` or `rules hivoss { traffic … }` computes.
    pub declared: bool,
    /// `setra`, `hivoss`, `ukna-walkers`, `ukna-joggers` or `ukna-crowd`.
    pub model: &'static str,
    pub class: &'static str,
    /// The load model in words with its clause, e.g. `Sétra/AFGC 2006 §2.5, class I …`.
    pub load_model: String,
    /// The guide's numbers that hold for every line (d, S, N, …).
    pub inputs: serde_json::Map<String, serde_json::Value>,
    /// The governing peak acceleration per method and section: the largest over modes,
    /// hypotheses and required lines.
    pub results: Vec<CodeMethodReport>,
    /// With dampers on the deck: the governing values of the guide's sheet on the bare
    /// structure (`results` are the structure's with the dampers).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub without: Option<Vec<CodeMethodReport>>,
    /// With dampers on the deck, why `results` leave out the factor method.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub factors_not_applicable: Option<String>,
    pub loads: Vec<CodeLoadReport>,
    /// The guide's coefficient against frequency (label, (f, value) points), for the chart;
    /// not part of the JSON contract.
    #[serde(skip)]
    pub curves: Vec<(String, Vec<(f64, f64)>)>,
}

/// One line of a code case's sheet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodeLoadReport {
    pub mode: String,
    /// `bending` (φ_w, M_w: the bending and factors methods) or `coupled` (φ, M*).
    pub framework: &'static str,
    /// `empty` or `loaded`.
    pub mass: &'static str,
    /// Sétra's load case 1, 2 or 3; `null` for the other guides.
    pub load_case: Option<u8>,
    /// UK NA walkers and joggers: the line walked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walking_line: Option<String>,
    pub required: bool,
    pub frequency_hz: f64,
    /// The guide's coefficients of the line (Sétra range, ψ, N_eq; HIVOSS ψ, n′; UK NA k, γ,
    /// S_eff or λ).
    #[serde(flatten)]
    pub terms: serde_json::Map<String, serde_json::Value>,
    /// N/m² for area loads, N for the UK NA moving force.
    pub load_amplitude: f64,
    pub modal_force_n: f64,
    pub modal_mass_kg: f64,
    pub added_modal_mass_kg: f64,
    /// With dampers on the deck, the structure's with them, each point at its worst forcing
    /// frequency in `forcing_band_hz`.
    pub results: Vec<CodeMethodReport>,
    /// With dampers on the deck: the guide's values on the bare structure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub without: Option<Vec<CodeMethodReport>>,
    /// With dampers on the deck: the forcing frequencies searched, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forcing_band_hz: Option<[f64; 2]>,
    /// With dampers on the deck: each damper's largest stroke and force under this load.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dampers: Vec<CodeDamperReport>,
}

/// A damper's largest stroke and force under a code line's load, each at its own worst
/// forcing frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodeDamperReport {
    pub name: String,
    pub stroke_m: f64,
    pub stroke_frequency_hz: f64,
    pub force_n: f64,
    pub force_frequency_hz: f64,
}

/// One method's peak accelerations at the points of one section, for a code case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodeMethodReport {
    pub method: Method,
    pub section: String,
    pub points: Ordered<CodePointReport>,
}

/// A code case's peak acceleration at one point; `null` where it has none (no required line,
/// or the factors undefined at a node of a mode), with the reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodePointReport {
    pub e_m: f64,
    pub peak_accel: Option<f64>,
    /// In the governing results: the index into `loads` of the line that governs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// With dampers on the deck, in a line's results: the forcing frequency of this peak, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forcing_hz: Option<f64>,
}

/// A single walker's crossing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkerReport {
    /// The load case's name.
    pub case: String,
    /// The path offset from G for offset paths and sweeps, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset_m: Option<f64>,
    pub pacing_hz: f64,
    pub step_length_m: f64,
    /// The pacing frequency is outside Li et al.'s 1.6–2.4 Hz and the DLF lines were
    /// extrapolated.
    pub dlf_extrapolated: bool,
    pub factors: Vec<FactorReport>,
    pub results: Vec<MethodReport<f64>>,
    /// Acceleration time histories for plots; not part of the JSON contract.
    #[serde(skip)]
    pub histories: Vec<History>,
    /// Peak accelerations across each response section, for d–e maps; not in the JSON.
    #[serde(skip)]
    pub profiles: Vec<ProfileReport>,
    /// The walker's body on the deck (human–structure interaction), if it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interaction: Option<InteractionReport>,
    /// With dampers or interaction: the crossing without them, and what they did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attached: Option<AttachedReport<f64>>,
}

impl WalkerReport {
    /// `subject_65`, or `subject_65 @ +0.50 m` for sweeps and offset paths.
    pub fn label(&self) -> String {
        match self.offset_m {
            Some(d) => format!(
                "{} @ {} m",
                self.case,
                super::numbers::signed(d, 2, super::numbers::Minus::Hyphen)
            ),
            None => self.case.clone(),
        }
    }
}

/// Peak acceleration over eccentricity at one response section (node samples, for plots).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileReport {
    pub section: String,
    /// Eccentricities from G, m, from A to C.
    pub e: Vec<f64>,
    /// Bending-only peak (the same at every e), if bending ran.
    pub bending: Option<f64>,
    /// Coupled peak at each e, if coupled ran.
    pub coupled: Option<Vec<f64>>,
}

/// The multiplication factors of Section 5 for one response section and mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FactorReport {
    pub section: String,
    pub mode: String,
    /// α_tors (Eq. 18); `null` where undefined.
    pub alpha_tors: Option<f64>,
    /// α_pos(H) per point (Eq. 19); empty where undefined.
    pub alpha_pos: Ordered<f64>,
    /// Why the factors are undefined (φ_w = 0 at the section), if they are.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub undefined: Option<&'static str>,
}

/// One method's responses at one section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodReport<V> {
    pub method: Method,
    pub section: String,
    pub points: Ordered<PointReport<V>>,
    /// Modes this method leaves out here and why (bending: pure torsion modes; factors:
    /// modes whose factors are undefined at the section). A point's values are `null` when
    /// every mode is left out.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub excluded_modes: Vec<ExcludedMode>,
}

/// A mode a method leaves out at a section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExcludedMode {
    pub mode: String,
    pub reason: &'static str,
}

/// The metrics at one point, SI units. Walkers give numbers, crowds statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointReport<V> {
    /// Eccentricity from G, m.
    pub e_m: f64,
    pub peak_accel: Option<V>,
    pub rms_accel: Option<V>,
    pub peak_velocity: Option<V>,
    pub peak_displacement: Option<V>,
    /// For the factor method: (factors − coupled) / coupled of the peak acceleration (of its
    /// mean for crowds), as the paper's Tables 4–6.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_accel_vs_coupled: Option<f64>,
}

/// An acceleration history at one point for one method (walkers), for plots.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    pub method: Method,
    pub section: String,
    pub point: String,
    /// Sample times, s, and accelerations, m/s².
    pub time: Vec<f64>,
    pub accel: Vec<f64>,
}

/// A crowd case: one entry per density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrowdReport {
    pub case: String,
    pub runs: u32,
    /// The factors with d = offset of the deck centreline from G (the equivalent arm).
    pub factors: Vec<FactorReport>,
    /// Every pedestrian's body on the deck (human–structure interaction), if it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interaction: Option<InteractionReport>,
    pub densities: Vec<DensityReport>,
}

/// The Monte Carlo statistics at one density.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensityReport {
    pub density_ped_m2: f64,
    pub n_pedestrians: usize,
    /// Realisations left out of the statistics because they diverged (absent when none): the
    /// checks on this density are inconclusive.
    #[serde(skip_serializing_if = "is_zero")]
    pub diverged_runs: usize,
    pub mean_speed_m_s: f64,
    pub weidmann_speed_m_s: f64,
    pub mean_pacing_hz: f64,
    pub results: Vec<MethodReport<Stats>>,
    /// With dampers or interaction: the same crowds without them, and what they did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attached: Option<AttachedReport<Stats>>,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl DensityReport {
    /// Every method, section and point with results, in report order: the columns of a
    /// crowd table.
    pub fn columns(&self) -> Vec<Column<'_>> {
        self.results
            .iter()
            .flat_map(|r| {
                r.points.iter().map(move |(point, _)| Column {
                    method: r.method,
                    section: &r.section,
                    point,
                })
            })
            .collect()
    }
}

/// One method's values at one point of one section: a column of a crowd table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column<'a> {
    pub method: Method,
    pub section: &'a str,
    pub point: &'a str,
}

/// A user check's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    pub name: String,
    pub outcome: Outcome,
    /// The statistic for crowd values (`mean` unless written).
    pub stat: Stat,
    pub metric: Metric,
    pub op: Op,
    pub value: Option<f64>,
    pub limit: f64,
    /// The SI unit of value and limit.
    pub unit: &'static str,
    pub margin_percent: Option<f64>,
    pub governing: Option<Governing>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Present when the limit lies inside the 95 % confidence interval of a crowd statistic
    /// the check holds against it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub marginal: Option<MarginalReport>,
    /// The values the check looks at, for drawing its limit; not part of the JSON contract.
    #[serde(skip)]
    pub scope: CheckScope,
}

impl CheckReport {
    /// Where the governing value was found, or why there is none.
    pub fn place(&self) -> String {
        match (&self.governing, &self.reason) {
            (Some(g), _) => g.describe(),
            (None, Some(reason)) => reason.clone(),
            (None, None) => String::new(),
        }
    }
}

/// A check whose outcome could turn with another Monte Carlo sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginalReport {
    /// The statistic there and its 95 % confidence interval.
    pub value: f64,
    pub ci_low: f64,
    pub ci_high: f64,
    /// Runs per density the interval rests on.
    pub runs: usize,
    /// Runs per density that would clear the limit at the spread observed (absent when the
    /// value equals the limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub runs_to_resolve: Option<usize>,
    /// Where, when it is not the governing place.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<Governing>,
}

impl MarginalReport {
    /// `marginal: the limit lies inside the 95 % CI 0.91 to 1.08 m/s² over 5 runs; about 23 runs
    /// would resolve it` (with ` at …` when not at the governing place).
    pub fn describe(&self, unit: &str) -> String {
        let at = self
            .at
            .as_ref()
            .map_or(String::new(), |g| format!(" at {}", g.describe()));
        let resolve = self.runs_to_resolve.map_or(String::new(), |n| {
            format!("; about {n} runs per density would resolve it")
        });
        format!(
            "marginal: the limit lies inside the 95 % CI {} to {} {unit}{at} over {} runs{resolve}",
            if self.ci_low < 0.0 {
                super::numbers::clipped_low(self.ci_low)
            } else {
                super::numbers::sig(self.ci_low, 3)
            },
            super::numbers::sig(self.ci_high, 3),
            self.runs
        )
    }
}

/// Where a check applies: the values it holds against its limit.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckScope {
    /// The response point's name.
    pub point: String,
    /// The response sections it looks at, by name.
    pub sections: Vec<String>,
    /// The load cases it looks at, by name.
    pub cases: Vec<String>,
    /// The method whose results it reads.
    pub method: Method,
}

/// A design-code rule finding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FindingReport {
    pub code: &'static str,
    pub set: &'static str,
    pub outcome: Outcome,
    pub message: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<f64>,
    /// The metric that `value` and `limit` measure (`peak_accel`), when there are any; not
    /// part of the JSON contract.
    #[serde(skip)]
    pub metric: Option<Metric>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub governing: Option<Governing>,
    /// Present when the limit lies inside the 95 % confidence interval of the crowd's mean
    /// peak the rule holds against it, as for a check.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub marginal: Option<MarginalReport>,
}

impl FindingReport {
    /// ` (where the governing value was found)`, or nothing: the tail of the finding's message.
    pub fn place_suffix(&self) -> String {
        self.governing
            .as_ref()
            .map_or(String::new(), |g| format!(" ({})", g.describe()))
    }
}

/// The verdict and the checks and rule codes that decided it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerdictReport {
    /// `pass`, `fail` or `inconclusive`.
    pub outcome: Outcome,
    pub reasons: Vec<String>,
    /// The checks whose limit lies inside a Monte Carlo confidence interval: the verdict
    /// could turn with another random sample.
    pub marginal: Vec<String>,
}

/// A parameter study: its parameters and variants, each response per variant, and each
/// check's value per variant with the one that governs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariationReport {
    /// The `vary` lines, in the order written (the first varies slowest).
    pub parameters: Vec<ParameterReport>,
    /// The variant where every parameter has the scenario's own value.
    pub nominal: usize,
    pub variants: Vec<VariantReport>,
    /// Every response point and method of every load case, per variant.
    pub responses: Vec<VariedResponse>,
    /// Every check, per variant.
    pub checks: Vec<VariedCheck>,
}

/// One varied parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParameterReport {
    /// `frequency of V2`, `damping of V2`, `mass of deck`.
    pub parameter: String,
    /// The unit of `values`: `Hz`, `ratio` (damping) or `factor` (deck mass).
    pub unit: &'static str,
    pub nominal: f64,
    pub values: Vec<f64>,
}

/// One variant of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariantReport {
    pub index: usize,
    /// The value of each parameter, in the order of `parameters`.
    pub values: Vec<f64>,
    /// The values in words: `frequency of V2 3.042 Hz (−10 %)`.
    pub label: String,
    /// Each parameter's value in words (`3.042 Hz (−10 %)`), for tables; not in the JSON.
    #[serde(skip)]
    pub shown: Vec<String>,
    pub nominal: bool,
    /// The verdict of this variant alone.
    pub verdict: Outcome,
}

/// One response per variant: a load case's peak acceleration at a point by a method (a
/// walker sweep's largest over its offsets, a crowd's largest mean over its densities, a
/// code case's governing value).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariedResponse {
    pub case: String,
    pub method: Method,
    pub section: String,
    pub point: String,
    pub metric: Metric,
    /// `mean` for a crowd: the statistic over its realisations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stat: Option<Stat>,
    /// Per variant; `null` where the method has no value.
    pub values: Vec<Option<f64>>,
    /// The variant with the largest value.
    pub governing: Option<usize>,
    /// The checks on this metric, point and method that hold this case.
    pub limits: Vec<LimitReport>,
}

/// A check's limit beside a response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitReport {
    pub check: String,
    pub stat: Stat,
    pub op: Op,
    pub limit: f64,
}

/// A check per variant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariedCheck {
    pub check: String,
    pub op: Op,
    pub limit: f64,
    pub unit: &'static str,
    pub values: Vec<Option<f64>>,
    pub margins_percent: Vec<Option<f64>>,
    pub outcomes: Vec<Outcome>,
    /// The variant whose result is the check's result.
    pub governing: usize,
}
