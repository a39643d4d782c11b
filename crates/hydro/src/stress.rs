//! Deviatoric stress → corner forces, and the zone's rate of deformation and spin
//! (theory.md phases 2 and 5).
//!
//! Velocity gradient of a zone from Green's theorem over its polygon with the corner
//! normals `n_k = ∂A/∂x_k` (Wilkins 1964, "Calculation of elastic-plastic flow", Methods
//! Comput. Phys. 3; the same discrete gradient as the compatible forces):
//! `L = (1/A) Σ_k u_k ⊗ n_k`, `D = sym L`, `W_xy = ½(∂u_x/∂y − ∂u_y/∂x)`. In r–z the hoop
//! component is `D_θθ = ū_r/r̄` with the zone-mean radial velocity and radius.
//! Both are evaluated with the step-mean velocity `ū = ½(u⁰ + u¹)` on the half-step
//! geometry and handed to the material as the increment's `d` and `spin`.
//!
//! Corner force of the in-plane deviatoric stress `s` (tension positive), compatible with
//! the gradient above: `F_k = −s·n_k` (the pressure part, `−σ = P·1`, is `P n_k`). In r–z (area-weighted momentum) the hoop term of
//! `ρ a_r = ∂σ_rr/∂r + ∂σ_rz/∂z + (σ_rr − σ_θθ)/r` adds `(s_rr − s_θθ) A_k / r̄` to the
//! radial force of corner `k` (area `A_k`); the pressure cancels from `σ_rr − σ_θθ`.
//! Limits: the hoop term uses the zone-centre radius, which is positive for every zone
//! (zones touch the axis only along an edge).
//!
//! The predictor's blocks of four zones ([`crate::lanes`]) use four-lane copies of the
//! gradient, the half-step deviator and the stress forces (`*4`, with [`S4`] the four-lane
//! [`Sym2`]) that do in each lane the scalar operations in the same order, the same bits
//! (the test `block_kernels_are_the_scalar_ones_bit_for_bit` compares them). A change to
//! one form must be made to both.

use material::Sym2;

use crate::geometry::{ZoneGeom, ZoneGeom4};
use crate::lanes::{F4, M4, V4};
use crate::vec2::Vec2;

/// Rate of deformation `D` (1/s, with the hoop `zz` in r–z) and in-plane spin `W_xy` (1/s)
/// of the zone with points `x` and point velocities `u`. The corner normals
/// `n_k = ½ rot₋₉₀(x_{k+1} − x_{k−1})` are those of [`ZoneGeom::corner_normal`].
#[inline(always)]
pub fn compute_velocity_gradient(x: &[Vec2; 4], u: &[Vec2; 4], rz: bool) -> (Sym2, f64) {
    let (mut lxx, mut lxy, mut lyx, mut lyy) = (0.0, 0.0, 0.0, 0.0);
    let mut a2 = 0.0;
    for k in 0..4 {
        let n = (x[(k + 1) & 3] - x[(k + 3) & 3]).rot_cw();
        lxx += u[k].x * n.x;
        lxy += u[k].x * n.y;
        lyx += u[k].y * n.x;
        lyy += u[k].y * n.y;
        a2 += x[k].cross(x[(k + 1) & 3]);
    }
    // Σ u ⊗ (2n) / (2A)
    let inv = 1.0 / a2;
    let (lxx, lxy, lyx, lyy) = (lxx * inv, lxy * inv, lyx * inv, lyy * inv);
    let zz = if rz {
        (u[0].x + u[1].x + u[2].x + u[3].x) / (x[0].x + x[1].x + x[2].x + x[3].x)
    } else {
        0.0
    };
    (
        Sym2::new(lxx, lyy, zz, 0.5 * (lxy + lyx)),
        0.5 * (lxy - lyx),
    )
}

