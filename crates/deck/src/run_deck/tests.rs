//! Run decks: the shipped problem decks load into the problem their comments describe; `--set`
//! overrides reach every kind of key; every refusal names file, line, column and key.

use std::path::{Path, PathBuf};

use hydro::{Boundary, Geometry, InitialVelocity, Vec2};
use material::Material;

use super::*;

fn problems() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../problems")
}

fn load(name: &str, sets: &[&str]) -> Result<RunDeck, DeckError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load_run_deck(problems().join(name).join("deck.toml"), &sets)
}

fn parse(text: &str, sets: &[&str]) -> Result<RunDeck, DeckError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    parse_run_deck(text, Path::new("deck.toml"), &sets)
}

const SMALL: &str = r#"
[run]
geometry = "planar"
t_end = "1 ms"

[[body]]
name = "gas"
material = { model = "ideal_gas", gamma = 1.4 }
density = "1.2 kg/m3"
pressure = "1 bar"
generator = { kind = "block", nx = 4, ny = 2, x = ["0 mm", "4 mm"], y = [0, "2 mm"] }

[[boundary]]
tags = ["x_lo", "x_hi"]
kind = "symmetry_plane"
"#;

#[test]
fn sod_deck_is_two_states_of_one_gas_on_one_strip() {
    let d = load("sod", &[]).unwrap();
    let p = &d.problem;
    assert_eq!(p.geometry, Geometry::Planar);
    assert_eq!(p.t_end, 0.2);
    assert_eq!(d.zones(), 200);
    assert_eq!(p.bodies.len(), 2);
    assert_eq!((d.bodies[0].zones, d.bodies[1].zones), (100, 100));
    let Material::IdealGas(g) = p.bodies[0].material else {
        panic!("gas")
    };
    assert_eq!(g.gamma, 1.4);
    // P = (γ − 1) ρ e: e = 2.5 on the left, 2.0 on the right.
    assert!((p.bodies[0].energy - 2.5).abs() < 1e-15 && p.bodies[0].density == 1.0);
    assert!((p.bodies[1].energy - 2.0).abs() < 1e-15 && p.bodies[1].density == 0.125);
    // the right state is exactly the zones with centre x >= 0.5
    for z in 0..d.zones() {
        let right = p.mesh.zone_center(z).x >= 0.5;
        assert_eq!(p.mesh.zones.body[z], u32::from(right));
    }
    assert_eq!(p.boundaries.len(), 4);
    assert!(p
        .boundaries
        .iter()
        .all(|b| b.condition == Boundary::Symmetry));
    assert_eq!(d.dump_times, vec![0.1]);
    assert_eq!(d.fields.len(), DumpField::ALL.len());
}

#[test]
fn set_overrides_reach_run_body_region_and_output_keys_with_units() {
    let d = load(
        "sod",
        &[
            "run.t_end=100ms",
            "body.left.generator.nx=40",
            "body.0.region.right.density=0.25",
            "run.dump_times=[\"50 ms\"]",
            "output.fields=[\"density\", \"velocity\"]",
            "output.history_every=5",
        ],
    )
    .unwrap();
    assert!((d.problem.t_end - 0.1).abs() < 1e-15);
    assert_eq!(d.zones(), 40);
    assert_eq!(d.problem.bodies[1].density, 0.25);
    // the region's pressure 0.1 is kept, so its energy follows the new density
    assert!((d.problem.bodies[1].energy - 0.1 / (0.4 * 0.25)).abs() < 1e-12);
    assert!((d.dump_times[0] - 0.05).abs() < 1e-15);
    assert_eq!(d.fields, vec![DumpField::Density, DumpField::Velocity]);
    assert_eq!(d.history_every, 5);
    assert_eq!(d.overrides.len(), 6);
}

#[test]
fn sedov_source_is_pennants_one_zone_and_keeps_its_energy_when_refined() {
    // Energy in the source (per radian) = e Σ ρ V over its zones, with V = ∫ r dr dz of the
    // zone; the exact source volume is 0.025³/2 whatever N (a multiple of 45).
    let mut energies = Vec::new();
    for n in [45, 90] {
        let nx = format!("body.gas.generator.nx={n}");
        let ny = format!("body.gas.generator.ny={n}");
        let d = load("sedov_rz", &[&nx, &ny]).unwrap();
        let p = &d.problem;
        assert_eq!(p.geometry, Geometry::Rz);
        assert_eq!(d.bodies[1].name, "source");
        assert_eq!(d.bodies[1].zones, (n / 45) * (n / 45));
        let mut e = 0.0;
        for z in 0..d.zones() {
            if p.mesh.zones.body[z] == 1 {
                let x = p.mesh.zones.points[z].map(|i| p.mesh.points.x[i as usize]);
                let (r0, r1, z0, z1) = (x[0].x, x[2].x, x[0].y, x[2].y);
                let vol = 0.5 * (r1 * r1 - r0 * r0) * (z1 - z0);
                e += p.bodies[1].energy * p.bodies[1].density * vol;
            }
        }
        energies.push(e);
    }
    let want = 5027.7 * 0.025f64.powi(3) / 2.0;
    for e in energies {
        assert!((e - want).abs() < 1e-12 * want, "{e} vs {want}");
    }
}

