//! Time-step control (theory.md phase 6): a Courant condition with the material's wave
//! speed and the viscous signal speed, a limit on the relative volume change per step, a
//! growth limit, and the end time. The zone and the criterion that set each step are kept
//! and reported.
//!
//! Courant (PENNANT `calcDtCourant`, with the elastic wave speed added):
//! `Δt_C = C · min_z ℓ_z / c_z`, `ℓ_z = min_k 4A_k/|e_k|`,
//! `c_z = max( max(c, √((K + 4μ/3)/ρ)), c₁ c + 2 c₂ |Δu|_max )`.
//! Volume (PENNANT `calcDtVolume`): `Δt_V = C_V · Δt · min_z V_z/|V_z − V_z⁰|`.
//! Growth: `Δt ≤ g Δt_prev`. The first step uses `dt_init` (capped by the initial Courant
//! value). Near the end, a step that would overshoot is shortened to land on `t_end`, and
//! one that would leave less than a step is halved (PENNANT). The same is done for an
//! intermediate stop set with [`crate::Simulation::set_next_stop`] (an output time), so a
//! dump or plot lands exactly on its requested time ([`DtReason::Output`]).

use material::ParamError;

use crate::lanes::{four, F4};

/// What set a time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DtReason {
    /// The first step's `dt_init` (or the initial Courant value).
    Initial,
    /// The Courant condition in a zone.
    Courant,
    /// The relative volume change of a zone.
    Volume,
    /// The growth limit `dt_growth × previous dt`.
    Growth,
    /// The user's `dt_max`.
    Max,
    /// Shortened to land on the end time.
    EndTime,
    /// Shortened to land on an output (dump or plot) time.
    Output,
}

/// A time-step limit: the criterion and, for zone criteria, the zone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DtLimit {
    pub reason: DtReason,
    pub zone: Option<u32>,
}

impl std::fmt::Display for DtLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let r = match self.reason {
            DtReason::Initial => "initial",
            DtReason::Courant => "Courant",
            DtReason::Volume => "volume change",
            DtReason::Growth => "growth limit",
            DtReason::Max => "dt_max",
            DtReason::EndTime => "end time",
            DtReason::Output => "output time",
        };
        match self.zone {
            Some(z) => write!(f, "{r} in zone {z}"),
            None => write!(f, "{r}"),
        }
    }
}

/// Time-step controls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controls {
    /// Courant number C (–) (PENNANT `cfl`, 0.6).
    pub cfl: f64,
    /// Largest relative volume change per step C_V (–) (PENNANT `cflv`, 0.1).
    pub cfl_volume: f64,
    /// First time step (s).
    pub dt_init: f64,
    /// Largest time step (s).
    pub dt_max: f64,
    /// Smallest admissible time step (s): below it the run stops with an error.
    pub dt_min: f64,
    /// Largest ratio of a step to the previous one (–) (PENNANT `dtfac`, 1.2).
    pub dt_growth: f64,
}

impl Default for Controls {
    fn default() -> Self {
        Controls {
            cfl: 0.6,
            cfl_volume: 0.1,
            dt_init: 1e-9,
            dt_max: f64::INFINITY,
            dt_min: 0.0,
            dt_growth: 1.2,
        }
    }
}

impl Controls {
    pub fn validate(&self) -> Result<(), ParamError> {
        material::state::require_in("controls.cfl", self.cfl, 1e-6, 1.0)?;
        material::state::require_in("controls.cfl_volume", self.cfl_volume, 1e-6, 1.0)?;
        material::state::require_positive("controls.dt_init", self.dt_init)?;
        if !(self.dt_max > 0.0) {
            return Err(ParamError::new(
                "controls.dt_max",
                format!("must be > 0, got {}", self.dt_max),
            ));
        }
        material::state::require_non_negative("controls.dt_min", self.dt_min)?;
        if !(self.dt_growth >= 1.0 && self.dt_growth.is_finite()) {
            return Err(ParamError::new(
                "controls.dt_growth",
                format!("must be >= 1, got {}", self.dt_growth),
            ));
        }
        Ok(())
    }
}

/// A candidate time step from one zone, kept squared (`dt2 = Δt²`) so that a zone needs no
/// square root; the smallest wins, ties to the lower zone index, so the choice does not
/// depend on how the zones were split among threads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtCandidate {
    pub dt2: f64,
    pub zone: u32,
    pub reason: DtReason,
}

