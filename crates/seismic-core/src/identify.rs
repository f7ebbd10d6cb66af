//! `seismic identify`: the paper's §5 on a measurement. The base and a floor's absolute
//! accelerations are low-passed (zero phase), the amplitude ratio |floor / base| is estimated by
//! Welch's H1 with its coherence, and the parameters named in `[identify] fit` are fitted so that
//! the small-angle model's amplitude ratio (the quantity `seismic frf` computes) matches it: least
//! squares on the log amplitude over a band, weighted by coherence, by Levenberg-Marquardt (the
//! `levenberg-marquardt` crate), with standard errors from the Jacobian at the optimum.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};

use crate::design::{AbsorberSpec, DesignSettings, Designer, Tuning};
use crate::error::{Error, Result};
use crate::frf::FrequencyResponse;
use crate::model::LinearSystem;
use crate::model::{Building, Equations, Structure};

/// A parameter `[identify] fit` may name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// The damping ratio of absorber k (0-based).
    AbsorberDamping(usize),
    /// The frequency ratio of absorber k (0-based).
    AbsorberFrequency(usize),
    /// The modal damping ratio of the bare building's mode k (0-based).
    BuildingDamping(usize),
}

impl Parameter {
    /// The name as written in `fit` and in outputs.
    pub fn name(self) -> String {
        match self {
            Self::AbsorberDamping(k) => format!("absorber{}_damping", k + 1),
            Self::AbsorberFrequency(k) => format!("absorber{}_frequency", k + 1),
            Self::BuildingDamping(k) => format!("building_damping_{}", k + 1),
        }
    }
}

/// Validated `[identify]` settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Column names of time (s), base and floor acceleration.
    pub columns: [String; 3],
    /// Floor the floor accelerometer is on, 1-based.
    pub floor: usize,
    /// Factor from the file's acceleration units to m/s².
    pub to_m_s2: f64,
    /// Low-pass cutoff, Hz, and (even) Butterworth order.
    pub lowpass_hz: f64,
    /// Butterworth order (even).
    pub filter_order: usize,
    /// Welch segment length, s, and overlap fraction.
    pub segment_s: f64,
    /// Overlap of the segments, fraction.
    pub overlap: f64,
    /// Band of the fit, Hz.
    pub band_hz: (f64, f64),
    /// Parameters fitted.
    pub fit: Vec<Parameter>,
}

/// A measurement: base and floor absolute accelerations at a constant step.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Sample step, s.
    pub dt_s: f64,
    /// Base acceleration, m/s².
    pub base_m_s2: Vec<f64>,
    /// Floor absolute acceleration, m/s².
    pub floor_m_s2: Vec<f64>,
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// Which.
    pub parameter: Parameter,
    /// Its value before the fit (-).
    pub initial: f64,
    /// Its fitted value (-).
    pub fitted: f64,
    /// Standard error of the fitted value (-), from the Jacobian at the optimum (neighbouring
    /// Welch bins are correlated, so it is a lower bound).
    pub std_error: f64,
    /// For an absorber's damping: the physical value before and after, with its key
    /// (`damping_nms` or `damping_ns_per_m`).
    pub physical: Option<(&'static str, f64, f64)>,
}

/// Everything `seismic identify` computed.
#[derive(Debug, Clone)]
pub struct Identification {
    /// Scenario name.
    pub scenario: String,
    /// Settings used.
    pub settings: Settings,
    /// Frequencies of the estimate, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Measured amplitude ratio |H1|.
    pub measured: Vec<f64>,
    /// Coherence.
    pub coherence: Vec<f64>,
    /// The model's amplitude ratio before and after the fit.
    pub model_initial: Vec<f64>,
    /// After the fit.
    pub model_fitted: Vec<f64>,
    /// The fitted parameters.
    pub parameters: Vec<Fitted>,
    /// RMS of the weighted log residual over the band, before and after.
    pub residual_initial: f64,
    /// After the fit.
    pub residual_fitted: f64,
    /// Welch segments averaged.
    pub segments: usize,
    /// What makes the fit doubtful (low coherence, a poor fit, implausible values), in words.
    pub warnings: Vec<String>,
}

