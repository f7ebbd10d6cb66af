//! `[design]`: the optimisers' settings and what the design and FRF reports show.

use super::checks::*;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDesign {
    pub(crate) methods: Option<Vec<TuningName>>,
    pub(crate) bands_hz: Option<Vec<[f64; 2]>>,
    pub(crate) weights: Option<Vec<f64>>,
    pub(crate) frequency_ratio_bounds: Option<[f64; 2]>,
    pub(crate) damping_ratio_bounds: Option<[f64; 2]>,
    pub(crate) population: Option<usize>,
    pub(crate) mutation_rate: Option<f64>,
    pub(crate) keep_fraction: Option<f64>,
    pub(crate) max_generations: Option<usize>,
    pub(crate) stall_generations: Option<usize>,
    pub(crate) seed: Option<u64>,
    pub(crate) peak_grid: Option<usize>,
    pub(crate) j1_evaluations: Option<usize>,
    pub(crate) frf_max_hz: Option<f64>,
    pub(crate) frf_points: Option<usize>,
    pub(crate) family_multipliers: Option<Vec<f64>>,
    pub(crate) frf_amplitude: Option<String>,
}

/// What `seismic design` and `seismic frf` compare and plot.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignReport {
    /// Methods compared side by side.
    pub methods: Vec<TuningName>,
    /// Upper end of the FRF plots, Hz.
    pub frf_max_hz: f64,
    /// Points of the FRF plots.
    pub frf_points: usize,
    /// Multipliers of the reference mass ratios for the FRF families (paper Figs. 9-12).
    pub family_multipliers: Vec<f64>,
    /// Whether the FRF figures' amplitude axis is logarithmic (`frf_amplitude = "log"`, the
    /// default) or linear (`"linear"`).
    pub frf_log_amplitude: bool,
}

pub(crate) fn design(d: RawDesign) -> std::result::Result<(DesignSettings, DesignReport), String> {
    let mut s = DesignSettings::default();
    if let Some(bands) = &d.bands_hz {
        if bands.is_empty() {
            return Err("bands_hz is empty: give at least one [low, high] band".into());
        }
        s.bands = bands.iter().map(|b| Band { lo_hz: b[0], hi_hz: b[1], weight: 1.0 / bands.len() as f64 }).collect();
    }
    for (i, b) in s.bands.iter().enumerate() {
        if !(b.lo_hz.is_finite() && b.hi_hz.is_finite() && b.lo_hz >= 0.0 && b.hi_hz > b.lo_hz) {
            return Err(format!(
                "bands_hz[{i}] = [{}, {}] is empty or negative: give 0 <= low < high",
                b.lo_hz, b.hi_hz
            ));
        }
    }
    if let Some(w) = &d.weights {
        if w.len() != s.bands.len() {
            return Err(format!("weights has {} entries for {} bands", w.len(), s.bands.len()));
        }
        if let Some(x) = w.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            return Err(format!("weights: {x} must be zero or positive"));
        }
        for (b, x) in s.bands.iter_mut().zip(w) {
            b.weight = *x;
        }
    }
    if let Some(p) = d.frequency_ratio_bounds {
        s.frequency_ratio_bounds = ordered_pair("frequency_ratio_bounds", p)?;
        if p[0] <= 0.0 {
            return Err(format!("frequency_ratio_bounds = [{}, {}]: the lower bound must be positive", p[0], p[1]));
        }
    }
    if let Some(p) = d.damping_ratio_bounds {
        s.damping_ratio_bounds = ordered_pair("damping_ratio_bounds", p)?;
        if p[0] < 0.0 {
            return Err(format!("damping_ratio_bounds = [{}, {}]: damping cannot be negative", p[0], p[1]));
        }
    }
    let mut ga = GaSettings::default();
    if let Some(p) = d.population {
        if p < 2 {
            return Err(format!("population = {p}: the GA needs at least 2 members"));
        }
        at_most("population", p, MAX_POPULATION)?;
        ga.population = p;
    }
    if let Some(m) = d.mutation_rate {
        if !(0.0..=1.0).contains(&m) {
            return Err(format!("mutation_rate = {m} must lie in [0, 1]"));
        }
        ga.mutation_rate = m;
    }
    if let Some(k) = d.keep_fraction {
        if !(k > 0.0 && k <= 1.0) {
            return Err(format!("keep_fraction = {k} must lie in (0, 1]"));
        }
        ga.keep_fraction = k;
    }
    ga.max_generations = d.max_generations.unwrap_or(ga.max_generations);
    at_most("max_generations", ga.max_generations, MAX_GENERATIONS)?;
    if ga.population.saturating_mul(ga.max_generations) > MAX_GA_EVALUATIONS {
        return Err(format!(
            "population × max_generations = {} × {} is above the limit of {MAX_GA_EVALUATIONS} cost evaluations (about 400 s)",
            ga.population, ga.max_generations
        ));
    }
    ga.stall_generations = d.stall_generations.unwrap_or(ga.stall_generations).max(1);
    s.ga = ga;
    s.seed = d.seed.unwrap_or(s.seed);
    if let Some(g) = d.peak_grid {
        if g < 4 {
            return Err(format!("peak_grid = {g}: give at least 4 intervals per band"));
        }
        at_most("peak_grid", g, MAX_PEAK_GRID)?;
        s.peak_grid = g;
    }
    s.j1_evaluations = d.j1_evaluations.unwrap_or(s.j1_evaluations);
    at_most("j1_evaluations", s.j1_evaluations, MAX_GENERATIONS)?;
    let methods = d.methods.unwrap_or_else(|| DEFAULT_METHODS.to_vec());
    if methods.is_empty() || methods.contains(&TuningName::Manual) {
        return Err("methods: list one or more design methods (\"manual\" is not one)".into());
    }
    let frf_max_hz = d.frf_max_hz.unwrap_or(10.0);
    positive("frf_max_hz", frf_max_hz)?;
    if frf_max_hz > 1e4 {
        return Err(format!(
            "frf_max_hz = {} is above 10 kHz, past any structural response",
            crate::numbers::show(frf_max_hz)
        ));
    }
    let frf_points = d.frf_points.unwrap_or(1001);
    if frf_points < 2 {
        return Err(format!("frf_points = {frf_points}: give at least 2"));
    }
    at_most("frf_points", frf_points, MAX_FRF_POINTS)?;
    let family_multipliers = d.family_multipliers.unwrap_or_else(|| vec![1.0, 2.0, 3.0, 4.0]);
    if let Some(m) = family_multipliers.iter().find(|m| !(m.is_finite() && **m > 0.0)) {
        return Err(format!("family_multipliers: {m} must be positive"));
    }
    at_most("family_multipliers' length", family_multipliers.len(), MAX_FAMILY)?;
    no_duplicates("family_multipliers", &family_multipliers)?;
    if let Some(m) = methods.iter().enumerate().find(|(i, m)| methods[..*i].contains(m)).map(|(_, m)| m) {
        return Err(format!("methods lists {:?} twice", m.label()));
    }
    let frf_log_amplitude = match d.frf_amplitude.as_deref() {
        None | Some("log") => true,
        Some("linear") => false,
        Some(other) => return Err(format!("frf_amplitude = {other:?}: give \"log\" or \"linear\"")),
    };
    Ok((s, DesignReport { methods, frf_max_hz, frf_points, family_multipliers, frf_log_amplitude }))
}