impl DtCandidate {
    pub const NONE: DtCandidate = DtCandidate {
        dt2: f64::INFINITY,
        zone: u32::MAX,
        reason: DtReason::Courant,
    };

    #[inline]
    pub fn min(self, o: DtCandidate) -> DtCandidate {
        if o.dt2 < self.dt2 || (o.dt2 == self.dt2 && o.zone < self.zone) {
            o
        } else {
            self
        }
    }

    pub fn dt(&self) -> f64 {
        self.dt2.sqrt()
    }
}

/// Courant and volume candidates of one zone after its update, from the squared
/// characteristic length `char_length2`, the squared wave speed `wave_speed2`
/// (`max(c², (K+4μ/3)/ρ)`), the sound speed and the largest viscous velocity jump.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn compute_zone_dt(
    zone: u32,
    char_length2: f64,
    wave_speed2: f64,
    sound_speed: f64,
    du_max: f64,
    volume: f64,
    volume_0: f64,
    dt: f64,
    controls: &Controls,
    linear: f64,
    quadratic: f64,
) -> DtCandidate {
    let cq = linear * sound_speed + 2.0 * quadratic * du_max;
    let c2 = wave_speed2.max(cq * cq).max(1e-300);
    let courant = DtCandidate {
        dt2: controls.cfl * controls.cfl * char_length2 / c2,
        zone,
        reason: DtReason::Courant,
    };
    let dv = (volume - volume_0).abs();
    let vol = if dv > 0.0 {
        let d = controls.cfl_volume * dt * volume / dv;
        DtCandidate {
            dt2: d * d,
            zone,
            reason: DtReason::Volume,
        }
    } else {
        DtCandidate::NONE
    };
    courant.min(vol)
}

/// [`compute_zone_dt`] of the four zones `zone..zone + 4` at once, lane `l` zone
/// `zone + l` (the hydro corrector's blocks, [`crate::lanes`]): in each lane the same
/// operations in the same order, the volume test and the choice between the two
/// candidates selections of the values the scalar form picks (within one zone the volume
/// candidate wins only when strictly smaller, as [`DtCandidate::min`] decides it), so the
/// same bits. A change to one form must be made to the other.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn compute_zone_dt4(
    zone: u32,
    char_length2: F4,
    wave_speed2: F4,
    sound_speed: F4,
    du_max: F4,
    volume: F4,
    volume_0: F4,
    dt: f64,
    controls: &Controls,
    linear: f64,
    quadratic: f64,
) -> [DtCandidate; 4] {
    let cq = linear * sound_speed + 2.0 * quadratic * du_max;
    let c2 = wave_speed2.max(cq * cq).max(F4::splat(1e-300));
    let courant = controls.cfl * controls.cfl * char_length2 / c2;
    let dv = (volume - volume_0).abs();
    let d = controls.cfl_volume * dt * volume / dv;
    let vol = dv.gt(F4::ZERO).select(d * d, F4::splat(f64::INFINITY));
    let take = vol.lt(courant);
    let dt2 = take.select(vol, courant);
    four!(l => DtCandidate {
        dt2: dt2.0[l],
        zone: zone + l as u32,
        reason: if take.get(l) {
            DtReason::Volume
        } else {
            DtReason::Courant
        },
    })
}

/// The next step from the zones' best candidate, the growth limit and `dt_max`.
pub fn choose_dt(best: DtCandidate, dt_prev: f64, controls: &Controls) -> (f64, DtLimit) {
    let mut dt = best.dt();
    let mut limit = DtLimit {
        reason: best.reason,
        zone: Some(best.zone),
    };
    if best.zone == u32::MAX {
        limit.zone = None;
    }
    let grow = controls.dt_growth * dt_prev;
    if grow < dt {
        dt = grow;
        limit = DtLimit {
            reason: DtReason::Growth,
            zone: None,
        };
    }
    if controls.dt_max < dt {
        dt = controls.dt_max;
        limit = DtLimit {
            reason: DtReason::Max,
            zone: None,
        };
    }
    (dt, limit)
}

