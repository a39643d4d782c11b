//! Tests of the JH-2 model against closed forms, the published float-glass set and the
//! invariants of the update (objectivity, bounds, energy consistency of the bulking).

use super::*;
use proptest::prelude::*;

/// The float-glass set of Holmquist et al. (1995), as in `data/materials/soda_lime_glass.toml`
/// (the test `data_file_matches_the_test_constants` keeps the two in step).
fn glass() -> Jh2 {
    Jh2 {
        rho0: 2530.0,
        shear_modulus: 30.4e9,
        a: 0.93,
        b: 0.088,
        c: 0.003,
        m: 0.35,
        n: 0.77,
        eps_dot0: 1.0,
        t_max: 0.15e9,
        hel: 5.95e9,
        p_hel: 2.92e9,
        sigma_f_max: 0.5,
        d1: 0.053,
        d2: 0.85,
        k1: 45.4e9,
        k2: -138e9,
        k3: 290e9,
        beta: 1.0,
        cv: 840.0,
        t0: 300.0,
        eps_f_min: 0.0,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn von_mises(s: &Sym2) -> f64 {
    (1.5 * s.ddot(s)).sqrt()
}

/// One point-driver increment: `ρ1 = ρ0 exp(−tr D Δt)`, energy integrated by the material.
fn inc(st: &MaterialState, d: Sym2, spin: f64, dt: f64) -> Increment {
    Increment {
        dt,
        d,
        spin,
        density: st.density * (-d.trace() * dt).exp(),
        work: Work::Integrate,
        q: 0.0,
    }
}

/// Normalised pressure the update uses for the strength: end-of-step density with the bulking
/// and damage of the start of the step.
fn trial_p_star(g: &Jh2, prev: &MaterialState, rho1: f64) -> f64 {
    g.pressure(rho1 / g.rho0 - 1.0, prev.bulking_pressure, prev.damage) / g.p_hel
}

fn rate_of(g: &Jh2, d: &Sym2) -> f64 {
    let dd = d.dev();
    g.rate_factor((2.0 / 3.0 * dd.ddot(&dd)).sqrt())
}

// --- the published set -------------------------------------------------------------------

#[test]
fn data_file_matches_the_test_constants() {
    let text = include_str!("../../../../data/materials/soda_lime_glass.toml");
    let g = glass();
    let want: [(&str, f64); 21] = [
        ("rho0", g.rho0),
        ("shear_modulus", g.shear_modulus),
        ("a", g.a),
        ("b", g.b),
        ("c", g.c),
        ("m", g.m),
        ("n", g.n),
        ("eps_dot0", g.eps_dot0),
        ("t_max", g.t_max),
        ("hel", g.hel),
        ("p_hel", g.p_hel),
        ("sigma_f_max", g.sigma_f_max),
        ("d1", g.d1),
        ("d2", g.d2),
        ("k1", g.k1),
        ("k2", g.k2),
        ("k3", g.k3),
        ("beta", g.beta),
        ("cv", g.cv),
        ("t0", g.t0),
        ("eps_f_min", g.eps_f_min),
    ];
    let section = text.split("[jh2]").nth(1).expect("a [jh2] section");
    for (key, value) in want {
        let line = section
            .lines()
            .find(|l| l.split('=').next().map(str::trim) == Some(key))
            .unwrap_or_else(|| panic!("key {key} missing from the data file"));
        assert!(line.contains("source = \""), "key {key} has no source");
        let v = line
            .split("value =")
            .nth(1)
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .trim();
        let v = v.trim_matches('"');
        let (num, unit) = match v.split_once(' ') {
            Some((n, u)) => (n, u.trim()),
            None => (v, ""),
        };
        let scale = match unit {
            "" => 1.0,
            "GPa" => 1e9,
            "g/cm3" => 1e3,
            other => panic!("unexpected unit {other} for {key}"),
        };
        let parsed: f64 = num.parse::<f64>().unwrap() * scale;
        assert!(
            rel(parsed, value) < 1e-12 || parsed == value,
            "{key}: file {parsed} vs {value}"
        );
    }
    g.validate().unwrap();
}

#[test]
fn hel_point_lies_on_the_eos_in_uniaxial_elastic_strain() {
    // In uniaxial elastic strain with engineering strain ε = 1 − ρ0/ρ the von Mises stress is
    // 2Gε; at the HEL it equals σ_HEL = 1.5 (HEL − P_HEL). The published set is built so that
    // the polynomial EOS at that strain gives P_HEL: μ = ε/(1 − ε).
    let g = glass();
    let eps = g.sigma_hel() / (2.0 * g.shear_modulus);
    let mu = eps / (1.0 - eps);
    let p = g.eos_pressure(mu);
    // Found: 2.92014 GPa vs 2.92 GPa (4.8e-5 relative).
    assert!(
        rel(p, g.p_hel) < 1e-4,
        "EOS at the HEL strain {p} vs P_HEL {}",
        g.p_hel
    );
    // And the longitudinal stress P + (4/3)Gε is the HEL.
    assert!(rel(p + 4.0 / 3.0 * g.shear_modulus * eps, g.hel) < 1e-4);
}

#[test]
fn intact_curve_meets_the_hel_at_a_plate_impact_strain_rate() {
    let g = glass();
    let closed = 0.93 * (1.0f64 + 0.15 / 2.92).powf(0.77);
    let s1 = g.intact_strength(1.0, 1.0);
    assert!(rel(s1, closed) < 1e-14);
    // Found: σi*(P* = 1, ε̇* = 1) = 0.9666, 3.3 % below the HEL point σ* = 1 ...
    assert!(s1 < 1.0 && s1 > 0.96, "σi*(1) = {s1}");
    // ... which it reaches at ε̇* = exp((1/σi* − 1)/C) ≈ 1.0e5, a plate-impact rate.
    let r = ((1.0 / s1 - 1.0) / g.c).exp();
    assert!(r > 5e4 && r < 2e5, "rate {r}");
    assert!((g.intact_strength(1.0, g.rate_factor(r * g.eps_dot0)) - 1.0).abs() < 1e-12);
}

// --- EOS -----------------------------------------------------------------------------------

#[test]
fn eos_polynomial_sound_speed_and_cold_energy_match_closed_forms() {
    let g = glass();
    for &mu in &[-0.05, -1e-3, 0.0, 1e-3, 0.05, 0.2, 0.5] {
        let exact = if mu > 0.0 {
            45.4e9 * mu - 138e9 * mu * mu + 290e9 * mu * mu * mu
        } else {
            45.4e9 * mu
        };
        assert!(
            (g.eos_pressure(mu) - exact).abs() <= 1e-6 * exact.abs().max(1.0),
            "mu {mu}"
        );
        // c² = dP/dρ: central differences in ρ, second order.
        let rho = g.rho0 * (1.0 + mu);
        let fd = |h: f64| {
            (g.eos_pressure((rho + h) / g.rho0 - 1.0) - g.eos_pressure((rho - h) / g.rho0 - 1.0))
                / (2.0 * h)
        };
        let c2 = g.bulk_sound_speed(mu).powi(2);
        if mu.abs() > 1e-2 {
            let (e1, e2) = ((fd(0.2) - c2).abs(), (fd(0.1) - c2).abs());
            assert!(e1 < 1e-6 * c2, "mu {mu}: {e1}");
            if e1 > 1e-9 * c2 {
                let order = (e1 / e2).log2();
                assert!((order - 2.0).abs() < 0.2, "mu {mu}: order {order}");
            }
        }
        // E_cold against composite Simpson of (1/ρ0) P(m)/(1+m)² on [0, μ].
        let nq = 2000;
        let h = mu / nq as f64;
        let f = |m: f64| g.eos_pressure(m) / (1.0 + m).powi(2) / g.rho0;
        let mut s = f(0.0) + f(mu);
        for i in 1..nq {
            s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let simpson = s * h / 3.0;
        let ec = g.cold_energy(mu);
        assert!(
            (ec - simpson).abs() <= 1e-9 * simpson.abs() + 1e-9,
            "mu {mu}: {ec} vs {simpson}"
        );
    }
    // The predictor sees the same EOS with the state's bulking and damage.
    let st = MaterialState {
        bulking_pressure: 1e8,
        damage: 0.5,
        ..g.reference_state()
    };
    let rho = 1.1 * g.rho0;
    let (p, c) = g.pressure_sound_speed(&st, rho, 0.0).unwrap();
    assert_eq!(p, g.eos_pressure(rho / g.rho0 - 1.0) + 1e8);
    assert_eq!(c, g.bulk_sound_speed(rho / g.rho0 - 1.0));
    // Tension is cut off at −T(1 − D).
    let (p, _) = g.pressure_sound_speed(&st, 0.9 * g.rho0, 0.0).unwrap();
    assert_eq!(p, -g.t_max * 0.5);
}

#[test]
fn reference_state_is_at_rest_with_elastic_wave_speeds() {
    let g = glass();
    let st = g.reference_state();
    assert_eq!(
        (st.density, st.pressure, st.energy, st.damage),
        (g.rho0, 0.0, 0.0, 0.0)
    );
    assert_eq!(st.temperature, g.t0);
    assert!(rel(st.sound_speed, (g.k1 / g.rho0).sqrt()) < 1e-15);
    let cl = ((g.k1 + 4.0 / 3.0 * g.shear_modulus) / g.rho0).sqrt();
    assert!(rel(st.wave_speed(), cl) < 1e-15);
    assert!(!st.failed);
}

// --- uniaxial strain through the HEL ---------------------------------------------------------

#[test]
fn uniaxial_strain_elastic_then_strength_plateau_then_fractured() {
    let g = glass();
    let gm = g.shear_modulus;
    let d_xx = -1.5e5; // ε̇ = ⅔|d| = 1e5 /s, where the intact curve passes through the HEL
    let d = Sym2::new(d_xx, 0.0, 0.0, 0.0);
    let dt = 2e-9;
    let rate = rate_of(&g, &d);

    // Yield onset (closed form): log strain e with 2G e = σ_HEL σi*(P(e^e − 1)/P_HEL).
    let f = |e: f64| {
        2.0 * gm * e
            - g.sigma_hel() * g.intact_strength(g.eos_pressure(e.exp() - 1.0) / g.p_hel, rate)
    };
    let (mut lo, mut hi) = (0.0, 0.3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let e_yield = 0.5 * (lo + hi);

    let mut st = g.reference_state();
    let mut onset = None;
    let mut plastic_steps = 0;
    let mut fractured_steps = 0;
    for _ in 0..6000 {
        let i = inc(&st, d, 0.0, dt);
        let next = g.update(&st, &i).unwrap();
        let e_log = (next.density / g.rho0).ln();
        let p_star = trial_p_star(&g, &st, i.density);
        let vm = von_mises(&next.stress_dev);
        let deps = next.plastic_strain - st.plastic_strain;
        if deps == 0.0 {
            // Elastic: s_xx = −(4/3) G ln(ρ/ρ0) exactly (constant D, exact rotation-free path).
            assert!(
                rel(next.stress_dev.xx, -4.0 / 3.0 * gm * e_log) < 1e-9,
                "elastic xx"
            );
        } else {
            onset.get_or_insert(e_log);
            // Damage increment Δεp/εf(P*), capped at 1.
            let want = (st.damage + deps / g.failure_strain(p_star)).min(1.0);
            assert!((next.damage - want).abs() < 1e-14, "damage");
            // Plateau: the deviator sits on the strength surface of the (new) damage.
            let y = g.strength(p_star, next.damage, rate) * g.sigma_hel();
            assert!(rel(vm, y) < 1e-12, "plateau {vm} vs {y}");
            plastic_steps += 1;
            if st.damage >= 1.0 {
                // Fully fractured: the fractured strength B (P*)^M, no intact part left.
                let yf = g.fractured_strength(p_star, rate) * g.sigma_hel();
                assert!(rel(vm, yf) < 1e-12);
                assert!(vm < g.intact_strength(p_star, rate) * g.sigma_hel());
                fractured_steps += 1;
            }
        }
        // Bulking never negative, never decreasing; failure exactly at D = 1.
        assert!(next.bulking_pressure >= st.bulking_pressure && next.bulking_pressure >= 0.0);
        assert_eq!(next.failed, next.damage >= 1.0);
        st = next;
        if fractured_steps > 20 {
            break;
        }
    }
    let onset = onset.expect("yield reached");
    assert!(
        (onset - e_yield).abs() <= d_xx.abs() * dt,
        "onset {onset} vs {e_yield}"
    );
    assert!(
        plastic_steps > 100 && fractured_steps > 20,
        "{plastic_steps} {fractured_steps}"
    );
    assert!(st.failed && st.bulking_pressure > 0.0);
}

// --- damage, bulking ------------------------------------------------------------------------

/// Simple shear at fixed volume from rest: P stays 0 without bulking, so εf = D1 T*^D2 is
/// constant and D = εp/εf until it reaches 1.
fn shear_path(g: &Jh2, steps: usize) -> Vec<MaterialState> {
    let d = Sym2::new(0.0, 0.0, 0.0, 1e5);
    let mut st = g.reference_state();
    let mut out = vec![st];
    for _ in 0..steps {
        st = g.update(&st, &inc(&st, d, 0.0, 1e-9)).unwrap();
        out.push(st);
    }
    out
}

#[test]
fn damage_is_plastic_strain_over_failure_strain_without_bulking() {
    let g = Jh2 {
        beta: 0.0,
        ..glass()
    };
    let ef = g.d1 * g.t_star().powf(g.d2);
    let path = shear_path(&g, 400);
    let mut failed_at = None;
    for s in &path {
        assert_eq!(s.bulking_pressure, 0.0, "beta = 0 gives no bulking");
        assert_eq!(s.pressure, 0.0);
        let want = (s.plastic_strain / ef).min(1.0);
        assert!((s.damage - want).abs() < 1e-12, "{} vs {want}", s.damage);
        if s.failed && failed_at.is_none() {
            failed_at = Some(s.plastic_strain);
        }
    }
    let failed_at = failed_at.expect("shear fails the glass");
    assert!(failed_at >= ef * (1.0 - 1e-12));
    let last = path.last().unwrap();
    // Fractured at P = 0: no strength left.
    assert!(last.failed && von_mises(&last.stress_dev) == 0.0);
}

#[test]
fn bulking_pressure_is_the_energy_consistent_root() {
    let g = glass();
    for &(mu, dp0, du) in &[
        (0.05, 0.0, 1e6),
        (0.2, 3e8, 5e7),
        (1e-4, 1e7, 1e5),
        (-0.001, 1e8, 1e6),
    ] {
        let dp1 = g.bulking_pressure(mu, dp0, du);
        let lhs = (dp1 - dp0) * mu + (dp1 * dp1 - dp0 * dp0) / (2.0 * g.k1);
        assert!(
            rel(lhs, g.beta * du) < 1e-9,
            "mu {mu}: {lhs} vs {}",
            g.beta * du
        );
        assert!(dp1 > dp0);
    }
    // No energy released, or tension beyond the bulking: unchanged.
    assert_eq!(g.bulking_pressure(0.1, 2e8, 0.0), 2e8);
    assert_eq!(g.bulking_pressure(-0.01, 1e8, 1e6), 1e8);
    let g0 = Jh2 { beta: 0.0, ..g };
    assert_eq!(g0.bulking_pressure(0.1, 0.0, 1e7), 0.0);
}

#[test]
fn bulking_along_a_shear_path_balances_the_released_shear_energy() {
    let g = glass();
    let path = shear_path(&g, 400);
    let d = Sym2::new(0.0, 0.0, 0.0, 1e5);
    let rate = rate_of(&g, &d);
    let mut bulked = 0;
    for w in path.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(b.bulking_pressure >= a.bulking_pressure);
        if b.damage > a.damage {
            let ps = trial_p_star(&g, a, b.density);
            let y0 = g.strength(ps, a.damage, rate) * g.sigma_hel();
            let y1 = g.strength(ps, b.damage, rate) * g.sigma_hel();
            let du = (y0 * y0 - y1 * y1) / (6.0 * g.shear_modulus);
            let mu = b.density / g.rho0 - 1.0;
            let (p0, p1) = (a.bulking_pressure, b.bulking_pressure);
            let lhs = (p1 - p0) * mu + (p1 * p1 - p0 * p0) / (2.0 * g.k1);
            assert!(rel(lhs, g.beta * du) < 1e-9, "{lhs} vs {du}");
            bulked += 1;
        }
    }
    assert!(bulked > 10);
    // With bulking the fractured glass keeps a positive pressure and hence some strength.
    let last = path.last().unwrap();
    assert!(last.failed && last.pressure > 0.0 && von_mises(&last.stress_dev) > 0.0);
}

// --- tension ----------------------------------------------------------------------------------

#[test]
fn hydrostatic_tension_is_cut_off_at_minus_t() {
    let g = glass();
    let d = Sym2::iso(1e5 / 3.0);
    let mut st = g.reference_state();
    let mut clamped = 0;
    for _ in 0..200 {
        st = g.update(&st, &inc(&st, d, 0.0, 1e-9)).unwrap();
        let mu = st.density / g.rho0 - 1.0;
        assert_eq!(st.pressure, (g.k1 * mu).max(-g.t_max));
        assert_eq!(st.damage, 0.0, "no shear, no damage");
        if st.pressure == -g.t_max {
            clamped += 1;
        }
    }
    assert!(clamped > 100);
}

#[test]
fn uniaxial_tension_fractures_and_then_carries_no_tension() {
    let g = glass();
    let d = Sym2::new(1e5, 0.0, 0.0, 0.0);
    let mut st = g.reference_state();
    for _ in 0..400 {
        st = g.update(&st, &inc(&st, d, 0.0, 1e-9)).unwrap();
        assert!(st.pressure >= -g.t_max * (1.0 - st.damage) - 1e-6);
        if st.failed {
            assert!(st.pressure >= 0.0);
        }
    }
    assert!(st.failed && st.damage == 1.0);
    assert_eq!(st.pressure, 0.0);
    assert_eq!(von_mises(&st.stress_dev), 0.0);
}

/// Fractured glass pulled apart at zero pressure (the tension cut-off at D = 1) takes no
/// work, so its temperature record stays where fracture left it: the record subtracts the
/// elastic energy of the tension actually carried (none), not the cold curve's tensile
/// energy `K1(ln(1+μ) − μ/(1+μ))/ρ0` of an expansion nothing resists (with that, this path
/// ends thousands of kelvin below zero; the Horz case C projectile zones reached −7e8 K).
#[test]
fn fractured_glass_expanding_at_zero_pressure_keeps_its_temperature_record() {
    let g = glass();
    let d = Sym2::new(1e5, 0.0, 0.0, 0.0);
    let mut st = g.reference_state();
    while !st.failed {
        st = g.update(&st, &inc(&st, d, 0.0, 1e-9)).unwrap();
    }
    // stretch on to a third of the density
    let t_frac = st.temperature;
    let e_frac = st.energy;
    while st.density > g.rho0 / 3.0 {
        st = g.update(&st, &inc(&st, d, 0.0, 1e-7)).unwrap();
        assert_eq!(st.pressure, 0.0);
    }
    assert_eq!(
        st.energy, e_frac,
        "no work at zero pressure and zero deviator"
    );
    assert!(
        (st.temperature - t_frac).abs() <= 1e-9 * t_frac,
        "{} vs {t_frac}",
        st.temperature
    );
    assert!(st.temperature > 0.0);
}

#[test]
fn failure_strain_floor_option_at_the_tension_cutoff() {
    // At P* = −T* (cutoff active) the intact strength is 0: any shear is plastic.
    for (floor, want_failed) in [(0.0, true), (0.01, false)] {
        let g = Jh2 {
            eps_f_min: floor,
            ..glass()
        };
        let st = MaterialState {
            density: 0.99 * g.rho0,
            ..g.reference_state()
        };
        let i = Increment {
            dt: 1e-9,
            d: Sym2::new(0.0, 0.0, 0.0, 1e4),
            spin: 0.0,
            density: st.density,
            work: Work::Integrate,
            q: 0.0,
        };
        let out = g.update(&st, &i).unwrap();
        let deps = out.plastic_strain;
        assert!(deps > 0.0);
        assert_eq!(out.failed, want_failed, "floor {floor}");
        if floor > 0.0 {
            assert!(rel(out.damage, deps / floor) < 1e-12);
        } else {
            assert_eq!(out.damage, 1.0);
        }
    }
}

#[test]
fn rate_term_is_one_below_the_reference_rate() {
    let g = glass();
    assert_eq!(g.rate_factor(0.5 * g.eps_dot0), 1.0);
    assert_eq!(g.rate_factor(0.0), 1.0);
    assert!((g.rate_factor(std::f64::consts::E * g.eps_dot0) - (1.0 + g.c)).abs() < 1e-15);
}

// --- objectivity --------------------------------------------------------------------------

fn loaded_state(g: &Jh2) -> MaterialState {
    let d = Sym2::new(-1.2e5, 2e4, 0.0, 4e4);
    let mut st = g.reference_state();
    for _ in 0..500 {
        st = g.update(&st, &inc(&st, d, 0.0, 1e-9)).unwrap();
    }
    assert!(
        st.damage > 0.0 && st.damage < 1.0,
        "partly damaged ({})",
        st.damage
    );
    st
}

#[test]
fn pure_spin_rotates_the_stress_and_keeps_its_invariants() {
    // C = 0: with the rate term, stopping the deformation would lower the strength by itself.
    let g = Jh2 { c: 0.0, ..glass() };
    let st = loaded_state(&g);
    let (omega, dt) = (3e5, 1e-6); // a rotation of 0.3 rad in one step
    let out = g.update(&st, &inc(&st, Sym2::ZERO, omega, dt)).unwrap();
    let want = st.stress_dev.rotate(omega * dt);
    for (a, b) in [
        (out.stress_dev.xx, want.xx),
        (out.stress_dev.yy, want.yy),
        (out.stress_dev.zz, want.zz),
        (out.stress_dev.xy, want.xy),
    ] {
        assert!((a - b).abs() < 1e-12 * st.yield_stress, "{a} vs {b}");
    }
    assert!(rel(out.stress_dev.j2(), st.stress_dev.j2()) < 1e-12);
    assert_eq!((out.pressure, out.energy), (st.pressure, st.energy));
    assert!((out.damage - st.damage).abs() < 1e-12);
    assert!((out.plastic_strain - st.plastic_strain).abs() < 1e-12);
}

#[test]
fn update_is_frame_indifferent() {
    let g = Jh2 { c: 0.0, ..glass() };
    let st = loaded_state(&g);
    let theta = 0.7;
    let d = Sym2::new(-5e4, 3e4, 1e4, -2e4);
    let out = g.update(&st, &inc(&st, d, 0.0, 2e-9)).unwrap();
    let st_r = MaterialState {
        stress_dev: st.stress_dev.rotate(theta),
        ..st
    };
    let out_r = g
        .update(&st_r, &inc(&st_r, d.rotate(theta), 0.0, 2e-9))
        .unwrap();
    let want = out.stress_dev.rotate(theta);
    let scale = st.yield_stress;
    assert!((out_r.stress_dev.xx - want.xx).abs() < 1e-9 * scale);
    assert!((out_r.stress_dev.yy - want.yy).abs() < 1e-9 * scale);
    assert!((out_r.stress_dev.zz - want.zz).abs() < 1e-9 * scale);
    assert!((out_r.stress_dev.xy - want.xy).abs() < 1e-9 * scale);
    assert!(rel(out_r.pressure, out.pressure) < 1e-12);
    assert!((out_r.damage - out.damage).abs() < 1e-12);
    assert!(rel(out_r.energy, out.energy) < 1e-9);
}

// --- energy -----------------------------------------------------------------------------------

#[test]
fn given_work_is_added_exactly() {
    let g = glass();
    let st = g.reference_state();
    let i = Increment {
        work: Work::Given(123.25),
        ..inc(&st, Sym2::new(-1e4, 0.0, 0.0, 0.0), 0.0, 1e-9)
    };
    let out = g.update(&st, &i).unwrap();
    assert_eq!(out.energy, 123.25);
}

#[test]
fn integrated_energy_of_elastic_compression_converges_at_second_order() {
    // Elastic uniaxial strain to ln(ρ/ρ0) = 0.04 at constant D = diag(d, 0, 0):
    // E = E_cold(μ) + (4/3) G v0 [e^{dτ}(dτ − 1) + 1] exactly (s = 2G D' t, v = v0 e^{dt}).
    let g = glass();
    let d: f64 = -1.5e5;
    let tau = 0.04 / d.abs();
    let v0 = 1.0 / g.rho0;
    let x = d * tau;
    let mu_end = (-x).exp() - 1.0;
    let e_exact =
        g.cold_energy(mu_end) + 4.0 / 3.0 * g.shear_modulus * v0 * (x.exp() * (x - 1.0) + 1.0);
    let mut errs = Vec::new();
    let mut last = g.reference_state();
    for &steps in &[25usize, 50, 100] {
        let dt = tau / steps as f64;
        let mut st = g.reference_state();
        for _ in 0..steps {
            st = g
                .update(&st, &inc(&st, Sym2::new(d, 0.0, 0.0, 0.0), 0.0, dt))
                .unwrap();
        }
        assert_eq!(st.plastic_strain, 0.0, "the path must stay elastic");
        errs.push((st.energy - e_exact).abs());
        last = st;
    }
    let order = (errs[0] / errs[2]).log2() / 2.0;
    assert!(errs[2] < 1e-5 * e_exact, "{errs:?} of {e_exact}");
    assert!(order > 1.8, "observed order {order} ({errs:?})");
    // The temperature record stays at T0 up to the difference between ∫ v s:D dt and the
    // current shear energy s:s/(4Gρ), which is at most |1 − v/v0| of the deviatoric work.
    let e_dev = e_exact - g.cold_energy(mu_end);
    let bound = (1.0 - (1.0 / last.density) / v0).abs() * e_dev + errs[2];
    assert!(
        (last.temperature - g.t0).abs() * g.cv <= bound,
        "T = {}",
        last.temperature
    );
}

// --- parameters and errors --------------------------------------------------------------------

#[test]
fn validation_names_the_bad_parameter() {
    let g = glass();
    assert!(g.validate().is_ok());
    let cases: [(Jh2, &str); 8] = [
        (Jh2 { rho0: 0.0, ..g }, "rho0"),
        (Jh2 { a: f64::NAN, ..g }, "a"),
        (Jh2 { hel: 2.0e9, ..g }, "hel"),
        (Jh2 { k2: -300e9, ..g }, "k2"),
        (Jh2 { beta: 1.5, ..g }, "beta"),
        (Jh2 { t_max: -1.0, ..g }, "t_max"),
        (
            Jh2 {
                eps_f_min: -1e-3,
                ..g
            },
            "eps_f_min",
        ),
        (
            Jh2 {
                shear_modulus: 0.0,
                ..g
            },
            "shear_modulus",
        ),
    ];
    for (bad, name) in cases {
        assert_eq!(bad.validate().unwrap_err().name, name);
    }
}

#[test]
fn bad_inputs_are_errors_not_nan() {
    let g = glass();
    let st = g.reference_state();
    let good = inc(&st, Sym2::new(-1e4, 0.0, 0.0, 0.0), 0.0, 1e-9);
    assert!(matches!(
        g.update(
            &st,
            &Increment {
                density: 0.0,
                ..good
            }
        ),
        Err(MaterialError::NonPositiveDensity { .. })
    ));
    assert!(matches!(
        g.update(
            &st,
            &Increment {
                density: f64::NAN,
                ..good
            }
        ),
        Err(MaterialError::NonFinite { .. })
    ));
    assert!(matches!(
        g.update(&st, &Increment { dt: -1.0, ..good }),
        Err(MaterialError::BadIncrement { .. })
    ));
    assert!(matches!(
        g.update(
            &st,
            &Increment {
                d: Sym2::new(f64::NAN, 0.0, 0.0, 0.0),
                ..good
            }
        ),
        Err(MaterialError::BadIncrement { .. })
    ));
    assert!(matches!(
        g.update(
            &st,
            &Increment {
                spin: f64::INFINITY,
                ..good
            }
        ),
        Err(MaterialError::BadIncrement { .. })
    ));
    assert!(g.pressure_sound_speed(&st, -1.0, 0.0).is_err());
    assert!(g.pressure_sound_speed(&st, g.rho0, f64::NAN).is_err());
}

// --- property test --------------------------------------------------------------------------

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_paths_stay_finite_and_within_the_model_bounds(
        steps in proptest::collection::vec(
            (-3e5f64..3e5, -3e5f64..3e5, -3e5f64..3e5, -3e5f64..3e5, -1e6f64..1e6, 1e-10f64..2e-8),
            1..30,
        )
    ) {
        let g = glass();
        let mut st = g.reference_state();
        for (xx, yy, zz, xy, spin, dt) in steps {
            let d = Sym2::new(xx, yy, zz, xy);
            let i = inc(&st, d, spin, dt);
            let next = g.update(&st, &i).unwrap();
            let fields = [next.pressure, next.energy, next.temperature, next.damage,
                next.bulking_pressure, next.sound_speed, next.bulk_modulus, next.yield_stress,
                next.plastic_strain, next.plastic_work];
            prop_assert!(fields.iter().all(|v| v.is_finite()));
            prop_assert!(next.stress_dev.is_finite());
            prop_assert!(next.stress_dev.trace().abs() <= 1e-9 * (1.0 + von_mises(&next.stress_dev)));
            prop_assert!(next.damage >= st.damage && next.damage <= 1.0);
            prop_assert!(next.bulking_pressure >= st.bulking_pressure);
            prop_assert!(next.pressure >= -g.t_max * (1.0 - next.damage) - 1e-6);
            prop_assert!(!next.failed || next.pressure >= 0.0);
            prop_assert!(next.sound_speed > 0.0);
            // Never above the intact surface at the trial pressure.
            let ps = trial_p_star(&g, &st, i.density);
            let cap = g.intact_strength(ps, rate_of(&g, &d)) * g.sigma_hel();
            prop_assert!(von_mises(&next.stress_dev) <= cap * (1.0 + 1e-12) + 1e-6);
            st = next;
        }
    }
}
