//! Microvoid nucleation, activation-rate form  [seed 4.38, 4.39; MODEL.md §6].
//!
//! `ξ̇_n = h/(1−ξ) · [exp(m1 (σ̄m − σn)/(k T)) − 1]` for `σ̄m > σn`, else 0 [4.38]
//! (Seaman et al. 1976 as modified by Perzyna 1986), with the nucleated total capped at ξ_nm
//! (number of available sites), and the threshold scaled with the current hardening [4.39]:
//! `σn = σn0 [C1 + C2 εp^n][1 + C3 ln(ε̇p/ε̇0)]/C1` (the rate factor is 1 for ε̇p ≤ ε̇0, as in
//! Johnson–Cook; no temperature factor, T being in the rate itself).
//!
//! Guards (documented in `docs/damage.md` §2): the exponent is capped at
//! [`MAX_EXPONENT`] (`e^50 ≈ 5·10²¹`: with any h the cap ξ_nm is then reached in far less
//! than a picosecond, so the cap changes nothing physical but keeps the rate finite), and
//! `T` is floored at [`T_FLOOR`] so that a zone cooled towards 0 K (the `energy_balance`
//! temperature can do this in expanding ejecta) does not divide by zero.

use crate::damage::{MatrixProps, Microdamage, VoidDrive, XI_MAX};
use crate::fastmath;
use crate::state::MaterialError;

/// Cap on the activation exponent `m1 (σ̄m − σn)/(kT)` (–).
pub const MAX_EXPONENT: f64 = 50.0;
/// Lowest temperature used in `kT` (K).
pub const T_FLOOR: f64 = 1.0;

/// Nucleation threshold σn (Pa) [4.39] from the zone's plastic strain and rate.
#[inline]
pub fn threshold(d: &Microdamage, m: &MatrixProps, drive: &VoidDrive) -> f64 {
    let eps = drive.plastic_strain.max(0.0);
    let hardening = if m.n == 0.0 {
        m.c1 + m.c2
    } else {
        m.c1 + m.c2 * eps.powf(m.n)
    };
    let ratio = drive.plastic_strain_rate / m.eps_dot0;
    let rate = if ratio > 1.0 {
        1.0 + m.c3 * ratio.ln()
    } else {
        1.0
    };
    d.sigma_n0 * hardening * rate / m.c1
}

/// Nucleation rate ξ̇_n (1/s) [4.38], before the ξ_nm cap; 0 unless σ̄m > σn.
#[inline]
pub fn rate(d: &Microdamage, xi: f64, sigma_m: f64, sigma_n: f64, temperature: f64) -> f64 {
    let excess = sigma_m - sigma_n;
    if excess.is_nan() || excess <= 0.0 || d.h == 0.0 {
        return 0.0;
    }
    let kt = d.boltzmann * temperature.max(T_FLOOR);
    let x = (d.m1 * excess / kt).min(MAX_EXPONENT);
    d.h / (1.0 - xi) * x.exp_m1()
}

/// ξ̇_n [4.38] and dξ̇_n/dξ along the aggregate stress σ̄m(ξ) = `sigma_m` (slope `ds`), the
/// activation formula continued below σn (negative there): the smooth law of a nucleating
/// sub-step, for the Rosenbrock integrator (`growth.rs`), which checks itself that the
/// sub-step stays above the threshold. The exponent cap holds (slope 0 at the cap).
#[inline]
pub(crate) fn rate_and_slope(
    d: &Microdamage,
    xi: f64,
    sigma_m: f64,
    ds: f64,
    sigma_n: f64,
    temperature: f64,
) -> (f64, f64) {
    if d.h == 0.0 {
        return (0.0, 0.0);
    }
    let kt = d.boltzmann * temperature.max(T_FLOOR);
    let a = d.m1 * (sigma_m - sigma_n) / kt;
    let g = d.h / (1.0 - xi);
    if a >= MAX_EXPONENT {
        let r = g * MAX_EXPONENT.exp_m1();
        return (r, r / (1.0 - xi));
    }
    let em1 = a.exp_m1();
    let r = g * em1;
    (r, r / (1.0 - xi) + g * (em1 + 1.0) * (d.m1 / kt) * ds)
}

