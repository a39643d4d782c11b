//! The fully resolved problem of a validated run deck, as text (`spall check DECK`, and the
//! short form at the start of `spall run`).
//!
//! Everything is printed from the validated structures ([`RunDeck`], its [`hydro::Problem`]
//! and mesh), never from the deck's text, so the printout is what the run will use. A value
//! equal to the built-in default is marked `(default)`; every dimensional value carries its SI
//! unit.

use std::fmt::Write as _;

use hydro::{
    Boundary, Controls, Geometry, HourglassParams, InitialVelocity, Limiter, ViscosityModel,
    ViscosityParams,
};
use material::Material;

use super::RunDeck;

/// A number as written in the printout: to 12 significant digits (so that a unit conversion's
/// round-off does not show), plain between 1e-3 and 1e6, else in exponent form.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let r: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    let a = r.abs();
    if r == 0.0 || (1e-3..1e6).contains(&a) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

fn mark(is_default: bool) -> &'static str {
    if is_default {
        " (default)"
    } else {
        ""
    }
}

/// `key = value unit` with the default mark.
fn line(out: &mut String, key: &str, v: f64, unit: &str, default: f64) {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let _ = writeln!(out, "  {key} = {}{u}{}", num(v), mark(v == default));
}

fn velocity(v: &InitialVelocity) -> String {
    match v {
        InitialVelocity::Uniform(u) => format!("({}, {}) m/s", num(u.x), num(u.y)),
        InitialVelocity::Radial { center, speed } => format!(
            "radial {} m/s about ({}, {}) m",
            num(*speed),
            num(center.x),
            num(center.y)
        ),
    }
}

/// The key constants of a material, with units.
pub fn material_constants(m: &Material) -> String {
    match m {
        Material::IdealGas(g) => format!("gamma = {}, cv = {} J/(kg K)", num(g.gamma), num(g.cv)),
        Material::Metal(mt) => {
            let d = match &mt.damage {
                Some(d) => format!(
                    "microdamage on (xi0 = {}, xi_F = {})",
                    num(d.xi0),
                    num(d.xi_f)
                ),
                None => "microdamage off".into(),
            };
            format!(
                "rho0 = {} kg/m3, K0 = {} Pa, mu0 = {} Pa, c0 = {} m/s, s = {}, Gamma0 = {}, \
                 Y0 (C1) = {} Pa, T0 = {} K; {d}",
                num(mt.reference_density()),
                num(mt.moduli.k0),
                num(mt.moduli.mu0),
                num(mt.eos.c0),
                num(mt.eos.s),
                num(mt.eos.gamma0),
                num(mt.strength.c1),
                num(mt.t0)
            )
        }
        Material::Jh2(j) => format!(
            "rho0 = {} kg/m3, G = {} Pa, K1 = {} Pa, A = {}, B = {}, C = {}, M = {}, N = {}",
            num(j.rho0),
            num(j.shear_modulus),
            num(j.k1),
            num(j.a),
            num(j.b),
            num(j.c),
            num(j.m),
            num(j.n)
        ),
    }
}

fn boundary_text(b: &Boundary) -> String {
    match b {
        Boundary::Axis => "symmetry axis (radial velocity 0)".into(),
        Boundary::Symmetry => "symmetry plane (normal velocity 0)".into(),
        Boundary::Free => "free surface".into(),
        Boundary::Velocity { x, y } => {
            let c = |v: &Option<f64>| v.map_or("free".to_string(), |v| format!("{} m/s", num(v)));
            format!("velocity ux = {}, uy = {}", c(x), c(y))
        }
        Boundary::Pressure(p) => format!("applied pressure {} Pa", num(*p)),
        Boundary::Transmit { ambient_pressure } => format!(
            "transmitting (ambient pressure {} Pa)",
            num(*ambient_pressure)
        ),
    }
}

impl RunDeck {
    /// Number of boundary edges carrying each mesh tag, in the mesh's tag order.
    pub fn edges_per_tag(&self) -> Vec<(String, usize)> {
        let b = &self.problem.mesh.boundary;
        let mut n = vec![0usize; b.tags.len()];
        for s in &b.segments {
            if let Some(k) = n.get_mut(s.tag as usize) {
                *k += 1;
            }
        }
        b.tags.iter().cloned().zip(n).collect()
    }

