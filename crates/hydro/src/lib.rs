//! # hydro — a 2-D staggered-grid Lagrangian hydrocode (issue #3)
//!
//! Planar and axisymmetric (r–z) geometry on unstructured quadrilaterals, in the style of
//! LANL's PENNANT (Ferenbaugh 2013): points / zones / sides / corners, compatible corner
//! forces with total-energy-conserving work (Caramana, Burton, Shashkov & Whalen 1998),
//! a predictor–corrector cycle, edge artificial viscosity with a limiter (Caramana,
//! Shashkov & Whalen 1998), TTS hourglass control, deviatoric stress forces, boundary
//! conditions (axis, symmetry, free, velocity, pressure, transmit) and a Courant/volume
//! time step. Every zone calls the material crate's single update API.
//!
//! Entry points: build a [`Problem`] (mesh from [`mesh::block`], [`mesh::cylinder`] or
//! [`mesh::half_disc`]; [`Body`]s; [`Boundary`] conditions), then
//! [`Simulation::new`] and [`Simulation::step`] (or [`Simulation::run`]). The cycle's
//! phases are documented in [`step`] and `docs/theory.md`.

// `!(x > 0.0)` is used on purpose: it is also true for NaN, which must be refused.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod boundary;
pub mod checkpoint;
pub mod contact;
pub mod erosion;
pub mod error;
pub mod finite;
pub mod forces_pressure;
pub mod geometry;
pub mod hourglass;
pub(crate) mod lanes;
pub mod measure;
pub mod mesh;
pub mod problem;
pub mod problems;
pub(crate) mod simd;
pub mod simulation;
pub mod step;
pub mod stress;
#[cfg(test)]
pub(crate) mod testing;
pub mod timestep;
pub mod tracer;
pub mod vec2;
pub mod viscosity;
pub mod viscosity_tensor;

pub use boundary::Boundary;
pub use checkpoint::{Checkpoint, CheckpointError};
pub use contact::{ContactParams, ContactReport, RigidWall};
pub use erosion::{ErodedMass, ErosionCause, ErosionParams, ErosionReport};
pub use error::{EnergyFault, HydroError, PointFault, SetupError, ZoneFault};
pub use hourglass::HourglassParams;
pub use measure::{measure_impact, ImpactMeasures, MeasureParams};
pub use mesh::{Mesh, MeshError, MeshQuality};
pub use problem::{Body, BoundarySpec, Geometry, InitialVelocity, Problem};
pub use simulation::{EnergyReport, Points, Simulation, StepInfo, Zones};
pub use timestep::{Controls, DtLimit, DtReason};
pub use tracer::{TracerSample, TracerSite};
pub use vec2::Vec2;
pub use viscosity::{Limiter, ViscosityModel, ViscosityParams};
