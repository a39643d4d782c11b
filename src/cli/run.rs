//! `spall run DECK [--out DIR] [--set key=value]... [--threads N] [--quiet] [--stop-at-cycle N]`
//! or `spall run --restart FILE [--out DIR] ...` — run a hydro deck (docs/run-decks.md), or
//! continue one from a restart file, and write into DIR:
//! - `series.pvd` and `dump_NNNN.vtu`: the initial state, every `run.dump_times` /
//!   `run.dump_interval` time (reached exactly; the `.pvd` has the time) and the final
//!   state, with the `[output] fields`;
//! - `history.csv`: one row every `output.history_every` cycles (and at the end): time, cycle,
//!   step and its limit, kinetic / internal / total energy, boundary work, the energy drift
//!   `total − total₀ − boundary work`, and momentum. Planar: per metre of depth; r–z: per
//!   radian (multiply by 2π for the whole body of revolution);
//! - `zones_final.csv`: `x_m, y_m` (zone centre; in r–z x is the radius and y the axis),
//!   `density_kg_m3, pressure_Pa, temperature_K, void_fraction, plastic_strain, material`;
//! - `summary.json`: zones, cycles, wall time, zone-cycles per second, energy figures and
//!   `energy_error_rel = |drift| / |total₀|`, the time-step limits; with a `[measure]`
//!   table the impact measurements (`crater_depth_mm`, …; `run/measure.rs`,
//!   docs/measurements.md), also printed as a table beside the deck's references;
//! - `plots/<field>_<t>us.png`: contour plots at `[output] plot_times` (`run/plots.rs`);
//! - `tracers.csv`: the `[[tracer]]` records (`run/tracers.rs`).
//!
//! Dump and plot times are landed on exactly: the step is shortened to reach each of them
//! (`Simulation::set_next_stop`, limit `output_time`).
//!
//! - `restart.spall` ([`restart`]): at `run.restart_interval` / `run.restart_every_cycles`,
//!   after `--stop-at-cycle N`, and on SIGINT/SIGTERM. A run resumed from it writes the same
//!   files (byte for byte) as the run that never stopped.
//!
//! The deck is validated, and the hydro set up, before DIR is created: a refused deck writes
//! nothing. A cycle that fails, leaves a NaN or infinite value anywhere in the state
//! (`Simulation::check_finite`), or breaks the energy balance by more than
//! `run.energy_error_max` ([`balance`]), stops the run with the hydro's message (cycle,
//! time, zone, body, position, the offending quantity) and the body's material
//! ([`failure`]); the last good state is written as a dump and as `zones_final.csv`, the
//! summary says `"status": "failed"`, and the exit status is non-zero. A stop request
//! (`--stop-at-cycle`: status 0; a signal: non-zero) writes the restart, a last dump,
//! `zones_final.csv` and a summary with `"status": "stopped"` / `"interrupted"`.

mod balance;
mod failure;
mod frame;
mod inject;
mod log;
mod measure;
mod peaks;
mod plots;
mod progress;
pub mod restart;
mod tracers;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context as _;
use deck::run_deck::RunDeck;
use hydro::{DtReason, Geometry, HydroError, Simulation, StepInfo};
use output::csv::{CsvValue, CsvWriter};
use output::vtu::PvdWriter;
use serde_json::json;

use frame::{Frame, Snapshot};
use progress::{reason_name, Progress};
use restart::{Books, DumpEntry, RunRestart, Source};

#[derive(clap::Args)]
pub struct Args {
    /// The run deck (TOML); not with --restart.
    #[arg(required_unless_present = "restart")]
    pub deck: Option<PathBuf>,
    /// Output folder (default: out/<the deck's folder name>; with --restart, the restart
    /// file's folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a deck value, e.g. `--set run.t_end=1us --set body.0.generator.nx=40`
    /// (dotted path; array entries by index or name). Repeatable. Not with --restart.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Worker threads (default: run.threads, else all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Print one JSON object (the summary) on stdout at the end, and nothing else there.
    #[arg(long)]
    pub json: bool,
    /// Continue the run saved in this restart file (DIR/restart.spall); it carries the deck
    /// and the --set list it was started with.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["deck", "set"])]
    pub restart: Option<PathBuf>,
    /// Stop after cycle N and write DIR/restart.spall (and a last dump); exit status 0.
    #[arg(long, value_name = "N")]
    pub stop_at_cycle: Option<u64>,
}