#[test]
fn noh_decks_move_inward_radially_with_axis_and_symmetry_conditions() {
    for (name, geometry) in [("noh_planar", Geometry::Planar), ("noh_rz", Geometry::Rz)] {
        let d = load(name, &[]).unwrap();
        assert_eq!(d.problem.geometry, geometry);
        let b = &d.problem.bodies[0];
        assert_eq!(b.energy, 0.0);
        let u = b.velocity.at(Vec2::new(0.3, 0.4));
        assert!(
            (u.x + 0.6).abs() < 1e-15 && (u.y + 0.8).abs() < 1e-15,
            "{name}: {u:?}"
        );
        let axis = d
            .problem
            .boundaries
            .iter()
            .any(|s| s.condition == Boundary::Axis);
        assert_eq!(axis, geometry == Geometry::Rz, "{name}");
    }
}

#[test]
fn energy_error_max_defaults_to_0_2_and_0_or_off_turn_it_off() {
    use super::DEFAULT_ENERGY_ERROR_MAX;
    assert_eq!(DEFAULT_ENERGY_ERROR_MAX, 0.2);
    assert_eq!(
        parse(SMALL, &[]).unwrap().energy_error_max,
        Some(DEFAULT_ENERGY_ERROR_MAX)
    );
    for (v, want) in [
        ("0.05", Some(0.05)),
        ("1e3", Some(1e3)),
        ("0", None),
        ("off", None),
        ("\"off\"", None),
    ] {
        let set = format!("run.energy_error_max={v}");
        let d = parse(SMALL, &[set.as_str()]).unwrap();
        assert_eq!(d.energy_error_max, want, "{v}");
        let text = d.describe();
        let shown = match want {
            Some(_) => format!("energy_error_max = {}", super::describe::num(want.unwrap())),
            None => "energy_error_max = off".to_string(),
        };
        assert!(text.contains(&shown), "{v}: {text}");
    }
    // Refused, at the key, with the reason: negative, a unit, a word that is not `off`.
    for (v, why) in [
        (
            "-0.1",
            "must be a finite fraction >= 0 (0 or \"off\": no check), got -0.1",
        ),
        (
            "5J",
            "expected a dimensionless number, got J (or \"off\": no check)",
        ),
        ("of", "(or \"off\": no check)"),
        ("true", "(or \"off\": no check)"),
    ] {
        let set = format!("run.energy_error_max={v}");
        let e = parse(SMALL, &[set.as_str()]).unwrap_err().to_string();
        assert!(e.contains("key `run.energy_error_max`"), "{v}: {e}");
        assert!(e.contains(why), "{v}: {e}");
    }
}

#[test]
fn viscosity_limiter_choices_map_to_the_hydro_limiters() {
    use hydro::Limiter;
    assert_eq!(
        parse(SMALL, &[]).unwrap().problem.viscosity.limiter,
        Limiter::Christensen
    );
    for (word, limiter) in [
        ("christensen", Limiter::Christensen),
        ("christensen_whole_jump", Limiter::ChristensenWholeJump),
        ("none", Limiter::None),
    ] {
        let set = format!("viscosity.limiter={word}");
        let d = parse(SMALL, &[set.as_str()]).unwrap();
        assert_eq!(d.problem.viscosity.limiter, limiter, "{word}");
    }
    let err = parse(SMALL, &["viscosity.limiter=whole"]).unwrap_err();
    assert!(err.to_string().contains("christensen_whole_jump"), "{err}");
}

