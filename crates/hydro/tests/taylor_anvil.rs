//! Copper Taylor anvil, r–z (issue #3, item 5.3), against the published test.
//!
//! An OFHC copper rod (`data/materials/cu_ofhc.toml`: Mie–Grüneisen + Johnson–Cook 1983
//! constants, no damage), L0 = 25.4 mm, D0 = 7.62 mm, at 190 m/s onto a rigid frictionless
//! wall (symmetry plane `bottom`, the impact face, in contact from t = 0), run to 80 µs, when
//! the rod is at rest (kinetic energy < 1 % of the initial).
//!
//! Published answer. Zerilli & Armstrong 1987, "Dislocation-mechanics-based constitutive
//! relations for material dynamics calculations", J. Appl. Phys. 61, 1816, the OFHC copper
//! cylinder-impact test at 190 m/s shown on their p. 1822 (L0 = 25.4 mm, D0 = 7.62 mm, room
//! temperature): final length Lf = 0.638 L0 = 16.2 mm; footprint (impact-face) diameter
//! Df = 13.56 mm (Df/D0 = 1.78); width 10.1 mm at 0.2 L0 above the anvil. The numbers are those
//! of B. Banerjee's compilation of Taylor-test data, github.com/bbanerjee/HighRateExptData,
//! `TaylorData/DAT/CuZerilli.dat` (row U = 190 m/s) and `TaylorData/MATLAB/profileCuZerilli.m`
//! (Lf = 0.638 L0; a second digitisation of the same profile there,
//! `taylorCuZerilliArmstrong.dat`, gives Df = 13.68 mm).
//!
//! Tolerances from the scatter of the tests. The same compilation holds ten OFHC copper tests
//! with this L0/D0 = 3.33 at room temperature between 100 and 205 m/s (Zerilli & Armstrong 1987
//! at 130, 146 and 190 m/s; Jones et al. 1987 at 102–203 m/s, `CuJones.dat`). A straight-line
//! fit of Lf/L0 against U through them leaves residuals with a standard deviation of 0.043
//! (computed in [`lf_scatter`] below) — test-to-test scatter, since Lf/L0 is smooth in U. The
//! final length is asserted within that one standard deviation of 0.638.
//!
//! Footprint: tolerance 3.2 %, and NOT met. The footprint has no repeat test at this L0/D0.
//! Its uncertainty is taken, like the length's, as the test-to-test scatter: the compilation
//! holds 24 OFHC copper tests at room temperature with a footprint and L0/D0 ≥ 3 (House et
//! al. 1995, `CuHouse.dat`, 21 tests at L0/D0 = 3–10, 123–200 m/s; Zerilli & Armstrong 1987,
//! three); a line Df/D0 = a + b U through them leaves residuals with a standard deviation of
//! 0.059 in Df/D0, 3.16 % of the line's 1.857 at 190 m/s (computed in [`df_scatter`]; House's
//! ten L0/D0 = 10 tests alone, one geometry and laboratory: 2.3 %; the two digitisations of the
//! Zerilli–Armstrong profile differ by 0.9 %). The Zerilli–Armstrong footprint itself lies 4 %
//! (1.3 standard deviations) below the line. Mesh convergence (4 × 27 … 32 × 213; session 5,
//! the longitudinal-only limiter): Df = 11.47, 13.01, 14.03, 14.49 mm, changes 1.54, 1.02,
//! 0.46 mm, observed order 0.60 then 1.16; Richardson from the three finest: 14.86 mm (15.38 mm
//! with the coarser order). So the 8 × 53 footprint (−4.1 % of the test) is 12 % below the
//! converged one: its nearness to the test is a partial cancellation of that discretisation
//! error against a +9.6 … +13 % difference between the converged computation and the test —
//! 3.0–4.2 standard deviations of the tests' scatter, far outside the ≈ 2.5 % numerical
//! uncertainty left at 32 × 213 (+5 … +9 % against the line through all 24 tests).
//! The footprint is therefore not asserted against the test (a 10 % band set after the first
//! run was, until this commit). Asserted instead: the footprint grows with resolution (every
//! run), and SPALL_SLOW=1 asserts that it converges (order of successive changes over the
//! three finest meshes, 8-16-32, > 0.5).
//!
//! Code or model? (problems/taylor_anvil/README.md, "Code or model".)
//! - The wall. The test's anvil has friction, of no published coefficient. Each mesh is run
//!   twice: frictionless (`Boundary::Symmetry` on the face) and sticking (`Boundary::Velocity`
//!   with both components 0: the face cannot slide). The two bound the friction; the test lies
//!   between. Converged (16, 32 zones, Richardson): sticking 11.6 mm (−14 %), frictionless
//!   14.8 mm (+9.4 %); SPALL_SLOW=1 asserts the bracket on 32 × 213. Friction lengthens the rod
//!   (Lf/L0 0.693 sticking against 0.677 on 32 zones), so it cannot remove the length's +6 %.
//! - The measure. The experiments' Df is the largest diameter at the anvil end (House et al.
//!   1995 are reported to measure it so, not read here; the compilation's profile of this test
//!   starts at its widest point, on the anvil). Here the
//!   footprint is the largest radius of any point of the rod: asserted to be the face corner on
//!   the frictionless wall (the same quantity); on the sticking face it is the bulge just above
//!   the face (the material that in the test rolls over onto the anvil).
//! - The shape. The digitised profile of the test (`taylorCuZerilliArmstrong.dat`, 16 points)
//!   is compared with the computed side at the same heights: at 7.5–11.5 mm above the anvil the
//!   computed rod is 6–12 % thinner than the test with either wall (16 × 107: −12.4 % and −6.6 %
//!   at 8.6 mm). Friction acts at the anvil; the difference up the rod is not a wall effect.
//! - The hourglass control. The footprint's slow convergence is the TTS hourglass control
//!   (α = 0.5) resisting the bending of coarse zones at the face: with α = 0 the 8 × 53
//!   footprint is 14.01 mm (16 × 107: 14.46 mm; 32 × 213: 14.75 mm), the length 17.31 mm
//!   (17.24, 17.21 mm). Its effect
//!   vanishes with the mesh (asserted), so the converged +9 … +11 % is not the hourglass
//!   control's; nor the artificial viscosity's (switched off, the steel footprint below moves
//!   by 0.4 %).
//! - The code. [`taylor_42crmo4_dynela_abaqus_code_comparison`] runs the DynELA/Abaqus
//!   Johnson–Cook Taylor comparison (Pantalé, DynELA 4.0 documentation): on their 5 × 50 mesh
//!   the footprint is 7 % below both codes (which agree to 0.1 %; α = 0: 7 % above) and the
//!   length 1.4 % short; the footprint converges to ≈ 12.2 mm, 9.3 % above their 11.15 mm. The
//!   code is not verified on this problem either; published simulations with these copper
//!   constants of this test were not available here (Johnson & Holmquist 1988, Zerilli &
//!   Armstrong 1987's own EPIC-2 runs).
//!
//! The CI run uses 4 and 8 zones across the radius (8 × 53 is the asserted mesh); SPALL_SLOW=1
//! adds 16 and 32 (docs/verification-strength.md).

