//! Johnson–Holmquist (JH-2) model for brittle materials, used for the soda-lime glass
//! projectile (MODEL.md §9) [Johnson & Holmquist 1994, "An improved computational constitutive
//! model for brittle materials", AIP Conf. Proc. 309, 981–984; float-glass constants Holmquist,
//! Johnson, Lopatin, Grady & Hertel 1995, 15th Int. Symp. Ballistics]. The seed ran Autodyn's
//! built-in JH-2 with its library glass and Taylor et al. (1999); this is an open implementation
//! of the same published model, constants in `data/materials/soda_lime_glass.toml`.
//!
//! Normalised quantities: `σ* = σ/σ_HEL`, `P* = P/P_HEL`, `T* = T/P_HEL`,
//! `σ_HEL = 1.5 (HEL − P_HEL)` (the von Mises stress at the HEL in uniaxial strain),
//! `ε̇* = ε̇/ε̇0`.
//!
//! - **EOS** (polynomial, no energy dependence), `μ = ρ/ρ0 − 1`:
//!   compression `P = K1 μ + K2 μ² + K3 μ³ + ΔP`; tension `P = K1 μ + ΔP`, limited below at
//!   `−T (1 − D)` (intact: −T, fully fractured: 0 — no tension).
//! - **Strength**: intact `σi* = A (P* + T*)^N (1 + C ln ε̇*)`, fractured
//!   `σf* = B (P*)^M (1 + C ln ε̇*) ≤ σ*fmax`, current `σ* = σi* − D (σi* − σf*)`.
//! - **Flow**: hypo-elastic Jaumann trial `s = R s Rᵀ + 2G D' Δt` (exact rotation by `W Δt`),
//!   radial return to `σ*(P*, D_t) σ_HEL`, `Δεp = (σ_trial − σ)/(3G)`; then, once D has grown,
//!   the deviator is scaled down onto `σ*(P*, D_t+Δt) σ_HEL` (no extra plastic strain), so a
//!   returned state never lies outside the surface of its own damage.
//! - **Damage**: `D = Σ Δεp/εf`, `εf = max(D1 (P* + T*)^D2, εf,min)`, `D ≤ 1`; D = 1 is failure
//!   (`failed = true`): fractured strength in compression, no tension.
//! - **Bulking** [JH-2 1994]: the elastic shear energy released as damage grows,
//!   `ΔU = U(D_t) − U(D_{t+Δt})`, `U = σ²/(6G)`, is turned (fraction β) into pressure:
//!   `ΔP_{t+Δt} = −K1 μ + √((K1 μ + ΔP_t)² + 2 β K1 ΔU)`, the root of the energy balance
//!   `(ΔP_{t+Δt} − ΔP_t) μ + (ΔP²_{t+Δt} − ΔP²_t)/(2K1) = β ΔU`.
//!
//! Implementation choices (not fixed by the 1994 paper; documented, each tested):
//! - ε̇ in the rate term is the equivalent *total* deviatoric strain rate `√(⅔ D':D')`, and
//!   `1 + C ln ε̇*` is taken as 1 for ε̇* < 1 (no weakening below the reference rate), as the
//!   LS-DYNA / Radioss implementations do.
//! - ΔU is evaluated at the current pressure with the old and new damage, so that only the
//!   strength lost to damage (not a pressure change) feeds the bulking. The update is applied
//!   only where `K1 μ + ΔP_t ≥ 0` (the energy balance is a compression-side statement);
//!   elsewhere ΔP is carried unchanged. So ΔP ≥ 0 and never decreases.
//! - `εf,min` (`eps_f_min`) is a floor on the failure strain. At 0 (the published model) the
//!   failure strain vanishes at `P* = −T*` and any plastic strain there fails the point at once.
//! - Temperature is a record only (nothing depends on it):
//!   `T = T0 + (E − E_el(μ, P) − s:s/(4Gρ))/Cv`, with `E_el` the exact integral of the elastic
//!   polynomial along the cold compression path in compression and the energy `P²/(2K1ρ0)` of
//!   the tension actually carried in expansion ([`Jh2::elastic_energy`]; bulking and fracture
//!   energy ignored).
//! - ΔP lives in [`MaterialState::bulking_pressure`] (a field added for this model).
//! - `sound_speed` is the bulk EOS speed `√((dP/dμ)/ρ0)`; the elastic wave speed is
//!   [`MaterialState::wave_speed`] from `bulk_modulus` and `shear_modulus` (G constant).
//!
//! Owner: JH-2 work (issue #2).