#[test]
fn velocities_speed_direction_and_units() {
    let text = SMALL.replace(
        "pressure = \"1 bar\"",
        "pressure = \"1 bar\"\nvelocity = { speed = \"6 km/s\", direction = [0, -2] }",
    );
    let d = parse(&text, &[]).unwrap();
    assert_eq!(
        d.problem.bodies[0].velocity,
        InitialVelocity::Uniform(Vec2::new(0.0, -6000.0))
    );
    assert!((d.problem.bodies[0].energy - 1e5 / (0.4 * 1.2)).abs() < 1e-9);
    let d = parse(SMALL, &["body.gas.velocity=[\"1 mm/us\", 0]"]).unwrap();
    let InitialVelocity::Uniform(u) = d.problem.bodies[0].velocity else {
        panic!("uniform")
    };
    assert!((u.x - 1000.0).abs() < 1e-9 && u.y == 0.0, "{u:?}");
    // lengths with units
    let xs: Vec<f64> = d.problem.mesh.points.x.iter().map(|p| p.x).collect();
    assert!((xs.iter().cloned().fold(0.0, f64::max) - 4e-3).abs() < 1e-18);
}

/// Refusals: (deck text or None for SMALL, --set args, line, key, words in the reason).
#[test]
fn refusals_name_file_line_column_and_key() {
    struct Case {
        text: Option<String>,
        sets: &'static [&'static str],
        file: &'static str,
        line: usize,
        key: &'static str,
        words: &'static [&'static str],
    }
    let small = |from: &str, to: &str| Some(SMALL.replacen(from, to, 1));
    let cases = [
        Case {
            text: small("t_end", "t_emd"),
            sets: &[],
            file: "deck.toml",
            line: 4,
            key: "run.t_emd",
            words: &["unknown key", "did you mean `t_end`"],
        },
        Case {
            text: small("\"1 ms\"", "\"1 m\""),
            sets: &[],
            file: "deck.toml",
            line: 4,
            key: "run.t_end",
            words: &["expected a time"],
        },
        Case {
            text: None,
            sets: &["run.t_end=1 kg"],
            file: "--set 'run.t_end=1 kg'",
            line: 1,
            key: "run.t_end",
            words: &["expected a time"],
        },
        Case {
            text: None,
            sets: &["run.t_ned=1us"],
            file: "--set 'run.t_ned=1us'",
            line: 1,
            key: "run.t_ned",
            words: &["unknown key", "t_end"],
        },
        Case {
            text: None,
            sets: &["body.7.density=1"],
            file: "--set 'body.7.density=1'",
            line: 1,
            key: "body.7.density",
            words: &["no entry 7"],
        },
        Case {
            text: None,
            sets: &["body.gaz.density=1"],
            file: "--set 'body.gaz.density=1'",
            line: 1,
            key: "body.gaz.density",
            words: &["did you mean `gas`"],
        },
        Case {
            text: None,
            sets: &["run.geometry=rz", "boundary.0.tags=[\"x_hi\"]"],
            file: "--set 'run.geometry=rz'",
            line: 1,
            key: "run.geometry",
            words: &["symmetry_axis"],
        },
        Case {
            text: small("x_hi\"]", "x_hj\"]"),
            sets: &[],
            file: "deck.toml",
            line: 14,
            key: "boundary.0.tags[1]",
            words: &["did you mean `x_hi`"],
        },
        Case {
            text: small("symmetry_plane", "symetry_plane"),
            sets: &[],
            file: "deck.toml",
            line: 15,
            key: "boundary.0.kind",
            words: &["did you mean \"symmetry_plane\""],
        },
        Case {
            text: None,
            sets: &["run.cfl=2"],
            file: "--set 'run.cfl=2'",
            line: 1,
            key: "run.cfl",
            words: &["must lie in", "got 2"],
        },
        Case {
            text: small("model = \"ideal_gas\"", "model = \"metal\""),
            sets: &[],
            file: "deck.toml",
            line: 8,
            key: "body.0.material.model",
            words: &["data file"],
        },
        Case {
            text: None,
            sets: &["body.0.material=\"unobtainium\""],
            file: "--set 'body.0.material=\"unobtainium\"'",
            line: 1,
            key: "body.0.material",
            words: &["no material file"],
        },
        Case {
            text: None,
            sets: &["body.0.energy=1"],
            file: "deck.toml",
            line: 10,
            key: "body.0.pressure",
            words: &["not both"],
        },
        Case {
            text: None,
            sets: &["run.dump_times=[\"2 ms\"]"],
            file: "--set 'run.dump_times=[\"2 ms\"]'",
            line: 1,
            key: "run.dump_times[0]",
            words: &["(0, t_end"],
        },
        Case {
            text: None,
            sets: &["body.0.region=[{name = \"r\", x = [5, 6]}]"],
            file: "--set 'body.0.region=[{name = \"r\", x = [5, 6]}]'",
            line: 1,
            key: "body.0.region.0",
            words: &["no zone"],
        },
        Case {
            text: None,
            sets: &["boundary.0.tags=[\"x_lo\", \"x_min\"]"],
            file: "--set 'boundary.0.tags=[\"x_lo\", \"x_min\"]'",
            line: 1,
            key: "boundary.0.tags[1]",
            words: &["already have a condition"],
        },
        Case {
            text: None,
            sets: &["body.0.generator.nx=0"],
            file: "--set 'body.0.generator.nx=0'",
            line: 1,
            key: "body.0.generator.nx",
            words: &["whole number from 1"],
        },
        Case {
            text: None,
            sets: &["output.fields=[\"densty\"]"],
            file: "--set 'output.fields=[\"densty\"]'",
            line: 1,
            key: "output.fields[0]",
            words: &["did you mean \"density\""],
        },
        Case {
            text: None,
            sets: &["run.t_end"],
            file: "--set 'run.t_end'",
            line: 1,
            key: "run.t_end",
            words: &["key=value"],
        },
        Case {
            text: small("[[boundary]]", "[[boundry]]"),
            sets: &[],
            file: "deck.toml",
            line: 13,
            key: "boundry",
            words: &["did you mean `boundary`"],
        },
    ];
    for (i, c) in cases.iter().enumerate() {
        let text = c.text.clone().unwrap_or_else(|| SMALL.to_string());
        let e = match parse(&text, c.sets) {
            Ok(_) => panic!("case {i}: accepted"),
            Err(e) => e,
        };
        let msg = e.to_string();
        assert_eq!(e.path, Path::new(c.file), "case {i}: {msg}");
        assert_eq!(e.line, c.line, "case {i}: {msg}");
        assert!(e.column >= 1, "case {i}: {msg}");
        assert_eq!(e.key, c.key, "case {i}: {msg}");
        for w in c.words {
            assert!(msg.contains(w), "case {i}: `{w}` not in: {msg}");
        }
    }
}

