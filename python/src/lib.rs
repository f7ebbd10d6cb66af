//! `seismic._seismic`: the Python extension module. It only converts types: every job is the
//! library's own (`seismic::app`, `seismic::sweep`, ...), every table the bytes the CLI writes
//! (`seismic::output`), every error the library's message. The `seismic` Python package
//! (python/seismic/__init__.py) turns these into numpy arrays and pandas DataFrames.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use seismic::record::{AccelerationUnits, GroundMotion};
use seismic::solver::interrupt;
use seismic::Error;

create_exception!(_seismic, SeismicError, PyException, "Any error of seismic.");
create_exception!(_seismic, ScenarioError, SeismicError, "A scenario that cannot be read or is invalid.");
create_exception!(_seismic, RecordError, SeismicError, "A ground-motion record that cannot be read or used.");
create_exception!(
    _seismic,
    AnalysisError,
    SeismicError,
    "An analysis that failed (Newton, divergence, failed sweep rows)."
);

/// The Python exception of a library error, with the CLI's one-line message. The module
/// reads no peer results or shards and writes no files, and the library reports a model that
/// cannot be built as an error of its scenario: the other variants are plain SeismicErrors.
fn to_py(e: Error) -> PyErr {
    let message = e.to_string().replace('\n', "\\n");
    match e {
        Error::Scenario { .. } => ScenarioError::new_err(message),
        Error::Record { .. } => RecordError::new_err(message),
        Error::Integration(_) | Error::Analysis { .. } => AnalysisError::new_err(message),
        Error::Input { .. } | Error::Model(_) | Error::Output { .. } => SeismicError::new_err(message),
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

    /// The samples, m/s², as little-endian f64 bytes (numpy.frombuffer reads them).
    fn samples_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let bytes: Vec<u8> = self.motion.samples_m_s2().iter().flat_map(|v| v.to_le_bytes()).collect();
        PyBytes::new(py, &bytes)
    }
}

/// The scenario file at `path`, read and validated.
#[pyfunction]
fn load_scenario(path: PathBuf) -> PyResult<Scenario> {
    seismic::scenario::Scenario::load(&path).map(|inner| Scenario { inner }).map_err(to_py)
}

/// A scenario from TOML `text`; `path` names it in errors and anchors its relative files.
#[pyfunction]
fn scenario_from_toml(text: &str, path: PathBuf) -> PyResult<Scenario> {
    seismic::scenario::Scenario::parse(text, &path).map(|inner| Scenario { inner }).map_err(to_py)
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
    scenario_from_toml(&text, path)
}

/// A record from samples in `units` ("g", "m/s2" or "cm/s2") at step `dt_s`.
#[pyfunction]
fn record_from_samples(name: String, dt_s: f64, units: &str, samples: Vec<f64>) -> PyResult<Record> {
    let u = AccelerationUnits::parse(units).ok_or_else(|| {
        RecordError::new_err(format!("{name}: units = {units:?}: expected \"g\", \"m/s2\" or \"cm/s2\""))
    })?;
    let factor = u.to_m_s2();
    let acc: Vec<f64> = samples.into_iter().map(|a| a * factor).collect();
    let motion = GroundMotion::new(name.clone(), dt_s, acc).map_err(to_py)?;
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

/// The scenario with `records` in place of its own (None: its own), and its records read.
fn prepare(
    scenario: &Scenario,
    records: Option<Vec<PyRef<'_, Record>>>,
) -> seismic::Result<(seismic::scenario::Scenario, Vec<GroundMotion>)> {
    let s = match records {
        Some(r) => scenario
            .inner
            .clone()
            .with_given_records(r.iter().map(|r| (r.motion.clone(), r.source.clone())).collect())?,
        None => scenario.inner.clone(),
    };
    seismic::app::check_generated(&s)?;
    let loaded = seismic::app::load_records(&s)?;
    Ok((s, loaded))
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

/// Runs `work` on its own thread without the GIL, so that other Python threads run; every
/// 100 ms it checks for Ctrl-C (raised as KeyboardInterrupt after the library's analyses are
/// asked to stop) and reports progress to `progress(done, total)` when given.
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<Bound<'_, PyAny>>,
    work: impl FnOnce(&Progress) -> T + Send + 'static,
) -> PyResult<T> {
    interrupt::clear();
    let state = Arc::new(Progress::default());
    let shared = Arc::clone(&state);
    let (tx, rx) = mpsc::channel();
    // (recv_timeout runs without the GIL, on this thread: the Mutex only makes that Send)
    let rx = std::sync::Mutex::new(rx);
    std::thread::Builder::new()
        .name("seismic".into())
        .spawn(move || {
            let _ = tx.send(work(&shared));
        })
        .map_err(|e| SeismicError::new_err(format!("cannot start the analysis thread: {e}")))?;
    let mut shown = (usize::MAX, usize::MAX);
    let mut report = |shown: &mut (usize, usize)| -> PyResult<()> {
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
            interrupt::request();
            // The analyses stop within a step; wait for them so that no work outlives the call.
            let _ = py.detach(|| receive(&rx, Duration::from_secs(10)));
            return Err(e);
        }
    }
}

