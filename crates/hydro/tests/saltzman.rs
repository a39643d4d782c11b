//! Saltzman piston on the classic skewed mesh (issue #3, item 5.1).
//!
//! Dukowicz & Meltz 1992, "Vorticity errors in multidimensional Lagrangian codes",
//! J. Comput. Phys. 99, 115; the compatible-hydro test of Caramana, Burton, Shashkov &
//! Whalen 1998, "The construction of compatible hydrodynamics algorithms utilizing
//! conservation of total energy", J. Comput. Phys. 146, 227 (their Saltzman problem).
//! A γ = 5/3 ideal gas at rest, ρ0 = 1, e0 = 0, on [0, 1] × [0, 0.1]; the left wall is a
//! piston moving at u_p = 1, the other three walls reflect. The mesh is the 100 × 10 grid
//! with every point moved to `x = X + (0.1 − y) sin(πX)` (45° skew at X = ½), here scaled
//! to `10k × k` zones with the same geometry. The exact solution is a planar shock of
//! speed `D = (γ+1)/4 u_p + √(((γ+1)/4 u_p)² + c0²) = 4/3` (c0 = 0) with `ρ = ρ0 D/(D − u_p)
//! = 4` behind it; it reaches the far wall at t = 0.75 and reflects as a shock of lab speed
//! −2/3 that leaves the gas at rest with ρ = 10.
//!
//! Asserted at t = 0.7 (before the reflection) on 50 × 5, 100 × 10 and 200 × 20 zones
//! (400 × 40 with SPALL_SLOW=1): no zone ever inverts; the shock position in every row of
//! zones is within 1.5 initial zone widths of `D t`; the plateau density is within
//! 3 % of 4; the L1 density error converges at an observed order ≥ 0.7 (first order is the
//! best a captured discontinuity gives). And on 100 × 10 at t = 0.85, after the reflection:
//! still no inverted zone and the reflected shock's density within 5 % of 10.

mod verify_common;

use hydro::mesh::Mesh;
use hydro::{
    Body, Boundary, Controls, Geometry, InitialVelocity, Limiter, Problem, Simulation, Vec2,
};
use material::ideal_gas::IdealGas;
use material::Material;
use verify_common::{inverted_zones, orders, slow};

const GAMMA: f64 = 5.0 / 3.0;
const U_PISTON: f64 = 1.0;

/// Shock speed and post-shock density of a piston at speed `up` driven into an ideal gas
/// at rest with density `rho0` and sound speed `c0` (Rankine–Hugoniot).
fn piston_shock(gamma: f64, rho0: f64, c0: f64, up: f64) -> (f64, f64) {
    let a = 0.25 * (gamma + 1.0) * up;
    let d = a + (a * a + c0 * c0).sqrt();
    (d, rho0 * d / (d - up))
}

