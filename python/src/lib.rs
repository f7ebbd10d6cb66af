//! `seismic._seismic`: the Python extension module. It only converts types: every job is the
//! library's own (`seismic::app`, `seismic::sweep`, ...), every table the bytes the CLI writes
//! (`seismic::output`), every error the library's message. The `seismic` Python package
//! (python/seismic/__init__.py) turns these into numpy arrays and pandas DataFrames.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use seismic::interrupt;
use seismic::record::{AccelerationUnits, GroundMotion, RecordMeta};
use seismic::scenario::RecordSource;
use seismic::Error;

create_exception!(seismic, SeismicError, PyException, "Any error of seismic.");
create_exception!(seismic, ScenarioError, SeismicError, "A scenario that cannot be read or is invalid.");
create_exception!(seismic, RecordError, SeismicError, "A ground-motion record that cannot be read or used.");
create_exception!(
    seismic,
    AnalysisError,
    SeismicError,
    "An analysis that failed (Newton, divergence, failed sweep rows)."
);

/// The Python exception of a library error, with the CLI's one-line message. The module
/// reads no peer results or shards and writes no files, and the library reports a model that
/// cannot be built as an error of its scenario: the other variants are plain SeismicErrors.
fn to_py(e: Error) -> PyErr {
    let message = seismic::error::one_line(&e.to_string());
    match e {
        Error::Scenario { .. } => ScenarioError::new_err(message),
        Error::Record { .. } => RecordError::new_err(message),
        Error::Integration(_) | Error::Analysis { .. } => AnalysisError::new_err(message),
        _ => SeismicError::new_err(message),
    }
}

/// A validated scenario (the library's `Scenario`).
#[pyclass(frozen, module = "seismic._seismic")]
#[derive(Clone)]
struct Scenario {
    inner: seismic::scenario::Scenario,
}

#[pymethods]
impl Scenario {
    /// Its name (the default output folder's).
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The file it was read from, or the name given to its text.
    #[getter]
    fn path(&self) -> String {
        self.inner.path.display().to_string()
    }

    /// Its TOML text.
    #[getter]
    fn text(&self) -> String {
        self.inner.text.clone()
    }

    /// The names of its records, in order.
    #[getter]
    fn record_names(&self) -> Vec<String> {
        self.inner.records.iter().map(|r| r.name.clone()).collect()
    }

    /// The response floor (1-based).
    #[getter]
    fn response_floor(&self) -> usize {
        self.inner.analysis.response_floor
    }
}

/// A ground-motion record in m/s², with where it came from.
#[pyclass(frozen, module = "seismic._seismic")]
#[derive(Clone)]
struct Record {
    motion: GroundMotion,
    source: String,
}

#[pymethods]
impl Record {
    /// Its name.
    #[getter]
    fn name(&self) -> String {
        self.motion.name().to_string()
    }

    /// Sample step, s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.motion.dt_s()
    }

    /// Where it came from.
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    /// Its format as read ("samples" for an array).
    #[getter]
    fn format(&self) -> String {
        self.motion.meta().format.clone()
    }

    /// Peak ground acceleration, m/s².
    #[getter]
    fn pga_m_s2(&self) -> f64 {
        self.motion.pga_m_s2()
    }

    /// Number of samples.
    #[getter]
    fn samples(&self) -> usize {
        self.motion.samples_m_s2().len()
    }

    /// The samples, m/s², as little-endian f64 bytes (numpy.frombuffer reads them).
    fn samples_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let bytes: Vec<u8> = self.motion.samples_m_s2().iter().flat_map(|v| v.to_le_bytes()).collect();
        PyBytes::new(py, &bytes)
    }
}

/// The scenario with its record files anchored to the current folder, as it is now: a later
/// change of folder (`os.chdir` in a notebook) must not change what the scenario reads.
fn anchored(mut inner: seismic::scenario::Scenario) -> PyResult<Scenario> {
    let here =
        std::env::current_dir().map_err(|e| SeismicError::new_err(format!("cannot read the current folder: {e}")))?;
    for r in &mut inner.records {
        if let RecordSource::File(p) = &mut r.source {
            if p.is_relative() {
                *p = here.join(&*p);
            }
        }
    }
    for f in &mut inner.record_folders {
        if f.is_relative() {
            *f = here.join(&*f);
        }
    }
    Ok(Scenario { inner })
}