#[test]
fn set_value_errors_point_at_the_value_column_in_the_argument() {
    let e = parse(SMALL, &["run.t_end=3 kg"]).unwrap_err();
    assert_eq!((e.line, e.column), (1, 11), "{e}");
    let e = parse(SMALL, &["  run.t_edn = 1"]).unwrap_err();
    assert_eq!((e.line, e.column), (1, 3), "{e}");
}

#[test]
fn setup_refusals_of_the_hydro_are_located_too() {
    // A metal body whose initial state the material refuses is not reachable from an ideal
    // gas deck; a missing axis condition is (checked before the simulation exists).
    let text = SMALL
        .replace("geometry = \"planar\"", "geometry = \"rz\"")
        .replace("[\"x_lo\", \"x_hi\"]", "[\"x_hi\"]");
    let e = parse(&text, &[]).unwrap_err();
    assert_eq!((e.line, e.key.as_str()), (3, "run.geometry"), "{e}");
    // with the axis held the deck loads and the simulation sets up
    let d = parse(
        &text,
        &[
            "boundary.0.tags=[\"x_lo\"]",
            "boundary.0.kind=symmetry_axis",
        ],
    )
    .unwrap();
    assert_eq!(d.problem.boundaries[0].condition, Boundary::Axis);
    let sim = d.simulation().unwrap();
    assert_eq!(sim.mesh().n_zones(), 8);
}

#[test]
fn dump_interval_gives_the_times_before_the_end() {
    let d = parse(SMALL, &["run.dump_interval=0.25ms"]).unwrap();
    let want = [0.25e-3, 0.5e-3, 0.75e-3];
    assert_eq!(d.dump_times.len(), 3, "{:?}", d.dump_times);
    for (a, b) in d.dump_times.iter().zip(want) {
        assert!((a - b).abs() < 1e-18);
    }
    let e = parse(
        SMALL,
        &["run.dump_interval=0.25ms", "run.dump_times=[0.0001]"],
    )
    .unwrap_err();
    assert!(e.reason.contains("not both"), "{e}");
}

