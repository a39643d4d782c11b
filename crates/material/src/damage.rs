//! Microdamage: nucleation, hollow-sphere growth and coalescence of microvoids
//! [seed 4.38–4.83, 5.4; MODEL.md §6]. This file holds the parameters and the public API;
//! the physics lives in `nucleation.rs` [4.38, 4.39], `hollow_sphere.rs` [4.43–4.68],
//! `growth.rs` (the stiff local integrator of [4.69a/b, 4.70, 5.4]) and
//! `void_temperature.rs` [4.71–4.83]. Derivations and every reconstruction choice:
//! `docs/damage.md`.
//!
//! One call of [`Microdamage::advance`] moves one material point's void state over one
//! hydro step, with the aggregate mean stress supplied as a function of the end-of-step void
//! fraction (the matrix decompresses as voids open at fixed aggregate density), so that the
//! void update is implicit in ξ and never limits the outer time step.
//!
//! Conventions: SI; mean stress positive in tension; ξ the void volume fraction.

use crate::hollow_sphere::{self, ThresholdTable};
use crate::state::{require_in, require_non_negative, require_positive, MaterialError, ParamError};
use crate::{growth, nucleation, void_temperature};

/// Which void-growth law is integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GrowthModel {
    /// Full second-order Carroll–Holt equation with micro-inertia τ [4.68].
    Inertial,
    /// Chapter 5 simplification [5.4]: the τ terms dropped, first order.
    Viscous,
}

/// Factor in front of the growth threshold σG [4.59, 4.67] (**reconstructed**, MODEL.md §6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThresholdFactor {
    /// `2/3` — uniaxial convention, consistent with the Johnson–Cook constants (default).
    TwoThirds,
    /// `2/√3` — shear-yield convention, as the scan shows.
    TwoOverSqrt3,
}

/// What the voids of a failed point do (the seed fails the zone [4.37] and says no more;
/// a project choice, `docs/metal.md` step 7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FailedVoids {
    /// Frozen under expansion (the matrix stretches at zero aggregate pressure, its
    /// temperature following the stretched matrix's isentrope, down to the 1 K floor);
    /// closed freely under compression down to the reference matrix density (default).
    #[default]
    Frozen,
    /// A gap: ξ takes the fraction that puts the matrix at its zero-pressure density at the
    /// step's energy, opening under expansion and closing under compression; also in the
    /// trial pressure of the hydrocode's predictor.
    Gap,
}

/// How the viscous void solve integrates within a hydro step (a project choice, not in the
/// seed: `docs/metal.md` step 4, `growth.rs`). The inertial law always uses
/// [`VoidIntegrator::BackwardEuler`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VoidIntegrator {
    /// Backward-Euler sub-steps with second-order corrections (trapezoid, the stiff
    /// exponential, Richardson), the step size controlled on the backward-Euler error
    /// estimate (default; the sessions 1–4 integrator).
    #[default]
    BackwardEuler,
    /// The ROS34PW2 Rosenbrock method (Rang & Angermann 2005: four stages, order 3,
    /// L-stable, an embedded order-2 solution for the error estimate) on the smooth law of
    /// the sub-step's regime; a sub-step that leaves its regime (rigid band, nucleation
    /// threshold, a bound, the nucleation cap) is taken by the backward-Euler path instead.
    Ros34pw2,
}

/// Microdamage parameters (Table 6.2 of the seed for Al 1100).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microdamage {
    /// Initial void fraction ξ0 (–).
    pub xi0: f64,
    /// Critical (fracture) void fraction ξF (–).
    pub xi_f: f64,
    /// Cap on the nucleated void fraction ξ_nm (–).
    pub xi_nm: f64,
    /// Initial void radius a0 (m).
    pub a0: f64,
    /// Nucleation rate constant h (1/s).
    pub h: f64,
    /// Nucleation threshold σn0 (Pa), a tensile mean stress (positive).
    pub sigma_n0: f64,
    /// Nucleation activation volume m1 (m³).
    pub m1: f64,
    /// Boltzmann constant k (J/K).
    pub boltzmann: f64,
    /// Coalescence constant φ (–) in `e^{φξ}` [4.69].
    pub phi: f64,
    /// Position `r̂ = a + q (b − a)` in the shell where the void-wall temperature is taken, 0 < q < 1 [4.51].
    pub q_wall: f64,
    /// Growth law.
    pub growth: GrowthModel,
    /// Threshold factor option.
    pub threshold_factor: ThresholdFactor,
    /// What a failed point's voids do.
    pub failed_voids: FailedVoids,
    /// The viscous void solve's integrator.
    pub void_integrator: VoidIntegrator,
}