/// Reads a measurement file: a CSV (or whitespace) table with a header naming the columns.
pub fn read_measurement(path: &std::path::Path, s: &Settings) -> Result<Measurement> {
    let shown = path.display().to_string();
    let fail = |m: String| Error::Record { source_name: shown.clone(), message: m };
    let text = crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|e| fail(e.into()))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut lines =
        text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with(['#', '%']));
    let (header_line, header) = lines.next().ok_or_else(|| fail("the file is empty".into()))?;
    let split = |l: &str| -> Vec<String> {
        let fields: Vec<String> = if l.contains(',') {
            l.split(',').map(|x| x.trim().to_string()).collect()
        } else {
            l.split_whitespace().map(String::from).collect()
        };
        fields.into_iter().map(|f| f.trim_matches('"').to_string()).collect()
    };
    let names = split(header);
    if let Some(d) = names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)).map(|(_, n)| n) {
        return Err(fail(format!("line {}: two columns are named {d:?}", header_line + 1)));
    }
    let index = |name: &str| {
        names.iter().position(|n| n == name).ok_or_else(|| {
            fail(format!(
                "line {}: no column {name:?} (the header has {names:?}); set [identify] columns",
                header_line + 1
            ))
        })
    };
    let idx = [index(&s.columns[0])?, index(&s.columns[1])?, index(&s.columns[2])?];
    let (mut t, mut base, mut floor) = (Vec::new(), Vec::new(), Vec::new());
    for (i, line) in lines {
        let fields = split(line);
        if fields.len() != names.len() {
            return Err(fail(format!(
                "line {}: {} values under a header of {} names",
                i + 1,
                fields.len(),
                names.len()
            )));
        }
        let get = |k: usize| -> std::result::Result<f64, String> {
            let token = &fields[idx[k]];
            let v: f64 = token.parse().map_err(|_| format!("line {}: {token:?} is not a number", i + 1))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("line {}: {token:?} is not a finite number", i + 1))
            }
        };
        t.push(get(0).map_err(fail)?);
        base.push(get(1).map_err(fail)? * s.to_m_s2);
        floor.push(get(2).map_err(fail)? * s.to_m_s2);
    }
    let dt_s = crate::record::uniform_time_step(&t).map_err(|e| fail(e.into()))?;
    Ok(Measurement { dt_s, base_m_s2: base, floor_m_s2: floor })
}

/// What an identification starts from (what a scenario gives): the bare building, the absorbers
/// to design on it and how, and the file named in errors.
#[derive(Debug, Clone, Copy)]
pub struct Subject<'a> {
    /// Name of the scenario (reported in [`Identification::scenario`]).
    pub name: &'a str,
    /// The scenario's file, named in errors.
    pub path: &'a std::path::Path,
    /// The bare building (its modal damping ratios are the initial ones).
    pub building: &'a Building,
    /// The absorbers, designed as `seismic design` would (their tunings are the initial ones).
    pub absorbers: &'a [AbsorberSpec],
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// Floor whose response the design targets, 1-based.
    pub response_floor: usize,
    /// The optimiser and cost settings of the design.
    pub design: &'a DesignSettings,
}

/// The model's parameters: the absorbers' tunings and the building's damping ratios.
#[derive(Debug, Clone)]
struct Model<'a> {
    subject: &'a Subject<'a>,
    tunings: Vec<Tuning>,
    damping: Vec<f64>,
}

impl Model<'_> {
    fn value(&self, p: Parameter) -> f64 {
        match p {
            Parameter::AbsorberDamping(k) => self.tunings[k].damping_ratio,
            Parameter::AbsorberFrequency(k) => self.tunings[k].frequency_ratio,
            Parameter::BuildingDamping(k) => self.damping[k],
        }
    }

    fn with(&self, params: &[Parameter], values: &[f64]) -> Self {
        let mut m = self.clone();
        for (p, v) in params.iter().zip(values) {
            match *p {
                Parameter::AbsorberDamping(k) => m.tunings[k].damping_ratio = *v,
                Parameter::AbsorberFrequency(k) => m.tunings[k].frequency_ratio = *v,
                Parameter::BuildingDamping(k) => m.damping[k] = *v,
            }
        }
        m
    }

    /// The bare building with these modal damping ratios.
    fn building(&self) -> Result<Building> {
        let b = self.subject.building;
        b.with_damping_ratios(self.damping.clone())
    }

    /// The designed absorbers of these parameters on `building`.
    fn absorbers_on(&self, building: &Building) -> Result<Vec<crate::design::DesignedAbsorber>> {
        let s = self.subject;
        let designer = Designer::new(building, s.absorbers, s.gravity_m_s2, s.response_floor, s.design)?;
        Ok(designer.fixed_design(&self.tunings, crate::design::TuningName::Manual)?.absorbers)
    }

    /// The designed absorbers of these parameters.
    fn absorbers(&self) -> Result<Vec<crate::design::DesignedAbsorber>> {
        self.absorbers_on(&self.building()?)
    }

    /// The amplitude ratio |floor / base| of the small-angle model at `freqs`.
    fn curve(&self, floor: usize, freqs: &[f64]) -> Result<Vec<f64>> {
        let building = self.building()?;
        let absorbers = self.absorbers_on(&building)?.iter().map(|d| d.absorber).collect();
        let structure = Structure::new(&building, absorbers, Equations::Linear, self.subject.gravity_m_s2)?;
        Ok(FrequencyResponse::new(LinearSystem::at_rest(&structure), floor - 1).curve(freqs))
    }
}

