//! `[building]`: floor masses and storey stiffnesses (given or from the columns), storey
//! heights, damping (modal ratios or Rayleigh), P-Delta and `[building.hysteresis]` (yielding
//! storeys); the defaults are the paper's Table 1.

use super::checks::*;

/// Paper Table 1: floor masses, kg.
pub const PAPER_FLOOR_MASSES_KG: [f64; 2] = [3.035, 3.010];

/// Paper Table 1: columns per storey.
pub const PAPER_COLUMN_COUNT: u32 = 4;

/// Paper Table 1: column length, m.
pub const PAPER_COLUMN_LENGTH_M: f64 = 0.210;

/// Paper Table 1: column second moment of area, m⁴ (1.667 mm⁴).
pub const PAPER_COLUMN_INERTIA_M4: f64 = 1.667e-12;

/// Paper Table 1 (corrected units slip, docs/model.md §1): steel, 190 GPa.
pub const PAPER_COLUMN_MODULUS_PA: f64 = 190e9;

/// Paper §4, Table 3: the absorbers' mass ratios μ1 (pendulum, mode 1) and μ2 (spring-mass, mode 2).
pub const PAPER_MASS_RATIOS: [f64; 2] = [0.12, 0.052];

/// Paper §4: modal damping ratios of the bare building.
pub const PAPER_DAMPING_RATIOS: [f64; 2] = [0.025, 0.01];

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBuilding {
    pub(crate) floor_masses_kg: Option<Vec<f64>>,
    pub(crate) column_count: Option<u32>,
    pub(crate) column_length_m: Option<f64>,
    pub(crate) column_inertia_m4: Option<f64>,
    pub(crate) column_modulus_pa: Option<f64>,
    pub(crate) storey_stiffness_n_per_m: Option<Vec<f64>>,
    pub(crate) damping_ratios: Option<Vec<f64>>,
    pub(crate) storey_height_m: Option<PerStorey>,
    pub(crate) rayleigh: Option<RawRayleigh>,
    pub(crate) p_delta: Option<bool>,
    pub(crate) gravity_load_n: Option<Vec<f64>>,
    pub(crate) hysteresis: Option<RawHysteresis>,
}

/// One value for every storey, or one per storey (ground storey first).
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub(crate) enum PerStorey {
    All(f64),
    Each(Vec<f64>),
}

