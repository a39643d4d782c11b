//! Noh's implosion (Noh 1987, J. Comput. Phys. 72, 78): γ = 5/3, ρ0 = 1, e0 = 0, inward
//! radial speed 1, t = 0.6, shock at r = 0.2. Cylindrical in planar geometry on [0,1]² and
//! spherical in r–z on [0,1]² (axis x = 0), symmetry planes on the other inner sides and
//! free outer sides (the cold inflow needs no boundary force). Exact density: 16 (cyl) or
//! 64 (sph) behind the shock, (1 + t/r) or (1 + t/r)² ahead of it. Tensor viscosity
//! (PENNANT's QCS) with q1 = 0.1, q2 = 1, TTS α = 0.5 with c_min = 0.1 (PENNANT's decks).

mod common;

use common::*;
use hydro::mesh::{block, Grading};
use hydro::{
    Boundary, Geometry, HourglassParams, InitialVelocity, Limiter, Problem, Simulation, Vec2,
};

const T_END: f64 = 0.6;

pub struct NohResult {
    pub l1: f64,
    pub energy_rel: f64,
    pub cycles: u64,
    pub rho_center_band: f64,
}

fn exact(r: f64, rz: bool) -> f64 {
    if r < T_END / 3.0 {
        if rz {
            64.0
        } else {
            16.0
        }
    } else {
        let f = 1.0 + T_END / r;
        if rz {
            f * f
        } else {
            f
        }
    }
}

/// Both geometries use the default viscosity: tensor, Christensen-type limiter on the
/// longitudinal part of the edge jumps (theory.md §5).
pub fn run_noh(n: usize, geometry: Geometry) -> NohResult {
    run_noh_with(n, geometry, Limiter::Christensen, 0.5)
}

pub fn run_noh_with(n: usize, geometry: Geometry, limiter: Limiter, alpha: f64) -> NohResult {
    let rz = geometry == Geometry::Rz;
    let mesh = block(n, n, 0.0, 1.0, 0.0, 1.0, Grading::UNIFORM).unwrap();
    let bodies = vec![gas_body(
        "gas",
        5.0 / 3.0,
        1.0,
        0.0,
        InitialVelocity::Radial {
            center: Vec2::ZERO,
            speed: -1.0,
        },
    )];
    let mut problem = Problem::new(mesh, bodies, geometry, T_END)
        .with_boundary(
            "x_lo",
            if rz {
                Boundary::Axis
            } else {
                Boundary::Symmetry
            },
        )
        .with_boundary("y_lo", Boundary::Symmetry);
    problem.hourglass = HourglassParams {
        alpha,
        sound_speed_min: 0.1,
    };
    problem.viscosity.limiter = limiter;
    problem.controls.dt_init = 1e-3 / n as f64;
    let mut sim = Simulation::new(problem).unwrap();
    let e0 = sim.energy();
    let cycles = sim.run().unwrap();
    let e1 = sim.energy();
    let (mut l1, mut vol) = (0.0, 0.0);
    let (mut band, mut nb) = (0.0, 0);
    for z in 0..sim.mesh().n_zones() {
        let c = sim.zone_center(z);
        let r = c.length();
        let v = sim.zones().volume[z];
        l1 += (sim.zone_density(z) - exact(r, rz)).abs() * v;
        vol += v;
        if r > 0.05 && r < 0.15 {
            band += sim.zone_density(z);
            nb += 1;
        }
    }
    NohResult {
        l1: l1 / vol,
        energy_rel: ((e1.total() - e1.boundary_work) - e0.total()).abs() / e0.total(),
        cycles,
        rho_center_band: band / nb.max(1) as f64,
    }
}

fn study(geometry: Geometry, ns: &[usize]) -> Vec<NohResult> {
    let res: Vec<NohResult> = ns.iter().map(|&n| run_noh(n, geometry)).collect();
    for (n, r) in ns.iter().zip(&res) {
        eprintln!(
            "noh {geometry:?} n={n}: L1(rho) = {:.4e}, mean rho in 0.05<r<0.15 = {:.3}, |dE|/E = {:.2e}, cycles = {}",
            r.l1, r.rho_center_band, r.energy_rel, r.cycles
        );
    }
    let l1: Vec<f64> = res.iter().map(|r| r.l1).collect();
    eprintln!("noh {geometry:?} observed orders: {:?}", orders(&l1));
    res
}

