//! Ideal-gas (γ-law) equation of state, for the hydro verification problems
//! (Sod, Noh, Sedov): `P = (γ − 1) ρ E`, `c² = γ P/ρ`, no strength.

use crate::state::{Increment, MaterialError, MaterialState, ParamError, Work};

/// A γ-law gas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealGas {
    /// Ratio of specific heats γ (–), > 1.
    pub gamma: f64,
    /// Specific heat at constant volume Cv (J/(kg K)), for a temperature `T = E/Cv`.
    pub cv: f64,
}

impl IdealGas {
    pub fn new(gamma: f64, cv: f64) -> Result<Self, ParamError> {
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(ParamError::new(
                "gamma",
                format!("must be > 1, got {gamma}"),
            ));
        }
        crate::state::require_positive("cv", cv)?;
        Ok(IdealGas { gamma, cv })
    }

    /// Pressure (Pa) and sound speed (m/s) at density `rho` and specific energy `e`.
    #[inline]
    pub fn pressure_sound_speed(&self, rho: f64, e: f64) -> (f64, f64) {
        let p = (self.gamma - 1.0) * rho * e.max(0.0);
        let c = (self.gamma * p / rho).sqrt();
        (p, c)
    }

    /// The state at density `rho` and specific energy `e`.
    #[inline]
    pub fn state(&self, rho: f64, e: f64) -> MaterialState {
        let (p, c) = self.pressure_sound_speed(rho, e);
        MaterialState {
            density: rho,
            energy: e,
            pressure: p,
            temperature: e / self.cv,
            void_temperature: e / self.cv,
            sound_speed: c,
            bulk_modulus: rho * c * c,
            ..MaterialState::default()
        }
    }

    /// One step. With [`Work::Integrate`], `E1 = E0 − (½(P0 + P1) + q) Δv`, solved exactly
    /// since `P1 = (γ−1) ρ1 E1` is linear in `E1`. Inlined (through [`crate::Material::update`])
    /// into the hydro corrector: a few dozen instructions, less than the call.
    #[inline(always)]
    pub fn update(
        &self,
        st: &MaterialState,
        inc: &Increment,
    ) -> Result<MaterialState, MaterialError> {
        let rho1 = inc.density;
        if rho1.is_nan() || rho1 <= 0.0 {
            return Err(MaterialError::NonPositiveDensity { density: rho1 });
        }
        let e1 = match inc.work {
            Work::Given(de) => st.energy + de,
            Work::Integrate => {
                let dv = 1.0 / rho1 - 1.0 / st.density;
                let g1 = (self.gamma - 1.0) * rho1;
                (st.energy - (0.5 * st.pressure + inc.q) * dv) / (1.0 + 0.5 * g1 * dv)
            }
        };
        if !e1.is_finite() {
            return Err(MaterialError::NonFinite {
                quantity: "specific internal energy",
                value: e1,
            });
        }
        Ok(self.state(rho1, e1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tensor::Sym2;

    #[test]
    fn integrated_adiabatic_compression_follows_p_rho_gamma() {
        // Along an adiabat P/ρ^γ is constant; the trapezoidal energy update is second order.
        let g = IdealGas::new(5.0 / 3.0, 1.0).unwrap();
        let mut errs = Vec::new();
        for &nsteps in &[100usize, 200, 400] {
            let mut st = g.state(1.0, 1.5);
            let rate = -1.0; // tr D < 0: compression
            let dt = 0.5 / nsteps as f64;
            for _ in 0..nsteps {
                let rho = st.density * (-rate * dt).exp();
                let inc = Increment {
                    dt,
                    d: Sym2::iso(rate / 3.0),
                    spin: 0.0,
                    density: rho,
                    work: Work::Integrate,
                    q: 0.0,
                };
                st = g.update(&st, &inc).unwrap();
            }
            let k0 = 1.0 / 1.0f64.powf(g.gamma); // P0 = (γ−1)·1·1.5 = 1 at ρ = 1
            let k = st.pressure / st.density.powf(g.gamma);
            errs.push((k - k0).abs());
        }
        let order = (errs[0] / errs[2]).log2() / 2.0;
        assert!(errs[2] < 1e-5, "adiabat error {errs:?}");
        assert!(order > 1.8, "observed order {order} ({errs:?})");
    }
}