#[test]
fn material_file_bodies_default_to_the_reference_density() {
    let text = SMALL
        .replace(
            "material = { model = \"ideal_gas\", gamma = 1.4 }",
            "material = \"al1100\"",
        )
        .replace("density = \"1.2 kg/m3\"\n", "")
        .replace("pressure = \"1 bar\"\n", "");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/materials");
    let d = parse_run_deck(&text, &data.join("deck.toml"), &[]).unwrap();
    let Material::Metal(m) = d.problem.bodies[0].material else {
        panic!("metal")
    };
    assert_eq!(d.problem.bodies[0].density, m.reference_state().density);
    assert!(d.problem.bodies[0].density <= m.eos.rho0);
    assert_eq!(d.bodies[0].material, "al1100");
    // overrides of the material file
    let text2 = text.replace(
        "material = \"al1100\"",
        "material = { file = \"al1100\", overrides = { \"thermal.temperature\" = \"energy_balanse\" } }",
    );
    let e = parse_run_deck(&text2, &data.join("deck.toml"), &[]).unwrap_err();
    assert_eq!(e.path, data.join("deck.toml"), "{e}");
    assert!(e.reason.contains("energy_balance"), "{e}");
}

#[test]
fn boundary_kinds_and_qualified_tags_of_several_bodies() {
    let text = r#"
[run]
geometry = "rz"
t_end = "1 us"

[[body]]
name = "ball"
material = { model = "ideal_gas", gamma = 1.4 }
density = 1.0
energy = 1.0
velocity = { speed = "6 km/s", direction = [0, -1] }
generator = { kind = "half_disc", radius = "1 mm", n_radial = 4, z_center = "2 mm" }

[[body]]
name = "plate"
material = { model = "ideal_gas", gamma = 1.4 }
density = 1.0
energy = 1.0
generator = { kind = "cylinder", n_r = 4, n_z = 2, radius = "5 mm", z = ["-1 mm", "0 mm"] }

[[boundary]]
tag = "axis"
kind = "symmetry_axis"

[[boundary]]
tag = "plate.side"
kind = "transmit"
pressure = "1 bar"

[[boundary]]
tag = "plate.bottom"
kind = "velocity"
uy = "-1 m/s"

[[boundary]]
tag = "plate.top"
kind = "pressure"
pressure = "1 GPa"

[[boundary]]
tag = "ball.surface"
kind = "fixed"
"#;
    let d = parse(text, &[]).unwrap();
    let cond = |tag: &str| {
        d.problem
            .boundaries
            .iter()
            .find(|b| b.tag == tag)
            .map(|b| b.condition.clone())
    };
    // a plain tag reaches every body that has it
    assert_eq!(cond("ball.axis"), Some(Boundary::Axis));
    assert_eq!(cond("plate.axis"), Some(Boundary::Axis));
    assert_eq!(
        cond("plate.side"),
        Some(Boundary::Transmit {
            ambient_pressure: 1e5
        })
    );
    assert_eq!(
        cond("plate.bottom"),
        Some(Boundary::Velocity {
            x: None,
            y: Some(-1.0)
        })
    );
    assert_eq!(cond("plate.top"), Some(Boundary::Pressure(1e9)));
    assert_eq!(
        cond("ball.surface"),
        Some(Boundary::Velocity {
            x: Some(0.0),
            y: Some(0.0)
        })
    );
    assert_eq!(d.problem.boundaries.len(), 6);
    // two separate meshes, each body its own zones, velocities per body
    let nz_ball = d.bodies[0].zones;
    assert_eq!(nz_ball + d.bodies[1].zones, d.zones());
    assert_eq!(d.bodies[1].zones, 8);
    let sim = d.simulation().unwrap();
    let u = &sim.points().u;
    // an interior point of the ball's core, and the plate's top-right corner (loaded only)
    let ball_pt = sim.mesh().zones.points[0][2] as usize;
    let plate_pt = sim.mesh().zones.points[d.zones() - 1][2] as usize;
    assert!((u[ball_pt].y + 6000.0).abs() < 1e-9 && u[plate_pt].y == 0.0);

    let bad = [
        (
            "tag = \"plate.side\"",
            "tag = \"plat.side\"",
            "did you mean `plate`",
        ),
        (
            "tag = \"plate.top\"",
            "tag = \"plate.surface\"",
            "the tags are: bottom, axis, side, top",
        ),
        (
            "kind = \"fixed\"",
            "kind = \"free\"\nuy = 0",
            "applies to kind = \"velocity\" only",
        ),
        ("uy = \"-1 m/s\"", "", "needs `ux` and/or `uy`"),
    ];
    for (from, to, words) in bad {
        let e = parse(&text.replacen(from, to, 1), &[]).unwrap_err();
        assert!(e.to_string().contains(words), "{from} -> {to}: {e}");
        assert!(e.key.starts_with("boundary."), "{e}");
    }
}