/// Largest void fraction the integrator evolves to (–). The hollow sphere degenerates as
/// ξ → 1 (F → 0, σG → 0: finite-time blow-up); the zone has failed long before (ξF ≤ 0.3
/// typically), so growth is stopped here and ξF must lie below it.
pub const XI_MAX: f64 = 0.99;

/// Compaction floor as a fraction of ξ0: ξ never goes below `XI_FLOOR_RATIO·ξ0`. There the
/// logarithmic wall strain is `(2/3)·ln(1000) ≈ 4.6`, far beyond any Johnson–Cook
/// calibration; the void is treated as closed (its rate set to zero).
pub const XI_FLOOR_RATIO: f64 = 1e-3;

/// The void state of one material point, carried from step to step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoidState {
    /// Void volume fraction ξ (–).
    pub xi: f64,
    /// Hollow-sphere growth rate ξ̇_g (1/s) at the end of the step: the state variable of the
    /// inertial law (0 after a rigid step). The nucleation rate is not included; the total
    /// rate over a step is `(xi_new − xi_old)/dt`.
    pub xi_dot: f64,
    /// Void fraction nucleated so far (–), ≤ ξ_nm.
    pub nucleated: f64,
    /// Void-wall temperature T̂ (K) [4.81]; never below the zone temperature.
    pub t_void: f64,
}

impl VoidState {
    /// Voids at rest at ξ0, nothing nucleated, T̂ = `t` (K).
    pub fn initial(d: &Microdamage, t: f64) -> Self {
        VoidState {
            xi: d.xi0,
            xi_dot: 0.0,
            nucleated: 0.0,
            t_void: t,
        }
    }
}

/// Matrix properties the void model needs (the Johnson–Cook, viscosity and thermal
/// constants of the metal, passed by value so that this module owns none of them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MatrixProps {
    /// JC initial yield stress C1 (Pa).
    pub c1: f64,
    /// JC hardening modulus C2 (Pa).
    pub c2: f64,
    /// JC strain-rate coefficient C3 (–) (nucleation threshold only [4.39]).
    pub c3: f64,
    /// JC hardening exponent n (–).
    pub n: f64,
    /// Thermal-softening exponent β (–) in `fT = 1 − ((T̂−T0)/(Tm0−T0))^β`.
    pub beta: f64,
    /// Reference plastic strain rate ε̇0 (1/s).
    pub eps_dot0: f64,
    /// Room temperature T0 (K).
    pub t0: f64,
    /// Zero-strain melt temperature Tm0 (K) (the void model is used in tension, where Tm = Tm0).
    pub tm0: f64,
    /// Matrix viscosity at T0, η0 (Pa·s).
    pub eta0: f64,
    /// Matrix viscosity at melt, ηm (Pa·s).
    pub eta_m: f64,
    /// Specific heat Cv (J/(kg·K)).
    pub cv: f64,
    /// Fraction ω of plastic work turned into heat (–).
    pub omega: f64,
    /// Solid-matrix density ρs0 (kg/m³), for τ and the wall heating.
    pub rho_s0: f64,
}

/// The zone quantities that drive the void model over one step (held fixed in the step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoidDrive {
    /// Zone (matrix) temperature T (K), in the nucleation rate and as T̂'s lower bound.
    pub temperature: f64,
    /// Zone equivalent plastic strain εp (–), in the nucleation threshold [4.39].
    pub plastic_strain: f64,
    /// Zone equivalent plastic strain rate ε̇p (1/s), in the nucleation threshold [4.39].
    pub plastic_strain_rate: f64,
}