/// The deviator at the half step for the predictor's corner forces (fix by the verification
/// helper, wip/verify): `s_½ = dev(R(W Δt/2) s⁰ Rᵀ + 2μ⁰ D'(u⁰) Δt/2)`, scaled back radially
/// onto the yield surface `√(3 J2) ≤ Y⁰` (μ⁰, Y⁰ of the start-of-step state), with `D`, `W`
/// from the start-of-step velocities `u0` on the half-step positions `x_half`.
///
/// Why: the pressure enters the forces at the half step (the predictor), but using the
/// start-of-step deviator `s⁰` there makes the shear part of the cycle the scheme
/// `u¹ = u⁰ + Δt a s⁰`, `s¹ = s⁰ − Δt b (u⁰ + u¹)/2`, whose amplification matrix has
/// determinant `1 + (ωΔt)²/2 > 1`: every elastic shear mode grows (a 20 m/s piston into an
/// elastic bar rang up to 155 m/s and ±6 GPa within 1.7 µs). With the half-step predictor the
/// determinant is exactly 1 and the scheme is stable for `ωΔt ≤ 2`, as for the pressure.
/// A zone with μ⁰ = 0 (failed, or a fluid) keeps `s⁰`.
#[inline(always)]
pub fn predict_half_step_deviator(
    x_half: &[Vec2; 4],
    u0: &[Vec2; 4],
    s0: &Sym2,
    mu0: f64,
    y0: f64,
    hdt: f64,
    rz: bool,
) -> Sym2 {
    if mu0.is_nan() || mu0 <= 0.0 {
        return *s0;
    }
    let (d, spin) = compute_velocity_gradient(x_half, u0, rz);
    let angle = spin * hdt;
    let s_rot = if angle == 0.0 { *s0 } else { s0.rotate(angle) };
    let s = (s_rot + d.dev() * (2.0 * mu0 * hdt)).dev();
    let eq = s.von_mises();
    if eq > y0 && eq > 0.0 {
        s * (y0.max(0.0) / eq)
    } else {
        s
    }
}

/// Add the deviatoric-stress corner forces `−s·n_k` (+ the r–z hoop term).
#[inline(always)]
pub fn add_stress_forces(g: &ZoneGeom, s: &Sym2, rz: bool, f: &mut [Vec2; 4]) {
    let hoop = if rz { (s.xx - s.zz) / g.center.x } else { 0.0 };
    for (k, fk) in f.iter_mut().enumerate() {
        let n = g.corner_normal(k);
        fk.x += hoop * g.corner_area(k) - (s.xx * n.x + s.xy * n.y);
        fk.y -= s.xy * n.x + s.yy * n.y;
    }
}

/// Four [`Sym2`] for the four zones of a block ([`crate::lanes`]), one component per lane
/// vector. Each operation is the [`Sym2`] one lane by lane, in the same order (the same
/// bits).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct S4 {
    pub xx: F4,
    pub yy: F4,
    pub zz: F4,
    pub xy: F4,
}

impl S4 {
    /// Lane `l` as a [`Sym2`].
    #[cfg(test)]
    pub fn get(&self, l: usize) -> Sym2 {
        Sym2::new(self.xx.0[l], self.yy.0[l], self.zz.0[l], self.xy.0[l])
    }

    /// Set lane `l` to `s`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, s: &Sym2) {
        (self.xx.0[l], self.yy.0[l], self.zz.0[l], self.xy.0[l]) = (s.xx, s.yy, s.zz, s.xy);
    }

    /// [`Sym2::dev`].
    #[inline(always)]
    fn dev(self) -> S4 {
        let m = (self.xx + self.yy + self.zz) / F4::splat(3.0);
        S4 {
            xx: self.xx - m,
            yy: self.yy - m,
            zz: self.zz - m,
            xy: self.xy,
        }
    }

    /// `self + o` as [`Sym2`]'s `Add`.
    #[inline(always)]
    fn add(self, o: S4) -> S4 {
        S4 {
            xx: self.xx + o.xx,
            yy: self.yy + o.yy,
            zz: self.zz + o.zz,
            xy: self.xy + o.xy,
        }
    }

    /// `self * a` as [`Sym2`]'s `Mul<f64>`, lane by lane.
    #[inline(always)]
    fn scale(self, a: F4) -> S4 {
        S4 {
            xx: self.xx * a,
            yy: self.yy * a,
            zz: self.zz * a,
            xy: self.xy * a,
        }
    }

    /// [`Sym2::von_mises`] (`√(3 J2)`, `J2 = ½ s:s` of the deviator `s`).
    #[inline(always)]
    fn von_mises(self) -> F4 {
        let s = self.dev();
        let ddot = s.xx * s.xx + s.yy * s.yy + s.zz * s.zz + 2.0 * s.xy * s.xy;
        (3.0 * (0.5 * ddot)).sqrt()
    }

    /// [`Sym2::rotate`] with the angle's sine and cosine given (lane by lane).
    #[inline(always)]
    fn rotate(self, s: F4, c: F4) -> S4 {
        let (a, b, d) = (self.xx, self.xy, self.yy);
        S4 {
            xx: c * c * a + 2.0 * c * s * b + s * s * d,
            yy: s * s * a - 2.0 * c * s * b + c * c * d,
            zz: self.zz,
            xy: (c * c - s * s) * b + c * s * (d - a),
        }
    }

    /// `if m { a } else { b }`, lane by lane.
    #[inline(always)]
    fn select(m: M4, a: S4, b: S4) -> S4 {
        S4 {
            xx: m.select(a.xx, b.xx),
            yy: m.select(a.yy, b.yy),
            zz: m.select(a.zz, b.zz),
            xy: m.select(a.xy, b.xy),
        }
    }
}

