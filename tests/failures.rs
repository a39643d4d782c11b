//! Failure diagnostics of `spall run` (issue #5, item 2), provoked by decks: an infinite
//! value, an inverted zone and a step below `run.dt_floor` each stop the run with a message
//! naming the cycle, time, zone, body, material, position and the offending quantity; the
//! last good state is written (a dump and `zones_final.csv`, byte-identical to those of the
//! same deck stopped at that cycle with `--stop-at-cycle`); `summary.json` says `failed`
//! with the message; the exit status is non-zero; no output file holds a NaN or infinity.
//! A NaN put (by the test hook `SPALL_TEST_INJECT_NAN`) into a quantity the cycle only carries
//! — a stress component, the void fraction, the temperature — is caught by the scan at the
//! end of that cycle, named, and the state before it written.
//! A run that runs away — too large a step (Courant number 1, the volume limit off) in the
//! small r–z Sedov problem — is stopped by the energy-balance check (`run.energy_error_max`)
//! at the first cycle whose drift exceeds the bound, found independently in the history of
//! the same deck with the check off, naming the cycle, time, zone, body, material and
//! position, with the state before that cycle written; `"off"` lets it go on. With
//! `SPALL_SLOW=1` the runaway seen in Horz C (Chapter 4 model, frozen failed voids) is
//! stopped before its time step collapses.
//! `spall point` on a path that produces a non-finite value or a material error stops with
//! the step, time and quantity, writes the rows it has, and exits non-zero.

mod common;

use common::*;
use std::path::Path;

/// `(cycle, time)` of "cycle N, t = T s" at the start of the message.
fn cycle_time(msg: &str) -> (u64, f64) {
    let rest = msg
        .split("cycle ")
        .nth(1)
        .unwrap_or_else(|| panic!("no cycle in {msg}"));
    let c: u64 = rest.split(',').next().unwrap().trim().parse().unwrap();
    let t = rest.split("t = ").nth(1).unwrap();
    let t: f64 = t.split(' ').next().unwrap().parse().unwrap();
    (c, t)
}

/// No CSV under `dir` holds a NaN or an infinity (the CSV and VTU writers refuse them; in
/// `summary.json`, where serde_json would write one as `null`, no number is null).
fn assert_no_non_finite(dir: &Path) {
    fn no_null(v: &serde_json::Value, key: &str, file: &Path) {
        match v {
            serde_json::Value::Null => assert!(
                ["restart", "material_file", "title", "description"].contains(&key),
                "`{key}` is null in {}",
                file.display()
            ),
            serde_json::Value::Array(a) => a.iter().for_each(|x| no_null(x, key, file)),
            serde_json::Value::Object(o) => o.iter().for_each(|(k, x)| no_null(x, k, file)),
            _ => {}
        }
    }
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let t = String::from_utf8_lossy(&read(&p)).into_owned();
        if p.extension().is_some_and(|x| x == "json") {
            let v: serde_json::Value = serde_json::from_str(&t).unwrap();
            no_null(&v, "", &p);
            assert!(v["energy"]["final_total_J"].is_f64());
        } else if p.extension().is_some_and(|x| x == "csv") {
            // (The .vtu dumps are raw binary; their writer refuses non-finite values.)
            for bad in ["NaN", "nan", "inf"] {
                assert!(!t.contains(bad), "{} holds `{bad}`", p.display());
            }
        }
    }
}

