//! ns per `Material::update`, for the paths and states of issue #2 (performance):
//!
//! * **ch5** — the Chapter 5 path: radial return, viscous growth, thermodynamic temperature
//!   (the seed's Autodyn model; target < 300 ns per update);
//! * **ch4** — the full Chapter 4 path: Perzyna flow, inertial growth, energy-balance
//!   temperature;
//! * **cu** — OFHC copper without microdamage (plain Johnson–Cook + Mie–Grüneisen, radial
//!   return, thermodynamic temperature), data of `data/materials/cu_ofhc.toml`.
//!
//! each in the states
//!
//! * `elastic_compression` — elastic uniaxial strain at 0.1 % compression (copper 0.04 %),
//!   compressed further;
//! * `plastic_compression` — uniaxial compression at 10⁶ s⁻¹ past the HEL (≈ 1 %), further;
//! * `nucleation_tension` — uniaxial tension at 10⁵ s⁻¹ just after nucleation began
//!   (σn < σ̄m < σG: the voids nucleate but do not grow);
//! * `tensile_growth` — uniaxial tension at 10⁵ s⁻¹ as the voids begin to grow (ξ ≈ 3ξ0,
//!   nucleation and growth both active), pulled on — the state of the original bench;
//! * `late_growth` — the same pull past the stress collapse, ξ ≈ 0.05: growth carries the
//!   expansion, the nucleation sites are spent;
//! * `growth_onset` (shipped data only) — ten steps after the voids began to grow.
//!
//! Increments carry `Work::Given(ΔE)` as the hydro passes them (ΔE from the old stress's
//! work); the `*_integrate_*` benches use the point driver's `Work::Integrate`.
//!
//! Run: `cargo bench -p material --bench update` (divan; times are ns per update).
//!
//! **Instruction counts** (repeatable on a loaded machine): with `SPALL_BENCH_CASE=<name>`
//! (a bench name below, e.g. `ch5_tensile_growth`) the binary sets the case up, then calls
//! `Material::update` `SPALL_BENCH_ITERS` times (default 1000) inside the non-inlined
//! `measure` function and prints the state; under callgrind collect only there:
//!
//! ```text
//! SPALL_BENCH_CASE=ch5_tensile_growth valgrind --tool=callgrind \
//!     --toggle-collect='*measure*' target/release/deps/update-<hash>
//! ```
//!
//! and divide the total Ir by the iteration count (`docs/performance.md`).
//!
//! The Al 1100 data of the `ch5_*`/`ch4_*` cases are those of `metal::al1100_test_metal` (seed
//! Table 6.2 with the exponents chosen there; sources in that function's docs), repeated here
//! because a bench cannot see test code. Its nucleation constants differ from the shipped
//! `data/materials/al1100.toml` (h, m1, η_m): the **shipped** cases (`shipped_*`, Chapter 5
//! options as shipped) use that file's values (`benches/shipped/al1100.rs`, checked against
//! the parsed file by `crates/deck/tests/shipped.rs`), so that the bench measures what users run.

use material::damage::{GrowthModel, Microdamage, ThresholdFactor};
use material::flow::FlowRule;
use material::johnson_cook::JohnsonCook;
use material::melt::MeltCurve;
use material::metal::Metal;
use material::mie_gruneisen::{GammaForm, MieGruneisen};
use material::moduli::Moduli;
use material::temperature::TemperatureModel;
use material::viscosity::Viscosity;
use material::{Increment, Material, MaterialState, Sym2, Work};