impl Microdamage {
    /// Validate every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        require_in("xi0", self.xi0, f64::MIN_POSITIVE, 1.0)?;
        if self.xi0 >= 1.0 {
            return Err(ParamError::new(
                "xi0",
                format!("must be < 1, got {}", self.xi0),
            ));
        }
        if !(self.xi_f.is_finite() && self.xi_f > 0.0 && self.xi_f < 1.0) {
            return Err(ParamError::new(
                "xi_f",
                format!("must lie in (0, 1), got {}", self.xi_f),
            ));
        }
        if self.xi0 >= self.xi_f {
            return Err(ParamError::new(
                "xi0",
                format!(
                    "initial void fraction {} must be below the critical xi_f = {}",
                    self.xi0, self.xi_f
                ),
            ));
        }
        if self.xi_f >= XI_MAX {
            return Err(ParamError::new(
                "xi_f",
                format!(
                    "must be below {XI_MAX}, where void growth is stopped, got {}",
                    self.xi_f
                ),
            ));
        }
        if !(self.xi_nm.is_finite() && self.xi_nm > 0.0 && self.xi_nm < 1.0) {
            return Err(ParamError::new(
                "xi_nm",
                format!("must lie in (0, 1), got {}", self.xi_nm),
            ));
        }
        require_positive("a0", self.a0)?;
        require_non_negative("h", self.h)?;
        if !(self.sigma_n0.is_finite() && self.sigma_n0 > 0.0) {
            return Err(ParamError::new(
                "sigma_n0",
                format!(
                    "must be a positive tensile mean stress (the seed prints -300 MPa for tension; enter 300 MPa), got {}",
                    self.sigma_n0
                ),
            ));
        }
        require_positive("m1", self.m1)?;
        require_positive("boltzmann", self.boltzmann)?;
        require_non_negative("phi", self.phi)?;
        if !(self.q_wall.is_finite() && self.q_wall > 0.0 && self.q_wall < 1.0) {
            return Err(ParamError::new(
                "q_wall",
                format!("must lie strictly between 0 and 1, got {}", self.q_wall),
            ));
        }
        Ok(())
    }

    /// Lowest void fraction reached in compaction, `XI_FLOOR_RATIO·ξ0`.
    #[inline]
    pub fn xi_floor(&self) -> f64 {
        XI_FLOOR_RATIO * self.xi0
    }

    /// Growth threshold σG (Pa) [4.59, 4.67] at void fraction ξ and void-wall temperature
    /// T̂ (K): `σG = f (1−ξ)[C1 ln(1/ξ) + C2 I(ξ)] fT(T̂)`; 0 at and above ξ = 1.
    pub fn growth_threshold(&self, m: &MatrixProps, xi: f64, t_void: f64) -> f64 {
        let table = hollow_sphere::cached_table(m.n, self.xi0);
        self.growth_threshold_with_table(&table, m, xi, t_void)
    }

    /// [`Microdamage::growth_threshold`] with an explicitly held table (built by
    /// `ThresholdTable::new(m.n, self.xi0)`).
    pub fn growth_threshold_with_table(
        &self,
        table: &ThresholdTable,
        m: &MatrixProps,
        xi: f64,
        t_void: f64,
    ) -> f64 {
        if xi >= 1.0 {
            return 0.0;
        }
        let xi = xi.max(f64::MIN_POSITIVE);
        let f_t = void_temperature::thermal_factor(m, t_void);
        hollow_sphere::threshold_and_slope(self.threshold_factor, m.c1, m.c2, table, xi, f_t).0
    }

    /// A cheap lower bound on the growth threshold σG(ξ, T̂) (Pa), with no table look-up, no
    /// power and no logarithm: `f fT_lb (1−ξ) C1 L_lb ≤ σG`, where the hardening integral is
    /// dropped (`C2 I ≥ 0`), `L_lb ≤ ln(1/ξ)` comes from the exponent and mantissa bits of ξ
    /// (`ln(1/ξ) = −e ln 2 − ln m`, `ln m ≤ x − x²/2 + x³/3`, `x = m − 1 ∈ [0, 1)`) and
    /// `fT_lb ≤ fT = 1 − s^β` from `s^β ≤ s` (β ≥ 1) or the tangent `s^β ≤ 1 − β(1 − s)`
    /// (β < 1). Typically 2–6 % below σG at small ξ. 0 for ξ outside (0, 1).
    pub fn growth_threshold_lower_bound(&self, m: &MatrixProps, xi: f64, t_void: f64) -> f64 {
        if !(xi > f64::MIN_POSITIVE && xi < 1.0) {
            return 0.0;
        }
        let bits = xi.to_bits();
        let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
        let x = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000) - 1.0;
        let ln_m_ub = x * (1.0 - x * (0.5 - x / 3.0));
        let l_lb = (-(e as f64) * core::f64::consts::LN_2 - ln_m_ub).max(0.0);
        let s = (t_void - m.t0) / (m.tm0 - m.t0);
        let f_t_lb = if s <= 0.0 {
            1.0
        } else if s >= 1.0 {
            0.0
        } else {
            m.beta.min(1.0) * (1.0 - s)
        };
        self.threshold_factor.value() * f_t_lb * (1.0 - xi) * m.c1 * l_lb
    }

    /// True when [`Microdamage::advance`] certainly leaves this void state unchanged: the void
    /// is at rest (the viscous law has no rate state), inside the rigid band
    /// `|σ̄m| ≤ σG` by the cheap [`Microdamage::growth_threshold_lower_bound`] (with a 1e-9
    /// relative margin for the round-off of the exact test), and not nucleating
    /// (`σ̄m ≤ σn0 ≤ σn`, or `σ̄m ≤ σn` computed exactly, or no sites left). The inputs must
    /// be finite and in range (ξ in `[ξ_floor, ξ_max]`, nucleated in `[0, ξ_nm]`), else false
    /// (the full update then reports or clamps them). `sigma_m` is σ̄m at ξ = `s.xi`.
    /// Then `advance` would return `s` with `xi_dot = 0` and `t_void = max(T̂, T)`.
    pub fn certainly_rigid(
        &self,
        m: &MatrixProps,
        s: &VoidState,
        drive: &VoidDrive,
        sigma_m: f64,
    ) -> bool {
        self.rigid_check(m, s, drive, sigma_m).0
    }

    /// [`Microdamage::certainly_rigid`], also returning the nucleation threshold σn (Pa) when
    /// it was computed (NaN otherwise), for the void solve that follows a negative answer.
    #[inline]
    pub(crate) fn rigid_check(
        &self,
        m: &MatrixProps,
        s: &VoidState,
        drive: &VoidDrive,
        sigma_m: f64,
    ) -> (bool, f64) {
        let finite = (s.xi
            + s.xi_dot
            + s.nucleated
            + s.t_void
            + drive.temperature
            + drive.plastic_strain
            + drive.plastic_strain_rate
            + sigma_m)
            .is_finite();
        if !finite
            || (self.growth == GrowthModel::Inertial && s.xi_dot != 0.0)
            || s.xi < self.xi_floor()
            || s.xi > XI_MAX
            || !(0.0..=self.xi_nm).contains(&s.nucleated)
        {
            return (false, f64::NAN);
        }
        let t_hat = s.t_void.max(drive.temperature);
        let sg_lb = self.growth_threshold_lower_bound(m, s.xi, t_hat);
        if sigma_m.abs() > sg_lb - 1e-9 * (sg_lb + sigma_m.abs()) {
            return (false, f64::NAN);
        }
        if self.h == 0.0 || s.nucleated >= self.xi_nm || s.xi >= XI_MAX || sigma_m <= self.sigma_n0
        {
            return (true, f64::NAN);
        }
        let sigma_n = nucleation::threshold(self, m, drive);
        (sigma_m <= sigma_n, sigma_n)
    }

    /// Nucleation rate ξ̇_n (1/s) [4.38] at void fraction ξ and aggregate tensile mean stress
    /// σ̄m (Pa), before the cap ξ_nm (which [`Microdamage::advance`] applies to the total).
    pub fn nucleation_rate(
        &self,
        m: &MatrixProps,
        xi: f64,
        sigma_m: f64,
        drive: &VoidDrive,
    ) -> f64 {
        let sigma_n = nucleation::threshold(self, m, drive);
        nucleation::rate(self, xi, sigma_m, sigma_n, drive.temperature)
    }

    /// Advance the void state over `dt` (s): nucleation [4.38], hollow-sphere growth or
    /// compaction [4.69a/b] (inertial, or viscous [5.4]) and the void-wall temperature [4.81].
    ///
    /// `mean_stress_of_xi(ξ)` returns the aggregate tensile mean stress σ̄m (Pa) if the void
    /// fraction at the end of the step were ξ (the caller has already applied the step's
    /// deformation). The update is implicit in ξ and sub-stepped with its own error control,
    /// so it never limits `dt`. Errors: a non-finite σ̄m or input (`NonFinite`), a negative
    /// `dt` (`BadIncrement`), a local solve that fails (`NoConvergence`, not expected).
    pub fn advance<F: Fn(f64) -> f64>(
        &self,
        m: &MatrixProps,
        s: &VoidState,
        drive: &VoidDrive,
        mean_stress_of_xi: F,
        dt: f64,
    ) -> Result<VoidState, MaterialError> {
        let table = hollow_sphere::cached_table(m.n, self.xi0);
        growth::advance(
            self,
            &table,
            m,
            s,
            drive,
            &mean_stress_of_xi,
            dt,
            growth::Control::Adaptive(growth::RTOL),
        )
    }

    /// [`Microdamage::advance`] with a closure that returns σ̄m(ξ) **and** its slope
    /// dσ̄m/dξ (Pa): the growth solve's Newton iteration then needs one closure call per
    /// iterate (with [`Microdamage::advance`] the slope costs a second call, by a forward
    /// difference). The metal passes the analytic slope of its EOS.
    pub fn advance_with_slope<F: Fn(f64) -> (f64, f64)>(
        &self,
        m: &MatrixProps,
        s: &VoidState,
        drive: &VoidDrive,
        mean_stress_and_slope: F,
        dt: f64,
    ) -> Result<VoidState, MaterialError> {
        let table = hollow_sphere::cached_table(m.n, self.xi0);
        growth::advance_slope(
            self,
            &table,
            m,
            s,
            drive,
            &mean_stress_and_slope,
            dt,
            growth::Control::Adaptive(growth::RTOL),
        )
    }

    /// [`Microdamage::advance`] with an explicitly held table (no thread-local look-up).
    #[allow(clippy::too_many_arguments)]
    pub fn advance_with_table<F: Fn(f64) -> f64>(
        &self,
        table: &ThresholdTable,
        m: &MatrixProps,
        s: &VoidState,
        drive: &VoidDrive,
        mean_stress_of_xi: F,
        dt: f64,
    ) -> Result<VoidState, MaterialError> {
        growth::advance(
            self,
            table,
            m,
            s,
            drive,
            &mean_stress_of_xi,
            dt,
            growth::Control::Adaptive(growth::RTOL),
        )
    }
}

