//! Hydro run decks (`spall run DECK`) → a validated [`hydro::Problem`] ([`RunDeck`]).
//!
//! ```toml
//! title = "Sod shock tube"                       # optional; also `description`
//!
//! [run]
//! geometry = "planar"                            # "planar" | "rz" (x = r, y = z)
//! t_end = "0.2 s"
//! cfl = 0.6                                      # optional: cfl_volume, dt_init, dt_max,
//! dt_init = "1e-4 s"                             #   dt_floor (stop below it), dt_growth,
//!                                                #   energy_error_max (stop beyond it; 0.2)
//! dump_interval = "0.05 s"                       # or dump_times = ["0.1 s", …]; optional
//! threads = 2                                    # optional (spall run --threads wins)
//! restart_interval = "5 us"                      # optional: OUT/restart.spall this often,
//! restart_every_cycles = 1000                    #   and/or every this many cycles
//!
//! [[body]]
//! name = "gas"
//! material = { model = "ideal_gas", gamma = 1.4 } # or "al1100" / "path.toml" /
//!                                                 # { file = "al1100", overrides = { … } }
//! density = "1 kg/m3"                            # default: the material's reference density
//! pressure = "1 Pa"                              # gas only; or energy = "2.5 J/kg"
//! velocity = ["0 m/s", "0 m/s"]                  # or { speed, direction } or { radial, center }
//! generator = { kind = "block", nx = 100, ny = 1, x = [0, 1], y = [0, 0.01] }
//!
//! [[body.region]]                                # zones of this body with centre in the box
//! name = "right"
//! x = [0.5, 1]                                   # and/or y = […]; inclusive
//! density = 0.125
//! pressure = 0.1                                 # any of density/energy/pressure/velocity
//!
//! [[boundary]]
//! tags = ["x_lo", "x_hi", "y_lo", "y_hi"]
//! kind = "symmetry_plane"
//!
//! [viscosity]                                    # optional: model, linear, quadratic, gamma, limiter
//! [hourglass]                                    # optional: alpha, sound_speed_min
//! [contact]                                      # optional: contact on (self_contact, walls,
//!                                                #   max_sweeps, tolerance, capture)
//! [erosion]                                      # optional: erosion on (strain_limit,
//!                                                #   void_fraction, mass, degenerate)
//! [resolution]                                   # optional: zones_per_radius, of = "<body>";
//!                                                #   generators may then leave out counts
//! [output]                                       # optional
//! fields = ["density", "pressure", "velocity"]   # default: every field
//! history_every = 1                              # cycles between history rows
//! tracer_interval = "10 ns"                      # optional; default: every cycle
//!
//! [[tracer]]                                     # a Lagrangian gauge ([`tracer`])
//! name = "free_surface"
//! position = ["4 mm", "25 um"]
//! body = "target"                                # optional
//! ```
//!
//! Values carry units (`"3.175 mm"`, `"6 km/s"`) or are SI numbers. Every refusal is a
//! [`DeckError`] naming file, line, column and key; unknown keys are refused with the closest
//! known one. `--set key=value` overrides ([`set`]) are applied to the parsed document first.
//! The whole deck — material files, meshes, boundary tags, r–z axis conditions — is checked
//! here; [`RunDeck::simulation`] then sets up the hydro and locates any set-up refusal too.
//! [`RunDeck::describe`] prints the resolved problem (`spall check`). The format is documented
//! in `docs/run-decks.md`.

mod body;
mod boundary;
pub mod contact;
pub mod describe;
pub mod erosion;
pub mod measure;
pub mod resolution;
pub mod set;
pub mod tracer;
pub mod values;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_impact;

use std::path::{Path, PathBuf};
use std::rc::Rc;

use hydro::boundary::build_boundaries;
use hydro::{
    Body, Controls, Geometry, HourglassParams, HydroError, Limiter, Mesh, Problem, SetupError,
    Simulation, ViscosityModel, ViscosityParams,
};

pub use body::{BodyMaterial, InitState, DEFAULT_GAS_CV, MAX_ZONES};
pub use boundary::KINDS as BOUNDARY_KINDS;
use values::{count, only_keys, place_of, quantity_list, string_list, Place};

use crate::error::DeckError;
use crate::tree::{self, Loc, Reader, Val};
use crate::units::Dimension::*;