/// Shorten `dt` to land on `t_end` (or halve the approach), PENNANT-style.
pub fn fit_to_end(dt: f64, limit: DtLimit, time: f64, t_end: f64) -> (f64, DtLimit, bool) {
    let left = t_end - time;
    let end = DtLimit {
        reason: DtReason::EndTime,
        zone: None,
    };
    if dt >= left {
        (left, end, true)
    } else if 2.0 * dt > left {
        (0.5 * left, end, false)
    } else {
        (dt, limit, false)
    }
}

/// [`fit_to_end`] with an optional intermediate stop: the target is `stop` when
/// `time < stop < t_end`, else `t_end`. Returns the step, its limit and, when the step lands
/// on the target, the target time (to be taken as the new time exactly).
pub fn fit_to_stop(
    dt: f64,
    limit: DtLimit,
    time: f64,
    t_end: f64,
    stop: Option<f64>,
) -> (f64, DtLimit, Option<f64>) {
    match stop {
        Some(s) if s > time && s < t_end => {
            let (dt, mut lim, lands) = fit_to_end(dt, limit, time, s);
            if lim.reason == DtReason::EndTime {
                lim.reason = DtReason::Output;
            }
            (dt, lim, lands.then_some(s))
        }
        _ => {
            let (dt, lim, lands) = fit_to_end(dt, limit, time, t_end);
            (dt, lim, lands.then_some(t_end))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_is_order_independent_and_ties_go_to_lower_zone() {
        let a = DtCandidate {
            dt2: 1.0,
            zone: 5,
            reason: DtReason::Courant,
        };
        let b = DtCandidate {
            dt2: 1.0,
            zone: 3,
            reason: DtReason::Volume,
        };
        let c = DtCandidate {
            dt2: 2.0,
            zone: 1,
            reason: DtReason::Courant,
        };
        assert_eq!(a.min(b).min(c), c.min(b).min(a));
        assert_eq!(a.min(b).zone, 3);
    }

    #[test]
    fn courant_uses_the_largest_signal_speed() {
        let ctl = Controls::default();
        let d = compute_zone_dt(0, 1.0, 4.0, 1.0, 0.0, 1.0, 1.0, 0.1, &ctl, 0.1, 1.0);
        assert!((d.dt() - 0.3).abs() < 1e-15 && d.reason == DtReason::Courant);
        let d = compute_zone_dt(0, 1.0, 4.0, 1.0, 5.0, 1.0, 1.0, 0.1, &ctl, 0.1, 1.0);
        assert!((d.dt() - 0.6 / 10.1).abs() < 1e-15);
        // 2 % volume change in a step of 0.1 with C_V = 0.1 → 0.5.
        let d = compute_zone_dt(0, 1e18, 1.0, 1.0, 0.0, 1.0, 1.02, 0.1, &ctl, 0.1, 1.0);
        assert!((d.dt() - 0.5).abs() < 1e-12 && d.reason == DtReason::Volume);
        let (dt, lim) = choose_dt(d, 0.1, &ctl);
        assert!((dt - 0.12).abs() < 1e-15 && lim.reason == DtReason::Growth);
    }

    #[test]
    fn a_stop_before_the_end_is_landed_on_exactly() {
        let courant = DtLimit {
            reason: DtReason::Courant,
            zone: Some(3),
        };
        // A step of 0.3 from 0.9 towards a stop at 1.0: lands on 1.0 (limit Output).
        let (dt, lim, at) = fit_to_stop(0.3, courant, 0.9, 5.0, Some(1.0));
        assert_eq!(at, Some(1.0));
        assert!((dt - 0.1).abs() < 1e-15 && lim.reason == DtReason::Output);
        // 0.3 from 0.5: more than half the way left, so half of it (0.25), not landing.
        let (dt, lim, at) = fit_to_stop(0.3, courant, 0.5, 5.0, Some(1.0));
        assert_eq!((dt, at, lim.reason), (0.25, None, DtReason::Output));
        // Far from the stop the step is untouched.
        let (dt, lim, at) = fit_to_stop(0.1, courant, 0.0, 5.0, Some(1.0));
        assert_eq!((dt, at, lim), (0.1, None, courant));
        // A stop in the past or beyond the end is ignored: the end time rules.
        for stop in [Some(0.5), Some(7.0), None] {
            let (dt, lim, at) = fit_to_stop(0.3, courant, 4.8, 5.0, stop);
            assert_eq!((at, lim.reason), (Some(5.0), DtReason::EndTime));
            assert!((dt - 0.2).abs() < 1e-15);
        }
    }
}