    /// The mesh tags no `[[boundary]]` names: free surfaces.
    pub fn free_tags(&self) -> Vec<String> {
        self.problem
            .mesh
            .boundary
            .tags
            .iter()
            .filter(|t| !self.problem.boundaries.iter().any(|b| &b.tag == *t))
            .cloned()
            .collect()
    }

    /// The short set-up (a few lines): title, zones, bodies and materials, t_end.
    pub fn summary_lines(&self) -> String {
        let p = &self.problem;
        let mut o = String::new();
        let _ = writeln!(
            o,
            "{} ({})",
            self.title.as_deref().unwrap_or("(untitled)"),
            self.path.display()
        );
        let _ = writeln!(
            o,
            "  {}, {} zones, {} points, t_end = {} s, {} tracer(s)",
            match p.geometry {
                Geometry::Planar => "planar",
                Geometry::Rz => "r-z",
            },
            p.mesh.n_zones(),
            p.mesh.n_points(),
            num(p.t_end),
            self.tracers.len()
        );
        for b in &self.bodies {
            let file = b
                .material_file
                .as_ref()
                .map(|f| format!(" from {}", f.display()))
                .unwrap_or_default();
            let _ = writeln!(
                o,
                "  body `{}`: {} zones of {} ({}){file}",
                b.name, b.zones, b.material, b.model
            );
        }
        o
    }