use crate::state::{
    require_in, require_non_negative, require_positive, Increment, MaterialError, MaterialState,
    ParamError, Work,
};
use crate::tensor::Sym2;

/// JH-2 parameters (SI units; strengths are normalised by the HEL's σ_HEL as in the model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jh2 {
    /// Reference density ρ0 (kg/m³).
    pub rho0: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
    /// Intact strength coefficient A (–).
    pub a: f64,
    /// Fractured strength coefficient B (–).
    pub b: f64,
    /// Strain-rate coefficient C (–).
    pub c: f64,
    /// Fractured strength exponent M (–).
    pub m: f64,
    /// Intact strength exponent N (–).
    pub n: f64,
    /// Reference strain rate ε̇0 (1/s).
    pub eps_dot0: f64,
    /// Maximum tensile hydrostatic pressure T (Pa), positive.
    pub t_max: f64,
    /// Hugoniot elastic limit HEL (Pa).
    pub hel: f64,
    /// Pressure at the HEL, P_HEL (Pa).
    pub p_hel: f64,
    /// Maximum normalised fractured strength σ*_fmax (–).
    pub sigma_f_max: f64,
    /// Damage constants D1, D2 (–) in `εf = D1 (P* + T*)^D2`.
    pub d1: f64,
    pub d2: f64,
    /// Polynomial EOS coefficients K1, K2, K3 (Pa): `P = K1 μ + K2 μ² + K3 μ³` (μ = ρ/ρ0 − 1).
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    /// Bulking factor β (–): fraction of the lost elastic energy converted to bulking pressure.
    pub beta: f64,
    /// Specific heat Cv (J/(kg K)) for a temperature record.
    pub cv: f64,
    /// Room temperature T0 (K).
    pub t0: f64,
    /// Floor εf,min (–) on the failure strain `εf`; 0 = the published model (εf → 0 at P* = −T*).
    pub eps_f_min: f64,
}

impl Jh2 {
    /// Check every parameter; the error names the parameter as in the data files.
    pub fn validate(&self) -> Result<(), ParamError> {
        require_positive("rho0", self.rho0)?;
        require_positive("shear_modulus", self.shear_modulus)?;
        require_positive("a", self.a)?;
        require_non_negative("b", self.b)?;
        require_non_negative("c", self.c)?;
        require_positive("m", self.m)?;
        require_positive("n", self.n)?;
        require_positive("eps_dot0", self.eps_dot0)?;
        require_non_negative("t_max", self.t_max)?;
        require_positive("p_hel", self.p_hel)?;
        require_positive("hel", self.hel)?;
        if self.hel <= self.p_hel {
            return Err(ParamError::new(
                "hel",
                format!("must exceed p_hel ({} Pa), got {} Pa", self.p_hel, self.hel),
            ));
        }
        require_positive("sigma_f_max", self.sigma_f_max)?;
        require_non_negative("d1", self.d1)?;
        require_non_negative("d2", self.d2)?;
        require_positive("k1", self.k1)?;
        if !self.k2.is_finite() {
            return Err(ParamError::new(
                "k2",
                format!("must be finite, got {}", self.k2),
            ));
        }
        require_non_negative("k3", self.k3)?;
        // dP/dμ = K1 + 2 K2 μ + 3 K3 μ² must stay > 0 for all μ ≥ 0 (else c² < 0 somewhere).
        if self.k2 < 0.0 && self.k2 * self.k2 >= 3.0 * self.k1 * self.k3 {
            return Err(ParamError::new(
                "k2",
                format!(
                    "with k2 < 0, k2² must be < 3·k1·k3 so that dP/dμ > 0 in compression \
                     (k1 = {}, k2 = {}, k3 = {})",
                    self.k1, self.k2, self.k3
                ),
            ));
        }
        require_in("beta", self.beta, 0.0, 1.0)?;
        require_positive("cv", self.cv)?;
        require_positive("t0", self.t0)?;
        require_non_negative("eps_f_min", self.eps_f_min)?;
        Ok(())
    }

    /// Von Mises stress at the HEL, `σ_HEL = 1.5 (HEL − P_HEL)` (Pa).
    #[inline]
    pub fn sigma_hel(&self) -> f64 {
        1.5 * (self.hel - self.p_hel)
    }

    /// Normalised tensile strength `T* = T/P_HEL`.
    #[inline]
    pub fn t_star(&self) -> f64 {
        self.t_max / self.p_hel
    }

    /// Elastic EOS pressure (Pa) at compression μ, without bulking or cutoff:
    /// `K1 μ + K2 μ² + K3 μ³` for μ > 0, `K1 μ` for μ ≤ 0.
    #[inline]
    pub fn eos_pressure(&self, mu: f64) -> f64 {
        if mu > 0.0 {
            mu * (self.k1 + mu * (self.k2 + mu * self.k3))
        } else {
            self.k1 * mu
        }
    }

