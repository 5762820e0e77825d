//! Beyond the paper: the structure with single-degree-of-freedom oscillators attached to its
//! deck — tuned mass dampers fixed at a place, and walkers' bodies moving along their paths
//! (human–structure interaction, HSI) — in the bending and the coupled frameworks.
//!
//! # The model
//!
//! The modal equations of the paper (Eq. 3 for bending, Eq. 12 for coupled bending–torsion)
//! gain the forces of the oscillators on the deck. An oscillator (mass m, frequency f,
//! damping ξ; [`SpringMass`]) at station s and lateral offset y from G is connected to the
//! deck point whose displacement is u = Σ_j ψ_j q_j, with ψ_j = φ_w,j(s) in the bending
//! framework and ψ_j = φ_w,j(s) + y φ_θ,j(s) in the coupled one (Eq. 16–17): its spring and
//! dashpot put F = k (z − u) + c (ż − u̇) on the deck, hence ψ_j F on mode j, and −F on its
//! mass. [`system`] writes the modes and the fixed oscillators as one linear system, which
//! [`integrate()`] advances exactly for forces linear between nodes, as [`crate::solve::sdof`]
//! does one mode: the only approximation is the linear interpolation of the footfall force,
//! the same (ωh)²/12 as without oscillators. A person standing still is such a fixed
//! oscillator too.
//!
//! **A walker's body** ([`Moving`]) is the same oscillator with the walker's mass and the
//! natural frequency and damping of [`human::WalkingHuman`] (Shahabpoor, Pavic & Racic
//! 2016), moving along its [`Track`]: its contact point is the body's place on its path at
//! each instant (the moving spring–mass–damper of the HSI literature), its mode shapes ψ_j(t)
//! interpolated there. The footfall force drives the body so that on a rigid deck the
//! contact force is the Li et al. (2010) force of Eq. (4), which was measured on a rigid
//! floor: the body is driven by G(t) = P(t) + m z̈_r(t), z_r being its motion on rigid ground,
//! and by linearity the contact force on a moving deck is then P(t) plus the force of the
//! same body attached *passively* (driven by nothing but the deck). So the footfalls still
//! act at the feet exactly as in [`crate::solve::modal`], and each body adds its passive
//! force at its place on the path (between its feet, within half a step of each). (Driving the body by P itself would put on a rigid floor the body-filtered
//! P, 1.6 times the first harmonic of a 1.9 Hz walker for a 2.875 Hz, 28.75 % body:
//! the Li et al. force counted through a second body.)
//!
//! The body's stroke r = z − u obeys r̈ + 2ξω ṙ + ω² r = −ü, ü = Σ_j ψ_j(t) q̈_j being the
//! deck's acceleration under it, and F = m (ω² r + 2ξω ṙ) = −m z̈. The shapes under a moving
//! body change continuously, so no constant matrix describes the system over an interval;
//! [`integrate()`] couples each body to the exact modal system step by step instead: the
//! body's own equation is advanced exactly for ü linear over the step, the modes exactly for
//! its force linear over the step, and the two end values (ü_{n+1}, F_{n+1}) are solved for
//! together (an m × m linear system per step, m the number of modes, whatever the number of
//! bodies). This is second order in the step — the error measured under step halving is in
//! the tests — and stable at any step: as ω_h → ∞ it becomes the added rigid mass m ψ². The
//! convective terms of ü (v ∂ψ/∂s q̇ and the like, a body walking over a deflected deck) are
//! left out, as in the moving-oscillator models of the HSI literature: 2 v ∂ψ/∂s q̇ is about
//! 2v / (λ f) ≈ 2 % of ψ q̈ for a 1.3 m/s walker on a mode of 40 m wavelength at 3.4 Hz.
//!
//! # How the jobs call it
//!
//! [`jobs`] runs every walker job and every crowd realisation with the scenario's dampers
//! ([`jobs::dampers`], resolved by the model stage, `tuning den-hartog` included) and, where
//! the case has `interaction`, the walkers' bodies ([`human::WalkingHuman`] of the case's
//! model), and once more without them ([`frameworks::analyse_from`], bit for bit the job
//! without oscillators), so the report puts the two side by side
//! ([`jobs::with_and_without`]); with `comparison off` in the analysis, only with them. A
//! job with nothing attached runs once, as before.
//!
//! **A walker** carries its own body ([`Moving::walker`]) on the corner grid of its
//! footfalls with the instant it leaves the deck on a node ([`Attachments::walker_grid`]).
//!
//! **A crowd realisation** gives one [`Moving`] per pedestrian and pass over the deck, a
//! track through the places of its heel strikes ([`jobs::crowd_bodies`]; a pedestrian who
//! walks off the end of the ring and re-enters is two tracks), on the crowd's uniform grid
//! from [`frameworks::Start::Equilibrium`]. A body joins at the first node at or after its track's start
//! and leaves at the last one before its end: quantised to the step, which at the supports
//! (ψ = 0) costs nothing. Each framework's [`Oscillators::occupants`] holds the bodies'
//! modal mass averaged over the record; [`System::vibration_modes`] with them (and the
//! dampers) gives the effective frequency and damping of the occupied structure, which the
//! results carry per mode and framework. [`jobs::frequency_responses`] gives the
//! structure's frequency-response functions with and without the dampers ([`System::frf`]).
//!
//! **Cost** (criterion medians on the 2-core machine, `benches/walker.rs`, `benches/crowd.rs`).
//! With fixed oscillators only, each framework is integrated in the coordinates of its poles
//! ([`poles`]): one damper on one mode is two complex coordinates, each advanced exactly by one
//! complex multiply-add a step, and the state a fixed combination of them. A walker's crossing
//! with one damper runs 5.09 M instructions against 3.20 M with nothing attached (1.59×; 6.78 M
//! with a modal oscillator per pole mixed afterwards, 10.0 M with the transition's dense product
//! every step), the damper's stroke and force included; its criterion median is 0.42 ms
//! against 0.24 ms (1.78×; 0.67 ms against 0.31 ms before) and 0.27 ms for the job of
//! [`crate::solve::run_job`] (1.55×), on the loaded machine. A moving
//! body costs about 96 instructions a step and a framework (its shapes are quadratics in time
//! between track points and sections,
//! [`System::moving_shape`]), so that a 1 ped/m² crowd job (264 bodies on the Bumerang-like
//! deck, 20 s + 120 s, Social Force included) takes 0.63 s with interaction against 0.38 s
//! without.
//!
//! **Effective frequency and damping** are the eigenvalues of the occupied system (modes,
//! dampers and the bodies frozen at their time-averaged modal mass), not a half-power
//! bandwidth fitted to a response spectrum: a 60 s record resolves 1/60 Hz, while the
//! half-power bandwidth of a 3.38 Hz mode at 0.5 % is 0.034 Hz, two spectral lines, so a fit
//! would mostly measure the window. The eigenvalues are exact for the linear system and have
//! no statistical scatter beyond that of the crowd's positions.