mod verify_common;

use hydro::mesh::cylinder;
use hydro::{
    Body, Boundary, Geometry, HourglassParams, InitialVelocity, Problem, Simulation, Vec2,
};
use verify_common::{inverted_zones, orders, shipped_material, slow};

const L0: f64 = 25.4e-3;
const D0: f64 = 7.62e-3;
const V: f64 = 190.0;
const T_END: f64 = 80e-6;

/// Zerilli & Armstrong 1987, p. 1822 (via Banerjee's compilation, see the module docs).
const LF_OVER_L0_TEST: f64 = 0.638;
const DF_TEST: f64 = 13.564e-3;
const WF_TEST: f64 = 10.1e-3;

/// The digitised outline of the same test, (radius mm, height above the anvil mm), from
/// github.com/bbanerjee/HighRateExptData `TaylorData/DAT/taylorCuZerilliArmstrong.dat` (scaled
/// there with Lf = 0.638 L0; its volume is 2.1 % above the rod's, the digitisation's error).
const ZA_PROFILE: [(f64, f64); 16] = [
    (6.841693, 0.0),
    (6.408064, 0.583521),
    (6.011498, 1.137032),
    (5.614932, 1.657198),
    (5.396265, 2.013980),
    (5.107179, 3.214365),
    (5.073823, 4.061303),
    (4.999698, 5.781855),
    (4.892218, 7.535751),
    (4.747675, 8.639439),
    (4.529008, 9.969866),
    (4.314047, 11.463679),
    (4.099086, 12.797440),
    (3.917481, 13.867783),
    (3.880418, 15.004815),
    (3.810000, 16.205200),
];