    /// The fully resolved problem: every section and key, defaults marked, units shown.
    pub fn describe(&self) -> String {
        let p = &self.problem;
        let mut o = String::new();
        let _ = writeln!(o, "run deck {}", self.path.display());
        let _ = writeln!(
            o,
            "title = {}",
            self.title
                .as_deref()
                .map_or("(none)".to_string(), |t| format!("\"{t}\""))
        );
        if let Some(d) = &self.description {
            let _ = writeln!(o, "description = \"{d}\"");
        }
        if !self.overrides.is_empty() {
            let _ = writeln!(o, "--set applied: {}", self.overrides.join(" "));
        }

        let _ = writeln!(o, "\n[run]");
        let _ = writeln!(
            o,
            "  geometry = {}",
            match p.geometry {
                Geometry::Planar => "planar",
                Geometry::Rz => "rz (x = r, y = z; per radian)",
            }
        );
        let _ = writeln!(o, "  t_end = {} s", num(p.t_end));
        let d = Controls::default();
        let c = &p.controls;
        line(&mut o, "cfl", c.cfl, "", d.cfl);
        line(&mut o, "cfl_volume", c.cfl_volume, "", d.cfl_volume);
        line(&mut o, "dt_init", c.dt_init, "s", d.dt_init);
        if c.dt_max.is_finite() {
            line(&mut o, "dt_max", c.dt_max, "s", d.dt_max);
        } else {
            let _ = writeln!(o, "  dt_max = none{}", mark(!d.dt_max.is_finite()));
        }
        line(&mut o, "dt_floor", c.dt_min, "s", d.dt_min);
        line(&mut o, "dt_growth", c.dt_growth, "", d.dt_growth);
        match self.energy_error_max {
            Some(e) => line(
                &mut o,
                "energy_error_max",
                e,
                "",
                super::DEFAULT_ENERGY_ERROR_MAX,
            ),
            None => {
                let _ = writeln!(o, "  energy_error_max = off (no energy-balance check)");
            }
        }
        if self.dump_times.is_empty() {
            let _ = writeln!(o, "  dumps = initial and final only (default)");
        } else {
            let shown: Vec<String> = self.dump_times.iter().take(8).map(|t| num(*t)).collect();
            let more = if self.dump_times.len() > 8 {
                ", …"
            } else {
                ""
            };
            let _ = writeln!(
                o,
                "  dump_times = [{}{more}] s ({} dumps between the initial and final ones)",
                shown.join(", "),
                self.dump_times.len()
            );
        }
        match self.threads {
            Some(n) => {
                let _ = writeln!(o, "  threads = {n}");
            }
            None => {
                let _ = writeln!(o, "  threads = all cores (default)");
            }
        }

        let v = &p.viscosity;
        let dv = ViscosityParams::default();
        let _ = writeln!(o, "\n[viscosity]");
        let _ = writeln!(
            o,
            "  model = {}{}",
            match v.model {
                ViscosityModel::Tensor => "tensor",
                ViscosityModel::Edge => "edge",
            },
            mark(v.model == dv.model)
        );
        line(&mut o, "linear", v.linear, "", dv.linear);
        line(&mut o, "quadratic", v.quadratic, "", dv.quadratic);
        line(&mut o, "gamma", v.gamma, "", dv.gamma);
        let _ = writeln!(
            o,
            "  limiter = {}{}",
            match v.limiter {
                Limiter::Christensen => "christensen",
                Limiter::ChristensenWholeJump => "christensen_whole_jump",
                Limiter::None => "none",
            },
            mark(v.limiter == dv.limiter)
        );
        let h = &p.hourglass;
        let dh = HourglassParams::default();
        let _ = writeln!(o, "\n[hourglass]");
        line(&mut o, "alpha", h.alpha, "", dh.alpha);
        line(
            &mut o,
            "sound_speed_min",
            h.sound_speed_min,
            "m/s",
            dh.sound_speed_min,
        );

        let _ = writeln!(o, "\n[output]");
        let names: Vec<&str> = self.fields.iter().map(|f| f.name()).collect();
        let _ = writeln!(
            o,
            "  fields = [{}]{}",
            names.join(", "),
            mark(self.fields == super::DumpField::ALL)
        );
        let _ = writeln!(
            o,
            "  history_every = {} cycle(s){}",
            self.history_every,
            mark(self.history_every == 1)
        );
        match self.tracer_interval {
            Some(t) => {
                let _ = writeln!(o, "  tracer_interval = {} s", num(t));
            }
            None => {
                let _ = writeln!(o, "  tracer_interval = every cycle (default)");
            }
        }
        let times: Vec<String> = self.plots.times.iter().map(|&t| num(t)).collect();
        let _ = writeln!(
            o,
            "  plot_times = [{}] s{}",
            times.join(", "),
            mark(times.is_empty())
        );
        let pf: Vec<&str> = self.plots.fields.iter().map(|f| f.name()).collect();
        let _ = writeln!(o, "  plot_fields = [{}]", pf.join(", "));
        match (self.restart_interval, self.restart_every_cycles) {
            (None, None) => {
                let _ = writeln!(o, "  restarts = none (default)");
            }
            (i, c) => {
                if let Some(i) = i {
                    let _ = writeln!(o, "  run.restart_interval = {} s", num(i));
                }
                if let Some(c) = c {
                    let _ = writeln!(o, "  run.restart_every_cycles = {c}");
                }
            }
        }

        let _ = writeln!(o, "\n[contact]");
        match &p.contact {
            None => {
                let _ = writeln!(o, "  off (default: no [contact] table)");
            }
            Some(c) => {
                let d = hydro::ContactParams::default();
                let _ = writeln!(
                    o,
                    "  self_contact = {}{}",
                    c.self_contact,
                    mark(c.self_contact == d.self_contact)
                );
                let _ = writeln!(o, "  walls = {}", c.walls.len());
                let _ = writeln!(
                    o,
                    "  max_sweeps = {}{}",
                    c.max_sweeps,
                    mark(c.max_sweeps == d.max_sweeps)
                );
                line(&mut o, "tolerance", c.tolerance, "", d.tolerance);
                line(&mut o, "capture", c.capture, "", d.capture);
            }
        }
        let _ = writeln!(o, "\n[erosion]");
        match &p.erosion {
            None => {
                let _ = writeln!(o, "  off (default: no [erosion] table)");
            }
            Some(e) => {
                let d = hydro::ErosionParams::default();
                let _ = writeln!(
                    o,
                    "  strain_limit = {}{}",
                    e.strain_limit.map_or("none".to_string(), num),
                    mark(e.strain_limit == d.strain_limit)
                );
                let _ = writeln!(
                    o,
                    "  void_fraction = {}{}",
                    e.void_fraction,
                    mark(e.void_fraction == d.void_fraction)
                );
                let _ = writeln!(
                    o,
                    "  mass = {}{}",
                    match e.mass {
                        hydro::ErodedMass::Keep => "keep",
                        hydro::ErodedMass::Discard => "discard",
                    },
                    mark(e.mass == d.mass)
                );
                let _ = writeln!(
                    o,
                    "  degenerate = {}{}",
                    e.degenerate,
                    mark(e.degenerate == d.degenerate)
                );
                let _ = writeln!(
                    o,
                    "  dt_min = {}{}",
                    e.dt_min
                        .map_or("none".to_string(), |t| format!("{} s", num(t))),
                    mark(e.dt_min == d.dt_min)
                );
            }
        }
        if let Some(r) = &self.resolution {
            let _ = writeln!(o, "\n[resolution]");
            let _ = writeln!(
                o,
                "  zones_per_radius = {} of body `{}`: nominal zone size {} m",
                r.zones_per_radius,
                r.of,
                num(r.size)
            );
        }
        if let Some(m) = &self.measure {
            let _ = writeln!(o, "\n[measure]");
            let _ = writeln!(o, "  target = {}", m.target);
            let dm = hydro::measure::MeasureParams::default();
            line(
                &mut o,
                "spall_band",
                m.params.spall_band,
                "x thickness",
                dm.spall_band,
            );
            line(
                &mut o,
                "detach_min_size",
                m.params.detach_min_size,
                "x thickness",
                dm.detach_min_size,
            );
            for r in &m.references {
                let _ = writeln!(
                    o,
                    "  {} ({}): {} value(s)",
                    r.name,
                    r.source,
                    r.values.len()
                );
            }
        }

        let _ = writeln!(o, "\n[mesh]");
        let q = p.mesh.quality();
        let _ = writeln!(
            o,
            "  {} zones, {} points; zone area {} to {} m2, aspect ratio {} to {}, \
             interior angles {} to {} deg, {} inverted",
            p.mesh.n_zones(),
            p.mesh.n_points(),
            num(q.min_area),
            num(q.max_area),
            num(q.min_aspect),
            num(q.max_aspect),
            num(q.min_angle_deg),
            num(q.max_angle_deg),
            q.inverted
        );

        for (id, (b, hb)) in self.bodies.iter().zip(&p.bodies).enumerate() {
            let region = if b.name == b.body {
                String::new()
            } else {
                format!(" (region of `{}`)", b.body)
            };
            let _ = writeln!(o, "\n[[body]] `{}`{region}: id {id}", b.name);
            let own: Vec<[u32; 4]> = p
                .mesh
                .zones
                .points
                .iter()
                .zip(&p.mesh.zones.body)
                .filter(|(_, &bz)| bz as usize == id)
                .map(|(q, _)| *q)
                .collect();
            let q = hydro::MeshQuality::of(&p.mesh.points.x, &own);
            let _ = writeln!(
                o,
                "  zones = {} (area {} to {} m2, aspect ratio {} to {}, angles {} to {} deg, {} inverted)",
                b.zones,
                num(q.min_area),
                num(q.max_area),
                num(q.min_aspect),
                num(q.max_aspect),
                num(q.min_angle_deg),
                num(q.max_angle_deg),
                q.inverted
            );
            let _ = writeln!(
                o,
                "  material = {} (model {}){}",
                b.material,
                b.model,
                b.material_file
                    .as_ref()
                    .map(|f| format!(", file {}", f.display()))
                    .unwrap_or_else(|| ", inline".into())
            );
            let _ = writeln!(o, "    {}", material_constants(&hb.material));
            let rho0 = hb.material.reference_density();
            let is_ref = !matches!(hb.material, Material::IdealGas(_)) && hb.density == rho0;
            let _ = writeln!(
                o,
                "  density = {} kg/m3{}",
                num(hb.density),
                if is_ref { " (default: reference)" } else { "" }
            );
            let _ = writeln!(o, "  energy = {} J/kg", num(hb.energy));
            let _ = writeln!(o, "  velocity = {}", velocity(&hb.velocity));
        }

        let _ = writeln!(o, "\n[[boundary]]");
        let edges = self.edges_per_tag();
        for spec in &p.boundaries {
            let n = edges
                .iter()
                .find(|(t, _)| t == &spec.tag)
                .map_or(0, |x| x.1);
            let _ = writeln!(
                o,
                "  {} ({n} edges): {}",
                spec.tag,
                boundary_text(&spec.condition)
            );
        }
        let free = self.free_tags();
        for t in &free {
            let n = edges.iter().find(|(x, _)| x == t).map_or(0, |x| x.1);
            let _ = writeln!(
                o,
                "  {t} ({n} edges): free surface (default: no [[boundary]])"
            );
        }
        let _ = writeln!(
            o,
            "  free surfaces: {}",
            if free.is_empty() {
                "none".to_string()
            } else {
                free.join(", ")
            }
        );

        let _ = writeln!(o, "\n[[tracer]]");
        if self.tracers.is_empty() {
            let _ = writeln!(o, "  none");
        }
        for t in &self.tracers {
            let z = t.site.zone as usize;
            let body = &self.bodies[p.mesh.zones.body[z] as usize].name;
            let _ = writeln!(
                o,
                "  {} at ({}, {}) m: zone {z} of `{body}`, bilinear (s, t) = ({:.6}, {:.6})",
                t.name,
                num(t.position.x),
                num(t.position.y),
                t.site.s,
                t.site.t
            );
        }
        o
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    const DECK: &str = r#"
title = "strip"
[run]
geometry = "planar"
t_end = "20 us"
dt_init = "2 ns"
[[body]]
name = "gas"
material = { model = "ideal_gas", gamma = 1.4 }
density = 1.0
pressure = 1.0
generator = { kind = "block", nx = 4, ny = 2, x = [0, 1], y = [0, 0.5] }
[[boundary]]
tags = ["x_lo", "x_hi"]
kind = "symmetry_plane"
[[tracer]]
name = "mid"
position = ["0.6 m", "0.3 m"]
"#;

    #[test]
    fn describe_shows_defaults_units_edges_free_surfaces_and_tracers() {
        let d = super::super::parse_run_deck(DECK, Path::new("t.toml"), &[]).unwrap();
        let s = d.describe();
        for want in [
            "t_end = 2e-5 s",
            "cfl = 0.6 (default)",
            "dt_init = 2e-9 s\n",
            "dt_growth = 1.2 (default)",
            "dt_max = none (default)",
            "alpha = 0.5 (default)",
            "tracer_interval = every cycle (default)",
            "history_every = 1 cycle(s) (default)",
            "8 zones, 15 points",
            "zones = 8 (area 0.0625 to 0.0625 m2, aspect ratio 1 to 1, angles 90 to 90 deg, 0 inverted)",
            "gas.x_lo (2 edges): symmetry plane",
            "gas.y_lo (4 edges): free surface",
            "free surfaces: gas.y_lo, gas.y_hi",
            "density = 1 kg/m3",
            "gamma = 1.4, cv = 1 J/(kg K)",
            "mid at (0.6, 0.3) m: zone 6 of `gas`",
        ] {
            assert!(s.contains(want), "missing {want:?} in\n{s}");
        }
        // dt_init was given and differs from the default: not marked.
        assert!(!s.contains("dt_init = 2e-9 s (default)"));
        // A --set value is what is printed.
        let d2 = super::super::parse_run_deck(DECK, Path::new("t.toml"), &["run.cfl=0.3".into()])
            .unwrap();
        let s2 = d2.describe();
        assert!(s2.contains("cfl = 0.3\n"), "{s2}");
        assert!(s2.contains("--set applied: run.cfl=0.3"), "{s2}");
    }

    #[test]
    fn num_formats() {
        assert_eq!(num(0.6), "0.6");
        assert_eq!(num(2e-5), "2e-5");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(2.7e9), "2.7e9");
        assert_eq!(num(1.9999999999999998e-5), "2e-5");
        assert_eq!(num(2.5000000000000004), "2.5");
        assert_eq!(num(f64::INFINITY), "inf");
    }
}