/// The run fails; the message names everything; the last good state is what a run of the
/// same deck stopped at that cycle writes.
fn check_failure(name: &str, deck: &Path, sets: &[&str], must: &[&str]) -> (u64, f64, String) {
    let dir = tmp(&format!("fail-{name}"));
    let msg = failed(&run_deck(deck, &dir, sets, &[]));
    for m in must {
        assert!(msg.contains(m), "`{m}` missing from: {msg}");
    }
    assert!(msg.contains(" at ("), "no position in: {msg}");
    assert!(msg.contains("material `"), "no material in: {msg}");
    let (c, t) = cycle_time(&msg);
    assert!(
        msg.contains(&format!("the last good state (cycle {c}")),
        "{msg}"
    );
    let s = summary(&dir);
    assert_eq!(s["status"], "failed");
    assert_eq!(s["cycles"].as_u64(), Some(c));
    assert!(msg.contains(s["error"].as_str().unwrap()));
    // The last dump is that state.
    let dumps = s["dumps"].as_array().unwrap();
    assert_eq!(dumps.last().unwrap()["cycle"].as_u64(), Some(c));
    assert!(dir
        .join(dumps.last().unwrap()["file"].as_str().unwrap())
        .exists());
    assert_no_non_finite(&dir);
    // The same deck stopped there has the same zones.
    let stop = tmp(&format!("fail-{name}-stop"));
    let cs = c.to_string();
    ok(&run_deck(deck, &stop, sets, &["--stop-at-cycle", &cs]));
    assert!(
        read(&dir.join("zones_final.csv")) == read(&stop.join("zones_final.csv")),
        "the last good state differs from the state at cycle {c}"
    );
    for d in [dir, stop] {
        let _ = std::fs::remove_dir_all(d);
    }
    (c, t, msg)
}

#[test]
fn an_infinite_energy_stops_the_run_naming_the_quantity() {
    // e = 1e308 J/kg in the source: P = (γ−1)ρe overflows in the first material update.
    let mut sets = SEDOV_SMALL.to_vec();
    sets.push("body.gas.region.source.energy=1e308");
    let (c, t, msg) = check_failure(
        "inf",
        &sedov_deck(),
        &sets,
        &[
            "zone ",
            "body 1 `source`",
            "material `ideal_gas`",
            "non-finite",
        ],
    );
    assert_eq!((c, t), (0, 0.0));
    assert!(msg.contains("energy") || msg.contains("pressure"), "{msg}");
}

#[test]
fn an_inverted_zone_stops_the_run_with_its_last_good_state() {
    // Sedov without artificial viscosity: the shock tangles the mesh within a few dozen
    // cycles.
    let mut sets = SEDOV_SMALL.to_vec();
    sets.extend(["viscosity.linear=0", "viscosity.quadratic=0"]);
    let (c, t, _) = check_failure(
        "inverted",
        &sedov_deck(),
        &sets,
        &[
            "zone ",
            "inverted",
            "side area",
            "body 0 `gas`",
            "material `ideal_gas`",
        ],
    );
    assert!(c > 5 && t > 0.0, "cycle {c}");
    // With the viscosity on, the same deck runs to the end.
    let dir = tmp("fail-inverted-ok");
    ok(&run_deck(&sedov_deck(), &dir, &SEDOV_SMALL, &[]));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_step_below_the_floor_stops_the_run_naming_the_limiting_zone() {
    // The smallest step of the run without a floor (after the first, dt_init, step) …
    let sets_base: Vec<&str> = SEDOV_SMALL
        .iter()
        .copied()
        .chain(["run.dt_init=2e-3"])
        .collect();
    let dir = tmp("fail-floor-ref");
    ok(&run_deck(&sedov_deck(), &dir, &sets_base, &[]));
    let h = String::from_utf8(read(&dir.join("history.csv"))).unwrap();
    let rows: Vec<Vec<&str>> = h.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let (k, min) = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r[3] == "courant" || r[3] == "volume")
        .map(|(k, r)| (k, r[2].parse::<f64>().unwrap()))
        .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    let cycle: u64 = rows[k][1].parse().unwrap();
    let zone = rows[k][4];
    // … no earlier step between it and 1 ppm above it.
    let floor = min * (1.0 + 1e-6);
    let first_below = rows
        .iter()
        .skip(1)
        .find(|r| r[2].parse::<f64>().unwrap() < floor)
        .unwrap();
    assert_eq!(first_below[1], rows[k][1]);
    let _ = std::fs::remove_dir_all(dir);
    // With the floor just above it, the run stops before that cycle.
    let f = format!("run.dt_floor={floor:e}");
    let mut sets = sets_base.clone();
    sets.push(&f);
    let (c, _, msg) = check_failure(
        "floor",
        &sedov_deck(),
        &sets,
        &[
            "below the floor",
            &format!("in zone {zone}"),
            &format!("the limiting zone {zone}"),
            "material `ideal_gas`",
        ],
    );
    assert_eq!(c + 1, cycle, "{msg}");
}