/// The skewed Saltzman mesh with `nx × ny` zones (nx = 10 ny for the classic aspect).
fn saltzman_mesh(nx: usize, ny: usize) -> Mesh {
    let mut pts = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        let y = 0.1 * j as f64 / ny as f64;
        for i in 0..=nx {
            let xi = i as f64 / nx as f64;
            // sin(πX) exactly 0 at both ends, so the piston and far wall stay at x = 0, 1.
            let s = if i == 0 || i == nx {
                0.0
            } else {
                (std::f64::consts::PI * xi).sin()
            };
            pts.push(Vec2::new(xi + (0.1 - y) * s, y));
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut quads = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            quads.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::from_quads(pts, quads, |a, b| {
        if a.x == 0.0 && b.x == 0.0 {
            "piston".into()
        } else if a.x == 1.0 && b.x == 1.0 {
            "wall".into()
        } else if a.y == 0.0 && b.y == 0.0 {
            "bottom".into()
        } else {
            "top".into()
        }
    })
    .expect("the skewed mesh is valid")
}

fn problem(nx: usize, ny: usize, t_end: f64) -> Problem {
    let gas = IdealGas::new(GAMMA, 1.0).unwrap();
    let body = Body {
        name: "gas".into(),
        material: Material::IdealGas(gas),
        density: 1.0,
        energy: 0.0,
        velocity: InitialVelocity::Uniform(Vec2::ZERO),
    };
    let mut p = Problem::new(saltzman_mesh(nx, ny), vec![body], Geometry::Planar, t_end)
        .with_boundary(
            "piston",
            Boundary::Velocity {
                x: Some(U_PISTON),
                y: None,
            },
        )
        .with_boundary("wall", Boundary::Symmetry)
        .with_boundary("bottom", Boundary::Symmetry)
        .with_boundary("top", Boundary::Symmetry);
    p.controls = Controls {
        dt_init: 1e-5,
        ..Controls::default()
    };
    // the longitudinal-only limiter (the default, stated; README.md gives both forms' figures)
    p.viscosity.limiter = Limiter::Christensen;
    p
}

/// Run to `t_end`, checking after every cycle that no zone is inverted.
fn run_checked(nx: usize, ny: usize, t_end: f64) -> Simulation {
    let mut sim = Simulation::new(problem(nx, ny, t_end)).unwrap();
    while !sim.done() {
        if let Err(e) = sim.step() {
            panic!("{nx}x{ny}: the run stopped at t = {:.4}: {e}", sim.time());
        }
        let bad = inverted_zones(&sim);
        assert_eq!(
            bad,
            0,
            "{nx}x{ny}: {bad} inverted zones at t = {:.4}",
            sim.time()
        );
    }
    sim
}

struct Measured {
    /// Largest |shock position − D t| over the rows of zones, in initial zone widths.
    shock_dev_zones: f64,
    /// Mean shock position over the rows.
    shock_mean: f64,
    /// Mean density in the plateau (middle half between piston and shock).
    plateau: f64,
    /// L1 density error per unit area, Σ|ρ − ρ_exact| A / Σ A.
    l1: f64,
    /// The same over the middle half of the channel (rows with 0.025 < y < 0.075).
    l1_mid: f64,
    /// Mean shock position over those rows.
    shock_mid: f64,
    /// max |u_y| / u_p (exact 0).
    uy_max: f64,
    /// Smallest and largest plateau density of a row of zones.
    row_min: f64,
    row_max: f64,
    /// Largest |y − Y| of a point over its initial height (exact 0), in initial zone heights.
    y_shift: f64,
}

fn measure(sim: &Simulation, nx: usize, ny: usize, t: f64) -> Measured {
    let (d, rho1) = piston_shock(GAMMA, 1.0, 0.0, U_PISTON);
    let xs = d * t;
    let xp = U_PISTON * t;
    let z = sim.zones();
    let mut dev: f64 = 0.0;
    let mut mean = 0.0;
    let (mut smid, mut nmid) = (0.0, 0.0);
    for j in 0..ny {
        // Scan each row from the undisturbed end for the half-jump crossing ρ = (1 + 4)/2.
        let xs_row: Vec<f64> = (0..nx).map(|i| sim.zone_center(j * nx + i).x).collect();
        let rho: Vec<f64> = (0..nx).map(|i| z.state[j * nx + i].density).collect();
        let x =
            verify_common::crossing_from_right(&xs_row, &rho, 0.5 * (1.0 + rho1)).expect("a shock");
        dev = dev.max((x - xs).abs());
        mean += x / ny as f64;
        let yc = 0.1 * (j as f64 + 0.5) / ny as f64;
        if yc > 0.025 && yc < 0.075 {
            smid += x;
            nmid += 1.0;
        }
    }
    let w = xs - xp;
    let (mut sum, mut n) = (0.0, 0.0);
    let (mut l1, mut area) = (0.0, 0.0);
    let (mut l1m, mut aream) = (0.0, 0.0);
    for zi in 0..nx * ny {
        let c = sim.zone_center(zi);
        let rho = z.state[zi].density;
        if c.x > xp + 0.25 * w && c.x < xs - 0.25 * w {
            sum += rho;
            n += 1.0;
        }
        let exact = if c.x < xs { rho1 } else { 1.0 };
        l1 += (rho - exact).abs() * z.area[zi];
        area += z.area[zi];
        let yc = 0.1 * ((zi / nx) as f64 + 0.5) / ny as f64;
        if yc > 0.025 && yc < 0.075 {
            l1m += (rho - exact).abs() * z.area[zi];
            aream += z.area[zi];
        }
    }
    let uy_max = sim.points().u.iter().fold(0.0f64, |m, u| m.max(u.y.abs())) / U_PISTON;
    let (mut row_min, mut row_max) = (f64::INFINITY, 0.0f64);
    for j in 0..ny {
        let (mut s, mut k) = (0.0, 0.0);
        for i in 0..nx {
            let c = sim.zone_center(j * nx + i);
            if c.x > xp + 0.25 * w && c.x < xs - 0.25 * w {
                s += z.state[j * nx + i].density;
                k += 1.0;
            }
        }
        row_min = row_min.min(s / k);
        row_max = row_max.max(s / k);
    }
    let x0 = &sim.mesh().points.x;
    let y_shift = sim
        .points()
        .x
        .iter()
        .zip(x0)
        .fold(0.0f64, |m, (a, b)| m.max((a.y - b.y).abs()))
        * ny as f64
        / 0.1;
    Measured {
        shock_dev_zones: dev * nx as f64,
        shock_mean: mean,
        plateau: sum / n,
        l1: l1 / area,
        l1_mid: l1m / aream,
        shock_mid: smid / nmid,
        uy_max,
        row_min,
        row_max,
        y_shift,
    }
}

#[test]
fn saltzman_shock_speed_density_and_convergence_on_the_skewed_mesh() {
    let t = 0.7;
    let (d, rho1) = piston_shock(GAMMA, 1.0, 0.0, U_PISTON);
    assert!((d - 4.0 / 3.0).abs() < 1e-15 && (rho1 - 4.0).abs() < 1e-14);
    let mut ks = vec![5usize, 10, 20];
    if slow() {
        ks.push(40);
    }
    let mut l1s = Vec::new();
    for &k in &ks {
        let (nx, ny) = (10 * k, k);
        let sim = run_checked(nx, ny, t);
        let m = measure(&sim, nx, ny, t);
        eprintln!(
            "saltzman {nx}x{ny} t={t}: cycles {}, shock mean {:.5} (exact {:.5}), max row dev {:.2} zones, \
             plateau rho {:.4} ({:+.2} %), rows {:.3}..{:.3}, L1(rho) {:.4e}, mid-channel: L1 {:.4e}, shock {:+.3e}, max|u_y| {:.3e}, max y shift {:.3} zones",
            sim.cycle(),
            m.shock_mean,
            d * t,
            m.shock_dev_zones,
            m.plateau,
            100.0 * (m.plateau / rho1 - 1.0),
            m.row_min,
            m.row_max,
            m.l1,
            m.l1_mid,
            m.shock_mid - d * t,
            m.uy_max,
            m.y_shift
        );
        assert!(
            m.shock_dev_zones < 1.5,
            "{nx}x{ny}: shock off by {:.2} zones",
            m.shock_dev_zones
        );
        assert!(
            (m.plateau / rho1 - 1.0).abs() < 0.03,
            "{nx}x{ny}: plateau density {}",
            m.plateau
        );
        l1s.push(m.l1);
    }
    let ord = orders(&l1s);
    eprintln!("saltzman L1(rho) {l1s:?}, observed orders {ord:.3?}");
    for (i, o) in ord.iter().enumerate() {
        assert!(
            *o > 0.7,
            "observed L1 order {o:.3} between {} and {} rows",
            ks[i],
            ks[i + 1]
        );
    }
}

/// Mean zone density over the zones whose centre lies in `(a, b)`, and how many there are.
fn mean_density(sim: &Simulation, a: f64, b: f64) -> (f64, usize) {
    let (mut s, mut n) = (0.0, 0);
    for zi in 0..sim.mesh().n_zones() {
        let c = sim.zone_center(zi).x;
        if c > a && c < b {
            s += sim.zones().state[zi].density;
            n += 1;
        }
    }
    (s / n as f64, n)
}

#[test]
fn saltzman_survives_two_reflections_without_inverting() {
    // The exact wave sequence (each reflection is a piston problem in the frame of the gas
    // it runs into): shock 1 (D = 4/3, ρ = 4) reaches the wall at t1 = 0.75; shock 2 runs
    // back at lab speed −2/3 leaving ρ = 10 at rest, and meets the piston at t2 = 0.9;
    // shock 3 runs forward at lab speed 2 leaving ρ = 20 moving with the piston.
    let (d1, rho1) = piston_shock(GAMMA, 1.0, 0.0, U_PISTON);
    let p1 = 1.0 * d1 * U_PISTON; // momentum jump ρ0 D u_p
    let (d2, rho2) = piston_shock(GAMMA, rho1, (GAMMA * p1 / rho1).sqrt(), U_PISTON);
    let p2 = p1 + rho1 * d2 * U_PISTON;
    let (d3, rho3) = piston_shock(GAMMA, rho2, (GAMMA * p2 / rho2).sqrt(), U_PISTON);
    let t1 = 1.0 / d1;
    let v2 = d2 - U_PISTON; // lab speed of shock 2 towards −x
    let t2 = (1.0 + v2 * t1) / (U_PISTON + v2);
    assert!(
        (rho2 - 10.0).abs() < 1e-12 && (v2 - 2.0 / 3.0).abs() < 1e-12 && (t2 - 0.9).abs() < 1e-12
    );
    assert!((rho3 - 20.0).abs() < 1e-12 && (d3 - 2.0).abs() < 1e-12);

    // Run to t = 0.925 (the late output time usually shown for this problem), checking every
    // cycle that no zone inverts, with a look at the ρ = 10 state at t ≈ 0.85.
    let (nx, ny) = (100, 10);
    let mut sim = Simulation::new(problem(nx, ny, 0.925)).unwrap();
    let mut looked = false;
    while !sim.done() {
        if let Err(e) = sim.step() {
            panic!("{nx}x{ny}: the run stopped at t = {:.4}: {e}", sim.time());
        }
        let bad = inverted_zones(&sim);
        assert_eq!(
            bad,
            0,
            "{nx}x{ny}: {bad} inverted zones at t = {:.4}",
            sim.time()
        );
        if !looked && sim.time() >= 0.85 {
            looked = true;
            let t = sim.time();
            let xr = 1.0 - v2 * (t - t1);
            let w = 1.0 - xr;
            let (rho, n) = mean_density(&sim, xr + 0.25 * w, 1.0 - 0.25 * w);
            eprintln!(
                "saltzman {nx}x{ny} t={t:.4}: shock 2 at {xr:.4}, mean rho behind it {rho:.4} \
                 ({:+.2} % of {rho2}) over {n} zones",
                100.0 * (rho / rho2 - 1.0)
            );
            assert!(n >= 100);
            assert!(
                (rho / rho2 - 1.0).abs() < 0.05,
                "density behind the reflected shock {rho}"
            );
        }
    }
    let t = sim.time();
    let x3 = t2 + d3 * (t - t2); // shock 3, from the piston at x = t2
    let (rho_b, nb) = mean_density(&sim, t + 0.25 * (x3 - t), x3 - 0.25 * (x3 - t));
    let (rho_a, na) = mean_density(&sim, x3 + 0.25 * (1.0 - x3), 1.0 - 0.25 * (1.0 - x3));
    let q = hydro::MeshQuality::of(&sim.points().x, &sim.mesh().zones.points);
    eprintln!(
        "saltzman {nx}x{ny} t={t}: shock 3 at {x3:.4}; rho behind it {rho_b:.3} ({:+.2} % of {rho3}, {nb} zones), \
         ahead {rho_a:.3} ({:+.2} % of {rho2}, {na} zones); mesh {q}",
        100.0 * (rho_b / rho3 - 1.0),
        100.0 * (rho_a / rho2 - 1.0)
    );
    assert!(nb >= 50 && na >= 50);
    assert!(
        (rho_b / rho3 - 1.0).abs() < 0.10,
        "density behind the second reflection {rho_b}"
    );
    assert!(
        (rho_a / rho2 - 1.0).abs() < 0.10,
        "density ahead of the second reflection {rho_a}"
    );
}