/// The history columns.
pub const HISTORY_COLUMNS: [&str; 16] = [
    "time_s",
    "cycle",
    "dt_s",
    "dt_limit",
    "dt_zone",
    "kinetic_J",
    "internal_J",
    "total_J",
    "boundary_work_J",
    "energy_drift_J",
    "momentum_x_kg_m_s",
    "momentum_y_kg_m_s",
    "contact_work_J",
    "eroded_mass_kg",
    "eroded_internal_J",
    "eroded_kinetic_J",
];

const REASONS: [DtReason; 7] = [
    DtReason::Initial,
    DtReason::Courant,
    DtReason::Volume,
    DtReason::Growth,
    DtReason::Max,
    DtReason::EndTime,
    DtReason::Output,
];

fn default_out(deck: &Path) -> PathBuf {
    let stem = deck
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = if stem == "deck" {
        deck.canonicalize()
            .ok()
            .and_then(|p| {
                p.parent()
                    .and_then(|d| d.file_name())
                    .map(|n| n.to_string_lossy().into_owned())
            })
            .unwrap_or(stem)
    } else {
        stem
    };
    Path::new("out").join(name)
}

/// What the run needs besides the simulation.
struct Ctx<'a> {
    deck: &'a RunDeck,
    source: &'a Source,
    out: &'a Path,
    mode: log::Mode,
    started: Instant,
    n_threads: usize,
    stop_at_cycle: Option<u64>,
}

pub fn main(a: Args) -> anyhow::Result<()> {
    let started = Instant::now();
    let (source, resume) = match (&a.deck, &a.restart) {
        (Some(d), None) => (restart::read_source(d, &a.set)?, None),
        (None, Some(f)) => {
            let r = restart::read(f)?;
            (r.source.clone(), Some(r))
        }
        _ => anyhow::bail!("give a deck or --restart FILE, not both"),
    };
    let deck = deck::run_deck::parse_run_deck(&source.text, &source.deck_path(), &source.sets)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let threads = a.threads.or(deck.threads);
    if threads == Some(0) {
        anyhow::bail!("--threads must be at least 1");
    }
    let out = match (&a.out, &a.restart) {
        (Some(o), _) => o.clone(),
        (None, Some(f)) => f
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from(".")),
        (None, None) => default_out(&source.path),
    };
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().context("cannot start the worker threads")?;
    let n_threads = pool.current_num_threads();
    restart::install_signal_handler()?;
    let ctx = Ctx {
        deck: &deck,
        source: &source,
        out: &out,
        mode: log::Mode::from_flags(a.quiet, a.json),
        started,
        n_threads,
        stop_at_cycle: a.stop_at_cycle,
    };
    pool.install(|| run(&ctx, resume))
}

fn dt_add(b: &mut Books, dt: f64, r: DtReason) {
    if b.dt_counts.iter().sum::<u64>() == 0 {
        b.dt_min = dt;
        b.dt_max = dt;
    }
    b.dt_min = b.dt_min.min(dt);
    b.dt_max = b.dt_max.max(dt);
    let k = REASONS.iter().position(|&x| x == r).unwrap_or(0);
    b.dt_counts[k] += 1;
}

fn dt_json(b: &Books) -> serde_json::Value {
    let limits: serde_json::Map<String, serde_json::Value> = REASONS
        .iter()
        .zip(b.dt_counts)
        .map(|(r, n)| (reason_name(*r).to_string(), json!(n)))
        .collect();
    json!({ "min_s": b.dt_min, "max_s": b.dt_max, "limited_by": limits })
}

struct Writers {
    /// The output folder, absolute.
    dir: PathBuf,
    pvd: PvdWriter,
    history: CsvWriter,
}