    /// `dP/dμ` of [`Self::eos_pressure`] (Pa).
    #[inline]
    pub fn eos_slope(&self, mu: f64) -> f64 {
        if mu > 0.0 {
            self.k1 + mu * (2.0 * self.k2 + 3.0 * self.k3 * mu)
        } else {
            self.k1
        }
    }

    /// Specific energy (J/kg) stored by elastic compression from ρ0 to `ρ0 (1 + μ)`:
    /// `E_cold = ∫ −P dv = (1/ρ0) ∫₀^μ P(m)/(1 + m)² dm`, integrated exactly (u = 1 + μ):
    /// `K1 (ln u − μ/u) + K2 (μ + μ/u − 2 ln u) + K3 (μ(μ+2)/2 − 3μ + 3 ln u − μ/u)`.
    pub fn cold_energy(&self, mu: f64) -> f64 {
        let u = 1.0 + mu;
        let ln_u = mu.ln_1p();
        let m_u = mu / u;
        let mut e = self.k1 * (ln_u - m_u);
        if mu > 0.0 {
            e += self.k2 * (mu + m_u - 2.0 * ln_u);
            e += self.k3 * (0.5 * mu * (mu + 2.0) - 3.0 * mu + 3.0 * ln_u - m_u);
        }
        e / self.rho0
    }

    /// The recoverable elastic (volumetric) energy per unit mass (J/kg) at compression μ and
    /// the pressure `p` actually carried, for the temperature record: the cold energy
    /// [`Self::cold_energy`] in compression; in expansion the energy `p²/(2 K1 ρ0)` of the
    /// tension actually carried (0 where the tension cut-off `−T(1−D)` holds P at 0, i.e. in
    /// failed glass) — not the cold curve's `K1(ln(1+μ) − μ/(1+μ))/ρ0`, which grows without
    /// bound as rubble expands at zero pressure and, subtracted from E, drove the record to
    /// −10⁸ K in the Horz projectiles. Equal to the cold energy to O(μ³) where P = K1 μ.
    #[inline]
    pub fn elastic_energy(&self, mu: f64, p: f64) -> f64 {
        if mu >= 0.0 {
            self.cold_energy(mu)
        } else {
            let pt = p.min(0.0);
            pt * pt / (2.0 * self.k1 * self.rho0)
        }
    }

    /// Rate factor `1 + C ln ε̇*` for an equivalent strain rate `eps_dot` (1/s); 1 for ε̇* ≤ 1.
    #[inline]
    pub fn rate_factor(&self, eps_dot: f64) -> f64 {
        let r = eps_dot / self.eps_dot0;
        if r > 1.0 {
            1.0 + self.c * r.ln()
        } else {
            1.0
        }
    }

    /// Normalised intact strength `σi* = A (P* + T*)^N · rate` (0 where P* + T* ≤ 0).
    #[inline]
    pub fn intact_strength(&self, p_star: f64, rate: f64) -> f64 {
        let x = p_star + self.t_star();
        if x > 0.0 {
            self.a * x.powf(self.n) * rate
        } else {
            0.0
        }
    }

    /// Normalised fractured strength `σf* = min(B (P*)^M · rate, σ*fmax)` (0 where P* ≤ 0).
    #[inline]
    pub fn fractured_strength(&self, p_star: f64, rate: f64) -> f64 {
        if p_star > 0.0 {
            (self.b * p_star.powf(self.m) * rate).min(self.sigma_f_max)
        } else {
            0.0
        }
    }

    /// Normalised strength `σ* = σi* − D (σi* − σf*)` at damage D.
    #[inline]
    pub fn strength(&self, p_star: f64, damage: f64, rate: f64) -> f64 {
        let si = self.intact_strength(p_star, rate);
        let sf = self.fractured_strength(p_star, rate);
        si - damage * (si - sf)
    }

    /// Plastic strain to fracture `εf = max(D1 (P* + T*)^D2, εf,min)` (0 where P* + T* ≤ 0 and
    /// no floor is set).
    #[inline]
    pub fn failure_strain(&self, p_star: f64) -> f64 {
        let x = p_star + self.t_star();
        let ef = if x > 0.0 {
            self.d1 * x.powf(self.d2)
        } else {
            0.0
        };
        ef.max(self.eps_f_min)
    }