#[test]
fn a_point_path_the_material_refuses_stops_and_keeps_its_states() {
    // Uniaxial compression at 10^7 /s for 1 µs (strain −10): the Mie–Grüneisen shock law has
    // no state beyond ψ = 1/s, which the path crosses part-way.
    let dir = tmp("fail-point");
    std::fs::create_dir_all(&dir).unwrap();
    let deck = dir.join("crush.toml");
    let mat = root().join("data/materials/al1100.toml");
    std::fs::write(
        &deck,
        format!(
            "title = \"crush\"\nmaterial = {:?}\n\n[[path]]\nkind = \"uniaxial_strain\"\nlabel = \"crush\"\nsegments = [{{ rate = \"-1e7 1/s\", duration = \"1 us\", steps = 1000 }}]\n",
            mat.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = spall(&[
        "point",
        deck.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let msg = failed(&o);
    assert!(msg.contains("path `crush`"), "{msg}");
    // The step, its time and the quantity.
    let step: usize = msg
        .split("increment ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no step in {msg}"));
    let t: f64 = msg
        .split("t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap();
    assert!(msg.contains("psi"), "{msg}");
    // Step k starts at t = (k − 1) Δt, Δt = 1 ns.
    assert!(
        (t - (step - 1) as f64 * 1e-9).abs() < 1e-15,
        "{t} vs step {step}"
    );
    assert!(step > 1 && step < 1000);
    // What it has: the states before the refused increment (steps 0 … step − 1).
    let csv = String::from_utf8(read(&out.join("path.csv"))).unwrap();
    assert_eq!(csv.lines().count(), 1 + step);
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    // The last state is the one just before the EOS limit: ψ below 1/s, and close to it.
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "psi").unwrap();
    let last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(k)
        .unwrap()
        .parse()
        .unwrap();
    let lim: f64 = msg
        .split("limit 1/s = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no limit in {msg}"));
    assert!(last < lim && last > lim - 0.01, "ψ = {last}, limit {lim}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert!(msg.contains(s["error"].as_str().unwrap()));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_nan_in_a_carried_quantity_is_caught_by_the_scan_at_the_end_of_its_cycle() {
    // The test hook SPALL_TEST_INJECT_NAN puts a NaN into a field the cycle only carries
    // (src/cli/run/inject.rs); the per-cycle scan stops the run before it is used or written.
    for field in ["stress_dev.xy", "void_fraction", "temperature"] {
        let dir = tmp(&format!("fail-scan-{field}"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_spall"))
            .args(["run", "--quiet", "--out"])
            .arg(&dir)
            .arg(al_deck())
            .env("SPALL_TEST_INJECT_NAN", format!("50:30:{field}"))
            .output()
            .unwrap();
        let msg = failed(&o);
        for m in [
            "cycle 50,",
            "zone 30 (body 0 `bar`)",
            " at (",
            &format!("non-finite {field} (NaN)"),
            "material `al1100` (model metal)",
            "the last good state (cycle 49",
        ] {
            assert!(msg.contains(m), "`{m}` missing from: {msg}");
        }
        let s = summary(&dir);
        assert_eq!(s["status"], "failed");
        assert_eq!(s["cycles"].as_u64(), Some(49));
        assert_no_non_finite(&dir);
        let stop = tmp(&format!("fail-scan-{field}-stop"));
        ok(&run_deck(
            &al_deck(),
            &stop,
            &[],
            &["--stop-at-cycle", "49"],
        ));
        assert!(read(&dir.join("zones_final.csv")) == read(&stop.join("zones_final.csv")));
        for d in [dir, stop] {
            let _ = std::fs::remove_dir_all(d);
        }
    }
}

/// The small r–z Sedov problem with too large a step: Courant number 1, the volume-change
/// limit at 1 and a step allowed to double every cycle. Its energy error grows by ×2–10 per
/// cycle from the first cycles on, until a zone inverts.
fn runaway_sets() -> Vec<&'static str> {
    // (Without the dumps, whose times would cap the step.)
    let mut sets: Vec<&str> = SEDOV_SMALL
        .iter()
        .copied()
        .filter(|s| !s.starts_with("run.dump_interval"))
        .collect();
    sets.extend(["run.cfl=1", "run.cfl_volume=1", "run.dt_growth=2"]);
    sets
}

/// `(cycle, |drift| / |total₀|)` of every row of a history.
fn relative_drifts(dir: &Path) -> Vec<(u64, f64)> {
    let h = String::from_utf8(read(&dir.join("history.csv"))).unwrap();
    let mut lines = h.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (c_cycle, c_total, c_drift) = (col("cycle"), col("total_J"), col("energy_drift_J"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let e0 = rows[0][c_total];
    assert!(e0 > 0.0);
    rows.iter()
        .map(|r| (r[c_cycle] as u64, (r[c_drift] / e0).abs()))
        .collect()
}

/// The energy check stops the run after cycle `k`; the message and the files say so.
fn check_energy_stop(name: &str, sets: &[&str], k: u64, rel: f64, limit: &str) -> String {
    let dir = tmp(&format!("fail-energy-{name}"));
    let msg = failed(&run_deck(&sedov_deck(), &dir, sets, &[]));
    for m in [
        &format!("cycle {k},"),
        "zone ",
        " at (",
        "energy balance error",
        &format!("{rel:.3e}"),
        &format!("exceeds the limit {limit}"),
        "this zone's energy changed most in the cycle",
        "density ",
        "material `ideal_gas` (model ideal_gas)",
        "run.energy_error_max",
        &format!("the last good state (cycle {}", k - 1),
    ] {
        assert!(msg.contains(m), "`{m}` missing from: {msg}");
    }
    // The body: the gas or its source region, each the ideal gas.
    assert!(
        msg.contains("(body 0 `gas`)") || msg.contains("(body 1 `source`)"),
        "{msg}"
    );
    let (c, t) = cycle_time(&msg);
    assert!(c == k && t > 0.0);
    let s = summary(&dir);
    assert_eq!(s["status"], "failed");
    assert_eq!(s["cycles"].as_u64(), Some(k - 1));
    assert!(msg.contains(s["error"].as_str().unwrap()));
    // The energy of the last good state is within the bound (the summary's figure is that
    // of its history row: this deck writes one every cycle).
    let lim: f64 = limit.parse().unwrap();
    assert!(s["energy_error_rel"].as_f64().unwrap() <= lim);
    assert_no_non_finite(&dir);
    // The last good state is that of the same deck stopped after cycle k − 1.
    let stop = tmp(&format!("fail-energy-{name}-stop"));
    let cs = (k - 1).to_string();
    ok(&run_deck(
        &sedov_deck(),
        &stop,
        sets,
        &["--stop-at-cycle", &cs],
    ));
    assert!(
        read(&dir.join("zones_final.csv")) == read(&stop.join("zones_final.csv")),
        "the last good state differs from the state at cycle {}",
        k - 1
    );
    let dumps = s["dumps"].as_array().unwrap();
    assert_eq!(dumps.last().unwrap()["cycle"].as_u64(), Some(k - 1));
    for d in [dir, stop] {
        let _ = std::fs::remove_dir_all(d);
    }
    msg
}

#[test]
fn a_runaway_is_stopped_by_the_energy_check_at_the_first_cycle_beyond_the_bound() {
    // The history of the deck with the check off: the drift of every cycle.
    let mut off = runaway_sets();
    off.push("run.energy_error_max=off");
    let dir = tmp("fail-energy-off");
    let o = run_deck(&sedov_deck(), &dir, &off, &[]);
    let drifts = relative_drifts(&dir);
    let s = summary(&dir);
    // … it runs away (the error roughly doubles every cycle) until a zone inverts.
    let msg = failed(&o);
    assert!(msg.contains("inverted"), "{msg}");
    assert!(!msg.contains("energy balance"), "{msg}");
    let last = s["cycles"].as_u64().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    for (limit, name) in [("2.000e-1", "default"), ("1.000e-2", "tight")] {
        let lim: f64 = limit.parse().unwrap();
        let (k, rel) = *drifts
            .iter()
            .find(|(_, r)| *r > lim)
            .unwrap_or_else(|| panic!("no cycle beyond {lim}: {drifts:?}"));
        assert!(k >= 2, "{drifts:?}");
        // "off" let the run go on past that cycle.
        assert!(
            last >= k,
            "the run without the check stopped at {last}, before {k}"
        );
        let mut sets = runaway_sets();
        let set = format!("run.energy_error_max={lim}");
        if name != "default" {
            sets.push(&set);
        }
        check_energy_stop(name, &sets, k, rel, limit);
    }
    // The same deck with a sound step is not stopped by the default bound.
    let dir = tmp("fail-energy-sound");
    ok(&run_deck(&sedov_deck(), &dir, &SEDOV_SMALL, &[]));
    let s = summary(&dir);
    assert!(s["energy_error_rel"].as_f64().unwrap() < 0.2);
    let _ = std::fs::remove_dir_all(dir);
}

/// SPALL_SLOW=1: the runaway of Horz et al. case C with the Chapter 4 target model and
/// frozen failed voids (session 4; 8 zones per radius). Without the check its step collapses
/// to below 10 ps within a few cycles while the time-step erosion keeps it going; with it,
/// the run stops at the first cycle of the runaway, before the collapse.
#[test]
fn the_horz_c_chapter4_runaway_stops_before_its_step_collapses() {
    if std::env::var("SPALL_SLOW").as_deref() != Ok("1") {
        eprintln!("skipped: set SPALL_SLOW=1");
        return;
    }
    let deck = root().join("problems/horz1995_c/deck.toml");
    let frozen = r#"body.target.material={ file = "al1100", overrides = { "flow.rule" = "perzyna", "damage.growth" = "inertial", "thermal.temperature" = "energy_balance", "damage.failed_voids" = "frozen" } }"#;
    let dir = tmp("fail-energy-horz");
    let msg = failed(&run_deck(
        &deck,
        &dir,
        &[frozen, "output.history_every=1"],
        &[],
    ));
    for m in [
        "(body 1 `target`)",
        "energy balance error",
        "material `al1100` (model metal)",
    ] {
        assert!(msg.contains(m), "`{m}` missing from: {msg}");
    }
    let (k, t) = cycle_time(&msg);
    assert!(t > 0.9e-6 && t < 1.2e-6, "{msg}");
    // The smallest step after the first 100 cycles (the run starts at dt_init = 10 ps).
    let dt_min = |dir: &Path| {
        let h = String::from_utf8(read(&dir.join("history.csv"))).unwrap();
        h.lines()
            .skip(101)
            .map(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap())
            .fold(f64::INFINITY, f64::min)
    };
    let d = dt_min(&dir);
    assert!(d > 1e-10, "the step collapsed before the stop: {d:e}");
    // With the check off the same deck goes on, and its step collapses a few cycles later.
    let off = tmp("fail-energy-horz-off");
    let stop = (k + 10).to_string();
    ok(&run_deck(
        &deck,
        &off,
        &[frozen, "output.history_every=1", "run.energy_error_max=off"],
        &["--stop-at-cycle", &stop],
    ));
    let d = dt_min(&off);
    assert!(d < 1e-10, "{d:e}");
    let drifts = relative_drifts(&off);
    assert!(drifts.iter().any(|(_, r)| *r > 10.0), "{drifts:?}");
    for d in [dir, off] {
        let _ = std::fs::remove_dir_all(d);
    }
}