/// The scenario file at `path`, read and validated.
#[pyfunction]
fn load_scenario(path: PathBuf) -> PyResult<Scenario> {
    anchored(seismic::scenario::Scenario::load(&path).map_err(to_py)?)
}

/// A scenario from TOML `text`; `path` names it in errors and anchors its relative files.
#[pyfunction]
fn scenario_from_toml(text: &str, path: PathBuf) -> PyResult<Scenario> {
    if text.len() as u64 > seismic::scenario::MAX_SCENARIO_BYTES {
        return Err(ScenarioError::new_err(format!(
            "{}: {} bytes, above the limit of {} for a scenario",
            path.display(),
            text.len(),
            seismic::scenario::MAX_SCENARIO_BYTES
        )));
    }
    anchored(seismic::scenario::Scenario::parse(text, &path).map_err(to_py)?)
}

/// A scenario from the JSON text of a dict of the TOML schema (converted to TOML, then read as
/// a file would be).
#[pyfunction]
fn scenario_from_json(json: &str, path: PathBuf) -> PyResult<Scenario> {
    let fail = |m: String| ScenarioError::new_err(format!("{}: {m}", path.display()));
    let value: serde_json::Value = serde_json::from_str(json).map_err(|e| fail(e.to_string()))?;
    if !value.is_object() {
        return Err(fail("a scenario is a dict of its TOML tables and keys".into()));
    }
    let table = toml::Value::try_from(&value).map_err(|e| fail(format!("not expressible in TOML: {e}")))?;
    let text = toml::to_string(&table).map_err(|e| fail(format!("not expressible in TOML: {e}")))?;
    scenario_from_toml(&text, path).map_err(|e| Python::attach(|py| with_toml_line(py, e, &text)))
}

/// `e` with the line of `text` that its "line N, column C" points at: the dict's TOML form is
/// text the user never saw.
fn with_toml_line(py: Python<'_>, e: PyErr, text: &str) -> PyErr {
    let message = e.value(py).to_string();
    let line = message
        .split("line ")
        .nth(1)
        .and_then(|rest| rest.split(',').next())
        .and_then(|n| n.trim().parse::<usize>().ok())
        .and_then(|n| text.lines().nth(n.saturating_sub(1)));
    match line {
        Some(l) if e.is_instance_of::<ScenarioError>(py) => {
            ScenarioError::new_err(format!("{message} (in the dict as TOML: `{}`)", l.trim()))
        }
        _ => e,
    }
}

/// A record from samples (little-endian f64 bytes) in `units` ("g", "m/s2" or "cm/s2") at
/// step `dt_s`.
#[pyfunction]
fn record_from_samples(name: String, dt_s: f64, units: &str, samples: &[u8]) -> PyResult<Record> {
    let u = AccelerationUnits::parse(units).ok_or_else(|| {
        RecordError::new_err(format!("{name}: units = {units:?}: expected \"g\", \"m/s2\" or \"cm/s2\""))
    })?;
    let factor = u.to_m_s2();
    let mut acc = Vec::with_capacity(samples.len() / 8);
    for (i, chunk) in samples.chunks_exact(8).enumerate() {
        let given = f64::from_le_bytes(chunk.try_into().unwrap_or([0; 8]));
        let a = given * factor;
        if given.is_finite() && !a.is_finite() {
            return Err(RecordError::new_err(format!(
                "{name}: sample {} = {given:e} {units} is beyond the floating-point range in m/s2",
                i + 1
            )));
        }
        acc.push(a);
    }
    let meta = RecordMeta { format: "samples".into(), units: u.name().to_string(), ..RecordMeta::default() };
    let motion = GroundMotion::new(name.clone(), dt_s, acc).map_err(to_py)?.with_meta(meta);
    Ok(Record { motion, source: format!("numpy array {name:?} ({units}, dt = {dt_s} s)") })
}

