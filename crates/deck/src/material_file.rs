//! Material data files (`data/materials/*.toml`) → a validated [`material::Material`].
//!
//! Format (BRIEF.md, docs/decks.md): a `[material]` table (`name`, `model` = `"metal"` |
//! `"jh2"` | `"ideal_gas"`, optional `description`), then one table per parameter struct with
//! the Rust field names as keys. Each value is a number in SI, a string with a unit, or a table
//! `{ value = …, source = "…" }`; options are plain strings. Unknown keys are refused with the
//! closest known key; missing keys are refused; each parameter is then checked by the material
//! crate's own `validate()` and a refusal is mapped back to the file, line, column and key.

use std::path::{Path, PathBuf};

use material::damage::{FailedVoids, GrowthModel, Microdamage, ThresholdFactor, VoidIntegrator};
use material::flow::FlowRule;
use material::ideal_gas::IdealGas;
use material::jh2::Jh2;
use material::johnson_cook::JohnsonCook;
use material::melt::MeltCurve;
use material::metal::Metal;
use material::mie_gruneisen::{GammaForm, MieGruneisen};
use material::moduli::Moduli;
use material::temperature::TemperatureModel;
use material::viscosity::Viscosity;
use material::{Material, ParamError};

use crate::error::DeckError;
use crate::tree::{self, Entry, Loc, Quantity, Reader, Table, Val};
use crate::units::Dimension::{self, *};

/// Boltzmann's constant (J/K), exact in the 2019 SI; the default for `damage.boltzmann`.
pub const BOLTZMANN: f64 = 1.380_649e-23;

/// A material read from a data file.
#[derive(Clone, Debug)]
pub struct LoadedMaterial {
    pub material: Material,
    /// `material.name`.
    pub name: String,
    /// `material.model`.
    pub model: String,
    pub description: Option<String>,
    /// The file it came from.
    pub path: PathBuf,
    /// Every value read: dotted key, SI value, and its source note (None for a plain value).
    pub sources: Vec<SourcedValue>,
}

/// One value of a data file and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct SourcedValue {
    pub key: String,
    pub value: f64,
    pub source: Option<String>,
}

/// One override: replace (or add) `section.key` in the material file with `node`, which may
/// come from another file (a point deck); errors about it point at that file.
#[derive(Clone, Debug)]
pub struct Override {
    pub section: String,
    pub key: String,
    pub key_loc: Loc,
    pub node: tree::Node,
}

/// Read and validate a material data file.
pub fn load_material(path: impl AsRef<Path>) -> Result<LoadedMaterial, DeckError> {
    load_material_with(path.as_ref(), &[])
}

/// Read a material data file, apply `overrides`, then validate.
pub fn load_material_with(
    path: &Path,
    overrides: &[Override],
) -> Result<LoadedMaterial, DeckError> {
    let text = read_text(path)?;
    parse_material_with(&text, path, overrides)
}

/// Read a file as UTF-8 text; I/O and encoding problems become a [`DeckError`] at 1:1.
pub fn read_text(path: &Path) -> Result<String, DeckError> {
    let bytes = std::fs::read(path).map_err(|e| DeckError {
        path: path.to_path_buf(),
        line: 1,
        column: 1,
        key: String::new(),
        reason: format!("cannot read the file: {e}"),
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let off = e.utf8_error().valid_up_to();
        let good = std::str::from_utf8(&e.as_bytes()[..off]).unwrap_or("");
        let (line, column) = tree::LineIndex::new(good).line_col(off);
        DeckError {
            path: path.to_path_buf(),
            line,
            column,
            key: String::new(),
            reason: "the file is not valid UTF-8".into(),
        }
    })
}

/// Parse a material data file from text (`path` is used in messages only).
pub fn parse_material(text: &str, path: &Path) -> Result<LoadedMaterial, DeckError> {
    parse_material_with(text, path, &[])
}