impl MatrixProps {
    /// Validate the matrix constants the void model uses.
    pub fn validate(&self) -> Result<(), ParamError> {
        require_positive("c1", self.c1)?;
        require_non_negative("c2", self.c2)?;
        require_non_negative("c3", self.c3)?;
        require_in("n", self.n, 0.0, hollow_sphere::N_MAX)?;
        require_positive("beta", self.beta)?;
        require_positive("eps_dot0", self.eps_dot0)?;
        require_positive("t0", self.t0)?;
        require_positive("tm0", self.tm0)?;
        if self.tm0 <= self.t0 {
            return Err(ParamError::new(
                "tm0",
                format!(
                    "melt temperature {} K must exceed t0 = {} K",
                    self.tm0, self.t0
                ),
            ));
        }
        require_positive("eta0", self.eta0)?;
        require_positive("eta_m", self.eta_m)?;
        require_positive("cv", self.cv)?;
        require_in("omega", self.omega, 0.0, 1.0)?;
        require_positive("rho_s0", self.rho_s0)?;
        Ok(())
    }
}

/// Test fixtures: Al 1100 after seed Table 6.2, with the exponents the scan lost chosen as
/// documented in `docs/damage.md` §8. Tests that must not depend on disputed values set
/// their own.
#[cfg(test)]
pub(crate) mod fixtures {
    use super::*;

