//! `[building]`: floor masses and storey stiffnesses (given or from the columns) and damping;
//! the defaults are the paper's Table 1.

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
}

/// The paper's building (Table 1, §4 damping), as the defaults of `[building]` give it.
pub fn paper_building() -> Building {
    building(RawBuilding::default()).expect("the paper's building is valid").0
}

/// The building and, where given by columns, the storey height (m).
pub(crate) fn building(raw: RawBuilding) -> std::result::Result<(Building, Option<f64>), String> {
    let masses = raw.floor_masses_kg.unwrap_or_else(|| PAPER_FLOOR_MASSES_KG.to_vec());
    let n = masses.len();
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
    let damping = match raw.damping_ratios {
        Some(d) => d,
        None if n == PAPER_DAMPING_RATIOS.len() => PAPER_DAMPING_RATIOS.to_vec(),
        None => return Err(format!("damping_ratios: give one ratio per mode ({n} floors)")),
    };
    let b = Building::new(masses, stiffness, damping).map_err(|e| match e {
        Error::Model(m) => m,
        other => other.to_string(),
    })?;
    Ok((b, height))
}