/// How a dump is named in this folder's `.pvd`: relative to the folder (`dump_0003.vtu`, or
/// `../first/dump_0001.vtu` for the dumps written before a restart into another folder).
fn pvd_name(dir: &Path, e: &DumpEntry) -> String {
    use std::path::Component;
    let (a, b): (Vec<Component>, Vec<Component>) =
        (dir.components().collect(), e.path.components().collect());
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if common == 0 {
        return e.path.display().to_string();
    }
    let mut rel = PathBuf::new();
    for _ in common..a.len() {
        rel.push("..");
    }
    for c in &b[common..] {
        rel.push(c);
    }
    rel.to_string_lossy().replace('\\', "/")
}

impl Writers {
    fn dump(
        &mut self,
        books: &mut Books,
        sim: &Simulation,
        f: &Frame<'_>,
        fields: &[deck::run_deck::DumpField],
    ) -> anyhow::Result<()> {
        if books.last_dump_cycle == Some(f.cycle) {
            return Ok(());
        }
        let name = format!("dump_{:04}.vtu", books.dumps.len());
        let path = self.dir.join(&name);
        frame::write_dump(&path, sim, f, fields)?;
        self.pvd.add(f.time, &name)?;
        books.dumps.push(DumpEntry {
            path,
            time: f.time,
            cycle: f.cycle,
        });
        books.last_dump_cycle = Some(f.cycle);
        // the history up to a dump survives a crash after it
        self.history.flush()?;
        Ok(())
    }

    /// Write a history row (with the energy books `e` of the current state) and return the
    /// energies in it.
    fn history_row(
        &mut self,
        books: &Books,
        sim: &Simulation,
        e: &balance::Books,
        dt: f64,
        reason: &str,
        zone: i64,
    ) -> anyhow::Result<(f64, f64, f64, f64)> {
        let (k, i, b) = (e.kinetic, e.internal, e.boundary_work);
        let m = e.momentum;
        // The books of contact and erosion: the drift is that of
        // `internal + kinetic + eroded − boundary work − contact work` (EnergyReport::balance).
        let t = e.total();
        self.history.write_record(&[
            CsvValue::Num(sim.time()),
            CsvValue::Int(sim.cycle() as i64),
            CsvValue::Num(dt),
            CsvValue::Str(reason),
            CsvValue::Int(zone),
            CsvValue::Num(k),
            CsvValue::Num(i),
            CsvValue::Num(k + i),
            CsvValue::Num(b),
            CsvValue::Num(t - books.e0 - b),
            CsvValue::Num(m.x),
            CsvValue::Num(m.y),
            CsvValue::Num(e.contact_work),
            CsvValue::Num(e.eroded_mass),
            CsvValue::Num(e.eroded_internal),
            CsvValue::Num(e.eroded_kinetic),
        ])?;
        Ok((k, i, t, b))
    }

    /// Write `DIR/restart.spall` from the state between two cycles.
    fn restart(
        &mut self,
        c: &Ctx,
        books: &Books,
        ex: &mut Extras,
        sim: &Simulation,
    ) -> anyhow::Result<(PathBuf, u64)> {
        self.history.flush()?;
        let history = std::fs::read(self.history.path())
            .with_context(|| format!("cannot read {} back", self.history.path().display()))?;
        let tracers = match &mut ex.tracer_log {
            Some(t) => Some(t.save()?),
            None => None,
        };
        let r = RunRestart {
            source: c.source.clone(),
            out: self.dir.clone(),
            books: books.clone(),
            history,
            tracers,
            sim: sim.checkpoint(),
        };
        restart::write(&self.dir, &r)
    }
}

/// How the loop ended.
enum End {
    Completed,
    Failed(HydroError),
    /// `--stop-at-cycle` (true) or a signal (false); the restart file and its size.
    Stopped(bool, PathBuf, u64),
}