/// The work's result if it comes within `wait`.
fn receive<T>(rx: &std::sync::Mutex<mpsc::Receiver<T>>, wait: Duration) -> Result<T, mpsc::RecvTimeoutError> {
    match rx.lock() {
        Ok(r) => r.recv_timeout(wait),
        Err(_) => Err(mpsc::RecvTimeoutError::Disconnected),
    }
}

/// `seismic run`: (summary.json text, [(record, history column names, columns)]).
#[pyfunction]
#[pyo3(signature = (scenario, records=None, progress=None))]
fn run(
    py: Python<'_>,
    scenario: &Scenario,
    records: Option<Vec<PyRef<'_, Record>>>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(String, Vec<(String, Vec<String>, Vec<Vec<f64>>)>)> {
    let (s, loaded) = prepare(scenario, records).map_err(to_py)?;
    let result = interruptible(py, progress, move |p| {
        let report = seismic::app::run_with_progress(&s, &loaded, &|d, t| p.set(d, t))?;
        let summary = seismic::output::summary_json(&report)?;
        let columns = seismic::output::history_columns(&report);
        let histories = (0..report.records.len())
            .map(|i| (report.records[i].name.clone(), columns.clone(), seismic::output::history_values(&report, i)))
            .collect::<Vec<_>>();
        Ok::<_, Error>((summary, histories))
    })?;
    let (summary, histories) = result.map_err(to_py)?;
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
    let (s, loaded) = prepare(scenario, records).map_err(to_py)?;
    let result = interruptible(py, None, move |_| {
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
    let (s, loaded) = prepare(scenario, records).map_err(to_py)?;
    let files = interruptible(py, None, move |_| seismic::output::frf_files(&seismic::app::frf_records(&s, &loaded)?))?;
    csv_files(files.map_err(to_py)?)
}

/// `seismic spectrum`: every CSV it writes, (file name, text).
#[pyfunction]
#[pyo3(signature = (scenario, records=None))]
fn spectrum(
    py: Python<'_>,
    scenario: &Scenario,
    records: Option<Vec<PyRef<'_, Record>>>,
) -> PyResult<Vec<(String, String)>> {
    let (s, loaded) = prepare(scenario, records).map_err(to_py)?;
    let files =
        interruptible(py, None, move |_| seismic::output::spectrum_files(&seismic::app::spectra(&s, &loaded)?))?;
    csv_files(files.map_err(to_py)?)
}

/// `seismic identify` of the measurement file at `measured`: (identify.json, amplitude_ratio.csv).
#[pyfunction]
fn identify(py: Python<'_>, scenario: &Scenario, measured: PathBuf) -> PyResult<(String, String, Vec<String>)> {
    let s = scenario.inner.clone();
    let m = seismic::identify::read_measurement(&measured, &s.identify).map_err(to_py)?;
    let result = interruptible(py, None, move |_| {
        let id = seismic::identify::identify(&s, &s.identify, &m)?;
        Ok::<_, Error>((
            seismic::output::identify_json(&id)?,
            seismic::output::amplitude_ratio_csv(&id)?,
            id.warnings.clone(),
        ))
    })?;
    let (json, csv, warnings) = result.map_err(to_py)?;
    Ok((utf8(json)?, utf8(csv)?, warnings))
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
    let (s, loaded) = prepare(scenario, records).map_err(to_py)?;
    seismic::sweep::check_sweep(&s, &loaded).map_err(to_py)?;
    let result = interruptible(py, progress, move |p| {
        let hooks = seismic::sweep::SweepHooks { done: Vec::new(), finished: &|_| {}, progress: &|d, t| p.set(d, t) };
        let rows = seismic::sweep::sweep_with(&s, &loaded, None, hooks)?;
        let table = seismic::output::sweep_table_csv(&rows, &seismic::output::SweepColumns::of(&s))?;
        Ok::<_, Error>((table, rows.iter().filter(|r| !r.is_ok()).count(), rows.len()))
    })?;
    let (table, failed, rows) = result.map_err(to_py)?;
    Ok((utf8(table)?, failed, rows))
}

/// The CSV files among `files`, as text.
fn csv_files(files: Vec<(String, Vec<u8>)>) -> PyResult<Vec<(String, String)>> {
    files.into_iter().filter(|(n, _)| n.ends_with(".csv")).map(|(n, b)| Ok((n, utf8(b)?))).collect()
}

fn utf8(bytes: Vec<u8>) -> PyResult<String> {
    String::from_utf8(bytes).map_err(|e| SeismicError::new_err(format!("an output is not UTF-8: {e}")))
}

/// The extension module.
#[pymodule]
fn _seismic(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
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
    Ok(())
}