/// A zone or point field a dump can hold (`[output] fields`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DumpField {
    Density,
    Pressure,
    Temperature,
    VoidFraction,
    PlasticStrain,
    Damage,
    /// The body id (int).
    Material,
    Energy,
    SoundSpeed,
    /// Deviatoric stress components and the von Mises stress.
    Stress,
    /// Artificial-viscosity pressure.
    Q,
    YieldStress,
    MeltTemperature,
    /// Failed flag (int).
    Failed,
    /// Point velocity.
    Velocity,
}

impl DumpField {
    pub const ALL: [DumpField; 15] = [
        DumpField::Density,
        DumpField::Pressure,
        DumpField::Temperature,
        DumpField::VoidFraction,
        DumpField::PlasticStrain,
        DumpField::Damage,
        DumpField::Material,
        DumpField::Energy,
        DumpField::SoundSpeed,
        DumpField::Stress,
        DumpField::Q,
        DumpField::YieldStress,
        DumpField::MeltTemperature,
        DumpField::Failed,
        DumpField::Velocity,
    ];

    /// The name used in decks.
    pub fn name(self) -> &'static str {
        match self {
            DumpField::Density => "density",
            DumpField::Pressure => "pressure",
            DumpField::Temperature => "temperature",
            DumpField::VoidFraction => "void_fraction",
            DumpField::PlasticStrain => "plastic_strain",
            DumpField::Damage => "damage",
            DumpField::Material => "material",
            DumpField::Energy => "energy",
            DumpField::SoundSpeed => "sound_speed",
            DumpField::Stress => "stress",
            DumpField::Q => "q",
            DumpField::YieldStress => "yield_stress",
            DumpField::MeltTemperature => "melt_temperature",
            DumpField::Failed => "failed",
            DumpField::Velocity => "velocity",
        }
    }
}

/// What the output reports about one hydro body (a deck body or one of its regions).
#[derive(Clone, Debug)]
pub struct BodyInfo {
    /// The body's or region's name.
    pub name: String,
    /// The deck body it belongs to (itself for a body).
    pub body: String,
    /// The material's name (`material.name` of the data file, or `ideal_gas`).
    pub material: String,
    pub model: String,
    pub material_file: Option<PathBuf>,
    /// Number of zones.
    pub zones: usize,
    pub init: InitState,
    pub place: Place,
}