    /// Al 1100 microdamage constants (Table 6.2; ? = exponent lost in the scan).
    pub fn al1100() -> Microdamage {
        Microdamage {
            xi0: 1e-4,       // "10^?"; text: 1e-4 – 1e-3 (Curran et al. 1987); lower end
            xi_f: 0.3,       // Table 6.2
            xi_nm: 5e-3,     // "5x10^?": chosen between ξ0 and ξF
            a0: 1e-6,        // "10^? cm"; text: 1e-4 cm
            h: 75.4,         // "7.54x10^? 1/s": 7.54e1 chosen (see docs/damage.md §8)
            sigma_n0: 300e6, // Table 6.2 (printed -300 MPa: tension)
            m1: 10.3e-30,    // "10.3x10^? m^3": 1.03e-29 makes m1·Δσ/kT ~ 2.5 at 1 GPa, 300 K
            boltzmann: 1.38e-23,
            phi: 20.0,   // Table 6.2
            q_wall: 0.1, // not in Table 6.2: project choice "near the wall" [4.51]
            growth: GrowthModel::Viscous,
            threshold_factor: ThresholdFactor::TwoThirds,
            failed_voids: FailedVoids::Frozen,
            void_integrator: VoidIntegrator::BackwardEuler,
        }
    }

    /// Al 1100 matrix constants (Table 6.2; η after Fig. 4.1: 1e3 and 1e-3 Pa·s).
    pub fn al1100_matrix() -> MatrixProps {
        MatrixProps {
            c1: 150e6,
            c2: 170e6,
            c3: 0.015,
            n: 0.34,
            beta: 1.03,
            eps_dot0: 1.0,
            t0: 300.0,
            tm0: 923.0,
            eta0: 1e3,
            eta_m: 1e-3,
            cv: 875.0,
            omega: 0.9,
            rho_s0: 2770.0,
        }
    }