/// A record file (or a built-in name) read as a `[[records]]` entry with these keys would be.
#[pyfunction]
fn read_record(py: Python<'_>, entry: &Bound<'_, PyDict>) -> PyResult<Record> {
    let json = py.import("json")?.call_method1("dumps", (entry,))?.extract::<String>()?;
    let value: serde_json::Value = serde_json::from_str(&json).map_err(|e| RecordError::new_err(e.to_string()))?;
    let table: toml::Table = toml::Value::try_from(&value)
        .ok()
        .and_then(|v| v.as_table().cloned())
        .ok_or_else(|| RecordError::new_err("record keys must be TOML values"))?;
    let file = table.get("file").and_then(|f| f.as_str()).unwrap_or_default().to_string();
    let spec = seismic::scenario::record_entry(table, Path::new(""), &file).map_err(to_py)?;
    let source = seismic::app::source_label(&spec);
    let motion = py.detach(|| seismic::app::load_record(&spec)).map_err(to_py)?.with_name(spec.name.clone());
    Ok(Record { motion, source })
}

/// What a job starts from: the scenario and the records given in place of its own.
type Inputs = (seismic::scenario::Scenario, Option<Vec<(GroundMotion, String)>>);

/// The job's inputs, copied out of Python's objects (with the GIL).
fn inputs(scenario: &Scenario, records: Option<Vec<PyRef<'_, Record>>>) -> Inputs {
    (scenario.inner.clone(), records.map(|r| r.iter().map(|r| (r.motion.clone(), r.source.clone())).collect()))
}

/// The scenario with the given records in place of its own (None: its own), and its records
/// read (on the job's thread: reading and generating records can take long).
fn prepare((scenario, records): Inputs) -> seismic::Result<(seismic::scenario::Scenario, Vec<GroundMotion>)> {
    let s = match records {
        Some(r) => scenario.with_given_records(r)?,
        None => scenario,
    };
    seismic::app::check_generated(&s)?;
    let loaded = seismic::app::load_records(&s)?;
    Ok((s, loaded))
}

/// The work's result if it comes within `wait`.
fn receive<T>(rx: &std::sync::Mutex<mpsc::Receiver<T>>, wait: Duration) -> Result<T, mpsc::RecvTimeoutError> {
    match rx.lock() {
        Ok(r) => r.recv_timeout(wait),
        Err(_) => Err(mpsc::RecvTimeoutError::Disconnected),
    }
}

/// Progress of the work: (done, total), written by the work's threads, read by Python's.
#[derive(Default)]
struct Progress {
    done: AtomicUsize,
    total: AtomicUsize,
}

impl Progress {
    fn set(&self, done: usize, total: usize) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
    }
}

