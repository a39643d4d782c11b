//! Errors: set-up errors name the offending input; run-time errors name the cycle, time,
//! zone (or point), body, position and the offending quantity.

use material::{MaterialError, ParamError};

use crate::mesh::MeshError;
use crate::timestep::DtLimit;

/// What went wrong in one zone during a cycle.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ZoneFault {
    #[error("zone inverted or bow-tied at the {stage} positions (side area {area:.3e} m^2)")]
    Inverted { stage: &'static str, area: f64 },
    #[error("non-finite {quantity} ({value})")]
    NonFinite { quantity: &'static str, value: f64 },
    #[error("material: {0}")]
    Material(MaterialError),
    /// The energy balance of the whole problem broke its bound in this cycle (checked by
    /// the run loop, e.g. `spall run`'s `run.energy_error_max`); the zone named is the one
    /// whose energy changed most in the cycle.
    #[error("{0}")]
    EnergyBalance(Box<EnergyFault>),
}

/// The energy balance broke its bound ([`ZoneFault::EnergyBalance`]): the figures, and the
/// zone whose energy `m e + Σ_corners ½ m_c u²` changed most in the cycle.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("energy balance error {rel:.3e} (drift {drift:.6e} J against {scale:.6e} J) exceeds the limit {limit:.3e}; this zone's energy changed most in the cycle: {delta:+.3e} J (density {density:.6e} kg/m^3{eroded})")]
pub struct EnergyFault {
    /// |drift| / scale (–).
    pub rel: f64,
    /// The bound it exceeded (–).
    pub limit: f64,
    /// `internal + kinetic + eroded − boundary work − contact work − initial total` (J).
    pub drift: f64,
    /// The scale of `rel` (J): |initial total|, else |total now|.
    pub scale: f64,
    /// The zone's energy change over the cycle (J).
    pub delta: f64,
    /// Its density after the cycle (kg/m³).
    pub density: f64,
    /// `", eroded in this cycle"` or empty.
    pub eroded: &'static str,
}

/// What went wrong at one point during a cycle.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PointFault {
    #[error("non-finite {quantity}")]
    NonFinite { quantity: &'static str },
    #[error("non-positive point mass {mass:.3e} kg")]
    NonPositiveMass { mass: f64 },
}

/// A problem that cannot be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SetupError {
    #[error("mesh: {0}")]
    Mesh(#[from] MeshError),
    #[error("{0}")]
    Param(#[from] ParamError),
    #[error("boundary condition on tag `{tag}`, but the mesh has only the tags {known:?}")]
    UnknownTag { tag: String, known: Vec<String> },
    #[error("zone {zone} belongs to body {body}, but the problem has {n_bodies} bodies")]
    MissingBody {
        zone: usize,
        body: u32,
        n_bodies: usize,
    },
    #[error("body {body} `{name}`: {reason}")]
    BadBody {
        body: usize,
        name: String,
        reason: String,
    },
    #[error("body {body} `{name}`: initial state: {source}")]
    Material {
        body: usize,
        name: String,
        source: MaterialError,
    },
    #[error("r-z geometry: point {point} at ({x:.6e}, {y:.6e}) has negative radius")]
    NegativeRadius { point: usize, x: f64, y: f64 },
    #[error("r-z geometry: point {point} at ({x:.6e}, {y:.6e}) lies on the axis but no `Axis` (or x-symmetry) boundary holds its radial velocity at zero")]
    AxisPointFree { point: usize, x: f64, y: f64 },
    #[error(
        "velocity field: expected {expected} finite point velocities (bad entry or length {got})"
    )]
    BadVelocities { expected: usize, got: usize },
    #[error("end time must be finite and > 0, got {0}")]
    EndTime(f64),
}

/// Every error the hydro can return.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HydroError {
    #[error("problem set-up: {0}")]
    Setup(#[from] SetupError),
    #[error("cycle {cycle}, t = {time:.6e} s: zone {zone} (body {body} `{body_name}`) at ({x:.6e}, {y:.6e}) m: {fault}")]
    Zone {
        cycle: u64,
        time: f64,
        zone: usize,
        body: usize,
        body_name: String,
        x: f64,
        y: f64,
        fault: ZoneFault,
    },
    #[error("cycle {cycle}, t = {time:.6e} s: point {point} at ({x:.6e}, {y:.6e}) m: {fault}")]
    Point {
        cycle: u64,
        time: f64,
        point: usize,
        x: f64,
        y: f64,
        fault: PointFault,
    },
    #[error("cycle {cycle}, t = {time:.6e} s: time step {dt:.3e} s is below the floor {floor:.3e} s ({limit}{place})")]
    DtBelowFloor {
        cycle: u64,
        time: f64,
        dt: f64,
        floor: f64,
        limit: DtLimit,
        place: String,
    },
    /// The energy balance broke its bound in a cycle in which no zone was live.
    #[error("cycle {cycle}, t = {time:.6e} s: energy balance error {rel:.3e} (drift {drift:.6e} J against {scale:.6e} J) exceeds the limit {limit:.3e} (no live zone)")]
    EnergyBalance {
        cycle: u64,
        time: f64,
        rel: f64,
        limit: f64,
        drift: f64,
        scale: f64,
    },
    #[error("the run has already reached its end time {t_end:.6e} s")]
    Finished { t_end: f64 },
}
