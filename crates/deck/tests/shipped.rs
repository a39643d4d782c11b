//! The shipped data files and decks load, every value names its source, and the values read are
//! the published ones (seed Table 6.2 for Al 1100; PROBLEMS.md P1 and Johnson–Cook 1983 for Cu).

use std::path::{Path, PathBuf};

use material::damage::{GrowthModel, ThresholdFactor};
use material::flow::FlowRule;
use material::temperature::TemperatureModel;
use material::Material;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn al1100_is_seed_table_6_2_with_every_value_sourced() {
    let m = deck::load_material(root().join("data/materials/al1100.toml")).unwrap();
    assert_eq!(m.name, "al1100");
    for s in &m.sources {
        assert!(
            s.source.as_deref().is_some_and(|t| t.len() > 10),
            "{} has no source",
            s.key
        );
    }
    let Material::Metal(a) = m.material else {
        panic!("not a metal")
    };
    let checks = [
        (a.eos.rho0, 2770.0),
        (a.eos.c0, 5328.0),
        (a.eos.s, 1.338),
        (a.eos.gamma0, 2.0),
        (a.eos.a, -7.245),
        (a.cv, 875.0),
        (a.t0, 300.0),
        (a.melt.tm0, 923.0),
        (a.omega, 0.9),
        (a.moduli.k0, 78.6e9),
        (a.moduli.mu0, 27.6e9),
        (a.strength.c1, 150e6),
        (a.strength.c2, 170e6),
        (a.strength.c3, 0.015),
        (a.strength.n, 0.34),
        (a.strength.beta, 1.03),
        (a.melt.a1, 1.5),
        (a.moduli.alpha2, 0.004),
        (a.viscosity.eta0, 1e3),
        (a.viscosity.eta_m, 2e-3),
    ];
    for (i, (got, want)) in checks.iter().enumerate() {
        assert!(rel(*got, *want) < 1e-12, "check {i}: {got} vs {want}");
    }
    // struct copies take the value they were read from
    assert_eq!(
        (a.moduli.s, a.moduli.gamma0, a.moduli.t0),
        (a.eos.s, a.eos.gamma0, a.t0)
    );
    assert_eq!(
        (a.melt.gamma0, a.strength.t0, a.viscosity.t0),
        (a.eos.gamma0, a.t0, a.t0)
    );
    assert_eq!(a.flow, FlowRule::RadialReturn);
    assert_eq!(a.temperature, TemperatureModel::Thermodynamic);
    let d = a.damage.expect("al1100 has [damage]");
    assert_eq!((d.xi_f, d.phi, d.sigma_n0), (0.3, 20.0, 300e6));
    assert!(rel(d.a0, 1e-6) < 1e-12 && rel(d.xi0, 1e-4) < 1e-12);
    assert!(rel(d.m1, 1.03e-28) < 1e-12 && rel(d.h, 7.54e-3) < 1e-12 && rel(d.xi_nm, 5e-3) < 1e-12);
    assert_eq!(
        (d.growth, d.threshold_factor),
        (GrowthModel::Viscous, ThresholdFactor::TwoThirds)
    );
}

#[test]
fn cu_ofhc_is_problems_p1_and_johnson_cook_1983() {
    let m = deck::load_material(root().join("data/materials/cu_ofhc.toml")).unwrap();
    for s in &m.sources {
        assert!(
            s.source.as_deref().is_some_and(|t| t.len() > 10),
            "{} has no source",
            s.key
        );
    }
    let Material::Metal(c) = m.material else {
        panic!("not a metal")
    };
    let checks = [
        (c.eos.rho0, 8930.0),
        (c.eos.c0, 3940.0),
        (c.eos.s, 1.49),
        (c.eos.gamma0, 2.04),
        (c.eos.a, -3.296),
        (c.melt.tm0, 1356.0),
        (c.strength.c1, 90e6),
        (c.strength.c2, 292e6),
        (c.strength.n, 0.31),
        (c.strength.c3, 0.025),
        (c.strength.beta, 1.09),
        (c.cv, 383.0),
        // K0 defaults to ρ0 c0²
        (c.moduli.k0, 8930.0 * 3940.0 * 3940.0),
    ];
    for (i, (got, want)) in checks.iter().enumerate() {
        assert!(rel(*got, *want) < 1e-12, "check {i}: {got} vs {want}");
    }
    assert!(c.damage.is_none());
}