/// Runs `work` as one job: on its own thread and its own thread pool (the library's
/// parallelism, `RAYON_NUM_THREADS` threads), without the GIL, so that other Python threads
/// run. Every 100 ms it checks for Ctrl-C and reports progress to `progress(done, total)`. On
/// Ctrl-C (or an exception from `progress`) it asks this job's analyses, and only this job's,
/// to stop, waits for them (a second Ctrl-C stops waiting) and raises.
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<Bound<'_, PyAny>>,
    work: impl FnOnce(&Progress) -> T + Send + 'static,
) -> PyResult<T> {
    let flag = Arc::new(AtomicBool::new(false));
    let installed = Arc::clone(&flag);
    let pool = rayon::ThreadPoolBuilder::new()
        .thread_name(|i| format!("seismic-{i}"))
        .start_handler(move |_| interrupt::install(Arc::clone(&installed)))
        .build()
        .map_err(|e| SeismicError::new_err(format!("cannot start the analysis threads: {e}")))?;
    let state = Arc::new(Progress::default());
    let shared = Arc::clone(&state);
    let (tx, rx) = mpsc::channel();
    // (recv_timeout runs without the GIL, on this thread: the Mutex only makes that Send)
    let rx = std::sync::Mutex::new(rx);
    std::thread::Builder::new()
        .name("seismic".into())
        .spawn(move || {
            let _ = tx.send(pool.install(|| work(&shared)));
        })
        .map_err(|e| SeismicError::new_err(format!("cannot start the analysis thread: {e}")))?;
    let mut shown = (usize::MAX, usize::MAX);
    let report = |shown: &mut (usize, usize)| -> PyResult<()> {
        let now = (state.done.load(Ordering::Relaxed), state.total.load(Ordering::Relaxed));
        if let Some(callback) = &progress {
            if now != *shown && now.1 > 0 {
                callback.call1(now)?;
                *shown = now;
            }
        }
        Ok(())
    };
    loop {
        match py.detach(|| receive(&rx, Duration::from_millis(100))) {
            Ok(value) => {
                report(&mut shown)?;
                return Ok(value);
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(SeismicError::new_err("the analysis stopped without a result (an internal error)"))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        let stop = py.check_signals().and_then(|()| report(&mut shown));
        if let Err(e) = stop {
            flag.store(true, Ordering::Relaxed);
            // The analyses stop within a few steps; wait so that no work outlives the call.
            for _ in 0..100 {
                if py.detach(|| receive(&rx, Duration::from_millis(100))).is_ok() || py.check_signals().is_err() {
                    break;
                }
            }
            return Err(e);
        }
    }
}

/// One record's history: (record, column names with units, columns as little-endian f64 bytes).
type History<'py> = (String, Vec<String>, Vec<Bound<'py, PyBytes>>);

/// `seismic run`: (summary.json text, [(record, history column names, columns)]).
#[pyfunction]
#[pyo3(signature = (scenario, records=None, progress=None))]
fn run<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    records: Option<Vec<PyRef<'_, Record>>>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, Vec<History<'py>>)> {
    let given = inputs(scenario, records);
    let result = interruptible(py, progress, move |p| {
        let (s, loaded) = prepare(given)?;
        let report = seismic::app::run_with_progress(&s, &loaded, &|d, t| p.set(d, t))?;
        let summary = seismic::output::summary_json(&report)?;
        let columns = seismic::output::history_columns(&report);
        // The columns as bytes, made here without the GIL; Python reads them with frombuffer.
        let bytes = |c: Vec<f64>| c.into_iter().flat_map(f64::to_le_bytes).collect::<Vec<u8>>();
        let histories = (0..report.records.len())
            .map(|i| {
                let values = seismic::output::history_values(&report, i).into_iter().map(bytes).collect::<Vec<_>>();
                (report.records[i].name.clone(), columns.clone(), values)
            })
            .collect::<Vec<_>>();
        Ok::<_, Error>((summary, histories))
    })?;
    let (summary, histories) = result.map_err(to_py)?;
    let histories = histories
        .into_iter()
        .map(|(name, columns, values)| (name, columns, values.iter().map(|v| PyBytes::new(py, v)).collect()))
        .collect();
    Ok((utf8(summary)?, histories))
}

/// `seismic design`: (design.json, design.csv, ga_history.csv where a GA ran).
#[pyfunction]
#[pyo3(signature = (scenario, records=None))]
fn design(
    py: Python<'_>,
    scenario: &Scenario,
    records: Option<Vec<PyRef<'_, Record>>>,
) -> PyResult<(String, String, Option<String>)> {
    let given = inputs(scenario, records);
    let result = interruptible(py, None, move |_| {
        let (s, loaded) = prepare(given)?;
        let c = seismic::app::design_records(&s, &loaded)?;
        let history = c.designs.iter().find(|(_, d)| !d.ga_history.is_empty());
        let ga = history.map(|(_, d)| seismic::output::ga_history_csv(&d.ga_history)).transpose()?;
        Ok::<_, Error>((seismic::output::design_json(&c)?, seismic::output::design_csv(&c)?, ga))
    })?;
    let (json, csv, ga) = result.map_err(to_py)?;
    Ok((utf8(json)?, utf8(csv)?, ga.map(utf8).transpose()?))
}

/// `seismic frf`: every CSV it writes, (file name, text).
#[pyfunction]
#[pyo3(signature = (scenario, records=None))]
fn frf(
    py: Python<'_>,
    scenario: &Scenario,
    records: Option<Vec<PyRef<'_, Record>>>,
) -> PyResult<Vec<(String, String)>> {
    let given = inputs(scenario, records);
    let files = interruptible(py, None, move |_| {
        let (s, loaded) = prepare(given)?;
        seismic::output::frf_tables(&seismic::app::frf_records(&s, &loaded)?)
    })?;
    files.map_err(to_py)?.into_iter().map(|(n, b)| Ok((n, utf8(b)?))).collect()
}