impl PerStorey {
    /// One value per storey of `n`; an error naming `key` for a list of another length.
    fn per_storey(self, key: &str, n: usize) -> std::result::Result<Vec<f64>, String> {
        match self {
            Self::All(v) => Ok(vec![v; n]),
            Self::Each(v) if v.len() == n => Ok(v),
            Self::Each(v) => {
                Err(format!("{key} has {} values for {n} storeys: give one for all, or one per storey", v.len()))
            }
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRayleigh {
    modes: [usize; 2],
    ratios: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawHysteresis {
    model: String,
    yield_force_n: PerStorey,
    post_yield_ratio: PerStorey,
    exponent: Option<f64>,
    beta: Option<f64>,
    gamma: Option<f64>,
    collapse_drift_ratio: Option<f64>,
}

/// The hysteresis laws' names, as `model` takes them.
pub const HYSTERESIS_MODELS: [&str; 2] = ["bilinear", "bouc-wen"];

/// `[building.hysteresis]` on the storeys of `b`.
fn hysteresis(raw: RawHysteresis, b: &Building) -> std::result::Result<Building, String> {
    let n = b.storey_count();
    let bouc_wen_keys = [("exponent", raw.exponent), ("beta", raw.beta), ("gamma", raw.gamma)];
    let model = match raw.model.as_str() {
        "bilinear" => {
            if let Some((key, _)) = bouc_wen_keys.iter().find(|(_, v)| v.is_some()) {
                return Err(format!("hysteresis: {key} applies to model = \"bouc-wen\" only"));
            }
            HysteresisModel::Bilinear
        }
        "bouc-wen" => HysteresisModel::BoucWen {
            exponent: raw.exponent.unwrap_or(DEFAULT_EXPONENT),
            beta: raw.beta.unwrap_or(DEFAULT_BETA),
            gamma: raw.gamma.unwrap_or(DEFAULT_GAMMA),
        },
        other => {
            return Err(format!(
                "hysteresis: model = {other:?} is unknown: give one of {}",
                HYSTERESIS_MODELS.map(|m| format!("{m:?}")).join(", ")
            ))
        }
    };
    let yield_force = raw.yield_force_n.per_storey("yield_force_n", n).map_err(|m| format!("hysteresis: {m}"))?;
    let ratio = raw.post_yield_ratio.per_storey("post_yield_ratio", n).map_err(|m| format!("hysteresis: {m}"))?;
    let b = b.with_hysteresis(model, &yield_force, &ratio).map_err(|e| format!("hysteresis: {}", e.message))?;
    match raw.collapse_drift_ratio {
        None => Ok(b),
        Some(_) if b.storey_heights_m().is_none() => {
            Err("hysteresis: collapse_drift_ratio needs storey_height_m (the drift ratio is over the height)".into())
        }
        Some(r) => b.with_collapse_drift_ratio(r).map_err(|e| format!("hysteresis: {}", e.message)),
    }
}

/// The paper's building (Table 1, §4 damping), as the defaults of `[building]` give it.
pub fn paper_building() -> Building {
    building(RawBuilding::default()).expect("the paper's building is valid")
}

/// The building; its storey heights where given (`storey_height_m`), or where the columns'
/// length gives them.
pub(crate) fn building(raw: RawBuilding) -> std::result::Result<Building, String> {
    let masses = raw.floor_masses_kg.unwrap_or_else(|| PAPER_FLOOR_MASSES_KG.to_vec());
    let n = masses.len();
    // Before any work on the building (Rayleigh's fit solves its eigenproblem).
    if n > super::checks::MAX_FLOORS {
        return Err(format!("{n} floors, above the limit of {}", super::checks::MAX_FLOORS));
    }
    let columns_given = raw.column_count.is_some()
        || raw.column_length_m.is_some()
        || raw.column_inertia_m4.is_some()
        || raw.column_modulus_pa.is_some();
    let mut height = None;
    let stiffness = match raw.storey_stiffness_n_per_m {
        Some(_) if columns_given => {
            return Err("give either the column properties or storey_stiffness_n_per_m, not both".into())
        }
        Some(k) => k,
        None => {
            let count = raw.column_count.unwrap_or(PAPER_COLUMN_COUNT);
            let length = raw.column_length_m.unwrap_or(PAPER_COLUMN_LENGTH_M);
            let inertia = raw.column_inertia_m4.unwrap_or(PAPER_COLUMN_INERTIA_M4);
            let modulus = raw.column_modulus_pa.unwrap_or(PAPER_COLUMN_MODULUS_PA);
            positive("column_count", f64::from(count))?;
            positive("column_length_m", length)?;
            positive("column_inertia_m4", inertia)?;
            positive("column_modulus_pa", modulus)?;
            height = Some(length);
            vec![column_storey_stiffness(count, modulus, inertia, length); n]
        }
    };
    let damping = match (raw.damping_ratios, &raw.rayleigh) {
        (Some(_), Some(_)) => return Err("give either damping_ratios or rayleigh, not both".into()),
        (Some(d), None) => d,
        // Placeholders that Building::new accepts, replaced by the Rayleigh damping below.
        (None, Some(_)) => vec![0.0; n],
        (None, None) if n == PAPER_DAMPING_RATIOS.len() => PAPER_DAMPING_RATIOS.to_vec(),
        (None, None) => return Err(format!("damping_ratios: give one ratio per mode ({n} floors), or rayleigh")),
    };
    let mut b = Building::new(masses, stiffness, damping).map_err(|e| match e {
        Error::Model(m) => m,
        other => other.to_string(),
    })?;
    let invalid = |e: crate::error::Invalid| e.message;
    if let Some(r) = raw.rayleigh {
        b = b.with_rayleigh(r.modes, r.ratios).map_err(invalid)?;
    }
    let heights =
        match (raw.storey_height_m, height) {
            (Some(_), Some(_)) => return Err(
                "give either storey_height_m or column_length_m (the columns' length is the storey height), not both"
                    .into(),
            ),
            (Some(h), None) => Some(h.per_storey("storey_height_m", n)?),
            (None, length) => length.map(|h| vec![h; n]),
        };
    if let Some(h) = heights {
        b = b.with_storey_heights(h).map_err(invalid)?;
    }
    match (raw.p_delta.unwrap_or(false), raw.gravity_load_n) {
        (false, Some(_)) => return Err("gravity_load_n is the load of P-Delta: set p_delta = true".into()),
        (false, None) => {}
        (true, load) => {
            let load = load.map_or(GravityLoad::FromMasses, GravityLoad::Given);
            b = b.with_p_delta(load).map_err(invalid)?;
        }
    }
    if let Some(h) = raw.hysteresis {
        b = hysteresis(h, &b)?;
    }
    Ok(b)
}
