//! `[sweep]`: the mass-ratio lines or grid, the designs and the scales (with the default sweep of
//! each ratio from 1x to 4x its value when the section is absent).

use super::checks::*;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSweep {
    pub(crate) mu1: Option<RawRange>,
    pub(crate) mu2: Option<RawRange>,
    pub(crate) mode: Option<SweepMode>,
    pub(crate) designs: Option<Vec<TuningName>>,
    pub(crate) scales: Option<Vec<f64>>,
}

/// A list of values, or `{ start, stop, count }` evenly spaced (both ends included).
#[derive(Debug)]
pub(crate) enum RawRange {
    List(Vec<f64>),
    Span { start: f64, stop: f64, count: usize },
}

/// Reads a range with a message that says what is wrong with it (serde's untagged enums say
/// only that nothing matched).
impl<'de> Deserialize<'de> for RawRange {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(RangeVisitor)
    }
}

/// What reads a [`RawRange`] from either form.
struct RangeVisitor;

impl<'de> serde::de::Visitor<'de> for RangeVisitor {
    type Value = RawRange;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a list of values or { start, stop, count }")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<RawRange, A::Error> {
        let mut values = Vec::new();
        while let Some(v) = seq.next_element::<f64>()? {
            values.push(v);
        }
        Ok(RawRange::List(values))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> std::result::Result<RawRange, A::Error> {
        use serde::de::Error as _;
        let (mut start, mut stop, mut count) = (None, None, None);
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "start" => start = Some(map.next_value::<f64>()?),
                "stop" => stop = Some(map.next_value::<f64>()?),
                "count" => {
                    let n = map.next_value::<i64>()?;
                    count = Some(usize::try_from(n).map_err(|_| {
                        A::Error::custom(format!("count = {n} must be a whole number of points, 1 or more"))
                    })?);
                }
                other => {
                    return Err(A::Error::custom(format!(
                        "unknown key `{other}` in a range: a range is {{ start, stop, count }}"
                    )))
                }
            }
        }
        let missing =
            |k: &str| A::Error::custom(format!("the range has no `{k}`: a range is {{ start, stop, count }}"));
        Ok(RawRange::Span {
            start: start.ok_or_else(|| missing("start"))?,
            stop: stop.ok_or_else(|| missing("stop"))?,
            count: count.ok_or_else(|| missing("count"))?,
        })
    }
}

/// How the mass ratios of a sweep are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepMode {
    /// Each ratio varied with the others at their base values (the paper's Figs. 14-15).
    Lines,
    /// The full product of the ratios.
    Grid,
}

/// A validated `[sweep]`: which absorbers' mass ratios vary over which values.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSettings {
    /// Per varied absorber (0-based index): its mass ratios (-).
    pub ratios: Vec<(usize, Vec<f64>)>,
    /// Lines or grid.
    pub mode: SweepMode,
    /// Design methods applied at every point.
    pub designs: Vec<TuningName>,
    /// Record scale factors (-), each applied on top of the record's own `scale`.
    pub scales: Vec<f64>,
}

pub(crate) fn range_values(key: &str, r: RawRange) -> std::result::Result<Vec<f64>, String> {
    let values = match r {
        RawRange::List(v) => v,
        RawRange::Span { start, stop, count } => {
            if count == 0 {
                return Err(format!("{key}: count = 0 gives no points"));
            }
            if count > MAX_SWEEP_POINTS {
                return Err(format!("{key}: count = {count} is above the limit of {MAX_SWEEP_POINTS} points"));
            }
            if count == 1 && stop != start {
                return Err(format!(
                    "{key}: count = 1 has no room for both ends (start = {start}, stop = {stop}): give count = 2 or more, or a list"
                ));
            }
            if count == 1 {
                vec![start]
            } else {
                (0..count)
                    .map(|i| crate::numbers::tidy(start + (stop - start) * i as f64 / (count - 1) as f64))
                    .collect()
            }
        }
    };
    if values.is_empty() {
        return Err(format!("{key} is empty"));
    }
    if values.len() > MAX_SWEEP_POINTS {
        return Err(format!("{key}: {} values, above the limit of {MAX_SWEEP_POINTS}", values.len()));
    }
    no_duplicates(key, &values)?;
    for &mu in &values {
        super::absorbers::check_mass_ratio(&format!("{key}: mass ratio"), mu)?;
    }
    Ok(values)
}

pub(crate) fn sweep(raw: Option<RawSweep>, absorbers: &[AbsorberSpec]) -> std::result::Result<SweepSettings, String> {
    let given = raw.is_some();
    let raw = raw.unwrap_or(RawSweep { mu1: None, mu2: None, mode: None, designs: None, scales: None });
    let base = |i: usize| match absorbers.get(i).map(|a| a.mass) {
        Some(MassSpec::Ratio(mu)) => Some(mu),
        _ => None,
    };
    let mut ratios = Vec::new();
    for (i, (key, range)) in [("mu1", raw.mu1), ("mu2", raw.mu2)].into_iter().enumerate() {
        match (range, base(i)) {
            (Some(r), Some(_)) => ratios.push((i, range_values(key, r)?)),
            (Some(_), None) => return Err(format!("{key} needs absorber #{} given by mass_ratio", i + 1)),
            (None, Some(mu)) if !given => {
                ratios.push((i, (0..31).map(|k| crate::numbers::tidy(mu * (1.0 + 3.0 * k as f64 / 30.0))).collect()))
            }
            (None, _) => {}
        }
    }
    let designs = raw.designs.unwrap_or_else(|| vec![TuningName::FixedPoints, TuningName::Ga]);
    if designs.is_empty() || designs.contains(&TuningName::Manual) {
        return Err("designs: list one or more design methods (\"manual\" is not one)".into());
    }
    if let Some(d) = designs.iter().enumerate().find(|(i, d)| designs[..*i].contains(d)).map(|(_, d)| d) {
        return Err(format!("designs lists {:?} twice", d.label()));
    }
    let scales = raw.scales.unwrap_or_else(|| vec![1.0]);
    if scales.is_empty() {
        return Err("scales is empty".into());
    }
    if scales.len() > MAX_SCALES {
        return Err(format!("scales: {} values, above the limit of {MAX_SCALES}", scales.len()));
    }
    no_duplicates("scales", &scales)?;
    if let Some(s) = scales.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
        return Err(format!("scales: {s} must be positive"));
    }
    let mode = raw.mode.unwrap_or(SweepMode::Lines);
    let points: f64 = match mode {
        SweepMode::Lines => ratios.iter().map(|(_, v)| v.len() as f64).sum(),
        SweepMode::Grid => ratios.iter().map(|(_, v)| v.len() as f64).product(),
    };
    if points > MAX_SWEEP_POINTS as f64 {
        return Err(format!(
            "the sweep has {points:.0} points, above the limit of {MAX_SWEEP_POINTS}: give fewer values"
        ));
    }
    Ok(SweepSettings { ratios, mode, designs, scales })
}
