//! The material enum: one `match` per update, no trait objects in the inner path.

use crate::ideal_gas::IdealGas;
use crate::jh2::Jh2;
use crate::metal::Metal;
use crate::state::{Increment, MaterialError, MaterialState};

/// Every material spall knows. A body holds one; each of its zones calls [`Material::update`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Material {
    IdealGas(IdealGas),
    Metal(Metal),
    Jh2(Jh2),
}

impl Material {
    /// Advance one material point by one increment (the single update API).
    ///
    /// The dispatch is inlined into the caller, and with it the few dozen instructions of
    /// the ideal gas (so a gas zone makes no call and its new state is written field by
    /// field); the metal and JH-2 updates stay out-of-line calls ([`update_metal`],
    /// [`update_jh2`]), so the callers' code does not grow with them.
    #[inline(always)]
    pub fn update(
        &self,
        state: &MaterialState,
        inc: &Increment,
    ) -> Result<MaterialState, MaterialError> {
        match self {
            Material::IdealGas(g) => g.update(state, inc),
            Material::Metal(m) => update_metal(m, state, *inc),
            Material::Jh2(j) => update_jh2(j, state, *inc),
        }
    }

    /// The state at rest at the reference density and temperature `t0` (K); for an ideal gas
    /// `density` and `energy` are given by the caller through [`IdealGas::state`] instead.
    pub fn reference_state(&self) -> MaterialState {
        match self {
            Material::IdealGas(g) => g.state(1.0, 0.0),
            Material::Metal(m) => m.reference_state(),
            Material::Jh2(j) => j.reference_state(),
        }
    }

    /// Pressure (Pa) and sound speed (m/s) at a trial density and energy, with every other
    /// state variable (voids, stress, damage) frozen at `state` — for a hydro predictor.
    /// Commits nothing.
    #[inline]
    pub fn pressure_sound_speed(
        &self,
        state: &MaterialState,
        density: f64,
        energy: f64,
    ) -> Result<(f64, f64), MaterialError> {
        match self {
            Material::IdealGas(g) => Ok(g.pressure_sound_speed(density, energy)),
            Material::Metal(m) => m.pressure_sound_speed(state, density, energy),
            Material::Jh2(j) => j.pressure_sound_speed(state, density, energy),
        }
    }

    /// Reference density (kg/m³) of the aggregate at rest.
    pub fn reference_density(&self) -> f64 {
        match self {
            Material::IdealGas(_) => 1.0,
            Material::Metal(m) => m.reference_density(),
            Material::Jh2(j) => j.rho0,
        }
    }
}

/// [`Metal::update`], one out-of-line function for every caller of [`Material::update`].
/// The increment is passed by value so that the caller builds its copy in memory on this
/// path only (the inlined ideal gas reads it from registers).
#[inline(never)]
fn update_metal(
    m: &Metal,
    state: &MaterialState,
    inc: Increment,
) -> Result<MaterialState, MaterialError> {
    m.update(state, &inc)
}

/// [`Jh2::update`], one out-of-line function for every caller of [`Material::update`]
/// (the increment by value, as for [`update_metal`]).
#[inline(never)]
fn update_jh2(
    j: &Jh2,
    state: &MaterialState,
    inc: Increment,
) -> Result<MaterialState, MaterialError> {
    j.update(state, &inc)
}