/// Parse, apply overrides, build and validate.
pub fn parse_material_with(
    text: &str,
    path: &Path,
    overrides: &[Override],
) -> Result<LoadedMaterial, DeckError> {
    let mut root = tree::parse(text, path)?;
    let root_loc = Loc {
        file: std::rc::Rc::new(path.to_path_buf()),
        line: 1,
        column: 1,
    };
    apply_overrides(&mut root, overrides)?;
    let mut b = Builder {
        sources: Vec::new(),
        locs: Vec::new(),
    };
    let mut r = Reader::new("", &root, root_loc);
    let mut head = r.table("material")?;
    let (name, _) = head.string("name")?;
    let (model, _) = head.choice("model", &["metal", "jh2", "ideal_gas"])?;
    let description = head.opt_string("description")?.map(|d| d.0);
    head.finish()?;
    let material = match model {
        "metal" => {
            let m = b.metal(&mut r)?;
            r.finish()?;
            b.validate_metal(&m, root.get("viscosity").is_some())?;
            Material::Metal(m)
        }
        "jh2" => {
            let j = b.jh2(&mut r)?;
            r.finish()?;
            j.validate().map_err(|e| b.locate("jh2", e))?;
            Material::Jh2(j)
        }
        _ => {
            let mut t = r.table("ideal_gas")?;
            let gamma = b.q(&mut t, "gamma", Dimensionless)?;
            let cv = b.q(&mut t, "cv", SpecificHeat)?;
            t.finish()?;
            r.finish()?;
            Material::IdealGas(IdealGas::new(gamma, cv).map_err(|e| b.locate("ideal_gas", e))?)
        }
    };
    Ok(LoadedMaterial {
        material,
        name,
        model: model.to_string(),
        description,
        path: path.to_path_buf(),
        sources: b.sources,
    })
}

fn apply_overrides(root: &mut Table, overrides: &[Override]) -> Result<(), DeckError> {
    for o in overrides {
        let section = match root.get_mut(&o.section) {
            Some(e) => e,
            None => {
                root.entries.push(Entry {
                    key: o.section.clone(),
                    key_loc: o.key_loc.clone(),
                    node: tree::Node {
                        val: Val::Table(Table::default()),
                        loc: o.key_loc.clone(),
                    },
                });
                root.entries.last_mut().expect("just pushed")
            }
        };
        let Val::Table(t) = &mut section.node.val else {
            return Err(o.key_loc.err(
                format!("{}.{}", o.section, o.key),
                format!(
                    "cannot override: `{}` is not a table in the material file",
                    o.section
                ),
            ));
        };
        t.set(Entry {
            key: o.key.clone(),
            key_loc: o.key_loc.clone(),
            node: o.node.clone(),
        });
    }
    Ok(())
}

/// Collects sources and the location of every parameter, for mapping validation errors.
struct Builder {
    sources: Vec<SourcedValue>,
    /// (struct-field name used by `ParamError`, dotted key, location)
    locs: Vec<(String, Loc)>,
}

impl Builder {
    fn record(&mut self, r: &Reader, key: &str, q: &Quantity) {
        let dk = r.dotted(key);
        self.sources.push(SourcedValue {
            key: dk.clone(),
            value: q.value,
            source: q.source.clone(),
        });
        self.locs.push((dk, q.loc.clone()));
    }

    fn q(&mut self, r: &mut Reader, key: &'static str, d: Dimension) -> Result<f64, DeckError> {
        let q = r.quantity(key, d)?;
        self.record(r, key, &q);
        Ok(q.value)
    }

    fn opt_q(
        &mut self,
        r: &mut Reader,
        key: &'static str,
        d: Dimension,
    ) -> Result<Option<f64>, DeckError> {
        let q = r.opt_quantity(key, d)?;
        if let Some(q) = &q {
            self.record(r, key, q);
        }
        Ok(q.map(|q| q.value))
    }

    fn choice(
        &mut self,
        r: &mut Reader,
        key: &'static str,
        choices: &[&'static str],
    ) -> Result<&'static str, DeckError> {
        let (c, loc) = r.choice(key, choices)?;
        self.locs.push((r.dotted(key), loc));
        Ok(c)
    }

    fn opt_choice(
        &mut self,
        r: &mut Reader,
        key: &'static str,
        choices: &[&'static str],
    ) -> Result<Option<&'static str>, DeckError> {
        Ok(r.opt_choice(key, choices)?.map(|(c, loc)| {
            self.locs.push((r.dotted(key), loc));
            c
        }))
    }