/// [`compute_velocity_gradient`] for the four zones of a block, one per lane (the same
/// operations in the same order: the same bits).
#[inline(always)]
pub(crate) fn compute_velocity_gradient4(x: &[V4; 4], u: &[V4; 4], rz: bool) -> (S4, F4) {
    let (mut lxx, mut lxy, mut lyx, mut lyy) = (F4::ZERO, F4::ZERO, F4::ZERO, F4::ZERO);
    let mut a2 = F4::ZERO;
    for k in 0..4 {
        let e = x[(k + 1) & 3] - x[(k + 3) & 3];
        // `rot_cw`: (y, −x).
        let (nx, ny) = (e.y, -e.x);
        lxx = lxx + u[k].x * nx;
        lxy = lxy + u[k].x * ny;
        lyx = lyx + u[k].y * nx;
        lyy = lyy + u[k].y * ny;
        a2 = a2 + x[k].cross(x[(k + 1) & 3]);
    }
    let inv = F4::splat(1.0) / a2;
    let (lxx, lxy, lyx, lyy) = (lxx * inv, lxy * inv, lyx * inv, lyy * inv);
    let zz = if rz {
        (u[0].x + u[1].x + u[2].x + u[3].x) / (x[0].x + x[1].x + x[2].x + x[3].x)
    } else {
        F4::ZERO
    };
    (
        S4 {
            xx: lxx,
            yy: lyy,
            zz,
            xy: 0.5 * (lxy + lyx),
        },
        0.5 * (lxy - lyx),
    )
}

/// [`predict_half_step_deviator`] for the four zones of a block, one per lane: the same
/// operations in the same order in each lane, its branches taken per lane by selection
/// (the sine and cosine of the rotation are the scalar [`f64::sin_cos`], called only for
/// the lanes that rotate), so the same bits.
#[inline(always)]
pub(crate) fn predict_half_step_deviator4(
    x_half: &[V4; 4],
    u0: &[V4; 4],
    s0: &S4,
    mu0: F4,
    y0: F4,
    hdt: f64,
    rz: bool,
) -> S4 {
    // The scalar test `mu0.is_nan() || mu0 <= 0.0`, negated.
    let active = mu0.gt(F4::ZERO);
    if !active.any() {
        return *s0;
    }
    let (d, spin) = compute_velocity_gradient4(x_half, u0, rz);
    let angle = spin * hdt;
    let (mut sn, mut cs) = (F4::ZERO, F4::splat(1.0));
    let mut rotates = M4::FALSE;
    for l in 0..4 {
        if active.get(l) && angle.0[l] != 0.0 {
            (sn.0[l], cs.0[l]) = angle.0[l].sin_cos();
            rotates.0[l] = u64::MAX;
        }
    }
    let s_rot = if rotates.any() {
        S4::select(rotates, s0.rotate(sn, cs), *s0)
    } else {
        *s0
    };
    let s = s_rot.add(d.dev().scale(2.0 * mu0 * hdt)).dev();
    let eq = s.von_mises();
    let scaled = eq.gt(y0).and(eq.gt(F4::ZERO));
    let s = S4::select(scaled, s.scale(y0.max(F4::ZERO) / eq), s);
    S4::select(active, s, *s0)
}

