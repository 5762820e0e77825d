//! What the solver hands on: the typed results that assessment reads and the report renders.
//!
//! Plain data in SI units, indexed into the checked scenario (cases, modes, response
//! sections, deck sections). Everything a report shows is here already computed — the
//! metrics at each point, the factors, every point's acceleration history, the peak across
//! each response section, the crowd statistics and Weidmann's law beside them — so no later
//! stage needs the solver's internals or does any physics.
//!
//! One hierarchy serves walkers and crowds: a [`MethodResult`] of one method at one response
//! section holds a [`PointResult`] per point, whose values are numbers for a walker (and for
//! one crowd realisation) and [`Stats`] over the realisations for a crowd density.

use serde::{Deserialize, Serialize};

pub use super::code::{
    Accel, Curve, Framework, Governing as CodeGoverning, GoverningPoint, Inputs as CodeInputs,
    LoadLine, Mass, MethodResult as CodeMethodResult, PointAccel, Sheet, Terms, WalkingLine,
};
pub use super::crowd_study::stats::{Interval, Stats, Uncertainty};
pub use super::load::footfall::Dlf;
pub use crate::plan::WalkPath;
use crate::vocab::{Method, Metric};

/// What a run produced, in job order: one per walker job, one per crowd case (its
/// realisations merged), then one sheet per design-code case.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum JobResult {
    /// A `pedestrian` load case (`kind: "pedestrian"`).
    #[serde(rename = "pedestrian")]
    Walker(WalkerResult),
    /// A `crowd` load case (`kind: "crowd"`): statistics per density.
    #[serde(rename = "crowd")]
    Crowd(CrowdResult),
    /// A design-code load case (`kind: "code"`), declared or a rule set's own: the
    /// calculation sheet of every mode.
    #[serde(rename = "code")]
    Code(Sheet),
}

/// One walker's crossing and its response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WalkerResult {
    /// Index into `Scenario::cases`.
    pub case: usize,
    /// The load case's name.
    pub name: String,
    /// The path offset of this job when the case is a sweep, m.
    pub offset: Option<f64>,
    /// The path walked.
    pub path: WalkPath,
    /// Pacing frequency f_s, Hz (Eq. 5 or as given).
    pub pacing: f64,
    /// Step length l_s = v_s / f_s, m.
    pub step_length: f64,
    /// Step period T, s.
    pub period: f64,
    /// Contact time T_c, s.
    pub contact: f64,
    /// DLF_1 … DLF_5 and whether Table 1 was extrapolated.
    pub dlf: Dlf,
    /// Number of footfalls on the deck.
    pub footfalls: usize,
    /// Record length, s.
    pub duration: f64,
    pub analysed: Analysed,
    /// The acceleration history at every point of every method, when the run recorded this
    /// job's (see [`crate::solve::Record`]): the metrics are the same either way.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub histories: Option<Histories>,
    /// The peak acceleration across each response section, from edge A to edge C.
    pub profiles: Vec<Profile>,
    /// With dampers or the walker's body on the deck: the same crossing without them, and
    /// what they did (`analysed` and the histories are then the response with them).
    pub attached: Option<Box<AttachedResult<f64>>>,
}

/// What oscillators attached to the deck (dampers, walkers' bodies) changed in one job, or
/// in one crowd density (`V = Stats` over its realisations).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttachedResult<V> {
    /// The methods' results on the bare structure, as the job's results would be without
    /// dampers and interaction (the factor method included when the analysis asks for it);
    /// `None` when the analysis says `comparison off` and the bare structure is not run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub without: Option<Vec<MethodResult<V>>>,
    /// Why the factor method is missing from the results with oscillators, when the
    /// analysis asked for it.
    pub factors_dropped: Option<String>,
    /// Each damper's largest stroke and force, per framework that ran.
    pub dampers: Vec<DamperPeaks<V>>,
    /// The walkers' bodies' largest stroke and contact force (beyond the footfall force),
    /// over every body, per framework that ran; empty without interaction.
    pub bodies: Vec<Peaks<V>>,
    /// Each mode of the occupied structure (dampers, and the bodies at their time-averaged
    /// places), per framework that ran.
    pub effective: Vec<EffectiveMode<V>>,
}

/// A damper's largest stroke (its mass's displacement relative to the deck) and force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DamperPeaks<V> {
    /// Index into `Scenario::dampers`.
    pub damper: usize,
    #[serde(flatten)]
    pub peaks: Peaks<V>,
}

/// The largest stroke, m, and force, N, of attached oscillators in one framework.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Peaks<V> {
    /// `bending` or `coupled`.
    pub method: Method,
    #[serde(rename = "stroke_m")]
    pub stroke: V,
    #[serde(rename = "force_n")]
    pub force: V,
}

/// A mode of the structure with its attached oscillators: the vibration mode in which the
/// scenario's mode takes the largest share.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EffectiveMode<V> {
    /// Index into `Scenario::modes`.
    pub mode: usize,
    /// `bending` or `coupled`.
    pub method: Method,
    #[serde(rename = "frequency_hz")]
    pub frequency: V,
    /// Damping ratio.
    pub damping: V,
}

