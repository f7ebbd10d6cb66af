//! `[[absorbers]]`: the common keys (kind, floor, mode, mass, tuning), the rest handed to the
//! kind found in the registry.

use super::checks::*;

/// Takes the value of `key` from `table` as `T`, naming the key on a type error.
pub(crate) fn take_typed<T: serde::de::DeserializeOwned>(
    table: &mut toml::Table,
    key: &str,
) -> std::result::Result<Option<T>, String> {
    match table.remove(key) {
        None => Ok(None),
        Some(v) => {
            let shown = shown_in_one_line(&v);
            T::deserialize(v)
                .map(Some)
                .map_err(|e| format!("{key} = {shown}: {}", crate::error::one_line(e.to_string().trim())))
        }
    }
}

/// `v` as written in TOML, on one line: a string quoted with its line breaks escaped (TOML
/// itself would write a multi-line string).
fn shown_in_one_line(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("{s:?}"),
        other => crate::error::one_line(&other.to_string()),
    }
}

/// The kind-specific keys left in `table`, as numbers; a key's name escaped (`"a\nb" = 1`
/// names no key of any kind, and is shown in errors on one line).
pub(crate) fn kind_keys(table: toml::Table) -> std::result::Result<Keys, String> {
    let values = table
        .into_iter()
        .map(|(k, v)| {
            let k = k.escape_debug().to_string();
            match v {
                toml::Value::Float(x) => Ok((k, x)),
                toml::Value::Integer(i) => Ok((k, i as f64)),
                other => Err(format!("{k} = {} must be a number", shown_in_one_line(&other))),
            }
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    Ok(Keys::new(values))
}

pub(crate) fn absorber(
    index: usize,
    mut a: toml::Table,
    floors: usize,
    building_mass_kg: f64,
) -> std::result::Result<AbsorberSpec, String> {
    let kind_name: String = take_typed(&mut a, "kind")?.ok_or("give the kind (kind = \"pendulum\", ...)")?;
    let kind = devices::kind(&kind_name).ok_or_else(|| {
        let kinds: Vec<String> = devices::names().iter().map(|k| format!("`{k}`")).collect();
        format!("kind = {kind_name:?} is not a device kind: expected one of {}", kinds.join(", "))
    })?;
    let floor: usize = take_typed(&mut a, "floor")?.ok_or("give the floor it stands on (floor = 1, 2, ...)")?;
    let mode: Option<usize> = take_typed(&mut a, "mode")?;
    let mass_ratio: Option<f64> = take_typed(&mut a, "mass_ratio")?;
    let mass_kg: Option<f64> = take_typed(&mut a, "mass_kg")?;
    let tuning: TuningName = take_typed(&mut a, "tuning")?.unwrap_or(TuningName::FixedPoints);
    if floor == 0 || floor > floors {
        return Err(format!("floor = {floor} does not exist (the building has floors 1 to {floors})"));
    }
    if let Some(m) = mode {
        if m == 0 || m > floors {
            return Err(format!("mode = {m} does not exist (the building has modes 1 to {floors})"));
        }
    }
    let mut keys = kind_keys(a)?;
    let device = kind.parse(&mut keys, tuning.label()).map_err(|e| match keys.first_name() {
        Some(k) => format!("{e} ({k} is not a key of {})", crate::model::spec::an_absorber_of(kind.name())),
        None => e.message,
    })?;
    keys.finish(kind.name())?;
    let mass = match (mass_ratio, mass_kg, device.own_mass_kg()) {
        (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => {
            return Err(format!(
                "a manual {} has the mass its own keys give; remove mass_ratio and mass_kg",
                kind.name()
            ))
        }
        (None, None, Some(m)) => {
            mass_in_kg("its liquid's mass density_kg_m3 × area_m2 × length_m (kg)", m, building_mass_kg)?
        }
        (Some(_), Some(_), None) => return Err("give mass_ratio or mass_kg, not both".into()),
        (Some(mu), None, None) => {
            check_mass_ratio("mass_ratio", mu)?;
            if mode.is_none() {
                return Err("mass_ratio needs the target mode (mode = 1, 2, ...)".into());
            }
            MassSpec::Ratio(mu)
        }
        (None, Some(m), None) => {
            positive("mass_kg", m)?;
            mass_in_kg("mass_kg", m, building_mass_kg)?
        }
        (None, None, None) => return Err("give mass_ratio (with mode) or mass_kg".into()),
    };
    if tuning != TuningName::Manual && mode.is_none() {
        return Err(format!("tuning = \"{}\" needs the target mode (mode = 1, 2, ...)", tuning.label()));
    }
    Ok(AbsorberSpec { index, device, floor, mode, mass, tuning })
}

/// A mass in kg, within the limits relative to the building's `building_mass_kg`.
pub(crate) fn mass_in_kg(key: &str, m: f64, building_mass_kg: f64) -> std::result::Result<MassSpec, String> {
    if m > MAX_MASS_RATIO * building_mass_kg {
        return Err(format!(
            "{key} = {} is above {MAX_MASS_RATIO} times the building's {building_mass_kg} kg: not a vibration absorber",
            crate::numbers::show(m)
        ));
    }
    if m < MIN_ABSORBER_MASS_FRACTION * building_mass_kg {
        return Err(format!(
            "{key} = {} is below {MIN_ABSORBER_MASS_FRACTION:e} of the building's {building_mass_kg} kg: so light an absorber does nothing measurable and leaves the mass matrix singular", crate::numbers::show(m)
        ));
    }
    Ok(MassSpec::Kilograms(m))
}

/// Refuses a mass ratio (given as `key`) outside what a vibration absorber can be: not a
/// positive number, above [`MAX_MASS_RATIO`] or below [`MIN_ABSORBER_MASS_FRACTION`].
pub(crate) fn check_mass_ratio(key: &str, mu: f64) -> std::result::Result<(), String> {
    positive(key, mu)?;
    if mu > MAX_MASS_RATIO {
        return Err(format!(
            "{key} = {} is above {MAX_MASS_RATIO}: an absorber heavier than the building is not a vibration absorber",
            crate::numbers::show(mu)
        ));
    }
    if mu < MIN_ABSORBER_MASS_FRACTION {
        return Err(format!(
            "{key} = {} is below {MIN_ABSORBER_MASS_FRACTION:e}: so light an absorber does nothing measurable and leaves the mass matrix singular", crate::numbers::show(mu)
        ));
    }
    Ok(())
}