/// OFHC copper Taylor tests with L0 = 25.4 mm, D0 = 7.62 mm at room temperature, (U m/s,
/// Lf/L0): Zerilli & Armstrong 1987 (`CuZerilli.dat`) and Jones et al. 1987 (`CuJones.dat`),
/// from github.com/bbanerjee/HighRateExptData, TaylorData/DAT (Jones's 262 m/s test is
/// left out: above the speed range of the others).
const LF_TESTS: [(f64, f64); 10] = [
    (130.0, 0.770),
    (146.0, 0.736),
    (190.0, 0.638),
    (102.0, 0.782),
    (106.0, 0.877),
    (112.0, 0.858),
    (124.0, 0.837),
    (178.0, 0.679),
    (185.0, 0.745),
    (203.0, 0.614),
];

/// OFHC copper Taylor tests at room temperature with a footprint measurement and L0/D0 ≥ 3,
/// (L0/D0, U m/s, Df/D0), from the same compilation: House et al. 1995 (`CuHouse.dat`, D0 =
/// 7.595 mm, 21 tests at L0/D0 = 3, 4, 5, 7.5 and 10; their L0/D0 = 1.5 and 2 rods are left
/// out, shorter than this one) and Zerilli & Armstrong 1987 (`CuZerilli.dat`, D0 = 7.62 mm).
const DF_TESTS: [(f64, f64, f64); 24] = [
    (3.0, 162.0, 1.6327),
    (3.0, 200.0, 1.8697),
    (4.0, 170.0, 1.6722),
    (4.0, 175.0, 1.7380),
    (5.0, 182.0, 1.7380),
    (5.0, 200.0, 1.9355),
    (7.5, 153.0, 1.5537),
    (7.5, 156.0, 1.5668),
    (7.5, 180.0, 1.8565),
    (7.5, 188.0, 1.8960),
    (7.5, 189.0, 1.9355),
    (10.0, 123.0, 1.4088),
    (10.0, 127.0, 1.3825),
    (10.0, 156.0, 1.6458),
    (10.0, 158.0, 1.5800),
    (10.0, 166.0, 1.7248),
    (10.0, 168.0, 1.7512),
    (10.0, 170.0, 1.7643),
    (10.0, 176.0, 1.7117),
    (10.0, 176.0, 1.7512),
    (10.0, 184.0, 1.7775),
    (3.333, 130.0, 1.30),
    (3.333, 146.0, 1.40),
    (3.333, 190.0, 1.78),
];

/// Standard deviation of the residuals of a least-squares line y = a + b U through the points
/// (U, y) (n − 2 degrees of freedom), and the line's value at 190 m/s.
fn line_scatter(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (su, sl) = points
        .iter()
        .fold((0.0, 0.0), |a, t| (a.0 + t.0, a.1 + t.1));
    let (mu, ml) = (su / n, sl / n);
    let (mut suu, mut sul) = (0.0, 0.0);
    for &(u, l) in points {
        suu += (u - mu) * (u - mu);
        sul += (u - mu) * (l - ml);
    }
    let b = sul / suu;
    let a = ml - b * mu;
    let ss: f64 = points.iter().map(|&(u, l)| (l - a - b * u).powi(2)).sum();
    ((ss / (n - 2.0)).sqrt(), a + b * V)
}

/// [`line_scatter`] of Lf/L0 through [`LF_TESTS`].
fn lf_scatter() -> (f64, f64) {
    line_scatter(&LF_TESTS)
}

/// [`line_scatter`] of Df/D0 through [`DF_TESTS`], and the same for House's ten L0/D0 = 10
/// tests alone (one geometry, one laboratory).
fn df_scatter() -> ((f64, f64), (f64, f64)) {
    let all: Vec<(f64, f64)> = DF_TESTS.iter().map(|t| (t.1, t.2)).collect();
    let ten: Vec<(f64, f64)> = DF_TESTS
        .iter()
        .filter(|t| t.0 == 10.0)
        .map(|t| (t.1, t.2))
        .collect();
    (line_scatter(&all), line_scatter(&ten))
}

