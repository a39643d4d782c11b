//! Hourglass control by temporary triangular subzoning (TTS), as in PENNANT (theory.md
//! phase 2).
//!
//! Wallick 1987 (LA-10829-MS) and Caramana & Shashkov 1998, "Elimination of artificial
//! grid distortion and hourglass-type motions by means of Lagrangian subzonal masses and
//! pressures", J. Comput. Phys. 142, 521. Each side triangle `k` keeps the mass fraction
//! `f_k = A_k⁰/A⁰` it had at the start, so its density is `ρ_k = ρ f_k A/A_k` and it
//! carries a pressure perturbation `δp_k = α c̃² (ρ_k − ρ)`, `c̃ = max(c, c_min)`. The side
//! force `−δp_k S_k` acts like the pressure force of the side (corner force
//! `F_k += σ_k − σ_{k−1}` with `σ_k = −δp_k S_k`). An hourglass mode changes the side areas
//! at fixed zone area, so it is resisted; uniform compression leaves `ρ_k = ρ` and no force.
//! The forces sum to zero in each zone, and their work enters the compatible energy update
//! like every other corner force, so total energy is still conserved exactly.
//! `α` is small (PENNANT default 0.5; its Noh deck uses 0.1); it is not a physical term.

use material::ParamError;

use crate::geometry::{ZoneGeom, ZoneGeom4};
use crate::lanes::{F4, V4};
use crate::vec2::Vec2;

/// TTS coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HourglassParams {
    /// Subzonal pressure coefficient α (–); 0 turns the hourglass control off.
    pub alpha: f64,
    /// Sound-speed floor c_min (m/s) for the subzonal pressure (PENNANT's `ssmin`).
    pub sound_speed_min: f64,
}

impl Default for HourglassParams {
    fn default() -> Self {
        HourglassParams {
            alpha: 0.5,
            sound_speed_min: 0.0,
        }
    }
}

impl HourglassParams {
    pub fn new(alpha: f64, sound_speed_min: f64) -> Result<Self, ParamError> {
        let p = HourglassParams {
            alpha,
            sound_speed_min,
        };
        p.validate()?;
        Ok(p)
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        material::state::require_in("hourglass.alpha", self.alpha, 0.0, 2.0)?;
        material::state::require_non_negative("hourglass.sound_speed_min", self.sound_speed_min)?;
        Ok(())
    }
}

/// Add the TTS corner forces for a zone of density `rho` (the zone mass over its volume),
/// sound speed `c` and initial side mass fractions `mass_frac`.
#[inline(always)]
pub fn add_tts_forces(
    g: &ZoneGeom,
    mass_frac: &[f64; 4],
    rho: f64,
    c: f64,
    p: &HourglassParams,
    f: &mut [Vec2; 4],
) {
    if p.alpha == 0.0 {
        return;
    }
    let cc = c.max(p.sound_speed_min);
    let coef = p.alpha * cc * cc;
    // 1/A_k for the four sides from one division: 1/A_k = Π_{j≠k} A_j / Π_j A_j.
    let a = &g.side_area;
    let (a01, a23) = (a[0] * a[1], a[2] * a[3]);
    let inv_all = 1.0 / (a01 * a23);
    let inv = [
        a[1] * a23 * inv_all,
        a[0] * a23 * inv_all,
        a[3] * a01 * inv_all,
        a[2] * a01 * inv_all,
    ];
    let mut side = [Vec2::ZERO; 4];
    for k in 0..4 {
        let rho_side = rho * mass_frac[k] * g.area * inv[k];
        side[k] = g.surf[k] * (-coef * (rho_side - rho));
    }
    for k in 0..4 {
        f[k] += side[k] - side[(k + 3) & 3];
    }
}

/// [`add_tts_forces`] of four zones at once (one per lane; `mass_frac[k]` side `k`'s
/// fractions), the same operations in the same order, so the same bits.
#[inline(always)]
pub(crate) fn add_tts_forces4(
    g: &ZoneGeom4,
    mass_frac: &[F4; 4],
    rho: F4,
    c: F4,
    p: &HourglassParams,
    f: &mut [V4; 4],
) {
    if p.alpha == 0.0 {
        return;
    }
    let cc = c.max(F4::splat(p.sound_speed_min));
    let coef = p.alpha * cc * cc;
    let a = &g.side_area;
    let (a01, a23) = (a[0] * a[1], a[2] * a[3]);
    let inv_all = F4::splat(1.0) / (a01 * a23);
    let inv = [
        a[1] * a23 * inv_all,
        a[0] * a23 * inv_all,
        a[3] * a01 * inv_all,
        a[2] * a01 * inv_all,
    ];
    let mut side = [V4::ZERO; 4];
    for k in 0..4 {
        let rho_side = rho * mass_frac[k] * g.area * inv[k];
        side[k] = g.surf[k] * (-coef * (rho_side - rho));
    }
    for k in 0..4 {
        f[k] = f[k] + (side[k] - side[(k + 3) & 3]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::compute_zone_geometry;

    #[test]
    fn resists_an_hourglass_mode_and_ignores_uniform_compression() {
        let x0 = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        let g0 = compute_zone_geometry(&x0, false);
        let frac = [0, 1, 2, 3].map(|k| g0.side_area[k] / g0.area);
        let p = HourglassParams::default();
        // Uniform compression: no force.
        let xc = x0.map(|x| x * 0.8);
        let gc = compute_zone_geometry(&xc, false);
        let mut f = [Vec2::ZERO; 4];
        add_tts_forces(&gc, &frac, 1.5, 1.0, &p, &mut f);
        assert!(f.iter().all(|v| v.length() < 1e-14));
        // Hourglass mode (+,−,+,−) in x: the zone area is unchanged, the sides are not.
        let h = 0.05;
        let xh = [
            x0[0] + Vec2::new(h, 0.0),
            x0[1] + Vec2::new(-h, 0.0),
            x0[2] + Vec2::new(h, 0.0),
            x0[3] + Vec2::new(-h, 0.0),
        ];
        let gh = compute_zone_geometry(&xh, false);
        assert!((gh.area - g0.area).abs() < 1e-14);
        let mut f = [Vec2::ZERO; 4];
        add_tts_forces(&gh, &frac, 1.0, 1.0, &p, &mut f);
        assert!((f[0] + f[1] + f[2] + f[3]).length() < 1e-14);
        // The force opposes the mode: its projection on the mode displacement is negative.
        let mode = [
            Vec2::new(1.0, 0.0),
            Vec2::new(-1.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(-1.0, 0.0),
        ];
        let proj: f64 = (0..4).map(|k| f[k].dot(mode[k])).sum();
        assert!(proj < 0.0, "projection {proj}");
    }
}