mod bodies;
pub mod human;
pub mod integrate;
pub mod jobs;
mod kernel;
pub mod poles;
pub mod system;
pub mod track;
pub mod tuning;

#[cfg(test)]
mod tests;

use nalgebra::DMatrix;
use serde::Serialize;

use crate::model::{Deck, GRAVITY, Method, Pedestrian};
use crate::plan::WalkPath;
use crate::solve::SolveError;
use crate::solve::frameworks::{self, Input, Solved};
use crate::solve::grid::{TimeGrid, footfall_corners};
use crate::solve::load::Footfall;
use crate::solve::modal::{Frameworks, modal_forces};
use human::WalkingHuman;

pub use integrate::{FixedResponse, MovingPeaks, Oscillators, integrate};
pub use system::{FixedAt, Framework, System, SystemMode, dominant, first_order};
pub use track::{Track, TrackPoint};

/// Why the factor method is left out when oscillators are attached.
pub const FACTORS_DO_NOT_APPLY: &str = "the factors (Eq. 18–19) compare one modal equation in \
     two frameworks that differ only in their forces; an attached oscillator changes the \
     equations themselves, differently in each (it couples through φ_w in one and φ_w + y·φ_θ \
     in the other), so the ratio no longer relates the responses";

/// A mass on a spring and a dashpot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpringMass {
    /// Mass m, kg.
    pub mass: f64,
    /// Natural frequency f = √(k/m) / 2π, Hz.
    pub frequency: f64,
    /// Damping ratio ξ = c / (2 m ω).
    pub damping: f64,
}

impl SpringMass {
    /// ω = 2π f, rad/s.
    pub fn omega(&self) -> f64 {
        std::f64::consts::TAU * self.frequency
    }

    /// k = m ω², N/m.
    pub fn stiffness(&self) -> f64 {
        self.mass * self.omega() * self.omega()
    }

    /// c = 2 ξ ω m, N·s/m.
    pub fn dashpot(&self) -> f64 {
        2.0 * self.damping * self.omega() * self.mass
    }
}

/// A place on the deck.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Place {
    /// Station along the walking axis, m.
    pub station: f64,
    /// Lateral offset from G, m, positive towards C.
    pub lateral: f64,
}

/// An oscillator fixed to the deck: a tuned mass damper, or a person standing still.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fixed {
    pub name: String,
    pub at: Place,
    pub oscillator: SpringMass,
}

/// A walker's body moving along a track.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Moving {
    pub track: Track,
    pub body: SpringMass,
}

/// Everything attached to the deck in one job.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Attachments {
    pub fixed: Vec<Fixed>,
    pub moving: Vec<Moving>,
}