    pub fn drive_at(t: f64) -> VoidDrive {
        VoidDrive {
            temperature: t,
            plastic_strain: 0.0,
            plastic_strain_rate: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::*;
    use super::*;

    #[test]
    fn al1100_fixture_is_valid() {
        al1100().validate().unwrap();
        al1100_matrix().validate().unwrap();
    }

    #[test]
    fn validation_names_the_parameter() {
        let ok = al1100();
        let cases: Vec<(Microdamage, &str)> = vec![
            (Microdamage { xi0: 0.3, ..ok }, "xi0"),
            (Microdamage { xi0: 0.5, ..ok }, "xi0"),
            (Microdamage { xi0: 0.0, ..ok }, "xi0"),
            (
                Microdamage {
                    xi0: f64::NAN,
                    ..ok
                },
                "xi0",
            ),
            (Microdamage { xi_f: 1.0, ..ok }, "xi_f"),
            (Microdamage { xi_f: 0.995, ..ok }, "xi_f"),
            (Microdamage { xi_nm: 0.0, ..ok }, "xi_nm"),
            (Microdamage { a0: 0.0, ..ok }, "a0"),
            (Microdamage { h: -1.0, ..ok }, "h"),
            (
                Microdamage {
                    sigma_n0: -300e6,
                    ..ok
                },
                "sigma_n0",
            ),
            (Microdamage { m1: 0.0, ..ok }, "m1"),
            (
                Microdamage {
                    boltzmann: f64::INFINITY,
                    ..ok
                },
                "boltzmann",
            ),
            (Microdamage { phi: -1.0, ..ok }, "phi"),
            (Microdamage { q_wall: 0.0, ..ok }, "q_wall"),
            (Microdamage { q_wall: 1.0, ..ok }, "q_wall"),
        ];
        for (d, name) in cases {
            let e = d.validate().expect_err(name);
            assert_eq!(e.name, name, "{e}");
        }
        let m = al1100_matrix();
        for (mm, name) in [
            (MatrixProps { c1: 0.0, ..m }, "c1"),
            (MatrixProps { n: -0.1, ..m }, "n"),
            (MatrixProps { tm0: 200.0, ..m }, "tm0"),
            (MatrixProps { eta_m: 0.0, ..m }, "eta_m"),
            (MatrixProps { omega: 1.5, ..m }, "omega"),
            (MatrixProps { rho_s0: -1.0, ..m }, "rho_s0"),
        ] {
            assert_eq!(mm.validate().unwrap_err().name, name);
        }
    }

    /// The cheap bound lies below σG everywhere (both factors, β above and below 1, ξ from
    /// the floor to ξ_max, T̂ from below room to above melt) and within 3 % of it at ξ0 and
    /// room temperature, where a point at rest sits (away from ξ0 the dropped hardening
    /// integral C2·I grows quickly: 10 % at 1.05 ξ0).
    #[test]
    fn threshold_lower_bound_is_below_and_near_the_threshold() {
        for factor in [ThresholdFactor::TwoThirds, ThresholdFactor::TwoOverSqrt3] {
            for beta in [0.5, 1.03, 2.0] {
                let d = Microdamage {
                    threshold_factor: factor,
                    ..al1100()
                };
                let m = MatrixProps {
                    beta,
                    ..al1100_matrix()
                };
                let mut lx = d.xi_floor().ln();
                while lx < crate::damage::XI_MAX.ln() {
                    let xi = lx.exp();
                    for t in [200.0, 300.0, 300.5, 450.0, 700.0, 922.0, 923.0, 1000.0] {
                        let sg = d.growth_threshold(&m, xi, t);
                        let lb = d.growth_threshold_lower_bound(&m, xi, t);
                        assert!(lb >= 0.0 && lb <= sg, "xi {xi} T {t}: {lb} > {sg}");
                    }
                    lx += 0.01;
                }
                // at rest at ξ0 (I = 0: only the ln bound is lost) it is within 3 %
                for t in [200.0, 300.0] {
                    let sg = d.growth_threshold(&m, d.xi0, t);
                    let lb = d.growth_threshold_lower_bound(&m, d.xi0, t);
                    assert!(lb <= sg && lb >= 0.97 * sg, "at xi0: {lb} vs {sg}");
                }
                assert_eq!(d.growth_threshold_lower_bound(&m, 1.0, 300.0), 0.0);
                assert_eq!(d.growth_threshold_lower_bound(&m, 0.0, 300.0), 0.0);
            }
        }
    }

    mod prop {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(300))]
            /// Whenever `certainly_rigid` holds, `advance` returns the void state unchanged
            /// (ξ, nucleated; ξ̇ = 0; T̂ = max(T̂, T)).
            #[test]
            fn certainly_rigid_means_advance_changes_nothing(
                inertial in any::<bool>(),
                two_over_sqrt3 in any::<bool>(),
                lxi_rel in -2.9f64..3.0,
                n_frac in 0.0f64..1.2,
                sigma in -3e9f64..3e9,
                t_zone in 250.0f64..1000.0,
                dt_hat in 0.0f64..300.0,
                strain in 0.0f64..1.0,
                lrate in -2.0f64..7.0,
                moving in any::<bool>(),
                ldt in -12.0f64..-6.0,
            ) {
                let d = Microdamage {
                    growth: if inertial { GrowthModel::Inertial } else { GrowthModel::Viscous },
                    threshold_factor: if two_over_sqrt3 { ThresholdFactor::TwoOverSqrt3 } else { ThresholdFactor::TwoThirds },
                    ..al1100()
                };
                let m = al1100_matrix();
                let s = VoidState {
                    xi: (d.xi0 * 10f64.powf(lxi_rel)).clamp(d.xi_floor(), 0.29),
                    xi_dot: if moving { 1e3 } else { 0.0 },
                    nucleated: n_frac * d.xi_nm,
                    t_void: t_zone + dt_hat,
                };
                let drive = VoidDrive { temperature: t_zone, plastic_strain: strain, plastic_strain_rate: 10f64.powf(lrate) };
                if d.certainly_rigid(&m, &s, &drive, sigma) {
                    let out = d.advance(&m, &s, &drive, |_| sigma, 10f64.powf(ldt)).unwrap();
                    prop_assert_eq!(out.xi, s.xi);
                    prop_assert_eq!(out.nucleated, s.nucleated);
                    prop_assert_eq!(out.xi_dot, 0.0);
                    prop_assert_eq!(out.t_void, s.t_void.max(t_zone));
                }
            }
        }
    }

    #[test]
    fn threshold_via_public_api_matches_table() {
        let d = al1100();
        let m = al1100_matrix();
        let t = ThresholdTable::new(m.n, d.xi0).unwrap();
        for &xi in &[1e-4, 2e-3, 0.2] {
            let a = d.growth_threshold(&m, xi, 500.0);
            let b = d.growth_threshold_with_table(&t, &m, xi, 500.0);
            assert_eq!(a, b);
        }
        assert_eq!(d.growth_threshold(&m, 1.0, 300.0), 0.0);
        // advance with the cached and with an explicitly held table agree exactly
        let s = VoidState::initial(&d, 300.0);
        let drive = drive_at(300.0);
        let f = |xi: f64| 1.5e9 - 78.6e9 * (xi - 1e-4);
        let a = d.advance(&m, &s, &drive, f, 1e-9).unwrap();
        let b = d.advance_with_table(&t, &m, &s, &drive, f, 1e-9).unwrap();
        assert_eq!(a, b);
        assert!(a.xi > d.xi0);
        // at melt the threshold vanishes (fT = 0)
        assert_eq!(d.growth_threshold(&m, 1e-3, 923.0), 0.0);
    }
}