    fn metal(&mut self, r: &mut Reader) -> Result<Metal, DeckError> {
        // [eos]
        let mut t = r.table("eos")?;
        let rho0 = self.q(&mut t, "rho0", Density)?;
        let c0 = self.q(&mut t, "c0", Velocity)?;
        let s = self.q(&mut t, "s", Dimensionless)?;
        let gamma0 = self.q(&mut t, "gamma0", Dimensionless)?;
        let a = self.q(&mut t, "a", Dimensionless)?;
        let gamma_form = match self.choice(&mut t, "gamma_form", &["linear", "rho_gamma_const"])? {
            "linear" => GammaForm::Linear,
            _ => GammaForm::RhoGammaConst,
        };
        t.finish()?;
        let eos = MieGruneisen {
            rho0,
            c0,
            s,
            gamma0,
            a,
            gamma_form,
        };

        // [thermal]
        let mut t = r.table("thermal")?;
        let cv = self.q(&mut t, "cv", SpecificHeat)?;
        let t0 = self.q(&mut t, "t0", Temperature)?;
        let omega = self.q(&mut t, "omega", Dimensionless)?;
        let temperature = match self.choice(
            &mut t,
            "temperature",
            &["thermodynamic", "energy_balance", "from_energy"],
        )? {
            "thermodynamic" => TemperatureModel::Thermodynamic,
            "energy_balance" => TemperatureModel::EnergyBalance,
            _ => TemperatureModel::FromEnergy,
        };
        t.finish()?;

        // [strength]
        let mut t = r.table("strength")?;
        let c1 = self.q(&mut t, "c1", Pressure)?;
        let c2 = self.q(&mut t, "c2", Pressure)?;
        let c3 = self.q(&mut t, "c3", Dimensionless)?;
        let n = self.q(&mut t, "n", Dimensionless)?;
        let beta = self.q(&mut t, "beta", Dimensionless)?;
        let eps_dot0 = self.opt_q(&mut t, "eps_dot0", Rate)?.unwrap_or(1.0);
        t.finish()?;
        let strength = JohnsonCook {
            c1,
            c2,
            c3,
            n,
            beta,
            eps_dot0,
            t0,
        };

        // [moduli]
        let mut t = r.table("moduli")?;
        let k0 = self
            .opt_q(&mut t, "k0", Pressure)?
            .unwrap_or(rho0 * c0 * c0);
        let mu0 = self.opt_q(&mut t, "mu0", Pressure)?;
        let nu_loc = t.raw("nu").map(|e| e.key_loc.clone());
        let nu = self.opt_q(&mut t, "nu", Dimensionless)?;
        let mu0 = match (mu0, nu) {
            (Some(m), None) => m,
            (None, Some(nu)) => 3.0 * (1.0 - 2.0 * nu) * k0 / (2.0 * (1.0 + nu)),
            (Some(_), Some(_)) => {
                return Err(nu_loc
                    .unwrap_or(t.loc.clone())
                    .err(t.dotted("nu"), "give either `mu0` or `nu`, not both"))
            }
            (None, None) => {
                return Err(t.loc.err(
                    t.dotted("mu0"),
                    "missing: [moduli] needs `mu0` (a pressure) or `nu` (Poisson's ratio)",
                ))
            }
        };
        let alpha2 = self.q(&mut t, "alpha2", Dimensionless)?;
        let mbeta = self.opt_q(&mut t, "beta", Dimensionless)?.unwrap_or(beta);
        t.finish()?;
        let moduli = Moduli {
            k0,
            mu0,
            s,
            gamma0,
            alpha2,
            beta: mbeta,
            t0,
        };

        // [melt]
        let mut t = r.table("melt")?;
        let tm0 = self.q(&mut t, "tm0", Temperature)?;
        let a1 = self.q(&mut t, "a1", Dimensionless)?;
        t.finish()?;
        let melt = MeltCurve { tm0, a1, gamma0 };

        // [flow]
        let mut t = r.table("flow")?;
        let rule = self.choice(&mut t, "rule", &["radial_return", "perzyna"])?;
        let m = self.opt_q(&mut t, "m", Dimensionless)?;
        let flow = match (rule, m) {
            ("radial_return", _) => FlowRule::RadialReturn,
            (_, Some(m)) => FlowRule::Perzyna { m },
            (_, None) => {
                return Err(t.loc.err(
                    t.dotted("m"),
                    "missing: flow rule \"perzyna\" needs the overstress exponent `m`",
                ))
            }
        };
        let flow_loc = t.loc.clone();
        t.finish()?;

        // [damage] (optional)
        let damage = match r.opt_table("damage")? {
            None => None,
            Some(mut t) => {
                let xi0 = self.q(&mut t, "xi0", Dimensionless)?;
                let xi_f = self.q(&mut t, "xi_f", Dimensionless)?;
                let xi_nm = self.q(&mut t, "xi_nm", Dimensionless)?;
                let a0 = self.q(&mut t, "a0", Length)?;
                let h = self.q(&mut t, "h", Rate)?;
                let sigma_n0 = self.q(&mut t, "sigma_n0", Pressure)?;
                let m1 = self.q(&mut t, "m1", Volume)?;
                let boltzmann = self
                    .opt_q(&mut t, "boltzmann", EnergyPerTemperature)?
                    .unwrap_or(BOLTZMANN);
                let phi = self.q(&mut t, "phi", Dimensionless)?;
                let q_wall = self.q(&mut t, "q_wall", Dimensionless)?;
                let growth = match self.choice(&mut t, "growth", &["inertial", "viscous"])? {
                    "inertial" => GrowthModel::Inertial,
                    _ => GrowthModel::Viscous,
                };
                let threshold_factor = match self.opt_choice(
                    &mut t,
                    "threshold_factor",
                    &["two_thirds", "two_over_sqrt3"],
                )? {
                    Some("two_over_sqrt3") => ThresholdFactor::TwoOverSqrt3,
                    _ => ThresholdFactor::TwoThirds,
                };
                let failed_voids =
                    match self.opt_choice(&mut t, "failed_voids", &["frozen", "gap"])? {
                        Some("gap") => FailedVoids::Gap,
                        _ => FailedVoids::Frozen,
                    };
                let void_integrator = match self.opt_choice(
                    &mut t,
                    "void_integrator",
                    &["backward_euler", "ros34pw2"],
                )? {
                    Some("ros34pw2") => VoidIntegrator::Ros34pw2,
                    _ => VoidIntegrator::BackwardEuler,
                };
                t.finish()?;
                Some(Microdamage {
                    xi0,
                    xi_f,
                    xi_nm,
                    a0,
                    h,
                    sigma_n0,
                    m1,
                    boltzmann,
                    phi,
                    q_wall,
                    growth,
                    threshold_factor,
                    failed_voids,
                    void_integrator,
                })
            }
        };

        // [viscosity]: needed by the Perzyna flow rule and by void growth
        let needs_viscosity = matches!(flow, FlowRule::Perzyna { .. }) || damage.is_some();
        let viscosity = match r.opt_table("viscosity")? {
            Some(mut t) => {
                let eta0 = self.q(&mut t, "eta0", Viscosity)?;
                let eta_m = self.q(&mut t, "eta_m", Viscosity)?;
                t.finish()?;
                Viscosity { eta0, eta_m, t0 }
            }
            None if needs_viscosity => {
                let why = if damage.is_some() {
                    "void growth ([damage])"
                } else {
                    "the \"perzyna\" flow rule"
                };
                return Err(flow_loc.err(
                    "viscosity",
                    format!("missing: {why} needs a [viscosity] table (eta0, eta_m)"),
                ));
            }
            None => unused_viscosity(t0),
        };

        Ok(Metal {
            eos,
            moduli,
            melt,
            strength,
            viscosity,
            flow,
            temperature,
            cv,
            omega,
            t0,
            damage,
        })
    }

