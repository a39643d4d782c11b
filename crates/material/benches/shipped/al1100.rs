// The Al 1100 of `data/materials/al1100.toml` as `deck::load_material` builds it (seed
// Table 6.2 with the exponents chosen there; every value's source is named in that file):
// radial return, viscous growth, thermodynamic temperature, threshold factor 2/3. It differs
// from the bench's older fixture (`metal::al1100_test_metal`) in h = 7.54e-3 1/s (fixture
// 75.4), m1 = 10.3e-29 m³ (fixture 10.3e-30) and η_m = 2e-3 Pa s (fixture 1e-3).
//
// Included (`include!`) by `benches/update.rs` (the `shipped_*` cases) and by
// `crates/deck/tests/shipped.rs`, which checks that it equals the parsed file: the material
// crate has no I/O, so the numbers are written out here.

/// The shipped Al 1100 (`data/materials/al1100.toml`).
#[allow(dead_code)]
fn al1100_shipped() -> material::metal::Metal {
    use material::damage::{GrowthModel, Microdamage, ThresholdFactor};
    use material::flow::FlowRule;
    use material::johnson_cook::JohnsonCook;
    use material::melt::MeltCurve;
    use material::metal::Metal;
    use material::mie_gruneisen::{GammaForm, MieGruneisen};
    use material::moduli::Moduli;
    use material::temperature::TemperatureModel;
    use material::viscosity::Viscosity;
    let t0 = 300.0;
    Metal {
        eos: MieGruneisen {
            rho0: 2770.0,
            c0: 5328.0,
            s: 1.338,
            gamma0: 2.0,
            a: -7.245,
            gamma_form: GammaForm::Linear,
        },
        moduli: Moduli {
            k0: 78.6e9,
            mu0: 27.6e9,
            s: 1.338,
            gamma0: 2.0,
            alpha2: 0.004,
            beta: 1.03,
            t0,
        },
        melt: MeltCurve {
            tm0: 923.0,
            a1: 1.5,
            gamma0: 2.0,
        },
        strength: JohnsonCook {
            c1: 150e6,
            c2: 170e6,
            c3: 0.015,
            n: 0.34,
            beta: 1.03,
            eps_dot0: 1.0,
            t0,
        },
        viscosity: Viscosity {
            eta0: 1e3,
            eta_m: 2e-3,
            t0,
        },
        flow: FlowRule::RadialReturn,
        temperature: TemperatureModel::Thermodynamic,
        cv: 875.0,
        omega: 0.9,
        t0,
        damage: Some(Microdamage {
            xi0: 1e-4,
            xi_f: 0.3,
            xi_nm: 5e-3,
            a0: 1e-6,
            h: 7.54e-3,
            sigma_n0: 300e6,
            m1: 10.3e-29,
            boltzmann: 1.38e-23,
            phi: 20.0,
            q_wall: 0.1,
            growth: GrowthModel::Viscous,
            threshold_factor: ThresholdFactor::TwoThirds,
            failed_voids: material::damage::FailedVoids::Gap,
            void_integrator: material::damage::VoidIntegrator::Ros34pw2,
        }),
    }
}
