//! `[identify]`: how a measurement is read and what is fitted.

use super::checks::*;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawIdentify {
    pub(crate) time_column: Option<String>,
    pub(crate) base_column: Option<String>,
    pub(crate) floor_column: Option<String>,
    pub(crate) floor: Option<usize>,
    pub(crate) units: Option<String>,
    pub(crate) lowpass_hz: Option<f64>,
    pub(crate) filter_order: Option<usize>,
    pub(crate) segment_s: Option<f64>,
    pub(crate) overlap: Option<f64>,
    pub(crate) band_hz: Option<[f64; 2]>,
    pub(crate) fit: Option<Vec<String>>,
}

pub(crate) fn identify_settings(
    raw: Option<RawIdentify>,
    floors: usize,
    absorbers: usize,
    response_floor: usize,
) -> std::result::Result<crate::identify::Settings, String> {
    use crate::identify::{Parameter, Settings};
    let raw = raw.unwrap_or_default();
    let floor = raw.floor.unwrap_or(response_floor);
    if floor == 0 || floor > floors {
        return Err(format!("floor = {floor} does not exist (floors 1 to {floors})"));
    }
    let units = raw.units.as_deref().unwrap_or("m/s2");
    let to_m_s2 = AccelerationUnits::parse(units)
        .ok_or_else(|| format!("units = {units:?}: expected \"g\", \"m/s2\" or \"cm/s2\""))?
        .to_m_s2();
    let lowpass_hz = raw.lowpass_hz.unwrap_or(10.0);
    positive("lowpass_hz", lowpass_hz)?;
    let filter_order = raw.filter_order.unwrap_or(4);
    if !(2..=8).contains(&filter_order) || filter_order % 2 == 1 {
        return Err(format!("filter_order = {filter_order}: give 2, 4, 6 or 8"));
    }
    let segment_s = raw.segment_s.unwrap_or(60.0);
    positive("segment_s", segment_s)?;
    let overlap = raw.overlap.unwrap_or(0.5);
    if !(0.0..0.95).contains(&overlap) {
        return Err(format!("overlap = {overlap} must lie in [0, 0.95)"));
    }
    let (lo, hi) = ordered_pair("band_hz", raw.band_hz.unwrap_or([0.5, 10.0]))?;
    if !(lo > 0.0 && hi > lo) {
        return Err(format!("band_hz = [{lo}, {hi}]: give 0 < low < high"));
    }
    let names = raw.fit.unwrap_or_else(|| vec!["absorber_damping".into()]);
    let mut fit = Vec::new();
    for n in &names {
        let indexed = |prefix: &str,
                       count: usize,
                       make: fn(usize) -> Parameter|
         -> Option<std::result::Result<Vec<Parameter>, String>> {
            let rest = n.strip_prefix(prefix)?;
            Some(match rest.parse::<usize>() {
                Ok(k) if (1..=count).contains(&k) => Ok(vec![make(k - 1)]),
                _ => Err(format!("fit: {n:?}: give {prefix}1 to {prefix}{count}")),
            })
        };
        let found = match n.as_str() {
            "absorber_damping" => Ok((0..absorbers).map(Parameter::AbsorberDamping).collect()),
            "absorber_frequency" => Ok((0..absorbers).map(Parameter::AbsorberFrequency).collect()),
            "building_damping" => Ok((0..floors).map(Parameter::BuildingDamping).collect()),
            _ => indexed("building_damping_", floors, Parameter::BuildingDamping)
                .or_else(|| n.strip_suffix("_damping").and_then(|a| a.strip_prefix("absorber")).map(|k| match k.parse::<usize>() {
                    Ok(k) if (1..=absorbers).contains(&k) => Ok(vec![Parameter::AbsorberDamping(k - 1)]),
                    _ => Err(format!("fit: {n:?}: no such absorber (1 to {absorbers})")),
                }))
                .or_else(|| n.strip_suffix("_frequency").and_then(|a| a.strip_prefix("absorber")).map(|k| match k.parse::<usize>() {
                    Ok(k) if (1..=absorbers).contains(&k) => Ok(vec![Parameter::AbsorberFrequency(k - 1)]),
                    _ => Err(format!("fit: {n:?}: no such absorber (1 to {absorbers})")),
                }))
                .unwrap_or_else(|| Err(format!("fit: {n:?}: give absorber_damping, absorberK_damping, absorber_frequency, absorberK_frequency, building_damping or building_damping_K"))),
        }?;
        for p in found {
            if !fit.contains(&p) {
                fit.push(p);
            }
        }
    }
    Ok(Settings {
        columns: [
            raw.time_column.unwrap_or_else(|| "time_s".into()),
            raw.base_column.unwrap_or_else(|| "base_acc_m_s2".into()),
            raw.floor_column.unwrap_or_else(|| "floor_acc_m_s2".into()),
        ],
        floor,
        to_m_s2,
        lowpass_hz,
        filter_order,
        segment_s,
        overlap,
        band_hz: (lo, hi),
        fit,
    })
}