#[test]
fn noh_cylindrical_planar_converges_and_conserves_energy() {
    let mut ns = vec![25, 50, 100];
    if slow() {
        ns.push(200);
    }
    let res = study(Geometry::Planar, &ns);
    let l1: Vec<f64> = res.iter().map(|r| r.l1).collect();
    let ord = orders(&l1);
    for r in &res {
        assert!(r.energy_rel < 1e-12, "energy drift {:.3e}", r.energy_rel);
    }
    assert!(ord.iter().all(|&o| o > 0.8), "orders {ord:?}");
    let last = res.last().unwrap();
    assert!(last.l1 < 0.15, "L1 {}", last.l1);
    assert!(
        (last.rho_center_band - 16.0).abs() < 0.8,
        "post-shock density {}",
        last.rho_center_band
    );
}

/// The r–z case with the longitudinal limiter (`Limiter::Christensen`), n = 25, 50, 100 (`SPALL_SLOW=1` adds 200): L1 of
/// the density against the exact solution, observed order, the post-shock density, and
/// against the unlimited viscosity on the same meshes (measured L1 1.580 / 0.826 / 0.413
/// against 2.383 / 1.290 / 0.652). Before the limiter was restricted to the longitudinal
/// part of the edge jump, the axis column sheared and a zone next to the axis inverted at
/// n = 100, t = 0.318 (theory.md §5).
#[test]
fn noh_spherical_rz_converges() {
    let mut ns = vec![25, 50, 100];
    if slow() {
        ns.push(200);
    }
    let res = study(Geometry::Rz, &ns);
    let l1: Vec<f64> = res.iter().map(|r| r.l1).collect();
    let ord = orders(&l1);
    assert!(ord.iter().all(|&o| o > 0.85), "orders {ord:?}");
    let last = res.last().unwrap();
    assert!(last.l1 < 0.45, "L1 {}", last.l1);
    assert!(
        (last.rho_center_band - 64.0).abs() < 6.0,
        "post-shock density {}",
        last.rho_center_band
    );
    // r–z energy figure (not conserved exactly, theory.md §4): it must shrink with resolution.
    assert!(
        res.windows(2).all(|w| w[1].energy_rel < w[0].energy_rel),
        "energy errors must fall"
    );
    // The unlimited viscosity converges too, and less accurately on every mesh.
    let full: Vec<NohResult> = ns
        .iter()
        .map(|&n| run_noh_with(n, Geometry::Rz, Limiter::None, 0.5))
        .collect();
    for ((n, a), b) in ns.iter().zip(&res).zip(&full) {
        eprintln!(
            "noh Rz no limiter n={n}: L1(rho) = {:.4e}, mean rho in 0.05<r<0.15 = {:.3}, |dE|/E = {:.2e}, cycles = {}",
            b.l1, b.rho_center_band, b.energy_rel, b.cycles
        );
        assert!(a.l1 < b.l1, "n={n}: limiter L1 {} vs {}", a.l1, b.l1);
    }
    let l1: Vec<f64> = full.iter().map(|r| r.l1).collect();
    let ord = orders(&l1);
    eprintln!("noh Rz no limiter observed orders: {ord:?}");
    assert!(ord.iter().all(|&o| o > 0.8), "orders {ord:?}");
}

/// The earlier limiter form (`ChristensenWholeJump`, the whole edge jump scaled by 1 − ψ) on
/// the meshes where it runs (n = 25, 50; at n = 100 a zone next to the axis inverts at
/// t ≈ 0.32, theory.md §5): it converges at first order, less accurately than the default.
#[test]
fn noh_spherical_rz_whole_jump_limiter_on_coarse_meshes() {
    let ns = [25, 50];
    let whole: Vec<NohResult> = ns
        .iter()
        .map(|&n| run_noh_with(n, Geometry::Rz, Limiter::ChristensenWholeJump, 0.5))
        .collect();
    let dflt: Vec<NohResult> = ns.iter().map(|&n| run_noh(n, Geometry::Rz)).collect();
    for ((n, a), b) in ns.iter().zip(&whole).zip(&dflt) {
        eprintln!(
            "noh Rz whole-jump limiter n={n}: L1(rho) = {:.4e} (default {:.4e}), mean rho in 0.05<r<0.15 = {:.3}, |dE|/E = {:.2e}, cycles = {}",
            a.l1, b.l1, a.rho_center_band, a.energy_rel, a.cycles
        );
        assert!(b.l1 < a.l1, "n={n}: default L1 {} vs {}", b.l1, a.l1);
    }
    let l1: Vec<f64> = whole.iter().map(|r| r.l1).collect();
    let ord = orders(&l1);
    eprintln!("noh Rz whole-jump limiter observed order: {ord:?}");
    assert!(ord.iter().all(|&o| o > 0.8), "orders {ord:?}");
}
