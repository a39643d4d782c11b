//! One state of the run as the writers see it — positions, velocities, zone states — either
//! the live simulation or the copy of the last good cycle kept in case a cycle fails — and
//! the files written from it: a `.vtu` dump and `zones_final.csv`.

use std::path::Path;

use deck::run_deck::DumpField;
use hydro::{Geometry, Simulation, Vec2};
use material::MaterialState;
use output::csv::{CsvValue, CsvWriter};
use output::vtu::{write_vtu, Field, FieldData, VtuMesh};
use output::OutputError;

/// A view of one state.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    pub time: f64,
    pub cycle: u64,
    pub x: &'a [Vec2],
    pub u: &'a [Vec2],
    pub state: &'a [MaterialState],
    pub q: &'a [f64],
}

impl<'a> Frame<'a> {
    pub fn of(sim: &'a Simulation) -> Frame<'a> {
        Frame {
            time: sim.time(),
            cycle: sim.cycle(),
            x: &sim.points().x,
            u: &sim.points().u,
            state: &sim.zones().state,
            q: &sim.zones().q,
        }
    }
}

/// A copy of the state at the end of the last good cycle.
#[derive(Default)]
pub struct Snapshot {
    pub time: f64,
    pub cycle: u64,
    x: Vec<Vec2>,
    u: Vec<Vec2>,
    state: Vec<MaterialState>,
    q: Vec<f64>,
    /// Per zone: live (not eroded).
    live: Vec<bool>,
}

impl Snapshot {
    /// Copy the simulation's state (reusing the buffers).
    pub fn save(&mut self, sim: &Simulation) {
        self.time = sim.time();
        self.cycle = sim.cycle();
        self.x.clone_from(&sim.points().x);
        self.u.clone_from(&sim.points().u);
        self.state.clone_from(&sim.zones().state);
        self.q.clone_from(&sim.zones().q);
        let nz = sim.mesh().n_zones();
        self.live.clear();
        self.live.extend((0..nz).map(|z| sim.zone_live(z)));
    }

    /// Whether zone `z` was live in this state.
    pub fn live(&self, z: usize) -> bool {
        self.live.get(z).copied().unwrap_or(false)
    }

    pub fn frame(&self) -> Frame<'_> {
        Frame {
            time: self.time,
            cycle: self.cycle,
            x: &self.x,
            u: &self.u,
            state: &self.state,
            q: &self.q,
        }
    }
}

/// Zone centre: the mean of its four points (as `Simulation::zone_center`).
fn center(x: &[Vec2], q: &[u32; 4]) -> Vec2 {
    q.iter().fold(Vec2::ZERO, |a, &p| a + x[p as usize]) * 0.25
}