fn main() {
    if let Ok(name) = std::env::var("SPALL_BENCH_CASE") {
        let iters = std::env::var("SPALL_BENCH_ITERS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1000usize);
        let Some((_, make)) = CASES.iter().find(|(n, _)| *n == name) else {
            let names: Vec<_> = CASES.iter().map(|(n, _)| *n).collect();
            eprintln!("unknown case {name}; cases: {names:?}");
            std::process::exit(2);
        };
        let (m, st, inc) = make();
        let out = measure(&m, &st, &inc, iters);
        println!("{name}: {iters} updates\nstate  {st:?}\nresult {out:?}");
        return;
    }
    divan::main();
}

/// The measured loop for the instruction counts (collect only inside this function).
#[inline(never)]
fn measure(
    m: &Material,
    st: &MaterialState,
    inc: &Increment,
    iters: usize,
) -> Result<MaterialState, material::MaterialError> {
    let mut out = m.update(st, inc);
    for _ in 1..iters {
        out = m.update(divan::black_box(st), divan::black_box(inc));
    }
    out
}

type Case = (Material, MaterialState, Increment);
type MakeCase = fn() -> Case;

/// Every case by name (the names of the divan benches).
const CASES: &[(&str, MakeCase)] = &[
    (
        "ch5_elastic_compression",
        || elastic_compression(chapter5()),
    ),
    (
        "ch5_plastic_compression",
        || plastic_compression(chapter5()),
    ),
    ("ch5_nucleation_tension", || nucleation_tension(chapter5())),
    ("ch5_tensile_growth", || tensile_growth(chapter5())),
    ("ch5_late_growth", || late_growth(chapter5())),
    (
        "ch4_elastic_compression",
        || elastic_compression(chapter4()),
    ),
    (
        "ch4_plastic_compression",
        || plastic_compression(chapter4()),
    ),
    ("ch4_nucleation_tension", || nucleation_tension(chapter4())),
    ("ch4_tensile_growth", || tensile_growth(chapter4())),
    ("ch4_late_growth", || late_growth(chapter4())),
    ("cu_elastic_compression", || elastic_compression(copper())),
    ("cu_plastic_compression", || plastic_compression(copper())),
    ("shipped_elastic_compression", || {
        elastic_compression(shipped())
    }),
    ("shipped_plastic_compression", || {
        plastic_compression(shipped())
    }),
    ("shipped_nucleation_tension", || {
        nucleation_tension(shipped())
    }),
    ("shipped_growth_onset", || growth_onset(shipped())),
    ("shipped_late_growth", || late_growth(shipped())),
    ("ch5_integrate_tensile_growth", || {
        integrate(tensile_growth(chapter5()))
    }),
    ("ch5_integrate_elastic_compression", || {
        integrate(elastic_compression(chapter5()))
    }),
];

fn al1100(flow: FlowRule, growth: GrowthModel, temperature: TemperatureModel) -> Metal {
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
            eta_m: 1e-3,
            t0,
        },
        flow,
        temperature,
        cv: 875.0,
        omega: 0.9,
        t0,
        damage: Some(Microdamage {
            xi0: 1e-4,
            xi_f: 0.3,
            xi_nm: 5e-3,
            a0: 1e-6,
            h: 75.4,
            sigma_n0: 300e6,
            m1: 10.3e-30,
            boltzmann: 1.38e-23,
            phi: 20.0,
            q_wall: 0.1,
            growth,
            threshold_factor: ThresholdFactor::TwoThirds,
            failed_voids: material::damage::FailedVoids::Frozen,
            void_integrator: material::damage::VoidIntegrator::BackwardEuler,
        }),
    }
}

/// OFHC copper of `data/materials/cu_ofhc.toml` (sources there: PROBLEMS.md P1, Johnson &
/// Cook 1983 Table 1, Steinberg et al. 1980 Table I), no damage; the viscosity is the
/// loader's unused placeholder (radial return reads none).
fn copper() -> Material {
    let t0 = 300.0;
    Material::Metal(Metal {
        eos: MieGruneisen {
            rho0: 8930.0,
            c0: 3940.0,
            s: 1.49,
            gamma0: 2.04,
            a: -3.296,
            gamma_form: GammaForm::Linear,
        },
        moduli: Moduli {
            k0: 8930.0 * 3940.0 * 3940.0,
            mu0: 47.7e9,
            s: 1.49,
            gamma0: 2.04,
            alpha2: 0.0,
            beta: 1.09,
            t0,
        },
        melt: MeltCurve {
            tm0: 1356.0,
            a1: 1.5,
            gamma0: 2.04,
        },
        strength: JohnsonCook {
            c1: 90e6,
            c2: 292e6,
            c3: 0.025,
            n: 0.31,
            beta: 1.09,
            eps_dot0: 1.0,
            t0,
        },
        viscosity: Viscosity {
            eta0: 1.0,
            eta_m: 1e-3,
            t0,
        },
        flow: FlowRule::RadialReturn,
        temperature: TemperatureModel::Thermodynamic,
        cv: 383.0,
        omega: 0.9,
        t0,
        damage: None,
    })
}

fn chapter5() -> Material {
    Material::Metal(al1100(
        FlowRule::RadialReturn,
        GrowthModel::Viscous,
        TemperatureModel::Thermodynamic,
    ))
}

include!("shipped/al1100.rs");

/// `data/materials/al1100.toml` as shipped (Chapter 5 options).
fn shipped() -> Material {
    Material::Metal(al1100_shipped())
}