/// The least-squares problem of the fit, in the logarithms of the parameters (kept positive).
struct Fit<'a> {
    model: &'a Model<'a>,
    params: &'a [Parameter],
    floor: usize,
    freqs: &'a [f64],
    log_measured: Vec<f64>,
    weights: Vec<f64>,
    x: DVector<f64>,
}

impl Fit<'_> {
    fn residuals_at(&self, x: &DVector<f64>) -> Option<DVector<f64>> {
        let values: Vec<f64> = x.iter().map(|v| v.exp()).collect();
        let curve = self.model.with(self.params, &values).curve(self.floor, self.freqs).ok()?;
        let r: Vec<f64> =
            curve.iter().zip(&self.log_measured).zip(&self.weights).map(|((m, y), w)| w * (m.ln() - y)).collect();
        r.iter().all(|v| v.is_finite()).then(|| DVector::from_vec(r))
    }

    fn jacobian_at(&self, x: &DVector<f64>) -> Option<DMatrix<f64>> {
        let r0 = self.residuals_at(x)?;
        let mut j = DMatrix::zeros(r0.len(), x.len());
        for c in 0..x.len() {
            let h = 1e-6 * x[c].abs().max(1.0);
            let (mut up, mut down) = (x.clone(), x.clone());
            up[c] += h;
            down[c] -= h;
            let d = (self.residuals_at(&up)? - self.residuals_at(&down)?) / (2.0 * h);
            j.set_column(c, &d);
        }
        Some(j)
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Fit<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.residuals_at(&self.x)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        self.jacobian_at(&self.x)
    }
}

