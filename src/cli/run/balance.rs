//! The energy books of one state, and the energy-balance check after every cycle
//! (`run.energy_error_max`, docs/run-decks.md "A failing run").
//!
//! The books are those of a history row: kinetic and internal energy of the live state
//! ([`frame::totals`]), the boundary work, the eroded energy and the contact work, so that
//! the drift is `internal + kinetic + eroded − boundary work − contact work − initial total`
//! (`hydro::EnergyReport::balance`). The check compares `|drift| / scale` — the scale of
//! `summary.json`'s `energy_error_rel`, `|initial total|`; when that is 0, the larger of
//! `|total now|` (the summary's) and `|boundary work|`, not below a floor ([`scale_floor`])
//! — with the deck's bound after every cycle. A cycle that breaks it stops the run as failed
//! (`hydro::ZoneFault::EnergyBalance`), naming the zone whose energy `m e + Σ_k ½ m_k u_k²`
//! (the zone's mass spread over its corners by corner volume, as the r–z kinetic energy)
//! changed most in the cycle, from the copy of the state before the cycle the run keeps
//! anyway ([`Snapshot`]). Cost: one pass over the zones (and points) per cycle, which a history row
//! every cycle (the default `history_every = 1`) already makes; the culprit is looked for only
//! when the check fails.

use hydro::{EnergyFault, Geometry, HydroError, Simulation, Vec2, ZoneFault};

use super::frame::{self, Frame, Snapshot};

/// What a history row reports of the energy and momentum (J, kg m/s; per unit depth in
/// planar, per radian in r–z).
#[derive(Clone, Copy, Debug)]
pub struct Books {
    pub kinetic: f64,
    pub internal: f64,
    pub boundary_work: f64,
    pub momentum: Vec2,
    pub contact_work: f64,
    pub eroded_mass: f64,
    pub eroded_internal: f64,
    pub eroded_kinetic: f64,
}

impl Books {
    /// The books of the simulation's current state.
    pub fn of(sim: &Simulation) -> Books {
        let tot = frame::totals(sim);
        let er = sim.erosion_report();
        Books {
            kinetic: tot.kinetic,
            internal: tot.internal,
            boundary_work: sim.boundary_work(),
            momentum: tot.momentum,
            contact_work: sim.contact_report().map_or(0.0, |r| r.work),
            eroded_mass: er.mass,
            eroded_internal: er.internal,
            eroded_kinetic: er.kinetic,
        }
    }

    /// "Total" as the drift sees it: what the live state holds plus what erosion took away,
    /// less the contact work (so that the drift is `total − total₀ − boundary work`).
    pub fn total(&self) -> f64 {
        self.kinetic + self.internal + self.eroded_internal + self.eroded_kinetic
            - self.contact_work
    }

    /// `total − total₀ − boundary work`.
    pub fn drift(&self, e0: f64) -> f64 {
        self.total() - e0 - self.boundary_work
    }
}

/// The scale of the relative energy error (`summary.json` `energy_error_rel`): `|e0|`, or
/// `|total|` when the initial total is 0.
pub fn scale(e0: f64, total: f64) -> f64 {
    if e0.abs() > 0.0 {
        e0.abs()
    } else {
        total.abs().max(f64::MIN_POSITIVE)
    }
}

/// The fraction of `Σ_z m_z c_z²` of the initial state below which the check's scale does not
/// go ([`scale_floor`]).
pub const FLOOR_FRACTION: f64 = 1e-9;

/// The smallest scale of the check: [`FLOOR_FRACTION`] × `Σ_z m_z c_z²` of `initial` (the
/// state a deck sets up; c the sound speed). It matters only when the initial total is 0 —
/// bodies at rest, perhaps driven by their boundaries —, where the scale `|total now|` of a
/// state still at rest is round-off (10⁻³⁵ J), and `|drift| / |total|` of order 1 would stop
/// a sound run; the floor is the energy of the whole mass moving at ~4.5·10⁻⁵ c.
pub fn scale_floor(initial: &Simulation) -> f64 {
    let z = initial.zones();
    let e: f64 = z
        .mass
        .iter()
        .zip(&z.state)
        .map(|(m, s)| m * s.sound_speed * s.sound_speed)
        .sum();
    if e.is_finite() {
        FLOOR_FRACTION * e
    } else {
        0.0
    }
}

/// Energy of zone `z` in a state: `m e + (m/ΣV_k) Σ_k V_k ½ u_k²` (V_k the corner volumes,
/// per radian in r–z; corner areas in planar).
fn zone_energy(sim: &Simulation, f: &Frame<'_>, z: usize, rz: bool) -> f64 {
    let m = sim.zones().mass[z];
    let q = sim.mesh().zones.points[z];
    let x = q.map(|p| f.x[p as usize]);
    let (mut v, mut k) = (0.0, 0.0);
    for (c, &p) in q.iter().enumerate() {
        let vc = hydro::geometry::corner_volume(&x, c, rz);
        v += vc;
        k += vc * 0.5 * f.u[p as usize].length2();
    }
    let kinetic = if v > 0.0 { m / v * k } else { 0.0 };
    m * f.state[z].energy + kinetic
}