fn chapter4() -> Material {
    Material::Metal(al1100(
        FlowRule::Perzyna { m: 2.0 },
        GrowthModel::Inertial,
        TemperatureModel::EnergyBalance,
    ))
}

/// A uniaxial-strain increment. `given` selects the hydro's energy rule (`Work::Given(ΔE)`,
/// ΔE from the work of the old stress, as a compatible hydro passes it); otherwise the point
/// driver's `Work::Integrate` (one more EOS evaluation).
fn uniaxial_with(st: &MaterialState, rate: f64, dt: f64, given: bool) -> Increment {
    let d = Sym2::new(rate, 0.0, 0.0, 0.0);
    let density = st.density * (-rate * dt).exp();
    let work = if given {
        let dv = 1.0 / density - 1.0 / st.density;
        Work::Given(-st.pressure * dv + st.stress_dev.ddot(&d) * dt / st.density)
    } else {
        Work::Integrate
    };
    Increment {
        dt,
        d,
        spin: 0.0,
        density,
        work,
        q: 0.0,
    }
}

fn uniaxial(st: &MaterialState, rate: f64, dt: f64) -> Increment {
    uniaxial_with(st, rate, dt, false)
}

/// The same state and deformation with the point driver's `Work::Integrate`.
fn integrate((m, st, inc): Case) -> Case {
    let rate = inc.d.xx;
    (m, st, uniaxial(&st, rate, inc.dt))
}

fn xi0_of(m: &Material) -> f64 {
    match m {
        Material::Metal(Metal {
            damage: Some(d), ..
        }) => d.xi0,
        _ => 0.0,
    }
}

/// Pull at 10⁵ s⁻¹ until ξ ≥ 3ξ0 (growth under way).
fn tensile_growth(m: Material) -> Case {
    let xi0 = xi0_of(&m);
    let mut st = m.reference_state();
    let dt = 1e-9;
    for _ in 0..100_000 {
        let next = m
            .update(&st, &uniaxial(&st, 1e5, dt))
            .expect("tension path");
        if next.void_fraction >= 3.0 * xi0 || next.failed {
            break;
        }
        st = next;
    }
    assert!(
        st.void_fraction > xi0 && !st.failed && st.void_rate > 0.0,
        "no growth state reached: {st:?}"
    );
    let inc = uniaxial_with(&st, 1e5, dt, true);
    (m, st, inc)
}

/// Pull at 10⁵ s⁻¹ until the voids grow (ξ̇ > 0), ten steps on. With the shipped data the
/// nucleation runs alone to ξ ≈ 3ξ0 and more (σ̄m < σG there), so `tensile_growth`'s state
/// is not reached by ξ; this is the shipped material's onset of growth.
fn growth_onset(m: Material) -> Case {
    let mut st = m.reference_state();
    let dt = 1e-9;
    let mut since = 0;
    for _ in 0..100_000 {
        st = m
            .update(&st, &uniaxial(&st, 1e5, dt))
            .expect("tension path");
        if st.void_rate > 0.0 || st.failed {
            since += 1;
            if since == 10 || st.failed {
                break;
            }
        }
    }
    assert!(
        !st.failed && st.void_rate > 0.0,
        "no growth state reached: {st:?}"
    );
    let inc = uniaxial_with(&st, 1e5, dt, true);
    (m, st, inc)
}

/// Pull at 10⁵ s⁻¹ through the stress collapse until ξ ≥ 0.05: growth carries the expansion
/// (nucleation spent), the state a spalling zone spends most of its life in. (With inertia the
/// void overshoots and rings about the quasi-static path, so ξ̇ may have either sign there.)
fn late_growth(m: Material) -> Case {
    let mut st = m.reference_state();
    let dt = 1e-9;
    for _ in 0..100_000 {
        st = m
            .update(&st, &uniaxial(&st, 1e5, dt))
            .expect("tension path");
        if st.void_fraction >= 0.05 || st.failed {
            break;
        }
    }
    assert!(
        st.void_fraction >= 0.05 && !st.failed && st.void_rate != 0.0,
        "no late growth state reached: {st:?}"
    );
    let inc = uniaxial_with(&st, 1e5, dt, true);
    (m, st, inc)
}