/// What the frameworks give for one excitation at the response points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Analysed {
    /// The largest integration step used, s.
    pub max_step: f64,
    /// Multiplication factors per response section (present whenever `factors` ran).
    pub factors: Vec<SectionFactors>,
    /// Per response section, per method in the analysis's order.
    pub results: Vec<MethodResult<f64>>,
}

/// One method's results at the points of one response section: numbers for a walker or one
/// crowd realisation (`V = f64`), statistics over the realisations of a crowd density
/// (`V = Stats`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodResult<V> {
    pub method: Method,
    /// Index into `Analysis::responses`.
    pub response: usize,
    /// Index into `Deck::sections`.
    pub section: usize,
    /// Modes this method leaves out here (bending: pure torsion; factors: undefined factors).
    pub excluded: Vec<Exclusion>,
    /// One per point of the response, in its order.
    pub points: Vec<PointResult<V>>,
}

/// One method's response at one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult<V> {
    /// The point's name (`A`, `G`, `C`, a named offset or a `point`).
    pub name: String,
    /// Eccentricity e from G, m.
    pub e: f64,
    /// The four metrics; `None` only for the factor method where every mode is excluded, so
    /// that it has no estimate at all (see [`MethodResult::excluded`]).
    pub metrics: Option<Metrics<V>>,
    /// Factor method only, when the coupled one ran too: (factors − coupled) / coupled per
    /// metric, of the means for crowds, as in the paper's Tables 4–6 (`None` where coupled
    /// is 0).
    pub vs_coupled: Option<Metrics<Option<f64>>>,
}

/// The four metrics of a response point, in SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Metrics<T = f64> {
    /// max over the record of |a(t)|, m/s².
    pub peak_accel: T,
    /// max over t of the trailing 1 s RMS of a(t), full windows only, m/s².
    pub rms_accel: T,
    /// max over the record of |v(t)|, m/s.
    pub peak_velocity: T,
    /// max over the record of |w(t)|, m.
    pub peak_displacement: T,
}

impl<T: Copy> Metrics<T> {
    /// The value of one metric.
    pub fn get(&self, metric: Metric) -> T {
        match metric {
            Metric::PeakAccel => self.peak_accel,
            Metric::RmsAccel => self.rms_accel,
            Metric::PeakVelocity => self.peak_velocity,
            Metric::PeakDisplacement => self.peak_displacement,
        }
    }
}

impl<T> Metrics<T> {
    /// Applies `f` to every metric.
    pub fn map<U>(self, f: impl Fn(T) -> U) -> Metrics<U> {
        Metrics {
            peak_accel: f(self.peak_accel),
            rms_accel: f(self.rms_accel),
            peak_velocity: f(self.peak_velocity),
            peak_displacement: f(self.peak_displacement),
        }
    }
}

impl Metrics {
    /// Every metric multiplied by `factor` ≥ 0 (they are all positively homogeneous).
    pub fn scaled(self, factor: f64) -> Metrics {
        self.map(|x| factor * x)
    }

    /// (self − reference) / reference per metric; `None` where the reference is 0.
    pub fn relative_to(self, reference: Metrics) -> Metrics<Option<f64>> {
        let rel = |x: f64, r: f64| (r != 0.0).then(|| (x - r) / r);
        Metrics {
            peak_accel: rel(self.peak_accel, reference.peak_accel),
            rms_accel: rel(self.rms_accel, reference.rms_accel),
            peak_velocity: rel(self.peak_velocity, reference.peak_velocity),
            peak_displacement: rel(self.peak_displacement, reference.peak_displacement),
        }
    }
}

/// Why a mode's multiplication factors, or its bending response, do not exist.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Undefined {
    /// φ_w ≡ 0: a pure torsion mode, which the bending framework cannot see.
    PureTorsion,
    /// φ_w = 0 at the response section (a node of the mode), so φ_θ/φ_w has no value there.
    NodeAtSection,
}

impl Undefined {
    /// The plain-words reason, for reports.
    pub fn message(self) -> &'static str {
        match self {
            Undefined::PureTorsion => {
                "pure torsion mode (φ_w ≡ 0): invisible to the bending framework, factors undefined"
            }
            Undefined::NodeAtSection => {
                "φ_w = 0 at the response section: the factors (Eq. 18–19) are undefined there"
            }
        }
    }
}

/// A multiplication factor, or why it has no value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Factor {
    Value(f64),
    Undefined { undefined: Undefined },
}

impl Factor {
    pub fn value(self) -> Option<f64> {
        match self {
            Factor::Value(v) => Some(v),
            Factor::Undefined { .. } => None,
        }
    }
}

/// One mode's factors at one response section (Section 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeFactors {
    /// Index into `Scenario::modes`.
    pub mode: usize,
    /// α_tors (Eq. 18) = (1 + φ_θ,z/φ_w,z · d) / (1 + φ_θᵀM_θφ_θ / φ_wᵀM_wφ_w).
    pub alpha_tors: Factor,
    /// α_pos(H) (Eq. 19) = 1 + φ_θ,z/φ_w,z · e_H, per point of the response, in its order.
    pub alpha_pos: Vec<Factor>,
}