/// The zone live before the cycle whose energy changed most (largest |ΔE|) between the
/// snapshot and the current state: (zone, ΔE).
fn most_changed(sim: &Simulation, before: &Snapshot) -> Option<(usize, f64)> {
    let rz = sim.geometry() == Geometry::Rz;
    let (b, a) = (before.frame(), Frame::of(sim));
    let mut best: Option<(usize, f64)> = None;
    for z in 0..sim.mesh().n_zones() {
        if !before.live(z) {
            continue;
        }
        let d = zone_energy(sim, &a, z, rz) - zone_energy(sim, &b, z, rz);
        if !d.is_finite() {
            continue;
        }
        if best.is_none_or(|(_, x)| d.abs() > x.abs()) {
            best = Some((z, d));
        }
    }
    best
}

/// The check after a completed cycle: `Err` when `|drift| / scale > limit`, the scale that
/// of [`scale`], and when the initial total is 0 the larger of it and the boundary work, but
/// at least `floor` ([`scale_floor`]).
pub fn check(
    sim: &Simulation,
    before: &Snapshot,
    books: &Books,
    e0: f64,
    limit: f64,
    floor: f64,
) -> Result<(), HydroError> {
    let drift = books.drift(e0);
    let mut scale = scale(e0, books.total());
    if e0 == 0.0 {
        scale = scale.max(books.boundary_work.abs());
    }
    let scale = scale.max(floor);
    let rel = (drift / scale).abs();
    // (A NaN drift cannot reach here: `check_finite` has passed.)
    if rel <= limit {
        return Ok(());
    }
    let (cycle, time) = (sim.cycle(), sim.time());
    let Some((zone, delta)) = most_changed(sim, before) else {
        return Err(HydroError::EnergyBalance {
            cycle,
            time,
            rel,
            limit,
            drift,
            scale,
        });
    };
    let body = sim.mesh().zones.body[zone] as usize;
    let c = sim.zone_center(zone);
    Err(HydroError::Zone {
        cycle,
        time,
        zone,
        body,
        body_name: sim.body_name(body).to_string(),
        x: c.x,
        y: c.y,
        fault: ZoneFault::EnergyBalance(Box::new(EnergyFault {
            rel,
            limit,
            drift,
            scale,
            delta,
            density: sim.zone_density(zone),
            eroded: if sim.zone_live(zone) {
                ""
            } else {
                ", eroded in this cycle"
            },
        })),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bodies at rest (initial total 0): the total after some cycles is round-off, so that
    /// `|drift| / |total|` is of order 1 — the floor keeps the check from reading it as an
    /// error, while a drift of a fraction `limit` of the floor still fails it.
    #[test]
    fn bodies_at_rest_pass_the_check_thanks_to_the_floor() {
        let deck = r#"
[run]
geometry = "rz"
t_end = "50 us"
[[body]]
name = "target"
material = "al1100"
generator = { kind = "block", nx = 4, ny = 2, x = [0, "4 mm"], y = ["-2 mm", 0] }
[[boundary]]
tags = ["target.x_lo"]
kind = "symmetry_axis"
"#;
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let d = deck::run_deck::parse_run_deck(deck, &root.join("t.toml"), &[]).unwrap();
        let mut sim = d.simulation().unwrap();
        let floor = scale_floor(&sim);
        // Σ m c² of the plate, per radian: ρ c² · ½ r² h.
        let (rho, c) = (sim.zone_density(0), sim.zones().state[0].sound_speed);
        let want = FLOOR_FRACTION * rho * c * c * 0.5 * 4e-3f64.powi(2) * 2e-3;
        assert!((floor - want).abs() < 1e-12 * want, "{floor} vs {want}");
        let e0 = Books::of(&sim).total();
        assert_eq!(e0, 0.0);
        let mut snap = Snapshot::default();
        let mut seen_noise = false;
        for _ in 0..50 {
            snap.save(&sim);
            sim.step().unwrap();
            let b = Books::of(&sim);
            seen_noise |= b.total() != 0.0;
            assert!(b.total().abs() < 1e-6 * floor);
            check(&sim, &snap, &b, e0, 0.2, floor).unwrap();
            // Without the floor the same state fails whenever its total is not exactly 0.
            if b.total() != 0.0 {
                assert!(check(&sim, &snap, &b, e0, 0.2, 0.0).is_err());
            }
        }
        assert!(
            seen_noise,
            "the total stayed exactly 0: the test shows nothing"
        );
        // A drift of 0.3 floor (planted in the books) fails at limit 0.2, naming a zone.
        let mut b = Books::of(&sim);
        b.internal += 0.3 * floor;
        let e = check(&sim, &snap, &b, e0, 0.2, floor).unwrap_err();
        assert!(
            e.to_string().contains("energy balance error 3.000e-1"),
            "{e}"
        );
    }
}