/// Identifies the parameters of `[identify] fit` from `m`.
pub fn identify(subject: &Subject, s: &Settings, m: &Measurement) -> Result<Identification> {
    let fail =
        |message: String| Error::Scenario { path: subject.path.to_path_buf(), message: format!("identify: {message}") };
    if s.fit.is_empty() {
        return Err(fail("[identify] fit names nothing to fit (the scenario has no absorbers?)".into()));
    }
    let nyquist = 0.5 / m.dt_s;
    if s.band_hz.1 >= nyquist || s.lowpass_hz >= nyquist {
        return Err(fail(format!(
            "the band ({} Hz) and the low-pass ({} Hz) must lie below the measurement's {nyquist} Hz Nyquist frequency",
            s.band_hz.1, s.lowpass_hz
        )));
    }
    if s.lowpass_hz < s.band_hz.1 {
        return Err(fail(format!(
            "lowpass_hz = {} cuts into the fit band ({}-{} Hz): give a cutoff above the band",
            crate::numbers::show(s.lowpass_hz),
            s.band_hz.0,
            s.band_hz.1
        )));
    }
    let segment_f = s.segment_s / m.dt_s;
    if segment_f < 64.0 {
        return Err(fail(format!(
            "segment_s = {} s holds {} samples at the measurement's {} s step: give a segment of 64 samples or more",
            crate::numbers::show(s.segment_s),
            segment_f.floor(),
            crate::numbers::show(m.dt_s)
        )));
    }
    if segment_f > m.base_m_s2.len() as f64 {
        return Err(fail(format!(
            "the measurement holds {} samples ({:.1} s), less than one {} s segment (segment_s)",
            m.base_m_s2.len(),
            m.base_m_s2.len() as f64 * m.dt_s,
            crate::numbers::show(s.segment_s)
        )));
    }
    let segment = segment_f.round() as usize;
    if m.floor_m_s2.iter().all(|v| *v == m.floor_m_s2[0]) {
        return Err(fail("the floor signal is constant: it carries no response to estimate".into()));
    }
    let base = crate::signal::lowpass_zero_phase(&m.base_m_s2, m.dt_s, s.lowpass_hz, s.filter_order)
        .map_err(|e| fail(e.into()))?;
    let floor = crate::signal::lowpass_zero_phase(&m.floor_m_s2, m.dt_s, s.lowpass_hz, s.filter_order)
        .map_err(|e| fail(e.into()))?;
    let est = crate::signal::h1(&base, &floor, m.dt_s, segment, s.overlap);
    let in_band: Vec<usize> = (0..est.frequencies_hz.len())
        .filter(|&k| (s.band_hz.0..=s.band_hz.1).contains(&est.frequencies_hz[k]))
        .collect();
    let energy: f64 = in_band.iter().map(|&k| est.gxx[k]).sum();
    let total: f64 = est.gxx.iter().sum();
    if in_band.len() < 4 || !(energy > 1e-6 * total) || !(energy > 0.0) {
        return Err(fail(format!(
            "the base signal has no energy in the {}-{} Hz band: nothing to estimate the amplitude ratio from",
            s.band_hz.0, s.band_hz.1
        )));
    }
    let designer = Designer::new(
        subject.building,
        subject.absorbers,
        subject.gravity_m_s2,
        subject.response_floor,
        subject.design,
    )?;
    let design = designer.design(&|i| subject.absorbers[i].tuning, None)?;
    let model = Model {
        subject,
        tunings: design.absorbers.iter().map(|d| d.tuning).collect(),
        damping: subject.building.damping_ratios().to_vec(),
    };
    let freqs: Vec<f64> = in_band.iter().map(|&k| est.frequencies_hz[k]).collect();
    let measured: Vec<f64> = est.h1.iter().map(|h| h.norm()).collect();
    let fit = Fit {
        model: &model,
        params: &s.fit,
        floor: s.floor,
        freqs: &freqs,
        log_measured: in_band.iter().map(|&k| measured[k].ln()).collect(),
        weights: in_band.iter().map(|&k| est.coherence[k].sqrt()).collect(),
        x: DVector::from_iterator(s.fit.len(), s.fit.iter().map(|p| model.value(*p).ln())),
    };
    let x0 = fit.x.clone();
    let r0 = fit.residuals_at(&x0).ok_or_else(|| fail("the initial model has no finite response".into()))?;
    let (fit, report) = LevenbergMarquardt::new().minimize(fit);
    if !report.termination.was_successful() {
        return Err(fail(format!(
            "the fit did not converge ({:?}): the model loses its response near these parameters; fit fewer, or widen band_hz",
            report.termination
        )));
    }
    let x = fit.x.clone();
    let r = fit.residuals_at(&x).ok_or_else(|| fail("the fitted model has no finite response".into()))?;
    let j = fit.jacobian_at(&x).ok_or_else(|| fail("no Jacobian at the fit".into()))?;
    let dof = (r.len() as f64 - x.len() as f64).max(1.0);
    let s2 = r.norm_squared() / dof;
    let cov = (j.transpose() * &j)
        .try_inverse()
        .ok_or_else(|| fail("the fitted parameters are not independent (singular JᵀJ): fit fewer".into()))?
        * s2;
    let fitted_values: Vec<f64> = x.iter().map(|v| v.exp()).collect();
    let fitted_model = model.with(&s.fit, &fitted_values);
    let before = model.absorbers()?;
    let after = fitted_model.absorbers()?;
    let parameters = s
        .fit
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let physical = match p {
                Parameter::AbsorberDamping(k) => {
                    let damping = |a: &crate::model::Absorber| a.parameters()[a.damping_parameter()];
                    let (b, f) = (damping(&before[k].absorber), damping(&after[k].absorber));
                    Some((b.name, b.value, f.value))
                }
                _ => None,
            };
            Fitted {
                parameter: p,
                initial: x0[i].exp(),
                fitted: fitted_values[i],
                std_error: fitted_values[i] * cov[(i, i)].max(0.0).sqrt(),
                physical,
            }
        })
        .collect();
    let rms = |v: &DVector<f64>| (v.norm_squared() / v.len() as f64).sqrt();
    let mut warnings = Vec::new();
    let coherence = in_band.iter().map(|&k| est.coherence[k]).sum::<f64>() / in_band.len() as f64;
    if coherence < 0.5 {
        warnings.push(format!(
            "the mean coherence over the band is {coherence:.2}: the floor signal is mostly noise or not the base's response; the fit means little"
        ));
    }
    if rms(&r) > 0.2 {
        warnings.push(format!(
            "the fitted model misses the measurement by {:.2} in log amplitude (RMS): check the columns, units and floor",
            rms(&r)
        ));
    }
    for (i, (p, v)) in s.fit.iter().zip(&fitted_values).enumerate() {
        let se = v * cov[(i, i)].max(0.0).sqrt();
        if matches!(p, Parameter::AbsorberDamping(_) | Parameter::BuildingDamping(_)) && *v > 1.0 {
            warnings.push(format!("{} = {v:.3} is past critical damping: implausible", p.name()));
        }
        if se > 0.5 * v {
            warnings
                .push(format!("{} = {v:.4} is not determined by the measurement (standard error {se:.4})", p.name()));
        }
    }
    Ok(Identification {
        scenario: subject.name.to_string(),
        warnings,
        settings: s.clone(),
        model_initial: model.curve(s.floor, &est.frequencies_hz)?,
        model_fitted: fitted_model.curve(s.floor, &est.frequencies_hz)?,
        frequencies_hz: est.frequencies_hz,
        measured,
        coherence: est.coherence,
        parameters,
        residual_initial: rms(&r0),
        residual_fitted: rms(&r),
        segments: est.segments,
    })
}