#[test]
fn point_decks_load_with_their_variants() {
    let p = deck::load_point_deck(root().join("problems/cu_hugoniot/deck.toml")).unwrap();
    let labels: Vec<&str> = p.variants.iter().map(|v| v.label.as_str()).collect();
    assert_eq!(labels, ["energy_balance", "thermodynamic", "from_energy"]);
    let temps: Vec<TemperatureModel> = p
        .variants
        .iter()
        .map(|v| match v.material.material {
            Material::Metal(m) => m.temperature,
            _ => panic!(),
        })
        .collect();
    assert_eq!(
        temps,
        [
            TemperatureModel::EnergyBalance,
            TemperatureModel::Thermodynamic,
            TemperatureModel::FromEnergy
        ]
    );
    let point::LoadPath::Hugoniot(h) = &p.paths[0].path else {
        panic!()
    };
    assert_eq!(h.pressures.len(), 150);
    assert!(rel(h.pressures[0], 2e9) < 1e-12 && rel(h.pressures[149], 3e11) < 1e-12);
    let refd = p.paths[0].reference_data.as_ref().unwrap();
    assert!(refd.ends_with("problems/cu_hugoniot/marsh1980_lasl.csv") && refd.is_file());
    assert!(rel(p.paths[0].plot_pressure_max.unwrap(), 142e9) < 1e-12);

    let p = deck::load_point_deck(root().join("problems/al1100_spall_point/deck.toml")).unwrap();
    assert_eq!(p.variants.len(), 4);
    let opts: Vec<(GrowthModel, ThresholdFactor)> = p
        .variants
        .iter()
        .map(|v| match v.material.material {
            Material::Metal(m) => {
                let d = m.damage.unwrap();
                (d.growth, d.threshold_factor)
            }
            _ => panic!(),
        })
        .collect();
    use GrowthModel::*;
    use ThresholdFactor::*;
    assert_eq!(
        opts,
        [
            (Viscous, TwoThirds),
            (Viscous, TwoOverSqrt3),
            (Inertial, TwoThirds),
            (Inertial, TwoOverSqrt3)
        ]
    );
    assert_eq!(p.paths.len(), 3);
    let point::LoadPath::UniaxialStrain(s) = &p.paths[2].path else {
        panic!()
    };
    assert_eq!(s.segments.len(), 4);
    assert!(rel(s.segments[0].rate, -1e5) < 1e-12 && rel(s.segments[0].duration, 1e-7) < 1e-12);
}

#[test]
fn user_files_may_give_plain_si_numbers_and_poisson_ratio() {
    let text = r#"
[material]
name = "plain"
model = "metal"
[eos]
rho0 = 2770
c0 = 5328.0
s = 1.338
gamma0 = 2.0
a = -7.245
gamma_form = "rho_gamma_const"
[moduli]
nu = 0.33
alpha2 = 0.004
[melt]
tm0 = 923
a1 = 1.5
[strength]
c1 = 150e6
c2 = 170e6
c3 = 0.015
n = 0.34
beta = 1.03
[flow]
rule = "radial_return"
[thermal]
cv = 875
t0 = 300
omega = 0.9
temperature = "from_energy"
"#;
    let m = deck::parse_material(text, Path::new("plain.toml")).unwrap();
    let Material::Metal(a) = m.material else {
        panic!()
    };
    let k0 = 2770.0 * 5328.0f64.powi(2);
    // [4.20]: μ0 = 3(1 − 2ν) K0 / (2(1 + ν))
    assert!(rel(a.moduli.mu0, 3.0 * (1.0 - 0.66) * k0 / (2.0 * 1.33)) < 1e-12);
    assert!(m.sources.iter().all(|s| s.source.is_none()));
    assert_eq!(a.strength.eps_dot0, 1.0);
}

#[test]
fn error_display_is_file_line_column_key_reason() {
    let text = "[material]\nname = \"x\"\nmodel = \"ideal_gas\"\n[ideal_gas]\ngamma = \"1.4 GPa\"\ncv = 718\n";
    let e = deck::parse_material(text, Path::new("data/materials/air.toml")).unwrap_err();
    assert_eq!(e.to_string(), "data/materials/air.toml:5:9: key `ideal_gas.gamma`: expected a dimensionless number, got GPa");
    let text =
        "[material]\nname = \"x\"\nmodel = \"ideal_gas\"\n[ideal_gas]\ngamma = 0.9\ncv = 718\n";
    let e = deck::parse_material(text, Path::new("air.toml")).unwrap_err();
    assert_eq!(
        (e.line, e.column, e.key.as_str()),
        (5, 1, "ideal_gas.gamma"),
        "{e}"
    );
    assert!(e.reason.contains("> 1"), "{e}");
}