/// The impact face: the two limits of the anvil's (unpublished) friction.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Face {
    /// `Boundary::Symmetry`: the face slides freely on the wall.
    Frictionless,
    /// `Boundary::Velocity { x: 0, y: 0 }`: the face sticks where it landed.
    Sticking,
}

struct Result {
    nr: usize,
    length: f64,
    /// Largest radius of any point of the rod (the experiments' footprint, Df/2).
    foot_radius: f64,
    /// Height above the anvil of that point.
    foot_height: f64,
    /// Outer radius at 0.2 L0 above the anvil.
    radius_at_02: f64,
    /// Outer radius at the heights of [`ZA_PROFILE`] (NaN above the rod).
    profile: Vec<f64>,
    ke_ratio: f64,
    total_ratio: f64,
    eps_max: f64,
    t_max: f64,
    cycles: u64,
}

/// Outer radius of the side `(x, y)` points (ascending y) at height `h`, or NaN above it.
fn radius_at(side: &[Vec2], h: f64) -> f64 {
    side.windows(2)
        .find(|w| w[0].y <= h && w[1].y > h)
        .map(|w| w[0].x + (w[1].x - w[0].x) * (h - w[0].y) / (w[1].y - w[0].y))
        .unwrap_or(f64::NAN)
}

/// A rod of radius `r0`, length `l0` at `v` onto the wall, `nr` × `nz` square-ish zones
/// (`nz` from the aspect when `None`), run to `t_end`; `alpha`: the TTS hourglass coefficient
/// (`None`: the default, 0.5).
#[allow(clippy::too_many_arguments)]
fn run_rod(
    m: material::Material,
    r0: f64,
    l0: f64,
    v: f64,
    t_end: f64,
    nr: usize,
    nz: Option<usize>,
    face: Face,
    alpha: Option<f64>,
) -> Result {
    let nz = nz.unwrap_or((l0 / (r0 / nr as f64)).round() as usize);
    let mesh = cylinder(nr, nz, r0, 0.0, l0).unwrap();
    let body = Body {
        name: "rod".into(),
        material: m,
        density: m.reference_density(),
        energy: 0.0,
        velocity: InitialVelocity::Uniform(Vec2::new(0.0, -v)),
    };
    let wall = match face {
        Face::Frictionless => Boundary::Symmetry,
        Face::Sticking => Boundary::Velocity {
            x: Some(0.0),
            y: Some(0.0),
        },
    };
    let mut problem = Problem::new(mesh, vec![body], Geometry::Rz, t_end)
        .with_boundary("axis", Boundary::Axis)
        .with_boundary("bottom", wall);
    if let Some(a) = alpha {
        problem.hourglass = HourglassParams::new(a, problem.hourglass.sound_speed_min).unwrap();
    }
    let mut sim = Simulation::new(problem).unwrap();
    let e0 = sim.energy();
    while !sim.done() {
        if let Err(e) = sim.step() {
            panic!(
                "{nr} radial zones ({face:?}): the run stopped at t = {:.2} us: {e}",
                sim.time() * 1e6
            );
        }
        let bad = inverted_zones(&sim);
        assert_eq!(
            bad,
            0,
            "{nr} radial zones ({face:?}): {bad} inverted zones at t = {:.2} us",
            sim.time() * 1e6
        );
        // No point may pass through the wall (only the face is constrained).
        let below = sim.points().x.iter().filter(|p| p.y < -1e-9 * l0).count();
        assert_eq!(below, 0, "{nr} ({face:?}): {below} points below the wall");
    }
    let e1 = sim.energy();
    let x = &sim.points().x;
    // Point (i, j) of the block has index j (nr + 1) + i.
    let length = x[nz * (nr + 1)].y;
    let top = x
        .iter()
        .copied()
        .fold(Vec2::new(0.0, 0.0), |a, p| if p.x > a.x { p } else { a });
    let side: Vec<Vec2> = (0..=nz).map(|j| x[j * (nr + 1) + nr]).collect();
    let st = &sim.zones().state;
    Result {
        nr,
        length,
        foot_radius: top.x,
        foot_height: top.y,
        radius_at_02: radius_at(&side, 0.2 * l0),
        profile: ZA_PROFILE
            .iter()
            .map(|p| radius_at(&side, p.1 * 1e-3))
            .collect(),
        ke_ratio: e1.kinetic / e0.kinetic,
        total_ratio: (e1.total() - e1.boundary_work) / e0.total(),
        eps_max: st.iter().fold(0.0, |a, s| a.max(s.plastic_strain)),
        t_max: st.iter().fold(0.0, |a, s| a.max(s.temperature)),
        cycles: sim.cycle(),
    }
}

