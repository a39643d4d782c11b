//! Ad hoc cost of one `Microdamage::advance` call in typical states (not a benchmark suite).
//!
//! Run: `cargo run -p material --release --example damage_cost`. Times are on-CPU
//! nanoseconds of this thread (Linux `/proc/thread-self/schedstat`, so a loaded host's
//! descheduled time is not counted), the minimum over 5 repeats of ~0.1 s loops.
//! The closure mimics what the metal model passes: at fixed aggregate density ρ the matrix
//! density is ρ/(1−ξ) and the aggregate mean stress `σ̄m(ξ) = −(1−ξ) K0 ψs`,
//! `ψs = 1 − ρs0 (1−ξ)/ρ` (a linear matrix EOS is enough for timing).

use material::damage::{
    GrowthModel, MatrixProps, Microdamage, ThresholdFactor, VoidDrive, VoidState,
};
use material::hollow_sphere::ThresholdTable;
use std::hint::black_box;
use std::time::Instant;

/// On-CPU time of this thread (ns) from `/proc/thread-self/schedstat` (Linux), so that time
/// spent descheduled on a shared host is not counted; wall time where unavailable.
fn cpu_ns(start: &Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .unwrap_or_else(|| start.elapsed().as_nanos() as f64)
}

fn main() {
    let only_stiff = std::env::var("ONLY_STIFF").is_ok();
    let d = Microdamage {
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
        growth: GrowthModel::Viscous,
        threshold_factor: ThresholdFactor::TwoThirds,
        failed_voids: material::damage::FailedVoids::Frozen,
        void_integrator: material::damage::VoidIntegrator::BackwardEuler,
    };
    let m = MatrixProps {
        c1: 150e6,
        c2: 170e6,
        c3: 0.015,
        n: 0.34,
        beta: 1.03,
        eps_dot0: 1.0,
        t0: 300.0,
        tm0: 923.0,
        eta0: 1e3,
        eta_m: 1e-3,
        cv: 875.0,
        omega: 0.9,
        rho_s0: 2770.0,
    };
    let k0 = 78.6e9;
    let drive = VoidDrive {
        temperature: 400.0,
        plastic_strain: 0.2,
        plastic_strain_rate: 1e5,
    };
    let table = ThresholdTable::new(m.n, d.xi0).unwrap();
    let dt = 1e-9;
    println!(
        "{:<48} {:>10} {:>12} {:>12}",
        "case", "ns/call", "xi start", "xi end"
    );
    for (label, growth, xi, t_void, over) in [
        (
            "rigid (below sigma_G and sigma_n)",
            GrowthModel::Viscous,
            1e-4,
            300.0,
            -500e6,
        ),
        (
            "nucleating only (sigma_n < sigma < sigma_G)",
            GrowthModel::Viscous,
            1e-4,
            300.0,
            -200e6,
        ),
        (
            "viscous, growing, T^=600 K (eta=1.3 Pa s)",
            GrowthModel::Viscous,
            1e-3,
            600.0,
            50e6,
        ),
        (
            "viscous, growing, T^=800 K (eta=0.015, fast event)",
            GrowthModel::Viscous,
            1e-3,
            800.0,
            50e6,
        ),
        (
            "viscous, growing, xi=0.05, T^=700 K (eta=0.14)",
            GrowthModel::Viscous,
            0.05,
            700.0,
            50e6,
        ),
        (
            "inertial, growing, T^=600 K",
            GrowthModel::Inertial,
            1e-3,
            600.0,
            50e6,
        ),
        (
            "inertial, growing, T^=800 K",
            GrowthModel::Inertial,
            1e-3,
            800.0,
            50e6,
        ),
        (
            "inertial, growing, xi=0.05, T^=700 K (eta=0.14)",
            GrowthModel::Inertial,
            0.05,
            700.0,
            50e6,
        ),
    ] {
        if only_stiff && !label.contains("fast") {
            continue;
        }
        let dd = Microdamage { growth, ..d };
        // Aggregate density such that σ̄m(ξ) = σG(ξ, T̂) + over at the start.
        let target = dd.growth_threshold(&m, xi, t_void) + over;
        // −(1−ξ)K0(1 − ρs0(1−ξ)/ρ) = target  →  ρ = ρs0(1−ξ)/(1 + target/((1−ξ)K0))
        let rho = m.rho_s0 * (1.0 - xi) / (1.0 + target / ((1.0 - xi) * k0));
        let sigma = move |x: f64| -(1.0 - x) * k0 * (1.0 - m.rho_s0 * (1.0 - x) / rho);
        // a start state with a growth rate from a previous step (inertial memory)
        let s0 = VoidState {
            xi,
            xi_dot: 0.0,
            nucleated: 0.0,
            t_void,
        };
        let warm = dd.advance(&m, &s0, &drive, sigma, dt).unwrap();
        let s = VoidState {
            xi,
            xi_dot: warm.xi_dot,
            nucleated: 0.0,
            t_void,
        };
        let calls = std::cell::Cell::new(0usize);
        let counted = |x: f64| {
            calls.set(calls.get() + 1);
            sigma(x)
        };
        black_box(dd.advance(&m, &s, &drive, counted, dt).unwrap());
        let closure_calls = calls.get();
        // min over repeats: this host is shared, so the minimum is the least disturbed figure
        // loop length calibrated to ~0.1 s (schedstat advances at scheduler ticks)
        let t_cal = Instant::now();
        for _ in 0..50 {
            black_box(dd.advance(&m, black_box(&s), &drive, sigma, dt).unwrap());
        }
        let est = t_cal.elapsed().as_secs_f64() / 50.0;
        let n = ((0.1 / est) as usize).clamp(50, 2_000_000);
        let mut per = f64::INFINITY;
        let mut per2 = f64::INFINITY;
        let mut last = s;
        for _ in 0..5 {
            let t = Instant::now();
            let c0 = cpu_ns(&t);
            for _ in 0..n {
                last = dd
                    .advance(black_box(&m), black_box(&s), &drive, sigma, black_box(dt))
                    .unwrap();
            }
            per = per.min((cpu_ns(&t) - c0) / n as f64);
            let t2 = Instant::now();
            let c2 = cpu_ns(&t2);
            for _ in 0..n {
                black_box(
                    dd.advance_with_table(&table, black_box(&m), black_box(&s), &drive, sigma, dt)
                        .unwrap(),
                );
            }
            per2 = per2.min((cpu_ns(&t2) - c2) / n as f64);
        }
        println!("{label:<48} {per:>10.0} {:>12.4e} {:>12.4e}   (explicit table: {per2:.0} ns; {closure_calls} closure calls)", s.xi, last.xi);
    }
    // The threshold alone.
    let n = 3_000_000;
    let t = Instant::now();
    let c0 = cpu_ns(&t);
    let mut acc = 0.0;
    for i in 0..n {
        let xi = 1e-4 + 1e-9 * i as f64;
        acc += d.growth_threshold_with_table(&table, &m, black_box(xi), 500.0);
    }
    println!(
        "growth_threshold: {:.1} ns/call ({acc:.3e})",
        (cpu_ns(&t) - c0) / n as f64
    );
    let t = Instant::now();
    let c0 = cpu_ns(&t);
    for i in 0..n {
        let xi = 1e-4 + 1e-9 * i as f64;
        acc += table.i_of_xi(black_box(xi));
    }
    println!(
        "I(xi) table look-up: {:.1} ns/call ({acc:.3e})",
        (cpu_ns(&t) - c0) / n as f64
    );
    let t = Instant::now();
    let tb = ThresholdTable::new(black_box(0.34), 1e-4).unwrap();
    println!("table build: {:.1} us", t.elapsed().as_nanos() as f64 / 1e3);
    black_box(tb);
}