/// What the run keeps besides the restart's books: tracers, warnings, peaks, plots.
struct Extras {
    tracer_log: Option<tracers::TracerLog>,
    warnings: log::Warnings,
    contact_sweeps: Option<u32>,
    /// Every output time, to land on: dumps and plots.
    stops: Vec<f64>,
    next_plot: usize,
    plot_files: Vec<String>,
    n_bodies: usize,
    peaks: peaks::Peaks,
}

/// Whether the cycle just completed writes a history row.
fn history_due(deck: &RunDeck, sim: &Simulation, info: &StepInfo) -> bool {
    info.cycle.is_multiple_of(deck.history_every) || sim.done()
}

/// After a completed cycle: step statistics, warnings, tracers, peaks, history row (from the
/// energy books `e`, computed when a row is due), dumps, periodic restarts.
fn after_cycle(
    c: &Ctx,
    w: &mut Writers,
    books: &mut Books,
    ex: &mut Extras,
    sim: &Simulation,
    info: &StepInfo,
    e: Option<balance::Books>,
) -> anyhow::Result<()> {
    let deck = c.deck;
    dt_add(books, info.dt, info.limit.reason);
    ex.warnings.check(sim, ex.contact_sweeps);
    if let Some(t) = &mut ex.tracer_log {
        t.after_cycle(sim, sim.done())?;
    }
    ex.peaks.update(sim, ex.n_bodies);
    if ex.stops.contains(&sim.time()) || sim.done() {
        ex.peaks.sample(sim, ex.n_bodies);
    }
    if history_due(deck, sim, info) {
        let zone = info.limit.zone.map_or(-1, i64::from);
        let e = e.unwrap_or_else(|| balance::Books::of(sim));
        books.last_e = w.history_row(
            books,
            sim,
            &e,
            info.dt,
            reason_name(info.limit.reason),
            zone,
        )?;
    }
    if books.next_dump < deck.dump_times.len() && sim.time() >= deck.dump_times[books.next_dump] {
        while books.next_dump < deck.dump_times.len()
            && sim.time() >= deck.dump_times[books.next_dump]
        {
            books.next_dump += 1;
        }
        if !sim.done() {
            w.dump(books, sim, &Frame::of(sim), &deck.fields)?;
        }
    }
    if sim.done() {
        return Ok(());
    }
    let mut due = deck
        .restart_every_cycles
        .is_some_and(|n| sim.cycle().is_multiple_of(n));
    if let Some(dt) = deck.restart_interval {
        if sim.time() >= books.next_restart as f64 * dt {
            due = true;
            while sim.time() >= books.next_restart as f64 * dt {
                books.next_restart += 1;
            }
        }
    }
    if due {
        w.restart(c, books, ex, sim)?;
    }
    Ok(())
}