    /// New bulking pressure (Pa) from the old one `dp_old` at compression μ when the elastic
    /// energy `du` (Pa, per unit volume) is released: the energy-consistent root
    /// `−K1 μ + √((K1 μ + ΔP)² + 2 β K1 ΔU)`. Unchanged when `du ≤ 0`, `β = 0` or
    /// `K1 μ + ΔP < 0`.
    pub fn bulking_pressure(&self, mu: f64, dp_old: f64, du: f64) -> f64 {
        let base = self.k1 * mu + dp_old;
        if du > 0.0 && self.beta > 0.0 && base >= 0.0 {
            let dp = -self.k1 * mu + (base * base + 2.0 * self.beta * self.k1 * du).sqrt();
            dp.max(dp_old)
        } else {
            dp_old
        }
    }

    /// Pressure (Pa) at compression μ with bulking `dp` and damage D, limited below at
    /// `−T (1 − D)`.
    #[inline]
    pub fn pressure(&self, mu: f64, dp: f64, damage: f64) -> f64 {
        let p = self.eos_pressure(mu) + dp;
        let p_min = -self.t_max * (1.0 - damage);
        if p < p_min {
            p_min
        } else {
            p
        }
    }

    /// Bulk sound speed `√((dP/dμ)/ρ0)` (m/s) at compression μ (the slope K1 is kept where the
    /// tension cutoff is active, so the time step never sees a zero speed).
    #[inline]
    pub fn bulk_sound_speed(&self, mu: f64) -> f64 {
        (self.eos_slope(mu).max(0.0) / self.rho0).sqrt()
    }

    /// The state at rest: ρ0, T0, zero stress and energy, intact.
    pub fn reference_state(&self) -> MaterialState {
        MaterialState {
            density: self.rho0,
            energy: 0.0,
            pressure: 0.0,
            stress_dev: Sym2::ZERO,
            temperature: self.t0,
            void_temperature: self.t0,
            sound_speed: self.bulk_sound_speed(0.0),
            bulk_modulus: self.k1,
            shear_modulus: self.shear_modulus,
            yield_stress: self.intact_strength(0.0, 1.0) * self.sigma_hel(),
            ..MaterialState::default()
        }
    }

    /// Pressure (Pa) and bulk sound speed (m/s) at a trial density, with ΔP and D frozen at
    /// `state`; the energy does not enter this EOS (it is only checked to be finite).
    pub fn pressure_sound_speed(
        &self,
        state: &MaterialState,
        density: f64,
        energy: f64,
    ) -> Result<(f64, f64), MaterialError> {
        check_density(density)?;
        if !energy.is_finite() {
            return Err(MaterialError::NonFinite {
                quantity: "specific internal energy",
                value: energy,
            });
        }
        let mu = density / self.rho0 - 1.0;
        Ok((
            self.pressure(mu, state.bulking_pressure, state.damage),
            self.bulk_sound_speed(mu),
        ))
    }

