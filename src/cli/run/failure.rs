//! The message a failed run stops with: the hydro's (cycle, time, zone or point, body,
//! position, the offending quantity) and, from the deck, the material of the body in
//! question (for a point, of its first zone; for a step below `run.dt_floor`, of the zone
//! that limited the step; for an energy-balance failure, the deck key of the limit).

use deck::run_deck::RunDeck;
use hydro::{HydroError, Simulation, ZoneFault};

fn material(deck: &RunDeck, body: usize) -> String {
    match deck.bodies.get(body) {
        Some(b) => format!(
            "body `{}` is material `{}` (model {})",
            b.name, b.material, b.model
        ),
        None => format!("body {body}"),
    }
}

fn zone_body(sim: &Simulation, z: usize) -> usize {
    sim.mesh()
        .zones
        .body
        .get(z)
        .map_or(usize::MAX, |&b| b as usize)
}

/// `e` with the material named.
pub fn describe(deck: &RunDeck, sim: &Simulation, e: &HydroError) -> String {
    let extra = match e {
        HydroError::Zone {
            body,
            fault: ZoneFault::EnergyBalance(_),
            ..
        } => Some(format!(
            "{}; the limit is run.energy_error_max (0 or \"off\" turns the check off)",
            material(deck, *body)
        )),
        HydroError::Zone { body, .. } => Some(material(deck, *body)),
        HydroError::EnergyBalance { .. } => {
            Some("the limit is run.energy_error_max (0 or \"off\" turns the check off)".to_string())
        }
        HydroError::Point { point, .. } => {
            let m = sim.mesh();
            m.point_corners
                .of(*point)
                .first()
                .map(|&c| material(deck, zone_body(sim, (c / 4) as usize)))
        }
        HydroError::DtBelowFloor { limit, .. } => limit.zone.map(|z| {
            format!(
                "the limiting zone {z}: {}",
                material(deck, zone_body(sim, z as usize))
            )
        }),
        _ => None,
    };
    match extra {
        Some(x) => format!("{e}; {x}"),
        None => e.to_string(),
    }
}
