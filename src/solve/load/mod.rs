//! Pedestrian load models: pacing from speed and the single-footfall force.

pub mod footfall;
pub mod pacing;

/// One footfall: a heel strike at `time` whose Li et al. (2010) force (Eq. 4) acts for the
/// contact time T_c of its own pacing frequency. Single walkers and crowds both reduce to a
/// list of these, which the modal forces P_j (Eq. 7) and R_j (Eq. 15) are assembled from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footfall {
    /// Heel-strike instant, s from the start of the record.
    pub time: f64,
    /// Station of the foot along the walking axis, m.
    pub station: f64,
    /// Moment arm d: lateral offset of the foot from G at that station, m, positive towards C.
    pub arm: f64,
    /// Pacing frequency f_s of this step, Hz (sets T, T_c and the DLFs).
    pub pacing: f64,
    /// Body weight G_p, N.
    pub weight: f64,
}