    /// One step: EOS at the new density, Jaumann trial deviator, radial return to the JH-2
    /// strength, damage, bulking, energy and the temperature record.
    pub fn update(
        &self,
        st: &MaterialState,
        inc: &Increment,
    ) -> Result<MaterialState, MaterialError> {
        check_increment(st, inc)?;
        let g = self.shear_modulus;
        let sigma_hel = self.sigma_hel();
        let rho1 = inc.density;
        let mu = rho1 / self.rho0 - 1.0;
        let d_old = st.damage;

        // Pressure at the end of the step with the bulking and damage of the start.
        let p_star = self.pressure(mu, st.bulking_pressure, d_old) / self.p_hel;

        // Equivalent total deviatoric strain rate √(⅔ D':D') for the rate term.
        let d_dev = inc.d.dev();
        let rate = self.rate_factor((2.0 / 3.0 * d_dev.ddot(&d_dev)).sqrt());

        // Jaumann trial: rotate the old deviator by W Δt, add the elastic increment 2G D' Δt.
        let s_rot = st.stress_dev.rotate(inc.spin * inc.dt);
        let s_trial = s_rot + d_dev * (2.0 * g * inc.dt);
        let vm_trial = (1.5 * s_trial.ddot(&s_trial)).sqrt();

        // Radial return to σ = σ*(P*, D_t) σ_HEL.
        let y = self.strength(p_star, d_old, rate) * sigma_hel;
        let (s_new, deps) = if vm_trial > y {
            (s_trial * (y / vm_trial), (vm_trial - y) / (3.0 * g))
        } else {
            (s_trial, 0.0)
        };

        // Damage D += Δεp/εf (a zero failure strain fails the point at once).
        let mut damage = d_old;
        if deps > 0.0 {
            let ef = self.failure_strain(p_star);
            damage = if ef > 0.0 {
                (d_old + deps / ef).min(1.0)
            } else {
                1.0
            };
        }

        // Damage softening: the deviator drops onto the surface of the new damage, and the
        // elastic shear energy released, ΔU = (σ(D_t)² − σ(D_t+Δt)²)/(6G), feeds the bulking.
        let mut s_new = s_new;
        let mut dp = st.bulking_pressure;
        if damage > d_old {
            let y_new = self.strength(p_star, damage, rate) * sigma_hel;
            let vm = (1.5 * s_new.ddot(&s_new)).sqrt();
            if vm > y_new {
                s_new = s_new * (y_new / vm);
            }
            let du = (y * y - y_new * y_new) / (6.0 * g);
            dp = self.bulking_pressure(mu, dp, du);
        }
        let p = self.pressure(mu, dp, damage);

        // Energy: ρ Ė = −(P + q) tr D + s:D; trapezoid in P and s (P does not depend on E).
        let v0 = 1.0 / st.density;
        let v1 = 1.0 / rho1;
        let energy = match inc.work {
            Work::Given(de) => st.energy + de,
            Work::Integrate => {
                let dev_work = 0.5 * (s_rot + s_new).ddot(&inc.d) * inc.dt * 0.5 * (v0 + v1);
                st.energy - (0.5 * (st.pressure + p) + inc.q) * (v1 - v0) + dev_work
            }
        };

        let shear_energy = s_new.ddot(&s_new) / (4.0 * g * rho1);
        let temperature = self.t0 + (energy - self.elastic_energy(mu, p) - shear_energy) / self.cv;

        let out = MaterialState {
            density: rho1,
            energy,
            pressure: p,
            stress_dev: s_new,
            temperature,
            plastic_strain: st.plastic_strain + deps,
            plastic_strain_rate: if inc.dt > 0.0 { deps / inc.dt } else { 0.0 },
            damage,
            yield_stress: self.strength(p / self.p_hel, damage, rate) * sigma_hel,
            sound_speed: self.bulk_sound_speed(mu),
            bulk_modulus: (1.0 + mu) * self.eos_slope(mu),
            shear_modulus: g,
            plastic_work: st.plastic_work + y * deps * v1,
            bulking_pressure: dp,
            failed: damage >= 1.0,
            ..*st
        };
        check_output(&out)?;
        Ok(out)
    }
}

fn check_density(density: f64) -> Result<(), MaterialError> {
    if !density.is_finite() {
        return Err(MaterialError::NonFinite {
            quantity: "density",
            value: density,
        });
    }
    if density <= 0.0 {
        return Err(MaterialError::NonPositiveDensity { density });
    }
    Ok(())
}

fn check_increment(st: &MaterialState, inc: &Increment) -> Result<(), MaterialError> {
    check_density(st.density)?;
    check_density(inc.density)?;
    if !(inc.dt.is_finite() && inc.dt >= 0.0) {
        return Err(MaterialError::BadIncrement {
            reason: "time step must be finite and >= 0",
        });
    }
    if !inc.d.is_finite() {
        return Err(MaterialError::BadIncrement {
            reason: "non-finite rate of deformation",
        });
    }
    if !inc.spin.is_finite() {
        return Err(MaterialError::BadIncrement {
            reason: "non-finite spin",
        });
    }
    if !inc.q.is_finite() {
        return Err(MaterialError::BadIncrement {
            reason: "non-finite artificial viscosity",
        });
    }
    if let Work::Given(de) = inc.work {
        if !de.is_finite() {
            return Err(MaterialError::BadIncrement {
                reason: "non-finite energy increment",
            });
        }
    }
    if !(st.stress_dev.is_finite() && st.energy.is_finite() && st.pressure.is_finite()) {
        return Err(MaterialError::BadIncrement {
            reason: "non-finite incoming state",
        });
    }
    Ok(())
}

fn check_output(s: &MaterialState) -> Result<(), MaterialError> {
    let checks = [
        ("pressure", s.pressure),
        ("specific internal energy", s.energy),
        ("deviatoric stress xx", s.stress_dev.xx),
        ("deviatoric stress yy", s.stress_dev.yy),
        ("deviatoric stress zz", s.stress_dev.zz),
        ("deviatoric stress xy", s.stress_dev.xy),
        ("temperature", s.temperature),
        ("bulking pressure", s.bulking_pressure),
        ("damage", s.damage),
    ];
    for (quantity, value) in checks {
        if !value.is_finite() {
            return Err(MaterialError::NonFinite { quantity, value });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