/// The factors of every mode at one response section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectionFactors {
    /// Index into `Analysis::responses`.
    pub response: usize,
    /// Index into `Deck::sections`.
    pub section: usize,
    /// The moment arm d used in Eq. (18), m.
    pub arm: f64,
    pub modes: Vec<ModeFactors>,
}

/// A mode that a method leaves out at a section, and why.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Exclusion {
    /// Index into `Scenario::modes`.
    pub mode: usize,
    pub reason: Undefined,
}

/// Acceleration histories at the response points, on the solver's grid.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Histories {
    /// Node times, s.
    pub times: Vec<f64>,
    /// One per method and point, in the order of [`Analysed::results`] and their points.
    pub points: Vec<PointHistory>,
}

/// One method's acceleration history at one point, m/s², on [`Histories::times`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointHistory {
    pub method: Method,
    /// Index into `Analysis::responses`.
    pub response: usize,
    /// Index into `Deck::sections`.
    pub section: usize,
    /// The point's name.
    pub point: String,
    pub accel: Vec<f64>,
}

/// Peak accelerations across a response section, for maps over eccentricity such as the
/// paper's Figure 9. Taken on the grid's nodes, without the refinement between them, so up
/// to (ωh)²/8 low: for plots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// Index into `Analysis::responses`.
    pub response: usize,
    /// Index into `Deck::sections`.
    pub section: usize,
    /// Eccentricities from G, m.
    pub e: Vec<f64>,
    /// Bending-only peak, the same at every e (`None` when no mode has bending).
    pub bending: Option<f64>,
    /// Coupled peak at each e (`None` when the coupled method did not run).
    pub coupled: Option<Vec<f64>>,
}

/// A crowd case's Monte Carlo statistics (the data behind the paper's Figure 11 and
/// Tables 4–6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrowdResult {
    /// Index into `Scenario::cases`.
    pub case: usize,
    /// The load case's name.
    pub name: String,
    /// Realisations per density.
    pub runs: u32,
    /// The factors at each response section, d = the centreline's offset from G there.
    pub factors: Vec<SectionFactors>,
    /// One per density, in the case's order.
    pub densities: Vec<DensityResult>,
    /// Weidmann's speed–density law from a hundredth of the case's densest crowd up to it,
    /// for comparison with the simulated speeds.
    pub weidmann: Vec<SpeedAtDensity>,
}

/// The statistics of one density over its realisations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DensityResult {
    #[serde(rename = "density_ped_m2")]
    pub density: f64,
    /// N = round(ρ × deck area).
    pub n_pedestrians: usize,
    /// Realisations that diverged and are left out of every statistic (0 normally): the
    /// checks on this density are then inconclusive, and the report says how many.
    #[serde(rename = "diverged_runs")]
    pub diverged: usize,
    /// Why the first of them diverged.
    #[serde(skip)]
    pub diverged_first: Option<String>,
    /// Mean over the runs of their steady mean walking speeds, m/s.
    #[serde(rename = "mean_speed_m_s")]
    pub mean_speed: f64,
    /// Weidmann's v(ρ), m/s, for comparison.
    #[serde(rename = "weidmann_speed_m_s")]
    pub weidmann_speed: f64,
    /// Mean over the runs of their mean pacing frequencies, Hz.
    #[serde(rename = "mean_pacing_hz")]
    pub mean_pacing: f64,
    /// Per method and response section, in the frameworks' order: the statistics, over the
    /// runs, of each run's peak metrics.
    pub results: Vec<MethodResult<Stats>>,
    /// With dampers or interaction: the same crowds without them, and what they did.
    pub attached: Option<AttachedResult<Stats>>,
}

/// A walking speed at a crowd density.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedAtDensity {
    /// ρ, ped/m².
    pub density: f64,
    /// m/s.
    pub speed: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_difference_is_undefined_against_zero() {
        let c = Metrics {
            peak_accel: 2.0,
            rms_accel: 0.0,
            peak_velocity: 1.0,
            peak_displacement: 4.0,
        };
        let f = c.scaled(1.1);
        let r = f.relative_to(c);
        assert!((r.peak_accel.unwrap() - 0.1).abs() < 1e-15);
        assert_eq!(r.rms_accel, None);
    }
}

/// The accelerance at a response point per unit force there, with and without the
/// scenario's dampers: the frequency-response function of the structure, m/s² per N.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// Index into `Analysis::responses`.
    pub response: usize,
    /// Index into `Deck::sections`.
    pub section: usize,
    /// The point's name.
    pub point: String,
    /// The framework: coupled when it ran, else bending.
    pub method: Method,
    /// Hz.
    pub frequencies: Vec<f64>,
    /// |accelerance| without and with the dampers, m/s²/N; not computed without the
    /// comparison (`comparison off`).
    pub without: Option<Vec<f64>>,
    pub with: Vec<f64>,
}