/// A validated run deck.
#[derive(Clone, Debug)]
pub struct RunDeck {
    pub path: PathBuf,
    pub title: Option<String>,
    pub description: Option<String>,
    /// The hydro problem: bodies in deck order, then every body's regions.
    pub problem: Problem,
    /// One per `problem.bodies` entry.
    pub bodies: Vec<BodyInfo>,
    /// (qualified tag `body.tag`, kind) of every boundary condition.
    pub boundaries: Vec<(String, &'static str)>,
    /// Dump times strictly between 0 and `t_end` (s), increasing; the initial and final
    /// states are always dumped as well.
    pub dump_times: Vec<f64>,
    pub threads: Option<usize>,
    pub fields: Vec<DumpField>,
    /// Cycles between history rows (≥ 1).
    pub history_every: u64,
    /// `[[tracer]]` points, located in the initial mesh.
    pub tracers: Vec<tracer::Tracer>,
    /// `[output] tracer_interval` (s); `None`: a tracer record every cycle.
    pub tracer_interval: Option<f64>,
    /// Contour plots (`[output] plot_times`, `plot_fields`; [`measure::read_plots`]).
    pub plots: measure::PlotSpec,
    /// Impact measurements (`[measure]`; [`measure::read_measure`]).
    pub measure: Option<measure::MeasureSpec>,
    /// `run.restart_interval` (s): a restart file every this much simulated time.
    pub restart_interval: Option<f64>,
    /// `run.restart_every_cycles`: a restart file every this many cycles.
    pub restart_every_cycles: Option<u64>,
    /// `run.energy_error_max` (–): a cycle after which |energy drift| / |initial total|
    /// exceeds it stops the run as failed; `None` (`0` or `"off"`): no check. Default
    /// [`DEFAULT_ENERGY_ERROR_MAX`].
    pub energy_error_max: Option<f64>,
    /// The `--set` arguments applied, as given.
    pub overrides: Vec<String>,
    /// The `[resolution]` table, if any.
    pub resolution: Option<resolution::Resolution>,
    places: Vec<(String, Place)>,
    generators: Vec<Place>,
}

/// The default `run.energy_error_max`: 0.2. The drift of every shipped deck stays well
/// below it during the whole run (largest: r–z Sedov, 7.1 % at its end; the Horz cases
/// ≤ 0.4 %), while a run that runs away passes it in the first cycle of the runaway
/// (docs/run-decks.md, "A failing run").
pub const DEFAULT_ENERGY_ERROR_MAX: f64 = 0.2;

/// Most dumps a deck may ask for.
pub const MAX_DUMPS: usize = 100_000;

/// Read and validate a run deck, applying `sets` (`key=value`, see [`set`]) first.
pub fn load_run_deck(path: impl AsRef<Path>, sets: &[String]) -> Result<RunDeck, DeckError> {
    let path = path.as_ref();
    let text = crate::material_file::read_text(path)?;
    parse_run_deck(&text, path, sets)
}

/// Parse a run deck from text; `path` locates material files and appears in messages.
pub fn parse_run_deck(text: &str, path: &Path, sets: &[String]) -> Result<RunDeck, DeckError> {
    let mut root = tree::parse(text, path)?;
    for s in sets {
        let o = set::parse_set(s)?;
        set::apply_set(&mut root, &o)?;
    }
    let root_loc = Loc {
        file: Rc::new(path.to_path_buf()),
        line: 1,
        column: 1,
    };
    let deck_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut r = Reader::new("", &root, root_loc.clone());
    only_keys(
        &mut r,
        &[
            "title",
            "description",
            "run",
            "body",
            "boundary",
            "viscosity",
            "hourglass",
            "output",
            "tracer",
            "contact",
            "erosion",
            "resolution",
            "measure",
        ],
    )?;
    let title = r.opt_string("title")?.map(|t| t.0);
    let description = r.opt_string("description")?.map(|t| t.0);
    let mut places: Vec<(String, Place)> = Vec::new();

    // [run]
    let mut run = r.table("run")?;
    only_keys(
        &mut run,
        &[
            "geometry",
            "t_end",
            "cfl",
            "cfl_volume",
            "dt_init",
            "dt_max",
            "dt_floor",
            "dt_growth",
            "dump_times",
            "dump_interval",
            "threads",
            "restart_interval",
            "restart_every_cycles",
            "energy_error_max",
        ],
    )?;
    let (geometry, gloc) = run.choice("geometry", &["planar", "rz"])?;
    places.push(("geometry".into(), Place::new(&gloc, "run.geometry")));
    let geometry = if geometry == "rz" {
        Geometry::Rz
    } else {
        Geometry::Planar
    };
    let t_end_q = run.quantity("t_end", Time)?;
    let t_end = t_end_q.value;
    places.push(("t_end".into(), Place::new(&t_end_q.loc, "run.t_end")));
    if t_end.is_nan() || t_end <= 0.0 {
        return Err(t_end_q
            .loc
            .err("run.t_end", format!("must be > 0, got {t_end} s")));
    }
    let mut controls = Controls::default();
    for (key, name, dim, slot) in [
        (
            "cfl",
            "controls.cfl",
            Dimensionless,
            &mut controls.cfl as &mut f64,
        ),
        (
            "cfl_volume",
            "controls.cfl_volume",
            Dimensionless,
            &mut controls.cfl_volume,
        ),
        ("dt_init", "controls.dt_init", Time, &mut controls.dt_init),
        ("dt_max", "controls.dt_max", Time, &mut controls.dt_max),
        ("dt_floor", "controls.dt_min", Time, &mut controls.dt_min),
        (
            "dt_growth",
            "controls.dt_growth",
            Dimensionless,
            &mut controls.dt_growth,
        ),
    ] {
        places.push((name.into(), place_of(&run, key)));
        if let Some(q) = run.opt_quantity(key, dim)? {
            *slot = q.value;
        }
    }
    let dump_times = read_dumps(&mut run, t_end)?;
    let threads = count(&mut run, "threads", 1, 4096)?;
    let restart_interval = match run.opt_quantity("restart_interval", Time)? {
        Some(q) if !(q.value > 0.0 && q.value.is_finite()) => {
            return Err(q.loc.err(
                "run.restart_interval",
                format!("must be finite and > 0, got {} s", q.value),
            ))
        }
        q => q.map(|q| q.value),
    };
    let restart_every_cycles =
        count(&mut run, "restart_every_cycles", 1, 1 << 40)?.map(|n| n as u64);
    let energy_error_max = read_energy_error_max(&mut run)?;
    run.finish()?;
    controls
        .validate()
        .map_err(|e| locate_param(&places, &root_loc, &e))?;

    // [viscosity], [hourglass]
    let mut viscosity = ViscosityParams::default();
    if let Some(mut v) = r.opt_table("viscosity")? {
        only_keys(
            &mut v,
            &["model", "linear", "quadratic", "gamma", "limiter"],
        )?;
        if let Some((m, _)) = v.opt_choice("model", &["tensor", "edge"])? {
            viscosity.model = if m == "edge" {
                ViscosityModel::Edge
            } else {
                ViscosityModel::Tensor
            };
        }
        for (key, slot) in [
            ("linear", &mut viscosity.linear as &mut f64),
            ("quadratic", &mut viscosity.quadratic),
            ("gamma", &mut viscosity.gamma),
        ] {
            places.push((format!("viscosity.{key}"), place_of(&v, key)));
            if let Some(q) = v.opt_quantity(key, Dimensionless)? {
                *slot = q.value;
            }
        }
        if let Some((l, _)) = v.opt_choice(
            "limiter",
            &["christensen", "christensen_whole_jump", "none"],
        )? {
            viscosity.limiter = match l {
                "none" => Limiter::None,
                "christensen_whole_jump" => Limiter::ChristensenWholeJump,
                _ => Limiter::Christensen,
            };
        }
        v.finish()?;
    }
    viscosity
        .validate()
        .map_err(|e| locate_param(&places, &root_loc, &e))?;
    let mut hourglass = HourglassParams::default();
    if let Some(mut h) = r.opt_table("hourglass")? {
        only_keys(&mut h, &["alpha", "sound_speed_min"])?;
        places.push(("hourglass.alpha".into(), place_of(&h, "alpha")));
        places.push((
            "hourglass.sound_speed_min".into(),
            place_of(&h, "sound_speed_min"),
        ));
        if let Some(q) = h.opt_quantity("alpha", Dimensionless)? {
            hourglass.alpha = q.value;
        }
        if let Some(q) = h.opt_quantity("sound_speed_min", Velocity)? {
            hourglass.sound_speed_min = q.value;
        }
        h.finish()?;
    }
    hourglass
        .validate()
        .map_err(|e| locate_param(&places, &root_loc, &e))?;

    // [output]
    let mut fields = DumpField::ALL.to_vec();
    let mut history_every = 1;
    let mut tracer_interval = None;
    let mut plots = measure::PlotSpec::default();
    if let Some(mut o) = r.opt_table("output")? {
        only_keys(
            &mut o,
            &[
                "fields",
                "history_every",
                "tracer_interval",
                "plot_times",
                "plot_fields",
            ],
        )?;
        tracer_interval = tracer::read_interval(&mut o)?;
        plots = measure::read_plots(&mut o, t_end)?;
        if let Some(list) = string_list(&mut o, "fields")? {
            fields.clear();
            let names: Vec<&str> = DumpField::ALL.iter().map(|f| f.name()).collect();
            for (i, (name, loc)) in list.iter().enumerate() {
                match DumpField::ALL.iter().find(|f| f.name() == name) {
                    Some(f) if !fields.contains(f) => fields.push(*f),
                    Some(_) => {
                        return Err(loc.err(
                            format!("output.fields[{i}]"),
                            format!("\"{name}\" is listed twice"),
                        ))
                    }
                    None => {
                        let hint = crate::suggest::closest(name, &names)
                            .map(|c| format!(" (did you mean \"{c}\"?)"))
                            .unwrap_or_default();
                        return Err(loc.err(
                            format!("output.fields[{i}]"),
                            format!(
                                "unknown field \"{name}\"{hint}; the fields are: {}",
                                names.join(", ")
                            ),
                        ));
                    }
                }
            }
        }
        if let Some(n) = count(&mut o, "history_every", 1, 1 << 40)? {
            history_every = n as u64;
        }
        o.finish()?;
    }

    // [contact], [erosion], [resolution]
    let contact = contact::read_contact(&mut r, &mut places)?;
    if let Some(c) = &contact {
        c.validate()
            .map_err(|e| locate_param(&places, &root_loc, &e))?;
    }
    let erosion = erosion::read_erosion(&mut r, &mut places)?;
    if let Some(e) = &erosion {
        e.validate()
            .map_err(|e| locate_param(&places, &root_loc, &e))?;
    }
    let resolution = resolution::read_resolution(&mut r)?;
    let h = resolution.as_ref().map(|r| r.size);
    let measure = measure::read_measure(&mut r)?;

    // [[body]]
    let mut bodies = Vec::new();
    match r.raw("body") {
        None => return Err(root_loc.err("body", "missing: a run deck needs at least one [[body]]")),
        Some(e) => {
            let Val::Array(items) = &e.node.val else {
                return Err(e.node.loc.err("body", "expected [[body]] tables"));
            };
            for (i, it) in items.iter().enumerate() {
                let Val::Table(t) = &it.val else {
                    return Err(it.loc.err(
                        format!("body.{i}"),
                        format!("expected a table, got {}", it.val.type_name()),
                    ));
                };
                let b = body::read_body(t, &it.loc, i, &deck_dir, h)?;
                if bodies.iter().any(|o: &body::DeckBody| {
                    o.name == b.name || o.regions.iter().any(|g| g.name == b.name)
                }) || b
                    .regions
                    .iter()
                    .any(|g| bodies.iter().any(|o: &body::DeckBody| o.name == g.name))
                {
                    return Err(b
                        .place
                        .err(format!("duplicate body or region name \"{}\"", b.name)));
                }
                bodies.push(b);
            }
            if bodies.is_empty() {
                return Err(e
                    .node
                    .loc
                    .err("body", "missing: a run deck needs at least one [[body]]"));
            }
        }
    }

    // [[boundary]]
    let mut deck_boundaries = Vec::new();
    if let Some(e) = r.raw("boundary") {
        let Val::Array(items) = &e.node.val else {
            return Err(e.node.loc.err("boundary", "expected [[boundary]] tables"));
        };
        for (i, it) in items.iter().enumerate() {
            let Val::Table(t) = &it.val else {
                return Err(it.loc.err(
                    format!("boundary.{i}"),
                    format!("expected a table, got {}", it.val.type_name()),
                ));
            };
            deck_boundaries.push(boundary::read_boundary(t, &it.loc, i)?);
        }
    }
    let deck_tracers = tracer::read_tracers(r.raw("tracer"))?;
    r.finish()?;

    // Assemble: one mesh, tags qualified by body name, regions as further bodies.
    let mut mesh: Option<Mesh> = None;
    let mut infos = Vec::new();
    let mut hbodies = Vec::new();
    let mut generators = Vec::new();
    for (b, db) in bodies.iter().enumerate() {
        let mut m = db.mesh.clone();
        if geometry == Geometry::Rz {
            if let Some(p) = m.points.x.iter().find(|p| p.x < 0.0) {
                return Err(db.generator.err(format!(
                    "r–z geometry needs x = r >= 0, but the mesh has a point at ({:e}, {:e}) m",
                    p.x, p.y
                )));
            }
        }
        m.set_body(b as u32);
        for t in m.boundary.tags.iter_mut() {
            *t = format!("{}.{t}", db.name);
        }
        mesh = Some(match mesh {
            None => m,
            Some(prev) => prev
                .append(&m)
                .map_err(|e| db.generator.err(format!("cannot add the mesh: {e}")))?,
        });
        hbodies.push(Body {
            name: db.name.clone(),
            material: db.material.material,
            density: db.init.density,
            energy: db.init.energy,
            velocity: db.init.velocity,
        });
        infos.push(info(db, &db.name, db.init, db.place.clone()));
        generators.push(db.generator.clone());
    }
    let mut mesh = mesh.expect("at least one body");
    for (b, db) in bodies.iter().enumerate() {
        for reg in &db.regions {
            let id = hbodies.len() as u32;
            let mut n = 0;
            for z in 0..mesh.n_zones() {
                if mesh.zones.body[z] == b as u32 && body::in_box(mesh.zone_center(z), reg.x, reg.y)
                {
                    mesh.zones.body[z] = id;
                    n += 1;
                }
            }
            if n == 0 {
                return Err(reg.place.err(format!(
                    "the region holds no zone of body `{}` (a zone belongs to it when its centre lies in the box)",
                    db.name
                )));
            }
            hbodies.push(Body {
                name: reg.name.clone(),
                material: db.material.material,
                density: reg.init.density,
                energy: reg.init.energy,
                velocity: reg.init.velocity,
            });
            infos.push(info(db, &reg.name, reg.init, reg.place.clone()));
            generators.push(db.generator.clone());
        }
    }
    for (b, i) in infos.iter_mut().enumerate() {
        i.zones = mesh.zones.body.iter().filter(|&&x| x == b as u32).count();
        if i.zones == 0 {
            return Err(i
                .place
                .err("every zone of the body lies in its regions: nothing is left of it"));
        }
    }
    let names: Vec<String> = bodies.iter().map(|b| b.name.clone()).collect();
    let resolved = boundary::resolve(&deck_boundaries, mesh.tag_names(), &names)?;
    let kinds: Vec<(String, &'static str)> = resolved
        .iter()
        .map(|(s, _, k)| (s.tag.clone(), *k))
        .collect();
    places.extend(
        resolved
            .iter()
            .map(|(s, p, _)| (format!("tag:{}", s.tag), p.clone())),
    );
    let specs: Vec<_> = resolved.into_iter().map(|(s, _, _)| s).collect();
    let tracers = tracer::resolve(&deck_tracers, &mesh, &infos)?;

    let measure = measure::resolve_measure(measure, &infos)?;
    let mut deck = RunDeck {
        path: path.to_path_buf(),
        title,
        description,
        problem: Problem {
            mesh,
            bodies: hbodies,
            boundaries: specs,
            geometry,
            t_end,
            controls,
            viscosity,
            hourglass,
            contact,
            erosion,
        },
        bodies: infos,
        boundaries: kinds,
        dump_times,
        threads,
        fields,
        history_every,
        tracers,
        tracer_interval,
        plots,
        measure,
        restart_interval,
        restart_every_cycles,
        energy_error_max,
        overrides: sets.to_vec(),
        resolution,
        places,
        generators,
    };
    // The boundary set-up checks (r–z axis held, radii >= 0) before any physics.
    if let Err(e) = build_boundaries(&deck.problem.mesh, &deck.problem.boundaries, geometry) {
        return Err(deck.locate(&e));
    }
    deck.places.shrink_to_fit();
    Ok(deck)
}

/// `run.energy_error_max`: a number ≥ 0 (a fraction; `0` turns the check off) or `"off"`;
/// absent: [`DEFAULT_ENERGY_ERROR_MAX`].
fn read_energy_error_max(run: &mut Reader) -> Result<Option<f64>, DeckError> {
    const KEY: &str = "energy_error_max";
    let off = matches!(
        run.table.get(KEY).map(|e| &e.node.val),
        Some(Val::Str(s)) if s == "off"
    );
    if off {
        run.allow(KEY);
        return Ok(None);
    }
    let q = run.opt_quantity(KEY, Dimensionless).map_err(|mut e| {
        e.reason.push_str(" (or \"off\": no check)");
        e
    })?;
    match q {
        None => Ok(Some(DEFAULT_ENERGY_ERROR_MAX)),
        Some(q) if q.value == 0.0 => Ok(None),
        Some(q) if q.value > 0.0 && q.value.is_finite() => Ok(Some(q.value)),
        Some(q) => Err(q.loc.err(
            run.dotted(KEY),
            format!(
                "must be a finite fraction >= 0 (0 or \"off\": no check), got {}",
                q.value
            ),
        )),
    }
}

fn info(db: &body::DeckBody, name: &str, init: InitState, place: Place) -> BodyInfo {
    BodyInfo {
        name: name.to_string(),
        body: db.name.clone(),
        material: db.material.name.clone(),
        model: db.material.model.clone(),
        material_file: db.material.file.clone(),
        zones: 0,
        init,
        place,
    }
}

/// `dump_times = [...]` or `dump_interval = "..."` (not both) → times in (0, t_end).
fn read_dumps(run: &mut Reader, t_end: f64) -> Result<Vec<f64>, DeckError> {
    let list = quantity_list(run, "dump_times", Time)?;
    let interval = run.opt_quantity("dump_interval", Time)?;
    match (list, interval) {
        (Some(_), Some(q)) => Err(q.loc.err(
            "run.dump_interval",
            "give either `dump_times` or `dump_interval`, not both",
        )),
        (Some((times, loc)), None) => {
            let mut prev = 0.0;
            for (i, &t) in times.iter().enumerate() {
                if t.is_nan() || t <= prev || t > t_end {
                    return Err(loc.err(
                        format!("run.dump_times[{i}]"),
                        format!("dump times must increase and lie in (0, t_end = {t_end:e} s], got {t:e} s"),
                    ));
                }
                prev = t;
            }
            if times.len() > MAX_DUMPS {
                return Err(loc.err("run.dump_times", format!("more than {MAX_DUMPS} dumps")));
            }
            Ok(times.into_iter().filter(|&t| t < t_end).collect())
        }
        (None, Some(q)) => {
            if q.value.is_nan() || q.value <= 0.0 {
                return Err(q.loc.err(
                    "run.dump_interval",
                    format!("must be > 0, got {} s", q.value),
                ));
            }
            let n = (t_end / q.value).floor();
            if n > MAX_DUMPS as f64 {
                return Err(q.loc.err(
                    "run.dump_interval",
                    format!("{n} dumps to t_end is more than {MAX_DUMPS}"),
                ));
            }
            Ok((1..=n as usize)
                .map(|k| k as f64 * q.value)
                .filter(|&t| t < t_end * (1.0 - 1e-12))
                .collect())
        }
        (None, None) => Ok(Vec::new()),
    }
}

fn locate_param(places: &[(String, Place)], root: &Loc, e: &material::ParamError) -> DeckError {
    match places.iter().find(|(n, _)| n == e.name) {
        Some((_, p)) => p.err(e.reason.clone()),
        None => root.err(e.name, e.reason.clone()),
    }
}

impl RunDeck {
    /// Number of zones.
    pub fn zones(&self) -> usize {
        self.problem.mesh.n_zones()
    }

    /// Set up the hydro (initial states, masses, boundary conditions, first step); a refusal
    /// is located in the deck.
    pub fn simulation(&self) -> Result<Simulation, DeckError> {
        Simulation::new(self.problem.clone()).map_err(|e| match e {
            HydroError::Setup(s) => self.locate(&s),
            other => Place {
                path: self.path.clone(),
                line: 1,
                column: 1,
                key: String::new(),
            }
            .err(other.to_string()),
        })
    }

    fn place(&self, name: &str) -> Option<&Place> {
        self.places.iter().find(|(n, _)| n == name).map(|(_, p)| p)
    }

    /// The body a point belongs to (of its first zone).
    fn body_of_point(&self, p: usize) -> usize {
        let m = &self.problem.mesh;
        let c = m.point_corners.of(p).first().copied().unwrap_or(0);
        m.zones.body[(c / 4) as usize] as usize
    }

    /// Map a hydro set-up refusal back to the deck key it comes from.
    pub fn locate(&self, e: &SetupError) -> DeckError {
        let deck_start = Place {
            path: self.path.clone(),
            line: 1,
            column: 1,
            key: String::new(),
        };
        let at = |name: &str| {
            self.place(name)
                .cloned()
                .unwrap_or_else(|| deck_start.clone())
        };
        match e {
            SetupError::EndTime(_) => at("t_end").err(e.to_string()),
            SetupError::Param(p) => at(p.name).err(p.reason.clone()),
            SetupError::BadBody { body, .. } | SetupError::Material { body, .. } => {
                match self.bodies.get(*body) {
                    Some(b) => b.place.err(e.to_string()),
                    None => deck_start.err(e.to_string()),
                }
            }
            SetupError::NegativeRadius { point, .. } => {
                let b = self.body_of_point(*point);
                self.generators
                    .get(b)
                    .cloned()
                    .unwrap_or(deck_start)
                    .err(e.to_string())
            }
            SetupError::AxisPointFree { point, .. } => {
                let b = self.body_of_point(*point);
                let body = self.bodies.get(b).map_or("?", |i| i.body.as_str());
                at("geometry").err(format!(
                    "{e}: in r–z, body `{body}` needs a [[boundary]] with kind = \"symmetry_axis\" on its edges at x = 0 \
                     (tag \"axis\" of a cylinder or half_disc, \"x_lo\" of a block)"
                ))
            }
            SetupError::UnknownTag { tag, .. } => at(&format!("tag:{tag}")).err(e.to_string()),
            SetupError::Mesh(_)
            | SetupError::MissingBody { .. }
            | SetupError::BadVelocities { .. } => self
                .generators
                .first()
                .cloned()
                .unwrap_or(deck_start)
                .err(e.to_string()),
        }
    }
}