/// Write one `.vtu` dump with the requested fields.
pub fn write_dump(
    path: &Path,
    sim: &Simulation,
    f: &Frame<'_>,
    fields: &[DumpField],
) -> Result<(), OutputError> {
    let mesh = sim.mesh();
    let points: Vec<[f64; 2]> = f.x.iter().map(|p| [p.x, p.y]).collect();
    let vmesh = VtuMesh {
        points: &points,
        quads: &mesh.zones.points,
    };
    let s = f.state;
    let col = |g: fn(&MaterialState) -> f64| -> Vec<f64> { s.iter().map(g).collect() };
    // (name, data) pairs built first, so the Field borrows outlive the loop.
    let mut scalars: Vec<(&'static str, Vec<f64>)> = Vec::new();
    let mut ints: Vec<(&'static str, Vec<i32>)> = Vec::new();
    let mut velocity: Option<Vec<[f64; 2]>> = None;
    for field in fields {
        match field {
            DumpField::Density => scalars.push(("density_kg_m3", col(|m| m.density))),
            DumpField::Pressure => scalars.push(("pressure_Pa", col(|m| m.pressure))),
            DumpField::Temperature => scalars.push(("temperature_K", col(|m| m.temperature))),
            DumpField::VoidFraction => scalars.push(("void_fraction", col(|m| m.void_fraction))),
            DumpField::PlasticStrain => scalars.push(("plastic_strain", col(|m| m.plastic_strain))),
            DumpField::Damage => scalars.push(("damage", col(|m| m.damage))),
            DumpField::Material => ints.push((
                "material",
                mesh.zones.body.iter().map(|&b| b as i32).collect(),
            )),
            DumpField::Energy => scalars.push(("energy_J_kg", col(|m| m.energy))),
            DumpField::SoundSpeed => scalars.push(("sound_speed_m_s", col(|m| m.sound_speed))),
            DumpField::Stress => {
                scalars.push(("s_xx_Pa", col(|m| m.stress_dev.xx)));
                scalars.push(("s_yy_Pa", col(|m| m.stress_dev.yy)));
                scalars.push(("s_zz_Pa", col(|m| m.stress_dev.zz)));
                scalars.push(("s_xy_Pa", col(|m| m.stress_dev.xy)));
                scalars.push(("von_mises_Pa", col(|m| m.stress_dev.von_mises())));
            }
            DumpField::Q => scalars.push(("q_Pa", f.q.to_vec())),
            DumpField::YieldStress => scalars.push(("yield_stress_Pa", col(|m| m.yield_stress))),
            DumpField::MeltTemperature => {
                scalars.push(("melt_temperature_K", col(|m| m.melt_temperature)))
            }
            DumpField::Failed => {
                ints.push(("failed", s.iter().map(|m| i32::from(m.failed)).collect()))
            }
            DumpField::Velocity => velocity = Some(f.u.iter().map(|v| [v.x, v.y]).collect()),
        }
    }
    let mut cells: Vec<Field> = scalars
        .iter()
        .map(|(n, d)| Field {
            name: n,
            data: FieldData::Scalar(d),
        })
        .collect();
    cells.extend(ints.iter().map(|(n, d)| Field {
        name: n,
        data: FieldData::Int(d),
    }));
    let pts: Vec<Field> = velocity
        .iter()
        .map(|v| Field {
            name: "velocity_m_s",
            data: FieldData::Vector2(v),
        })
        .collect();
    write_vtu(path, &vmesh, &pts, &cells)
}

/// The columns of `zones_final.csv`, exactly.
pub const ZONE_COLUMNS: [&str; 8] = [
    "x_m",
    "y_m",
    "density_kg_m3",
    "pressure_Pa",
    "temperature_K",
    "void_fraction",
    "plastic_strain",
    "material",
];

/// Write `zones_final.csv`: one row per zone, centre (in r–z x is the radius, y the axis),
/// state, and the body name.
pub fn write_zones(path: &Path, sim: &Simulation, f: &Frame<'_>) -> Result<(), OutputError> {
    let mesh = sim.mesh();
    let mut w = CsvWriter::create(path, &ZONE_COLUMNS)?;
    for (z, q) in mesh.zones.points.iter().enumerate() {
        let c = center(f.x, q);
        let s = &f.state[z];
        w.write_record(&[
            CsvValue::Num(c.x),
            CsvValue::Num(c.y),
            CsvValue::Num(s.density),
            CsvValue::Num(s.pressure),
            CsvValue::Num(s.temperature),
            CsvValue::Num(s.void_fraction),
            CsvValue::Num(s.plastic_strain),
            CsvValue::Str(sim.body_name(mesh.zones.body[z] as usize)),
        ])?;
    }
    w.finish()
}

/// Zones (or points) per chunk of the history sums: fixed, so that the sums are added in
/// the same order whatever the number of threads.
const CHUNK: usize = 4096;

/// What a history row reports (J and kg m/s per unit depth in planar, per radian in r–z).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Totals {
    pub internal: f64,
    pub kinetic: f64,
    pub momentum: Vec2,
}

impl std::ops::Add for Totals {
    type Output = Totals;
    fn add(self, o: Totals) -> Totals {
        Totals {
            internal: self.internal + o.internal,
            kinetic: self.kinetic + o.kinetic,
            momentum: self.momentum + o.momentum,
        }
    }
}

/// Internal and kinetic energy and momentum of the live state, with the definitions of
/// `Simulation::energy`: internal `Σ_z m_z e_z`; kinetic planar `½ Σ_p m_p u_p²` with the
/// scheme's fixed point masses, r–z `Σ_z (m_z/V_z) Σ_k V_corner ½ u_k²`. Momentum likewise:
/// planar `Σ_p m_p u_p`, r–z `Σ_z (m_z/V_z) Σ_k V_corner u_k` (its x, radial, sum is not a
/// conserved quantity; the axial y sum is). One pass, in parallel over fixed chunks whose
/// partial sums are added in chunk order: deterministic for any thread count.
pub fn totals(sim: &Simulation) -> Totals {
    use rayon::prelude::*;
    // Once a zone is eroded the sums below would still count it (and, in r–z, miss the
    // masses it left on its points): use the hydro's own books, which skip eroded zones
    // and add the retained particle masses (serial, so deterministic as well).
    let er = sim.erosion_report();
    if er.zones_strain + er.zones_void + er.zones_degenerate > 0 {
        let e = sim.energy();
        return Totals {
            internal: e.internal,
            kinetic: e.kinetic,
            momentum: sim.momentum(),
        };
    }
    let p = sim.points();
    let mesh = sim.mesh();
    let zones = sim.zones();
    let nz = mesh.n_zones();
    let rz = sim.geometry() == Geometry::Rz;
    let zone_part: Vec<Totals> = (0..nz.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut t = Totals::default();
            for z in c * CHUNK..((c + 1) * CHUNK).min(nz) {
                t.internal += zones.mass[z] * zones.state[z].energy;
                if rz {
                    let q = mesh.zones.points[z];
                    let x = q.map(|i| p.x[i as usize]);
                    let rho = zones.mass[z] / zones.volume[z];
                    let vc = corner_volumes_rz(&x);
                    for (k, &i) in q.iter().enumerate() {
                        let m = rho * vc[k];
                        let u = p.u[i as usize];
                        t.kinetic += 0.5 * m * u.length2();
                        t.momentum += u * m;
                    }
                }
            }
            t
        })
        .collect();
    let mut total = zone_part.into_iter().fold(Totals::default(), |a, b| a + b);
    if !rz {
        let np = mesh.n_points();
        let point_part: Vec<Totals> = (0..np.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut t = Totals::default();
                for i in c * CHUNK..((c + 1) * CHUNK).min(np) {
                    let (m, u) = (p.mass[i], p.u[i]);
                    t.kinetic += 0.5 * m * u.length2();
                    t.momentum += u * m;
                }
                t
            })
            .collect();
        total = point_part.into_iter().fold(total, |a, b| a + b);
    }
    total
}