    fn jh2(&mut self, r: &mut Reader) -> Result<Jh2, DeckError> {
        let mut t = r.table("jh2")?;
        let j = Jh2 {
            rho0: self.q(&mut t, "rho0", Density)?,
            shear_modulus: self.q(&mut t, "shear_modulus", Pressure)?,
            a: self.q(&mut t, "a", Dimensionless)?,
            b: self.q(&mut t, "b", Dimensionless)?,
            c: self.q(&mut t, "c", Dimensionless)?,
            m: self.q(&mut t, "m", Dimensionless)?,
            n: self.q(&mut t, "n", Dimensionless)?,
            eps_dot0: self.q(&mut t, "eps_dot0", Rate)?,
            t_max: self.q(&mut t, "t_max", Pressure)?,
            hel: self.q(&mut t, "hel", Pressure)?,
            p_hel: self.q(&mut t, "p_hel", Pressure)?,
            sigma_f_max: self.q(&mut t, "sigma_f_max", Dimensionless)?,
            d1: self.q(&mut t, "d1", Dimensionless)?,
            d2: self.q(&mut t, "d2", Dimensionless)?,
            k1: self.q(&mut t, "k1", Pressure)?,
            k2: self.q(&mut t, "k2", Pressure)?,
            k3: self.q(&mut t, "k3", Pressure)?,
            beta: self.q(&mut t, "beta", Dimensionless)?,
            cv: self.q(&mut t, "cv", SpecificHeat)?,
            t0: self.q(&mut t, "t0", Temperature)?,
            eps_f_min: self.q(&mut t, "eps_f_min", Dimensionless)?,
        };
        t.finish()?;
        Ok(j)
    }