fn run(nr: usize, face: Face) -> Result {
    let m = shipped_material("cu_ofhc");
    run_rod(m, 0.5 * D0, L0, V, T_END, nr, None, face, None)
}

#[test]
fn taylor_anvil_ofhc_copper_zerilli_armstrong1987_final_length_and_footprint() {
    let (sigma, fit190) = lf_scatter();
    eprintln!(
        "Taylor tests (L0/D0 = 3.33, OFHC Cu): residual sd of Lf/L0 {sigma:.4}, line at 190 m/s {fit190:.4}; \
         Zerilli-Armstrong 1987 at 190 m/s: Lf/L0 {LF_OVER_L0_TEST}, Df {:.2} mm",
        DF_TEST * 1e3
    );
    assert!((sigma - 0.043).abs() < 0.001, "{sigma}");
    let ((df_sd, df_line), (df_sd10, df_line10)) = df_scatter();
    let df_tol = df_sd / df_line;
    eprintln!(
        "Taylor footprints (24 OFHC Cu tests, L0/D0 >= 3): residual sd of Df/D0 {df_sd:.4}, line at 190 m/s \
         {df_line:.4} ({:.2} mm for D0 = 7.62 mm): relative scatter {:.2} %; House L0/D0 = 10 alone: sd {df_sd10:.4}, \
         {:.2} %; Zerilli-Armstrong 1987 at 190 m/s: Df/D0 {:.3}",
        df_line * D0 * 1e3,
        100.0 * df_tol,
        100.0 * df_sd10 / df_line10,
        DF_TEST / D0
    );
    assert!((df_tol - 0.0316).abs() < 0.0005, "{df_tol}");
    let mut nrs = vec![4usize, 8];
    if slow() {
        nrs.extend([16, 32]);
    }
    let mut results = Vec::new();
    let mut sticking = Vec::new();
    for &nr in &nrs {
        let r = run(nr, Face::Frictionless);
        let k = run(nr, Face::Sticking);
        for (name, r) in [("frictionless", &r), ("sticking", &k)] {
            eprintln!(
                "Taylor {nr} x {} zones, {name}: Lf {:.3} mm (Lf/L0 {:.4}, {:+.2} % of the test), footprint D {:.3} mm \
                 at {:.2} mm ({:+.2} %), D at 0.2 L0 {:.3} mm ({:+.2} % of {:.1} mm); KE/KE0 {:.2e}, (E - W)/E0 {:.5}; \
                 max eps_p {:.3}, max T {:.0} K; {} cycles",
                (L0 / (0.5 * D0 / nr as f64)).round(),
                r.length * 1e3,
                r.length / L0,
                100.0 * (r.length / (LF_OVER_L0_TEST * L0) - 1.0),
                2.0 * r.foot_radius * 1e3,
                r.foot_height * 1e3,
                100.0 * (2.0 * r.foot_radius / DF_TEST - 1.0),
                2.0 * r.radius_at_02 * 1e3,
                100.0 * (2.0 * r.radius_at_02 / WF_TEST - 1.0),
                WF_TEST * 1e3,
                r.ke_ratio,
                r.total_ratio,
                r.eps_max,
                r.t_max,
                r.cycles
            );
            let shape: Vec<String> = ZA_PROFILE
                .iter()
                .zip(&r.profile)
                .filter(|(_, c)| c.is_finite())
                .map(|(t, c)| format!("{:.1} mm {:+.1} %", t.1, 100.0 * (c * 1e3 / t.0 - 1.0)))
                .collect();
            eprintln!(
                "  radius - test at the test's heights: {}",
                shape.join(", ")
            );
            assert!(
                r.ke_ratio < 0.01,
                "{nr} {name}: not at rest, KE/KE0 = {}",
                r.ke_ratio
            );
        }
        // The measure: on the frictionless wall the widest point of the rod is the face corner,
        // the experiments' largest diameter on the anvil.
        assert_eq!(
            r.foot_height, 0.0,
            "{nr}: the widest point is not on the anvil"
        );
        // The wall: sticking narrows the footprint and lengthens the rod.
        assert!(
            k.foot_radius < r.foot_radius && k.length > r.length,
            "{nr}: sticking D {} L {} against frictionless D {} L {}",
            k.foot_radius,
            k.length,
            r.foot_radius,
            r.length
        );
        results.push(r);
        sticking.push(k);
    }
    for (name, set) in [("frictionless", &results), ("sticking", &sticking)] {
        if set.len() >= 3 {
            let e: Vec<f64> = set
                .windows(2)
                .map(|w| (w[1].foot_radius - w[0].foot_radius).abs())
                .collect();
            let l: Vec<f64> = set
                .windows(2)
                .map(|w| (w[1].length - w[0].length).abs())
                .collect();
            let ord = orders(&e);
            eprintln!(
                "Taylor mesh study, {name}: successive footprint changes {e:?} m (order {ord:.3?}), length changes {l:?} m"
            );
            // The footprint converges, asserted over the three finest meshes (8-16-32 in a
            // slow run). Measured (session 5, the longitudinal-only limiter): frictionless 0.60
            // over 4-8-16, 1.16 over 8-16-32; sticking 0.44, 0.82 — 4 × 27 is not in the
            // asymptotic range of the sticking face's corner (with the whole-jump limiter the
            // sticking orders were 0.58, 0.93, and 4-8-16 was the asserted triple).
            let o = ord[ord.len() - 1];
            assert!(
                o > 0.5,
                "{name} footprint: observed order {o:.3} of its changes on the three finest meshes"
            );
        }
        // The direction of the mesh study, on every run (CI: 4 and 8 zones).
        for w in set.windows(2) {
            assert!(
                w[1].foot_radius > w[0].foot_radius,
                "{name}: the footprint grows with resolution: {} -> {} zones",
                w[0].nr,
                w[1].nr
            );
        }
    }
    // The hourglass control. TTS (alpha = 0.5, the default) resists the bending of the coarse
    // zones at the face: without it (alpha = 0) the footprint on 8 x 53 is 14.01 mm, not
    // 13.01 mm. Its effect must vanish with the mesh (measured: 1.00 mm on 8 x 53, 0.42 mm on
    // 16 x 107, 0.25 mm on 32 x 213), i.e. the converged footprint is not the hourglass control's.
    let m = shipped_material("cu_ofhc");
    let mut hg = Vec::new();
    for r in results.iter().filter(|r| r.nr >= 8) {
        let z = run_rod(
            m,
            0.5 * D0,
            L0,
            V,
            T_END,
            r.nr,
            None,
            Face::Frictionless,
            Some(0.0),
        );
        eprintln!(
            "Taylor {} zones, frictionless, hourglass alpha = 0: Lf {:.3} mm, Df {:.3} mm ({:+.2} % of the test; \
             alpha = 0.5: {:.3} mm); KE/KE0 {:.2e}",
            r.nr,
            z.length * 1e3,
            2e3 * z.foot_radius,
            100.0 * (2.0 * z.foot_radius / DF_TEST - 1.0),
            2e3 * r.foot_radius,
            z.ke_ratio
        );
        assert!(
            z.foot_radius > r.foot_radius,
            "{}: the hourglass control should narrow the coarse footprint",
            r.nr
        );
        hg.push(z.foot_radius - r.foot_radius);
    }
    if hg.len() >= 2 {
        let ord = orders(&hg);
        eprintln!("hourglass effect on the footprint: {hg:?} m, order {ord:.3?}");
        for o in &ord {
            assert!(
                *o > 0.5,
                "the hourglass control's effect does not vanish: order {o:.3}"
            );
        }
    }
    // The bracket, on the finest mesh of a slow run (32 x 213): the test's footprint lies
    // between the sticking and the frictionless limits (measured: 11.32 < 13.56 < 14.49 mm; on
    // 8 x 53 the frictionless footprint, 13.01 mm, is still below the test).
    if slow() {
        let (r, k) = (results.last().unwrap(), sticking.last().unwrap());
        assert!(
            2.0 * k.foot_radius < DF_TEST && DF_TEST < 2.0 * r.foot_radius,
            "{}: the test's Df {} outside [{}, {}]",
            r.nr,
            DF_TEST,
            2.0 * k.foot_radius,
            2.0 * r.foot_radius
        );
    }
    // The asserted (CI) mesh: 8 zones across the radius, and every finer one.
    for r in results.iter().filter(|r| r.nr >= 8) {
        let lf = r.length / L0;
        assert!(
            (lf - LF_OVER_L0_TEST).abs() < sigma,
            "{}: Lf/L0 = {lf:.4}",
            r.nr
        );
        // The footprint is not compared with the test here: on these meshes its
        // discretisation error (−12 % on 8 x 53, −5.6 % on 16 x 107 against the converged
        // 14.86 mm) is larger than the test's uncertainty `df_tol`, and the converged value is
        // +9.4 % above the test (see the module docs): the footprint is not validated.
        let df = 2.0 * r.foot_radius;
        eprintln!(
            "{}: Df {:.3} mm = test {:+.2} % (tolerance from the tests' scatter: {:.2} %; not asserted)",
            r.nr,
            df * 1e3,
            100.0 * (df / DF_TEST - 1.0),
            100.0 * df_tol
        );
    }
}