impl Moving {
    /// A walker's body on `path`, from its start section to its end section at its speed from
    /// t = 0 (as [`crate::solve::walk::walk`] puts its footfalls), with the walker's mass and
    /// the frequency and damping of `model`.
    pub fn walker(deck: &Deck, walker: &Pedestrian, path: &WalkPath, model: WalkingHuman) -> Self {
        let station = |section: usize| deck.sections[section].station;
        Moving {
            track: Track::walking(
                deck,
                path,
                station(walker.start),
                station(walker.end),
                walker.speed,
            ),
            body: model.body(walker.weight / GRAVITY),
        }
    }
}

impl Attachments {
    /// Whether anything attached has mass: oscillators of zero mass change nothing.
    pub fn any(&self) -> bool {
        self.fixed.iter().any(|f| f.oscillator.mass > 0.0)
            || self.moving.iter().any(|m| m.body.mass > 0.0)
    }

    /// The corner grid of a walker's footfalls ([`TimeGrid::for_footfalls`]) with the instants
    /// at which the bodies leave the deck on nodes too.
    pub fn walker_grid(&self, footfalls: &[Footfall], duration: f64, max_step: f64) -> TimeGrid {
        let leaving = self.moving.iter().map(|m| m.track.end());
        let corners = footfall_corners(footfalls).chain(leaving);
        TimeGrid::with_corners(0.0, duration, corners, max_step)
    }
}

/// Bodies of one natural frequency and damping at frozen places, as the modal mass matrix
/// M_g = Σ_k m_k ψ_k ψ_kᵀ they put on the included modes of a framework (see
/// [`System::vibration_modes`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Occupant {
    /// Natural frequency of the bodies, Hz.
    pub frequency: f64,
    /// Their damping ratio.
    pub damping: f64,
    /// M_g, kg, over the included modes of the framework.
    pub mass: DMatrix<f64>,
}

impl Occupant {
    /// ω = 2π f, rad/s.
    pub fn omega(&self) -> f64 {
        std::f64::consts::TAU * self.frequency
    }
}

/// What [`analyse`] produces.
#[derive(Debug, Clone, PartialEq)]
pub struct AttachedAnalysis {
    /// The methods' results at the response points, with the modal histories and point
    /// weights, as [`frameworks::analyse`] gives them.
    pub solved: Solved,
    /// When the analysis asks for the factor method and oscillators are attached, it is left
    /// out of `solved`, and this says why ([`FACTORS_DO_NOT_APPLY`]).
    pub factors_dropped: Option<&'static str>,
    /// The oscillators' responses in each framework that ran.
    pub bending: Option<Oscillators>,
    pub coupled: Option<Oscillators>,
}

/// Runs the methods of `input.analysis` for its footfalls on `grid` with `attachments` on the
/// deck, the structure starting as `input.start` says (see the module documentation for how
/// the walker and crowd jobs call it). With nothing of mass attached it is exactly
/// [`frameworks::analyse_from`], bit for bit, factor method included. `input.cancel`, looked
/// at inside the modal forces, at every step of the integration and before each method's
/// metrics, stops it with [`SolveError::Cancelled`].
pub fn analyse(
    input: Input,
    grid: TimeGrid,
    arm: impl Fn(usize) -> f64,
    attachments: &Attachments,
) -> Result<AttachedAnalysis, SolveError> {
    if !attachments.any() {
        return Ok(AttachedAnalysis {
            solved: frameworks::analyse_from(input, grid, arm)?,
            factors_dropped: None,
            bending: None,
            coupled: None,
        });
    }
    let Input {
        start,
        deck,
        modes,
        analysis,
        footfalls,
        cancel,
    } = input;
    let mut analysis = analysis.clone();
    let factors_dropped = analysis
        .methods
        .contains(&Method::Factors)
        .then_some(FACTORS_DO_NOT_APPLY);
    analysis.methods.retain(|&m| m != Method::Factors);
    let which = Frameworks {
        bending: analysis.methods.contains(&Method::Bending),
        coupled: analysis.methods.contains(&Method::Coupled),
    };
    let mut forces = modal_forces(deck, modes, footfalls, &grid, which, cancel)?;
    start.shift(&mut forces);
    let run = |framework: Framework, forces: Vec<Option<Vec<f64>>>, asked: bool| {
        if !asked {
            return Ok((vec![None; modes.len()], None));
        }
        let system = System::new(framework, deck, modes, &attachments.fixed);
        let (responses, oscillators) =
            integrate(&system, &attachments.moving, forces, &grid, cancel)?;
        Ok::<_, SolveError>((responses, Some(oscillators)))
    };
    let (bending, bending_osc) = run(Framework::Bending, forces.bending, which.bending)?;
    let (coupled, coupled_osc) = run(Framework::Coupled, forces.coupled, which.coupled)?;
    let responses = frameworks::Responses { bending, coupled };
    Ok(AttachedAnalysis {
        solved: frameworks::analyse_responses(
            deck, modes, &analysis, grid, responses, arm, cancel,
        )?,
        factors_dropped,
        bending: bending_osc,
        coupled: coupled_osc,
    })
}