/// The four corner volumes per radian of an r–z zone: corner k is the quadrilateral
/// (x_k, edge-k midpoint, centre, edge-(k−1) midpoint), two triangles each revolved by
/// Pappus (`A · r̄`) — `hydro::geometry::corner_volume` for all four corners at once, sharing
/// the centre and midpoints (and inlined: that function is not, across crates).
#[inline]
fn corner_volumes_rz(x: &[Vec2; 4]) -> [f64; 4] {
    let c = (x[0] + x[1] + x[2] + x[3]) * 0.25;
    let mid = [
        (x[0] + x[1]) * 0.5,
        (x[1] + x[2]) * 0.5,
        (x[2] + x[3]) * 0.5,
        (x[3] + x[0]) * 0.5,
    ];
    let tri = |a: Vec2, b: Vec2, d: Vec2| 0.5 * (b - a).cross(d - a) * (a.x + b.x + d.x) / 3.0;
    std::array::from_fn(|k| tri(x[k], mid[k], c) + tri(x[k], c, mid[(k + 3) & 3]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The history's one-pass sums are `Simulation::energy`'s quantities (to round-off: the
    /// order of addition differs), in planar and r–z, after some cycles of Sedov-like flow.
    #[test]
    fn corner_volumes_are_the_hydros() {
        let x = [
            Vec2::new(0.3, 0.1),
            Vec2::new(1.4, 0.2),
            Vec2::new(1.2, 1.3),
            Vec2::new(0.2, 0.9),
        ];
        let v = corner_volumes_rz(&x);
        for (k, vk) in v.iter().enumerate() {
            let h = hydro::geometry::corner_volume(&x, k, true);
            assert!((vk - h).abs() <= 1e-15 * h, "corner {k}: {vk} vs {h}");
        }
    }

    #[test]
    fn totals_match_the_hydro_energy_report() {
        let deck = r#"
[run]
geometry = "planar"
t_end = 1.0
dt_init = 1e-4
[[body]]
name = "gas"
material = { model = "ideal_gas", gamma = 1.4 }
density = 1.0
energy = 1.0
velocity = { radial = -0.5, center = [0.3, 0.2] }
generator = { kind = "block", nx = 70, ny = 65, x = [0, 1], y = [0, 1] }
[[body.region]]
name = "hot"
x = [0, 0.1]
y = [0, 0.1]
energy = 100.0
[[boundary]]
tags = ["x_lo", "y_lo"]
kind = "symmetry_plane"
"#;
        for geometry in ["planar", "rz"] {
            let text = deck.replace("\"planar\"", &format!("\"{geometry}\""));
            let d =
                deck::run_deck::parse_run_deck(&text, std::path::Path::new("t.toml"), &[]).unwrap();
            let mut sim = d.simulation().unwrap();
            for _ in 0..20 {
                sim.step().unwrap();
            }
            let t = totals(&sim);
            let e = sim.energy();
            assert!(
                (t.internal - e.internal).abs() <= 1e-13 * e.internal,
                "{geometry}"
            );
            assert!(
                (t.kinetic - e.kinetic).abs() <= 1e-13 * e.kinetic,
                "{geometry}"
            );
            assert!(e.kinetic > 0.0);
            assert_eq!(sim.boundary_work(), e.boundary_work);
            // momentum by the other route: planar Σ m_p u_p over the points in order
            if geometry == "planar" {
                let p = sim.points();
                let m = p
                    .mass
                    .iter()
                    .zip(&p.u)
                    .fold(Vec2::ZERO, |a, (&m, &u)| a + u * m);
                assert!((t.momentum.x - m.x).abs() <= 1e-13 * m.x.abs().max(1e-300));
                assert!((t.momentum.y - m.y).abs() <= 1e-13 * m.y.abs().max(1e-300));
            }
        }
    }
}