/// Implicit nucleation increment over a sub-step `h` starting from void fraction `xi1`
/// (after the growth part of the sub-step): the `dn ≥ 0` with
/// `dn = min(h ξ̇_n(ξ1 + dn, σ̄m(ξ1 + dn)), cap_left)` — nucleated voids decompress the
/// matrix too, which lowers σ̄m and so the rate. `Φ(dn) = dn − min(h ξ̇_n, cap_left)` is
/// negative at 0 and non-negative at `cap_left`, so a bracketed secant/bisection
/// (Illinois), started from the explicit increment, finds the root; at most 100 iterations.
#[cfg(test)]
pub(crate) fn implicit_increment<F: Fn(f64) -> f64>(
    d: &Microdamage,
    xi1: f64,
    cap_left: f64,
    h: f64,
    sigma_n: f64,
    temperature: f64,
    sigma_of_xi: &F,
) -> Result<f64, MaterialError> {
    let f = |x: f64| (sigma_of_xi(x), f64::NAN);
    implicit_increment_slope(d, xi1, cap_left, h, sigma_n, temperature, &f)
}

/// [`implicit_increment`] with `sigma_of_xi` giving σ̄m and dσ̄m/dξ: the bracketed iteration
/// then takes Newton steps (`Φ' = 1 − h dξ̇_n/dξ`, from the slope) where they fall inside the
/// bracket, else the Illinois secant (always, where the slope is not finite). The same root
/// to the same tolerance in fewer evaluations of σ̄m (`docs/performance.md`, session 3).
pub(crate) fn implicit_increment_slope<F: Fn(f64) -> (f64, f64)>(
    d: &Microdamage,
    xi1: f64,
    cap_left: f64,
    h: f64,
    sigma_n: f64,
    temperature: f64,
    sigma_of_xi: &F,
) -> Result<f64, MaterialError> {
    let hi_max = cap_left.min(XI_MAX - xi1);
    if hi_max.is_nan() || hi_max <= 0.0 {
        return Ok(0.0);
    }
    // The activation factor incrementally from its value at dn = 0 (`fastmath`):
    // e^{a} − 1 = (e^{a0} − 1) + e^{a0} (e^{a − a0} − 1), a = m1(σ̄m − σn)/kT.
    let kt = d.boltzmann * temperature.max(T_FLOOR);
    let mut reference: Option<(f64, f64, f64)> = None; // (a0, e^{a0} − 1, e^{a0})
                                                       // Φ(dn) and Φ'(dn) (NaN where not smooth or not known: at the caps, without a slope)
    let mut phi = |dn: f64| -> Result<(f64, f64), MaterialError> {
        let x = xi1 + dn;
        let (s, ds) = sigma_of_xi(x);
        if !s.is_finite() {
            return Err(MaterialError::NonFinite {
                quantity: "mean stress (nucleation)",
                value: s,
            });
        }
        let excess = s - sigma_n;
        let (r, dr) = if excess.is_nan() || excess <= 0.0 || d.h == 0.0 {
            (0.0, 0.0)
        } else {
            let a = d.m1 * excess / kt;
            let (em1, capped) = match reference {
                Some((a0, m0, e0)) if a < MAX_EXPONENT && (a - a0).abs() <= fastmath::SMALL => {
                    (m0 + e0 * fastmath::exp_m1(a - a0), false)
                }
                _ => {
                    let capped = a >= MAX_EXPONENT;
                    let a = a.min(MAX_EXPONENT);
                    let m = a.exp_m1();
                    if !capped {
                        reference = Some((a, m, m + 1.0));
                    }
                    (m, capped)
                }
            };
            let g = d.h / (1.0 - x);
            let r = g * em1;
            // dr/dx = r/(1 − x) + g e^a (m1/kT) dσ̄m/dξ
            let dr = if capped {
                f64::NAN
            } else {
                r / (1.0 - x) + g * (em1 + 1.0) * (d.m1 / kt) * ds
            };
            (r, dr)
        };
        if h * r >= cap_left {
            Ok((dn - cap_left, 1.0))
        } else {
            Ok((dn - h * r, 1.0 - h * dr))
        }
    };
    let (f0, _) = phi(0.0)?;
    if f0 >= 0.0 {
        return Ok(0.0);
    }
    // Bracket from the explicit increment −Φ(0): usually Φ(−Φ(0)) ≥ 0 already (the rate
    // falls as the matrix decompresses) and the root is one step away.
    let x1 = (-f0).min(hi_max);
    let (g1, dg1) = phi(x1)?;
    let tol = 1e-12 * (xi1 + x1);
    if g1.abs() <= tol {
        return Ok(x1);
    }
    let (mut a, mut fa, mut b, mut fb) = if g1 > 0.0 {
        (0.0, f0, x1, g1)
    } else {
        let (f1, _) = phi(hi_max)?;
        if f1 <= 0.0 {
            return Ok(hi_max); // reaches the cap (or the growth stop) within the sub-step
        }
        (x1, g1, hi_max, f1)
    };
    // the last evaluated point, for the Newton candidate
    let (mut xl, mut fl, mut dfl) = (x1, g1, dg1);
    let mut side = 0i8;
    for _ in 0..100 {
        let newton = if dfl.is_finite() && dfl > 0.0 {
            xl - fl / dfl
        } else {
            f64::NAN
        };
        let c = if newton > a && newton < b {
            newton
        } else {
            let c = (a * fb - b * fa) / (fb - fa);
            if c > a && c < b {
                c
            } else {
                0.5 * (a + b)
            }
        };
        let (fc, dfc) = phi(c)?;
        if fc.abs() <= tol || (b - a) < tol {
            return Ok(c);
        }
        (xl, fl, dfl) = (c, fc, dfc);
        if fc < 0.0 {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    Ok(0.5 * (a + b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::damage::fixtures::*;
    use crate::damage::VoidState;

    /// The implicit increment solves its equation `dn = min(h ξ̇n(ξ1 + dn), cap)` with the
    /// direct rate (library exponential) to round-off, whether the matrix decompression
    /// changes the activation exponent a little or a lot, and at the exponent cap.
    #[test]
    fn implicit_increment_solves_its_equation() {
        let d = al1100();
        let (sigma_n, t) = (300e6, 300.0);
        let xi1 = 2e-4;
        for &(excess, k, h) in &[
            (5e7, 7e10, 1e-9),
            (3e8, 7e10, 1e-9),
            (3e8, 7e12, 1e-8),
            (2e9, 7e10, 1e-10),
            (1e8, 1e9, 1e-6),
        ] {
            let s0 = sigma_n + excess;
            let f = move |x: f64| s0 - k * (x - xi1);
            let cap = d.xi_nm;
            let dn = implicit_increment(&d, xi1, cap, h, sigma_n, t, &f).unwrap();
            let x = xi1 + dn;
            let target = (h * rate(&d, x, f(x), sigma_n, t)).min(cap);
            assert!(dn > 0.0);
            assert!(
                (dn - target).abs() <= 1e-10 * dn.max(1e-300),
                "excess {excess} K {k} h {h}: dn {dn} vs {target}"
            );
        }
    }

    /// With the closure's slope (Newton steps inside the bracket) the increment solves the
    /// same equation to round-off, on linear and on curved σ̄m(ξ), in no more evaluations of
    /// σ̄m than the secant iteration.
    #[test]
    fn implicit_increment_with_slope_solves_its_equation_in_fewer_evaluations() {
        let d = al1100();
        let (sigma_n, t) = (300e6, 300.0);
        let xi1 = 2e-4;
        let (mut calls_secant, mut calls_newton) = (0, 0);
        for &(excess, k, h, curv) in &[
            (5e7, 7e10, 1e-9, 0.0),
            (3e8, 7e10, 1e-9, 0.0),
            (3e8, 7e12, 1e-8, 0.0),
            (2e9, 7e10, 1e-10, 0.0),
            (1e8, 1e9, 1e-6, 0.0),
            (3e8, 7e12, 1e-8, 5e16),
            (1e9, 7e11, 1e-9, 1e15),
        ] {
            let s0 = sigma_n + excess;
            let f = move |x: f64| s0 - k * (x - xi1) - curv * (x - xi1) * (x - xi1);
            let df = move |x: f64| -k - 2.0 * curv * (x - xi1);
            let n = core::cell::Cell::new(0);
            let plain = |x: f64| {
                n.set(n.get() + 1);
                f(x)
            };
            let dn_s = implicit_increment(&d, xi1, d.xi_nm, h, sigma_n, t, &plain).unwrap();
            calls_secant += n.replace(0);
            let sloped = |x: f64| {
                n.set(n.get() + 1);
                (f(x), df(x))
            };
            let dn = implicit_increment_slope(&d, xi1, d.xi_nm, h, sigma_n, t, &sloped).unwrap();
            calls_newton += n.get();
            let x = xi1 + dn;
            let target = (h * rate(&d, x, f(x), sigma_n, t)).min(d.xi_nm);
            assert!(dn > 0.0);
            assert!(
                (dn - target).abs() <= 1e-10 * dn,
                "excess {excess} K {k} h {h}: dn {dn} vs {target}"
            );
            assert!((dn - dn_s).abs() <= 1e-10 * dn, "{dn} vs secant {dn_s}");
        }
        assert!(
            calls_newton <= calls_secant,
            "{calls_newton} evaluations with the slope, {calls_secant} without"
        );
    }

    #[test]
    fn threshold_scales_with_hardening_and_rate() {
        let d = al1100();
        let m = al1100_matrix();
        let base = threshold(&d, &m, &drive_at(300.0));
        assert_eq!(base, d.sigma_n0);
        let dr = VoidDrive {
            temperature: 300.0,
            plastic_strain: 0.5,
            plastic_strain_rate: 1e6,
        };
        let expect =
            d.sigma_n0 * (m.c1 + m.c2 * 0.5_f64.powf(m.n)) * (1.0 + m.c3 * 1e6_f64.ln()) / m.c1;
        assert!((threshold(&d, &m, &dr) - expect).abs() < 1e-6);
        // below the reference rate the rate factor is 1
        let slow = VoidDrive {
            plastic_strain_rate: 0.1,
            ..dr
        };
        assert!(threshold(&d, &m, &slow) < threshold(&d, &m, &dr));
    }

    #[test]
    fn rate_is_zero_at_and_below_threshold_and_the_closed_form_above() {
        let d = al1100();
        let sn = 300e6;
        assert_eq!(rate(&d, 1e-4, sn, sn, 300.0), 0.0);
        assert_eq!(rate(&d, 1e-4, sn - 1.0, sn, 300.0), 0.0);
        assert_eq!(rate(&d, 1e-4, -5e9, sn, 300.0), 0.0);
        let s = sn + 1e9;
        let expect = d.h / (1.0 - 1e-4) * ((d.m1 * 1e9 / (d.boltzmann * 300.0)).exp() - 1.0);
        assert!((rate(&d, 1e-4, s, sn, 300.0) - expect).abs() < 1e-12 * expect);
    }

    #[test]
    fn exponent_cap_keeps_the_rate_finite() {
        let d = al1100();
        for &t in &[300.0, 1.0, 0.0, -5.0] {
            let r = rate(&d, 0.1, 1e12, 300e6, t);
            assert!(r.is_finite() && r > 0.0);
            assert!((r - d.h / 0.9 * MAX_EXPONENT.exp_m1()).abs() < 1e-9 * r);
        }
    }

    #[test]
    fn nucleation_is_zero_below_threshold_through_advance() {
        let d = Microdamage { h: 1e6, ..al1100() };
        let m = al1100_matrix();
        let s = VoidState::initial(&d, 300.0);
        // tension below both σn and σG: nothing happens
        let out = d
            .advance(&m, &s, &drive_at(300.0), |_| 250e6, 1e-6)
            .unwrap();
        assert_eq!(out.nucleated, 0.0);
        assert_eq!(out.xi, d.xi0);
    }

    /// Mean stress above σn but below σG: only nucleation acts. With a constant σ̄m the
    /// nucleated fraction obeys dn/dt = h/(1−ξ0−n)·c, c = e^x − 1, whose solution is
    /// `(1−ξ0) − n... `: (1 − ξ0 − n)² = (1 − ξ0)² − 2 h c t, until it reaches ξ_nm.
    #[test]
    fn nucleation_follows_its_closed_form_and_stops_at_the_cap() {
        let d = Microdamage {
            h: 1e3,
            xi_nm: 2e-3,
            ..al1100()
        };
        let m = al1100_matrix();
        let sigma = 700e6; // above σn = 300 MPa, below σG(ξ0) ≈ 920 MPa
        assert!(sigma < d.growth_threshold(&m, d.xi0, 300.0));
        let c = (d.m1 * (sigma - d.sigma_n0) / (d.boltzmann * 300.0)).exp_m1();
        let mut s = VoidState::initial(&d, 300.0);
        let dt = 1e-7;
        let u0 = 1.0 - d.xi0;
        let mut t = 0.0;
        let mut worst: f64 = 0.0;
        for _ in 0..40 {
            s = d.advance(&m, &s, &drive_at(300.0), |_| sigma, dt).unwrap();
            t += dt;
            let exact = (u0 - (u0 * u0 - 2.0 * d.h * c * t).sqrt()).min(d.xi_nm);
            worst = worst.max((s.nucleated - exact).abs() / exact);
            assert!(s.nucleated <= d.xi_nm);
            assert!(
                (s.xi - d.xi0 - s.nucleated).abs() < 1e-15,
                "growth must stay rigid here"
            );
        }
        assert!(worst < 1e-3, "worst relative error {worst:.3e}");
        assert_eq!(s.nucleated, d.xi_nm, "the cap must be reached in this run");
    }
}