/// Pull at 10⁵ s⁻¹ until nucleation has begun (ten steps into it), before any growth.
fn nucleation_tension(m: Material) -> Case {
    let xi0 = xi0_of(&m);
    let mut st = m.reference_state();
    let dt = 1e-9;
    let mut since = 0;
    for _ in 0..100_000 {
        st = m
            .update(&st, &uniaxial(&st, 1e5, dt))
            .expect("tension path");
        if st.nucleated > 0.0 {
            since += 1;
            if since == 10 {
                break;
            }
        }
    }
    assert!(
        st.nucleated > 0.0 && (st.void_fraction - xi0 - st.nucleated).abs() <= 1e-9 * xi0,
        "not a nucleation-only state: {st:?}"
    );
    let inc = uniaxial_with(&st, 1e5, dt, true);
    (m, st, inc)
}

/// Elastic uniaxial compression to 0.1 % (copper, softer in yield: 0.04 %).
fn elastic_compression(m: Material) -> Case {
    let steps = if xi0_of(&m) > 0.0 { 100 } else { 40 };
    let mut st = m.reference_state();
    let dt = 1e-10;
    for _ in 0..steps {
        st = m
            .update(&st, &uniaxial(&st, -1e5, dt))
            .expect("compression path");
    }
    assert_eq!(st.plastic_strain, 0.0);
    let inc = uniaxial_with(&st, -1e5, dt, true);
    (m, st, inc)
}

/// Uniaxial compression at 10⁶ s⁻¹ to 1 %, past the HEL.
fn plastic_compression(m: Material) -> Case {
    let mut st = m.reference_state();
    let dt = 1e-10;
    for _ in 0..100 {
        st = m
            .update(&st, &uniaxial(&st, -1e6, dt))
            .expect("plastic path");
    }
    assert!(st.plastic_strain > 0.0 && st.plastic_strain_rate > 0.0);
    let inc = uniaxial_with(&st, -1e6, dt, true);
    (m, st, inc)
}

fn run(b: divan::Bencher, (m, st, inc): Case) {
    b.bench_local(|| m.update(divan::black_box(&st), divan::black_box(&inc)));
}

#[divan::bench]
fn ch5_elastic_compression(b: divan::Bencher) {
    run(b, elastic_compression(chapter5()));
}

#[divan::bench]
fn ch5_plastic_compression(b: divan::Bencher) {
    run(b, plastic_compression(chapter5()));
}

#[divan::bench]
fn ch5_nucleation_tension(b: divan::Bencher) {
    run(b, nucleation_tension(chapter5()));
}

#[divan::bench]
fn ch5_tensile_growth(b: divan::Bencher) {
    run(b, tensile_growth(chapter5()));
}

#[divan::bench]
fn ch5_late_growth(b: divan::Bencher) {
    run(b, late_growth(chapter5()));
}

#[divan::bench]
fn ch4_elastic_compression(b: divan::Bencher) {
    run(b, elastic_compression(chapter4()));
}

#[divan::bench]
fn ch4_plastic_compression(b: divan::Bencher) {
    run(b, plastic_compression(chapter4()));
}

#[divan::bench]
fn ch4_nucleation_tension(b: divan::Bencher) {
    run(b, nucleation_tension(chapter4()));
}

#[divan::bench]
fn ch4_tensile_growth(b: divan::Bencher) {
    run(b, tensile_growth(chapter4()));
}

#[divan::bench]
fn ch4_late_growth(b: divan::Bencher) {
    run(b, late_growth(chapter4()));
}

#[divan::bench]
fn cu_elastic_compression(b: divan::Bencher) {
    run(b, elastic_compression(copper()));
}

#[divan::bench]
fn cu_plastic_compression(b: divan::Bencher) {
    run(b, plastic_compression(copper()));
}

/// The point driver's energy rule (`Work::Integrate`) on the Chapter 5 path, for comparison.
#[divan::bench]
fn ch5_integrate_tensile_growth(b: divan::Bencher) {
    run(b, integrate(tensile_growth(chapter5())));
}

#[divan::bench]
fn ch5_integrate_elastic_compression(b: divan::Bencher) {
    run(b, integrate(elastic_compression(chapter5())));
}

#[divan::bench]
fn shipped_elastic_compression(b: divan::Bencher) {
    run(b, elastic_compression(shipped()));
}

#[divan::bench]
fn shipped_plastic_compression(b: divan::Bencher) {
    run(b, plastic_compression(shipped()));
}

#[divan::bench]
fn shipped_nucleation_tension(b: divan::Bencher) {
    run(b, nucleation_tension(shipped()));
}

#[divan::bench]
fn shipped_growth_onset(b: divan::Bencher) {
    run(b, growth_onset(shipped()));
}

#[divan::bench]
fn shipped_late_growth(b: divan::Bencher) {
    run(b, late_growth(shipped()));
}