/// The DynELA/Abaqus Johnson–Cook Taylor comparison: O. Pantalé, DynELA finite element code
/// v.4.0 documentation (github.com/pantale/DynELA-v.-4.0, `Documentation/Samples-Impacts.tex`,
/// section "Axisymmetric Taylor impact"; input `Samples/Taylor/Taylor-Axi/Taylor.py`): a
/// 42CrMo4 steel rod (`problems/taylor_anvil/steel_42crmo4_dynela.toml`), height 32.4 mm, radius
/// 3.2 mm, at 287 m/s onto a frictionless wall (axial displacement of the face restrained), 5 × 50
/// axisymmetric elements, 80 µs. Their table: DynELA Lf = 26.52 mm, Df = 11.15 mm, ε̄p = 1.78,
/// T = 582.34 °C; Abaqus Lf = 26.56 mm, Df = 11.16 mm, ε̄p = 1.81, T = 590.96 °C (ε̄p and T in the
/// element at the centre of the face; the 3-D runs there: 26.52/26.55 mm, 11.18/11.22 mm).
///
/// A code comparison, not a validation: the two codes agree to 0.15 % (Lf) and 0.6 % (Df, axi
/// and 3-D). Measured here on their mesh (5 × 50): Lf 26.16 mm (−1.4 %), Df 10.36 mm (−7.1 %),
/// face-centre zone ε̄p 1.05, T 390 °C; refined (10 × 101, 20 × 203): Df 11.51, 11.94 mm
/// (order 1.43, Richardson 12.19 mm: +9.3 %; α = 0: 11.93, 12.10, 12.19 mm), Lf 26.12, 26.09 mm. **Not met, not asserted**:
/// the code's footprint disagrees with two codes that agree with each other, below them on
/// their mesh and above them converged; its length is 1.0–1.8 % short on every mesh. The
/// differences of the material reduction (docs of the .toml: f_μ3, Tm(ψ)) are not the cause:
/// the shear-modulus softening switched off (β = 20) moves Lf by 0.03 mm and Df by 0.01 mm;
/// nor is the artificial viscosity (off on 5 × 50: Df +0.4 %). The coarse-mesh deficit is the
/// TTS hourglass control: with α = 0 the 5 × 50 footprint is 11.93 mm and 10 × 101 gives
/// 12.10 mm, converging to the same ≈ 12.2 mm as α = 0.5. So the code's own limit is robust and
/// 9 % above the two FE codes' 5 × 50 value; whether theirs is mesh-converged is not known here.
/// Asserted: the rod is at rest, no zone inverts or crosses the wall, the footprint grows
/// with resolution and without hourglass control (SPALL_SLOW=1: and converges, order > 0.5).
#[test]
fn taylor_42crmo4_dynela_abaqus_code_comparison() {
    const R0: f64 = 3.2e-3;
    const H0: f64 = 32.4e-3;
    const V0: f64 = 287.0;
    // (code, Lf mm, Df mm, eps_p, T °C) of the reference's axisymmetric table.
    const REF: [(&str, f64, f64, f64, f64); 2] = [
        ("DynELA", 26.52, 11.15, 1.78, 582.34),
        ("Abaqus", 26.56, 11.16, 1.81, 590.96),
    ];
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../problems/taylor_anvil/steel_42crmo4_dynela.toml");
    let m = match deck::load_material(&path) {
        Ok(m) => m.material,
        Err(e) => panic!("cannot load {}: {e}", path.display()),
    };
    // Their mesh first (5 x 50), then square zones.
    let mut meshes = vec![(5usize, Some(50usize)), (10, None)];
    if slow() {
        meshes.push((20, None));
    }
    let mut results = Vec::new();
    for &(nr, nz) in &meshes {
        let r = run_rod(m, R0, H0, V0, 80e-6, nr, nz, Face::Frictionless, None);
        // The zone at the centre of the face is zone 0.
        let nz_used = nz.unwrap_or((H0 / (R0 / nr as f64)).round() as usize);
        let vs: Vec<String> = REF
            .iter()
            .map(|(c, lf, df, _, _)| {
                format!(
                    "{c}: Lf {:+.2} %, Df {:+.2} %",
                    100.0 * (r.length * 1e3 / lf - 1.0),
                    100.0 * (2.0 * r.foot_radius * 1e3 / df - 1.0)
                )
            })
            .collect();
        eprintln!(
            "42CrMo4 Taylor {nr} x {nz_used}: Lf {:.3} mm, Df {:.3} mm ({}); max eps_p {:.3}, max T {:.1} C; \
             KE/KE0 {:.2e}; {} cycles (not asserted against the codes)",
            r.length * 1e3,
            2.0 * r.foot_radius * 1e3,
            vs.join("; "),
            r.eps_max,
            r.t_max - 273.15,
            r.ke_ratio,
            r.cycles
        );
        assert!(
            r.ke_ratio < 0.01,
            "{nr}: not at rest, KE/KE0 = {}",
            r.ke_ratio
        );
        assert_eq!(
            r.foot_height, 0.0,
            "{nr}: the widest point is not on the wall"
        );
        results.push(r);
    }
    // Their mesh without the hourglass control (alpha = 0; measured Df 11.93 mm, Lf 26.24 mm):
    // most of the coarse-mesh difference is the TTS hourglass control, not the converged one.
    let z = run_rod(
        m,
        R0,
        H0,
        V0,
        80e-6,
        5,
        Some(50),
        Face::Frictionless,
        Some(0.0),
    );
    eprintln!(
        "42CrMo4 Taylor 5 x 50, hourglass alpha = 0: Lf {:.3} mm ({:+.2} % of DynELA), Df {:.3} mm ({:+.2} %); max eps_p {:.3}",
        z.length * 1e3,
        100.0 * (z.length * 1e3 / REF[0].1 - 1.0),
        2e3 * z.foot_radius,
        100.0 * (2e3 * z.foot_radius / REF[0].2 - 1.0),
        z.eps_max
    );
    assert!(z.foot_radius > results[0].foot_radius);
    for w in results.windows(2) {
        assert!(
            w[1].foot_radius > w[0].foot_radius,
            "the footprint grows with resolution: {} -> {} zones",
            w[0].nr,
            w[1].nr
        );
    }
    if results.len() >= 3 {
        let e: Vec<f64> = results
            .windows(2)
            .map(|w| (w[1].foot_radius - w[0].foot_radius).abs())
            .collect();
        let ord = orders(&e);
        let p = ord[ord.len() - 1];
        let last = results.last().unwrap().foot_radius;
        let rich = last + e[e.len() - 1] / (2f64.powf(p) - 1.0);
        eprintln!(
            "42CrMo4 mesh study: footprint changes {e:?} m, order {ord:.3?}, Richardson Df {:.3} mm ({:+.2} % of DynELA)",
            2e3 * rich,
            100.0 * (2e3 * rich / REF[0].2 - 1.0)
        );
        for o in &ord {
            assert!(*o > 0.5, "footprint: observed order {o:.3} of its changes");
        }
    }
}