fn run(c: &Ctx, resume: Option<RunRestart>) -> anyhow::Result<()> {
    let deck = c.deck;
    let out = c.out;
    let mut sim = deck.simulation().map_err(|e| anyhow::anyhow!("{e}"))?;
    // From the initial state, also when resuming (so a resumed run checks as the first did).
    let energy_floor = balance::scale_floor(&sim);
    let (mut books, history, saved_tracers) = match resume {
        None => (
            Books {
                next_restart: 1,
                ..Books::default()
            },
            None,
            None,
        ),
        Some(r) => {
            sim.restore(r.sim)
                .map_err(|e| anyhow::anyhow!("cannot resume: {e}"))?;
            (r.books, Some(r.history), r.tracers)
        }
    };
    let fresh = history.is_none();
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let dir = out
        .canonicalize()
        .with_context(|| format!("cannot resolve the output folder {}", out.display()))?;
    let mut pvd = PvdWriter::create(out.join("series.pvd"))?;
    for e in &books.dumps {
        pvd.add(e.time, &pvd_name(&dir, e))?;
    }
    let history_path = out.join("history.csv");
    let history = match &history {
        None => CsvWriter::create(&history_path, &HISTORY_COLUMNS)?,
        Some(b) => CsvWriter::resume(&history_path, &HISTORY_COLUMNS, b)?,
    };
    let mut w = Writers { dir, pvd, history };
    if fresh {
        let e = balance::Books::of(&sim);
        books.e0 = e.internal + e.kinetic;
        books.last_e = w.history_row(&books, &sim, &e, 0.0, "initial", -1)?;
        w.dump(&mut books, &sim, &Frame::of(&sim), &deck.fields)?;
    }
    log::setup(c.mode, deck, out, c.n_threads);
    let tracer_log = match saved_tracers {
        None => {
            let mut t = tracers::TracerLog::create(out, &deck.tracers, deck.tracer_interval)?;
            if let Some(t) = &mut t {
                t.after_cycle(&sim, true)?;
            }
            t
        }
        Some(saved) => Some(tracers::TracerLog::resume(
            out,
            &deck.tracers,
            deck.tracer_interval,
            saved,
        )?),
    };
    let mut stops: Vec<f64> = deck
        .dump_times
        .iter()
        .chain(&deck.plots.times)
        .copied()
        .collect();
    stops.sort_by(f64::total_cmp);
    stops.dedup();
    let mut ex = Extras {
        tracer_log,
        warnings: log::Warnings::new(c.mode, &sim),
        contact_sweeps: deck.problem.contact.as_ref().map(|c| c.max_sweeps),
        stops,
        // A resumed run wrote the plots up to its restart time before it stopped.
        next_plot: if fresh {
            0
        } else {
            deck.plots.times.partition_point(|&t| t <= sim.time())
        },
        plot_files: Vec::new(),
        n_bodies: deck.problem.bodies.len(),
        peaks: peaks::Peaks::default(),
    };
    ex.peaks.update(&sim, ex.n_bodies);
    ex.peaks.sample(&sim, ex.n_bodies);

    let inject = inject::Inject::from_env()?;
    let mut progress = Progress::new(c.mode != log::Mode::Normal, deck.problem.t_end);
    let mut snap = Snapshot::default();
    let mut end = End::Completed;
    let plot_times = &deck.plots.times;
    while !sim.done() || ex.next_plot < plot_times.len() {
        // Plots due now (time 0 before the first cycle; t_end after the last).
        if ex.next_plot < plot_times.len() && sim.time() >= plot_times[ex.next_plot] {
            while ex.next_plot < plot_times.len() && sim.time() >= plot_times[ex.next_plot] {
                ex.next_plot += 1;
            }
            ex.plot_files
                .extend(write_plots(&sim, out, &deck.plots.fields)?);
        }
        if sim.done() {
            break;
        }
        let stop_cycle = c.stop_at_cycle.is_some_and(|n| sim.cycle() >= n);
        if stop_cycle || restart::stop_requested() {
            let (path, size) = w.restart(c, &books, &mut ex, &sim)?;
            end = End::Stopped(stop_cycle, path, size);
            break;
        }
        sim.set_next_stop(ex.stops.iter().copied().find(|&t| t > sim.time()));
        snap.save(&sim);
        let t0 = Instant::now();
        let res = sim.step();
        books.step_wall += t0.elapsed().as_secs_f64();
        if let (Some(j), Ok(_)) = (&inject, &res) {
            j.apply(&mut sim)?;
        }
        // A value the cycle only carries may have become NaN/inf: stop before it is used
        // or written.
        let res = res.and_then(|i| sim.check_finite().map_or(Ok(i), Err));
        // The energy books of the new state, for the balance check (every cycle) and the
        // history row (when one is due); a cycle that breaks `run.energy_error_max` fails.
        let mut energy = None;
        let res = res.and_then(|i| {
            if deck.energy_error_max.is_none() && !history_due(deck, &sim, &i) {
                return Ok(i);
            }
            let e = balance::Books::of(&sim);
            energy = Some(e);
            match deck.energy_error_max {
                Some(limit) => {
                    balance::check(&sim, &snap, &e, books.e0, limit, energy_floor).map(|()| i)
                }
                None => Ok(i),
            }
        });
        let info = match res {
            Ok(i) => i,
            Err(e) => {
                end = End::Failed(e);
                break;
            }
        };
        after_cycle(c, &mut w, &mut books, &mut ex, &sim, &info, energy)?;
        if ex.warnings.has_pending() {
            progress.suspend(|| ex.warnings.print_pending());
        }
        progress.update(&sim, &info);
    }
    progress.finish();
    finish(c, &sim, &mut w, &mut books, &mut ex, &snap, end)
}