include!("../../material/benches/shipped/al1100.rs");

/// The material bench's `shipped_*` cases use `al1100_shipped` (numbers written out in
/// `crates/material/benches/shipped/al1100.rs`: the material crate has no I/O). They must be
/// the shipped file's: every field of the two `Metal`s, walked through their `Debug` text,
/// has the same names and variants, and the same numbers to 1e-12 relative (unit conversions
/// may differ in the last bits).
#[test]
fn bench_al1100_fixture_equals_the_shipped_file() {
    let m = deck::load_material(root().join("data/materials/al1100.toml")).unwrap();
    let Material::Metal(loaded) = m.material else {
        panic!("not a metal")
    };
    let (a, b) = (format!("{loaded:?}"), format!("{:?}", al1100_shipped()));
    let split = |s: &str| -> Vec<String> {
        s.split([',', '{', '}', '(', ')', ' '])
            .filter(|t| !t.is_empty())
            .map(str::to_owned)
            .collect()
    };
    let (ta, tb) = (split(&a), split(&b));
    assert_eq!(ta.len(), tb.len(), "{a}\n{b}");
    let mut numbers = 0;
    for (x, y) in ta.iter().zip(&tb) {
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(u), Ok(v)) => {
                numbers += 1;
                assert!(
                    u == v || rel(u, v) < 1e-12,
                    "{x} vs {y}\nloaded {a}\nbench  {b}"
                );
            }
            _ => assert_eq!(x, y, "\nloaded {a}\nbench  {b}"),
        }
    }
    // eos 5, moduli 7, melt 3, strength 7, viscosity 3, cv, omega, t0, damage 10
    assert!(numbers >= 38, "only {numbers} numbers compared");
}

#[test]
fn failed_voids_option_is_gap_in_the_shipped_file_frozen_by_default_and_checked() {
    use material::damage::FailedVoids;
    let path = root().join("data/materials/al1100.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let failed_voids = |text: &str| {
        let m = deck::parse_material(text, Path::new("al1100.toml")).unwrap();
        let Material::Metal(a) = m.material else {
            panic!()
        };
        a.damage.unwrap().failed_voids
    };
    assert_eq!(failed_voids(&text), FailedVoids::Gap);
    let line = text
        .lines()
        .find(|l| l.starts_with("failed_voids = \"gap\""))
        .expect("the shipped file names its choice");
    assert_eq!(failed_voids(&text.replace(line, "")), FailedVoids::Frozen);
    let bad = text.replace(line, "failed_voids = \"open\"");
    let e = deck::parse_material(&bad, Path::new("al1100.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("damage.failed_voids") && e.contains("gap") && e.contains("al1100.toml:"),
        "{e}"
    );
}

#[test]
fn void_integrator_option_is_ros34pw2_in_the_shipped_file_backward_euler_by_default_and_checked() {
    use material::damage::VoidIntegrator;
    let path = root().join("data/materials/al1100.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let integrator = |text: &str| {
        let m = deck::parse_material(text, Path::new("al1100.toml")).unwrap();
        let Material::Metal(a) = m.material else {
            panic!()
        };
        a.damage.unwrap().void_integrator
    };
    assert_eq!(integrator(&text), VoidIntegrator::Ros34pw2);
    let line = text
        .lines()
        .find(|l| l.starts_with("void_integrator = \"ros34pw2\""))
        .expect("the shipped file names its choice");
    assert_eq!(
        integrator(&text.replace(line, "")),
        VoidIntegrator::BackwardEuler
    );
    assert_eq!(
        integrator(&text.replace(line, "void_integrator = \"backward_euler\"")),
        VoidIntegrator::BackwardEuler
    );
    let bad = text.replace(line, "void_integrator = \"rk4\"");
    let e = deck::parse_material(&bad, Path::new("al1100.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("damage.void_integrator")
            && e.contains("ros34pw2")
            && e.contains("backward_euler")
            && e.contains("al1100.toml:"),
        "{e}"
    );
}