    /// Map a [`ParamError`] from a `validate()` to the file position of the parameter it names.
    /// `section` is the table the validated struct was read from; the name may be dotted
    /// (`damage.xi0`) or a bare field name (`xi0`). Copies of a value held by several structs
    /// (`t0`, `s`, `gamma0`, a defaulted `k0` or `beta`) map to the key they were read from.
    fn locate(&self, section: &str, e: ParamError) -> DeckError {
        let name = e.name;
        let (sec, key) = match name.split_once('.') {
            Some((s, k)) => (s, k),
            None => (section, name),
        };
        let mut candidates: Vec<String> = Vec::new();
        if !sec.is_empty() {
            candidates.push(format!("{sec}.{key}"));
        }
        match key {
            "t0" => candidates.push("thermal.t0".into()),
            "cv" | "omega" => candidates.push(format!("thermal.{key}")),
            "tm0" | "a1" => candidates.push(format!("melt.{key}")),
            "s" | "gamma0" | "rho0" | "c0" => candidates.push(format!("eos.{key}")),
            "k0" => candidates.extend(["eos.rho0".to_string(), "eos.c0".to_string()]),
            "beta" => candidates.push("strength.beta".into()),
            _ => {}
        }
        // any key of that name, in file order
        candidates.extend(
            self.locs
                .iter()
                .filter(|(dk, _)| dk.rsplit('.').next() == Some(key))
                .map(|(dk, _)| dk.clone()),
        );
        for c in &candidates {
            if let Some((dk, loc)) = self.locs.iter().find(|(dk, _)| dk == c) {
                let reason = if dk.rsplit('.').next() == Some(key) {
                    e.reason.clone()
                } else {
                    format!(
                        "{} (the value of `{sec}.{key}` is derived from this key)",
                        e.reason
                    )
                };
                return loc.err(dk.clone(), reason);
            }
        }
        let file = self
            .locs
            .first()
            .map(|(_, l)| l.file.clone())
            .unwrap_or_default();
        let dk = if sec.is_empty() {
            key.to_string()
        } else {
            format!("{sec}.{key}")
        };
        Loc {
            file,
            line: 1,
            column: 1,
        }
        .err(
            dk,
            format!("{} (a default value, not given in the file)", e.reason),
        )
    }

    /// Validate a metal section by section, so that a refusal names the right table.
    fn validate_metal(&self, m: &Metal, viscosity_given: bool) -> Result<(), DeckError> {
        m.eos.validate().map_err(|e| self.locate("eos", e))?;
        m.moduli.validate().map_err(|e| self.locate("moduli", e))?;
        m.melt.validate().map_err(|e| self.locate("melt", e))?;
        m.strength
            .validate()
            .map_err(|e| self.locate("strength", e))?;
        if viscosity_given {
            m.viscosity
                .validate()
                .map_err(|e| self.locate("viscosity", e))?;
        }
        m.flow.validate().map_err(|e| self.locate("flow", e))?;
        // the cross-checks and [damage]
        m.validate().map_err(|e| {
            self.locate(
                if m.damage.is_some() {
                    "damage"
                } else {
                    "thermal"
                },
                e,
            )
        })
    }
}

/// The viscosity given to a metal that no equation reads it for (radial-return flow and no
/// damage): 1 Pa s at room temperature, 1 mPa s at melt — valid numbers, never used. The loader
/// refuses a missing `[viscosity]` wherever it would be read.
fn unused_viscosity(t0: f64) -> Viscosity {
    Viscosity {
        eta0: 1.0,
        eta_m: 1e-3,
        t0,
    }
}