/// `seismic spectrum`: spectrum.csv's text.
#[pyfunction]
#[pyo3(signature = (scenario, records=None))]
fn spectrum(py: Python<'_>, scenario: &Scenario, records: Option<Vec<PyRef<'_, Record>>>) -> PyResult<String> {
    let given = inputs(scenario, records);
    let csv = interruptible(py, None, move |_| {
        let (s, loaded) = prepare(given)?;
        seismic::output::spectrum_csv(&seismic::app::spectra(&s, &loaded)?)
    })?;
    utf8(csv.map_err(to_py)?)
}

/// `seismic identify` of the measurement file at `measured`: (identify.json, amplitude_ratio.csv).
#[pyfunction]
fn identify(py: Python<'_>, scenario: &Scenario, measured: PathBuf) -> PyResult<(String, String, Vec<String>)> {
    let s = scenario.inner.clone();
    let result = interruptible(py, None, move |_| {
        let m = seismic::identify::read_measurement(&measured, &s.identify)?;
        let id = seismic::app::identify(&s, &m)?;
        Ok::<_, Error>((
            seismic::output::identify_json(&id)?,
            seismic::output::amplitude_ratio_csv(&id)?,
            id.warnings.clone(),
        ))
    })?;
    let (json, csv, warnings) = result.map_err(to_py)?;
    Ok((utf8(json)?, utf8(csv)?, warnings))
}

/// `seismic pushover`: (pushover.json, pushover.csv). Reads no records.
#[pyfunction]
fn pushover(py: Python<'_>, scenario: &Scenario) -> PyResult<(String, String)> {
    let s = scenario.inner.clone();
    let result = interruptible(py, None, move |_| {
        let r = seismic::app::pushover(&s)?;
        Ok::<_, Error>((seismic::output::pushover_json(&r)?, seismic::output::pushover_csv(&r)?))
    })?;
    let (json, csv) = result.map_err(to_py)?;
    Ok((utf8(json)?, utf8(csv)?))
}

/// `seismic sweep`: (j1_table.csv text, failed rows, rows).
#[pyfunction]
#[pyo3(signature = (scenario, records=None, progress=None))]
fn sweep(
    py: Python<'_>,
    scenario: &Scenario,
    records: Option<Vec<PyRef<'_, Record>>>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, usize, usize)> {
    let given = inputs(scenario, records);
    let result = interruptible(py, progress, move |p| {
        let (s, loaded) = prepare(given)?;
        let hooks = seismic::sweep::SweepHooks { done: Vec::new(), finished: &|_| {}, progress: &|d, t| p.set(d, t) };
        let rows = seismic::sweep::sweep_with(&s, &loaded, None, hooks)?;
        let table = seismic::output::sweep_table_csv(&rows, &seismic::output::SweepColumns::of(&s))?;
        Ok::<_, Error>((table, rows.iter().filter(|r| !r.is_ok()).count(), rows.len()))
    })?;
    let (table, failed, rows) = result.map_err(to_py)?;
    Ok((utf8(table)?, failed, rows))
}

fn utf8(bytes: Vec<u8>) -> PyResult<String> {
    String::from_utf8(bytes).map_err(|e| SeismicError::new_err(format!("an output is not UTF-8: {e}")))
}

/// The extension module.
#[pymodule]
fn _seismic(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_SAMPLES", seismic::record::MAX_SAMPLES)?;
    m.add("MAX_SCENARIO_BYTES", seismic::scenario::MAX_SCENARIO_BYTES)?;
    for (name, class) in [
        ("SeismicError", py.get_type::<SeismicError>()),
        ("ScenarioError", py.get_type::<ScenarioError>()),
        ("RecordError", py.get_type::<RecordError>()),
        ("AnalysisError", py.get_type::<AnalysisError>()),
    ] {
        m.add(name, class)?;
    }
    m.add_class::<Scenario>()?;
    m.add_class::<Record>()?;
    m.add_function(wrap_pyfunction!(load_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(record_from_samples, m)?)?;
    m.add_function(wrap_pyfunction!(read_record, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(design, m)?)?;
    m.add_function(wrap_pyfunction!(frf, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(pushover, m)?)?;
    Ok(())
}