/// The final (or last good) dump, `zones_final.csv`, `summary.json` and the report.
fn finish(
    c: &Ctx,
    sim: &Simulation,
    w: &mut Writers,
    books: &mut Books,
    ex: &mut Extras,
    snap: &Snapshot,
    end: End,
) -> anyhow::Result<()> {
    let (deck, out) = (c.deck, c.out);
    let measured = match (&deck.measure, &end) {
        (Some(spec), End::Completed) => Some((measure::measure(sim, spec), spec)),
        _ => None,
    };
    let (status, last) = match &end {
        End::Completed => ("completed", None),
        End::Stopped(true, ..) => ("stopped", None),
        End::Stopped(false, ..) => ("interrupted", None),
        End::Failed(_) => ("failed", Some((snap.cycle, snap.time))),
    };
    let frame = match last {
        None => Frame::of(sim),
        Some(_) => snap.frame(),
    };
    w.dump(books, sim, &frame, &deck.fields)?;
    frame::write_zones(&out.join("zones_final.csv"), sim, &frame)?;
    w.history.flush()?;
    if let Some(t) = &mut ex.tracer_log {
        t.flush()?;
    }
    // The energies of the last history row: the final state, or the last good one written.
    let (k, i, t, b) = books.last_e;
    let e0 = books.e0;
    let drift = t - e0 - b;
    let scale = balance::scale(e0, t);
    let zones = deck.zones();
    let cycles = last.map_or(sim.cycle(), |l| l.0);
    let wall = c.started.elapsed().as_secs_f64();
    let step_wall = books.step_wall;
    let zcps = if step_wall > 0.0 {
        zones as f64 * cycles as f64 / step_wall
    } else {
        0.0
    };
    let basis = match deck.problem.geometry {
        Geometry::Planar => "per metre of depth (planar)",
        Geometry::Rz => "per radian (r-z; multiply by 2 pi for the whole body of revolution)",
    };
    let bodies: Vec<serde_json::Value> = deck
        .bodies
        .iter()
        .enumerate()
        .map(|(id, b)| {
            json!({ "id": id, "name": b.name, "body": b.body, "material": b.material, "model": b.model,
                    "material_file": b.material_file.as_ref().map(|p| p.display().to_string()), "zones": b.zones })
        })
        .collect();
    let message = match &end {
        End::Failed(e) => Some(failure::describe(deck, sim, e)),
        _ => None,
    };
    let restart_file = match &end {
        End::Stopped(_, p, _) => Some(p.display().to_string()),
        _ => None,
    };
    let eroded = sim.erosion_report();
    let tracer_list: Vec<serde_json::Value> = deck
        .tracers
        .iter()
        .map(|t| json!({ "name": t.name, "position_m": [t.position.x, t.position.y], "zone": t.site.zone }))
        .collect();
    let mut files = vec!["series.pvd".to_string()];
    files.extend(books.dumps.iter().map(|e| pvd_name(&w.dir, e)));
    files.extend(["history.csv", "zones_final.csv", "summary.json"].map(String::from));
    if ex.tracer_log.is_some() {
        files.push("tracers.csv".into());
    }
    files.extend(ex.plot_files.iter().cloned());
    if restart_file.is_some() {
        files.push(restart::RESTART_FILE.into());
    }
    let mut summary = json!({
        "deck": c.source.path.display().to_string(),
        "title": deck.title,
        "overrides": deck.overrides,
        "status": status,
        "error": message,
        "restart": restart_file,
        "geometry": match deck.problem.geometry { Geometry::Planar => "planar", Geometry::Rz => "rz" },
        "zones": zones,
        "points": deck.problem.mesh.n_points(),
        "bodies": bodies,
        "boundaries": deck.boundaries.iter().map(|(t, k)| json!({ "tag": t, "kind": k })).collect::<Vec<_>>(),
        "t_end_s": deck.problem.t_end,
        "time_s": last.map_or(sim.time(), |l| l.1),
        "cycles": cycles,
        "threads": c.n_threads,
        "wall_s": wall,
        "step_wall_s": step_wall,
        "zone_cycles_per_s": zcps,
        "dt": dt_json(books),
        "energy": {
            "basis": basis,
            "initial_total_J": e0,
            "final_kinetic_J": k,
            "final_internal_J": i,
            "final_total_J": k + i,
            "eroded_and_contact_J": t - (k + i),
            "boundary_work_J": b,
            "drift_J": drift,
        },
        "energy_error_rel": (drift / scale).abs(),
        "dumps": books.dumps.iter().map(|e| json!({ "file": pvd_name(&w.dir, e), "time_s": e.time, "cycle": e.cycle })).collect::<Vec<_>>(),
        "eroded": { "mass_kg": eroded.mass, "zones": eroded.zones_strain + eroded.zones_void + eroded.zones_degenerate },
        "warnings": ex.warnings.json(),
        "tracers": tracer_list,
        "outputs": { "dir": out.display().to_string(), "files": files },
    });
    if let Some(o) = summary.as_object_mut() {
        let names: Vec<String> = deck.bodies.iter().map(|b| b.name.clone()).collect();
        o.insert("peaks".into(), ex.peaks.json(&names));
        if !matches!(end, End::Failed(_)) {
            o.insert("budgets".into(), peaks::budgets(sim));
        }
    }
    if let Some((m, spec)) = &measured {
        measure::add_to_summary(&mut summary, m, spec);
    }
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&summary)? + "\n",
    )
    .with_context(|| format!("cannot write {}", out.join("summary.json").display()))?;
    log::finish(c.mode, &summary);
    match end {
        End::Failed(_) => {
            let (cy, tl) = last.unwrap_or((0, 0.0));
            anyhow::bail!(
                "{}\nthe last good state (cycle {cy}, t = {tl:.6e} s) is written to {} (the last dump) and zones_final.csv",
                message.unwrap_or_default(),
                out.display()
            );
        }
        End::Stopped(false, p, _) => anyhow::bail!(
            "interrupted after cycle {} (t = {:.6e} s): restart written to {}; continue with `spall run --restart {}`",
            sim.cycle(),
            sim.time(),
            p.display(),
            p.display()
        ),
        End::Stopped(true, p, n) => {
            if c.mode == log::Mode::Normal {
                println!(
                    "spall run: stopped after cycle {} (t = {:.6e} s); restart written to {} ({n} bytes); continue with `spall run --restart {}`",
                    sim.cycle(),
                    sim.time(),
                    p.display(),
                    p.display()
                );
            }
            return Ok(());
        }
        End::Completed => {}
    }
    if c.mode == log::Mode::Normal {
        if let Some((m, spec)) = &measured {
            println!(
                "  measured on body `{}` (lengths in mm; docs/measurements.md):",
                spec.target
            );
            print!("{}", measure::table(m, spec));
        }
    }
    Ok(())
}

/// The contour plots of the current state; returns the files written, relative to `out`.
fn write_plots(
    sim: &Simulation,
    out: &Path,
    fields: &[deck::run_deck::DumpField],
) -> anyhow::Result<Vec<String>> {
    let live: Vec<bool> = (0..sim.mesh().n_zones())
        .map(|z| sim.zone_live(z))
        .collect();
    let input = plots::PlotInput {
        mesh: sim.mesh(),
        x: &sim.points().x,
        state: &sim.zones().state,
        q: &sim.zones().q,
        live: &live,
        rz: sim.geometry() == Geometry::Rz,
    };
    Ok(plots::write_plots(out, &input, sim.time(), fields)?
        .iter()
        .map(|p| {
            p.strip_prefix(out)
                .unwrap_or(p)
                .to_string_lossy()
                .into_owned()
        })
        .collect())
}
