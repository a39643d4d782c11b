//! Pressure forces and the predictor pressure (theory.md phases 1–2).
//!
//! Compatible corner force of the zone pressure (Caramana, Burton, Shashkov & Whalen 1998,
//! J. Comput. Phys. 146, 227, eq. 2.11 with the PENNANT side surface vectors):
//! `F_k = P n_k`, `n_k = S_{k−1} − S_k = ∂A/∂x_k` (outward). In planar geometry the energy
//! these forces take from the zone over a step, `Σ F_k·ū_k Δt`, is exactly `P ΔA` because the polygon area is quadratic
//! in the positions and the forces are evaluated at the half-step positions.
//! In r–z the same planar forces act on area-weighted point masses (PENNANT's
//! area-weighted momentum equation; see theory.md §4).
//!
//! The half-step pressure comes from the material's `pressure_sound_speed` at the half-step
//! density and the predicted energy `e_½ = e⁰ − P⁰ (V_½ − V⁰)/m + ½ Δt ė_q`, where
//! `ė_q` is last cycle's heating rate beyond `−P dV` (the viscous and hourglass work), as
//! PENNANT's `calcStateAtHalf` does.

use crate::geometry::{ZoneGeom, ZoneGeom4};
use crate::lanes::{F4, V4};
use crate::vec2::Vec2;

/// Predicted specific energy at the half step (J/kg).
#[inline(always)]
pub fn compute_half_step_energy(
    e0: f64,
    p0: f64,
    v_half: f64,
    v0: f64,
    mass: f64,
    dt: f64,
    heat_rate: f64,
) -> f64 {
    e0 - p0 * (v_half - v0) / mass + 0.5 * dt * heat_rate
}

/// [`compute_half_step_energy`] of four zones at once (one per lane), the same bits.
#[inline(always)]
pub(crate) fn compute_half_step_energy4(
    e0: F4,
    p0: F4,
    v_half: F4,
    v0: F4,
    mass: F4,
    dt: f64,
    heat_rate: F4,
) -> F4 {
    e0 - p0 * (v_half - v0) / mass + 0.5 * dt * heat_rate
}

/// Add the pressure corner forces `P n_k` (N per unit depth; in r–z, per radian and unit radius).
#[inline(always)]
pub fn add_pressure_forces(g: &ZoneGeom, p: f64, f: &mut [Vec2; 4]) {
    for (k, fk) in f.iter_mut().enumerate() {
        *fk += g.corner_normal(k) * p;
    }
}

/// [`add_pressure_forces`] of four zones at once (one per lane), the same bits.
#[inline(always)]
pub(crate) fn add_pressure_forces4(g: &ZoneGeom4, p: F4, f: &mut [V4; 4]) {
    for (k, fk) in f.iter_mut().enumerate() {
        *fk = *fk + g.corner_normal(k) * p;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::compute_zone_geometry;

    #[test]
    fn uniform_pressure_forces_balance_and_do_exact_pdv_work() {
        let x0 = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.1),
            Vec2::new(1.1, 1.0),
            Vec2::new(-0.1, 0.9),
        ];
        let u = [
            Vec2::new(0.3, -0.2),
            Vec2::new(-0.4, 0.1),
            Vec2::new(0.2, 0.5),
            Vec2::new(0.1, -0.3),
        ];
        let dt = 0.1;
        let xh = [0, 1, 2, 3].map(|k| x0[k] + u[k] * (0.5 * dt));
        let x1 = [0, 1, 2, 3].map(|k| x0[k] + u[k] * dt);
        let g = compute_zone_geometry(&xh, false);
        let mut f = [Vec2::ZERO; 4];
        add_pressure_forces(&g, 2.0, &mut f);
        let sum = f[0] + f[1] + f[2] + f[3];
        assert!(sum.length() < 1e-15);
        let work: f64 = (0..4).map(|k| f[k].dot(u[k]) * dt).sum();
        let da = compute_zone_geometry(&x1, false).area - compute_zone_geometry(&x0, false).area;
        assert!((work - 2.0 * da).abs() < 1e-15, "{work} vs {}", 2.0 * da);
    }

    /// [`compute_half_step_energy4`] is [`compute_half_step_energy`] lane by lane, bit for
    /// bit (values of mixed sizes and signs, whose rounding depends on the order).
    #[test]
    fn half_step_energy4_is_the_scalar_one_bit_for_bit() {
        let mut v = 0.37f64;
        let mut next = move || {
            v = (v * 3.7 + 0.123).fract();
            (v - 0.5) * 10f64.powi((v * 12.0) as i32 - 6)
        };
        for _ in 0..200 {
            let lanes: [[f64; 6]; 4] = std::array::from_fn(|_| std::array::from_fn(|_| next()));
            let f = |i: usize| F4(std::array::from_fn(|l| lanes[l][i]));
            let m = F4(std::array::from_fn(|l| lanes[l][4].abs() + 1e-3));
            let dt = next().abs();
            let e4 = compute_half_step_energy4(f(0), f(1), f(2), f(3), m, dt, f(5));
            for (l, a) in lanes.iter().enumerate() {
                let e = compute_half_step_energy(a[0], a[1], a[2], a[3], m.0[l], dt, a[5]);
                assert_eq!(e.to_bits(), e4.0[l].to_bits());
            }
        }
    }
}