/// [`add_stress_forces`] for the four zones of a block, one per lane (the same bits).
#[inline(always)]
pub(crate) fn add_stress_forces4(g: &ZoneGeom4, s: &S4, rz: bool, f: &mut [V4; 4]) {
    let hoop = if rz {
        (s.xx - s.zz) / g.center.x
    } else {
        F4::ZERO
    };
    for (k, fk) in f.iter_mut().enumerate() {
        let n = g.corner_normal(k);
        let corner_area = 0.5 * (g.side_area[k] + g.side_area[(k + 3) & 3]);
        fk.x = fk.x + (hoop * corner_area - (s.xx * n.x + s.xy * n.y));
        fk.y = fk.y - (s.xy * n.x + s.yy * n.y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::compute_zone_geometry;

    fn quad() -> [Vec2; 4] {
        [
            Vec2::new(0.5, 0.1),
            Vec2::new(1.6, 0.3),
            Vec2::new(1.4, 1.2),
            Vec2::new(0.4, 1.0),
        ]
    }

    #[test]
    fn gradient_is_exact_for_linear_fields() {
        let x = quad();
        // u = (a x + b y, c x + d y)
        let (a, b, c, d) = (0.3, -1.1, 0.7, 0.2);
        let u = x.map(|p| Vec2::new(a * p.x + b * p.y, c * p.x + d * p.y));
        let (dd, w) = compute_velocity_gradient(&x, &u, false);
        assert!((dd.xx - a).abs() < 1e-14 && (dd.yy - d).abs() < 1e-14);
        assert!((dd.xy - 0.5 * (b + c)).abs() < 1e-14);
        assert!((w - 0.5 * (b - c)).abs() < 1e-14);
        assert_eq!(dd.zz, 0.0);
    }

    #[test]
    fn rigid_rotation_has_no_deformation_and_hoop_rate_is_ur_over_r() {
        let x = quad();
        let om = 2.5;
        let u = x.map(|p| Vec2::new(om * p.y, -om * p.x));
        let (dd, w) = compute_velocity_gradient(&x, &u, false);
        assert!(dd.xx.abs() < 1e-14 && dd.yy.abs() < 1e-14 && dd.xy.abs() < 1e-14);
        assert!((w - om).abs() < 1e-14);
        // Uniform radial expansion u_r = r: D = diag(1, 0, 1) in r–z.
        let u = x.map(|p| Vec2::new(p.x, 0.0));
        let (dd, _) = compute_velocity_gradient(&x, &u, true);
        assert!((dd.xx - 1.0).abs() < 1e-14 && dd.yy.abs() < 1e-14 && (dd.zz - 1.0).abs() < 1e-14);
    }

    #[test]
    fn stress_forces_balance_and_their_work_is_s_colon_d_times_area() {
        let x = quad();
        let g = compute_zone_geometry(&x, false);
        let s = Sym2::new(2.0, -1.5, -0.5, 0.8);
        let mut f = [Vec2::ZERO; 4];
        add_stress_forces(&g, &s, false, &mut f);
        assert!((f[0] + f[1] + f[2] + f[3]).length() < 1e-14);
        let u = [
            Vec2::new(0.1, 0.4),
            Vec2::new(-0.3, 0.2),
            Vec2::new(0.5, -0.1),
            Vec2::new(0.0, 0.3),
        ];
        let (d, _) = compute_velocity_gradient(&x, &u, false);
        // Power of the corner forces on the points = −(power into the zone) = −(−s:D A)…
        // with tension-positive stress the zone gains s:D A, the points lose it.
        let p: f64 = (0..4).map(|k| f[k].dot(u[k])).sum();
        assert!(
            (p + s.ddot(&d) * g.area).abs() < 1e-13,
            "{p} vs {}",
            -s.ddot(&d) * g.area
        );
    }

    /// The block kernels ([`predict_half_step_deviator4`], [`add_stress_forces4`]) give the
    /// same bits as the scalar ones zone by zone, over zones that compress, rotate, stand
    /// still or shear, with μ⁰ positive, zero or NaN, deviators inside and beyond the yield
    /// surface, a negative yield stress, and a zero deviator; planar and r–z.
    #[test]
    fn block_kernels_are_the_scalar_ones_bit_for_bit() {
        use crate::geometry::compute_zone_geometry4;
        let mut rng = crate::testing::Lcg(987654321);
        let mut rnd = move || rng.next();
        let (mut rotated, mut scaled, mut kept) = (0, 0, 0);
        for trial in 0..400 {
            let rz = trial % 2 == 1;
            let hdt = 1e-3 * (0.5 + rnd());
            let (mut x4, mut u4) = ([V4::ZERO; 4], [V4::ZERO; 4]);
            let (mut s0, mut mu0, mut y0) = (S4::default(), F4::ZERO, F4::ZERO);
            for l in 0..4 {
                let base = Vec2::new(0.5 + rnd(), rnd());
                let h = 0.1 + rnd();
                let x = crate::testing::jittered_square(base, h, || {
                    Vec2::new(rnd() - 0.5, rnd() - 0.5) * (0.3 * h)
                });
                let kind = (trial + l) % 4;
                let om = 50.0 * (rnd() - 0.5);
                let mut jitter = || Vec2::new(rnd() - 0.5, rnd() - 0.5) * 20.0;
                for k in 0..4 {
                    let v = match kind {
                        0 => x[k] * -30.0 + jitter(),
                        1 => Vec2::new(om * x[k].y, -om * x[k].x),
                        2 => Vec2::ZERO,
                        _ => jitter(),
                    };
                    x4[k].set(l, x[k]);
                    u4[k].set(l, v);
                }
                let mag = [0.0, 1e6, 1e8, 1e9][(trial / 2 + l) % 4];
                let dev = Sym2::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
                s0.set(l, &(dev.dev() * mag));
                mu0.0[l] = match (trial / 3 + l) % 6 {
                    0 => 0.0,
                    1 => f64::NAN,
                    _ => 2.6e10 * (0.5 + rnd()),
                };
                y0.0[l] = match (trial / 5 + l) % 5 {
                    0 => -1.0,
                    1 => 0.0,
                    _ => 3e8 * rnd(),
                };
            }
            let g4 = compute_zone_geometry4(&x4, rz);
            let s4 = predict_half_step_deviator4(&x4, &u4, &s0, mu0, y0, hdt, rz);
            let mut f4 = [V4::ZERO; 4];
            for (k, fk) in f4.iter_mut().enumerate() {
                *fk = V4 {
                    x: F4::splat(k as f64 - 1.5),
                    y: F4::splat(0.25 * k as f64),
                };
            }
            let f4_in = f4;
            add_stress_forces4(&g4, &s4, rz, &mut f4);
            for l in 0..4 {
                let x: [Vec2; 4] = std::array::from_fn(|k| x4[k].get(l));
                let u: [Vec2; 4] = std::array::from_fn(|k| u4[k].get(l));
                let s = predict_half_step_deviator(&x, &u, &s0.get(l), mu0.0[l], y0.0[l], hdt, rz);
                let b = s4.get(l);
                assert_eq!(
                    [s.xx, s.yy, s.zz, s.xy].map(f64::to_bits),
                    [b.xx, b.yy, b.zz, b.xy].map(f64::to_bits),
                    "trial {trial} lane {l}"
                );
                let g = compute_zone_geometry(&x, rz);
                let mut f: [Vec2; 4] = std::array::from_fn(|k| f4_in[k].get(l));
                add_stress_forces(&g, &s, rz, &mut f);
                for k in 0..4 {
                    let b = f4[k].get(l);
                    assert_eq!(
                        (f[k].x.to_bits(), f[k].y.to_bits()),
                        (b.x.to_bits(), b.y.to_bits()),
                        "trial {trial} lane {l} corner {k}"
                    );
                }
                let s0l = s0.get(l);
                if s == s0l {
                    kept += 1;
                } else if mu0.0[l] > 0.0 && compute_velocity_gradient(&x, &u, rz).1 != 0.0 {
                    rotated += 1;
                }
                // Scaled back onto the yield surface.
                if mu0.0[l] > 0.0 && y0.0[l] > 0.0 {
                    let eq = s.von_mises();
                    if (eq - y0.0[l]).abs() < 1e-9 * y0.0[l] {
                        scaled += 1;
                    }
                }
            }
        }
        // Each branch was taken in a good share of the lanes (the test is not vacuous).
        assert!(
            rotated > 400 && kept > 400 && scaled > 200,
            "{rotated} {kept} {scaled}"
        );
    }
}
