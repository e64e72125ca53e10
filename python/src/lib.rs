//! `trackdyn._core`: the Python binding of the trackdyn library (PyO3).
//!
//! Thin by design: a [`Scenario`] holds a loaded, validated
//! `trackdyn::scenario::Scenario`; each function runs the library's own
//! job (`trackdyn::jobs`) when an output directory is asked for — so the
//! files are the CLI's, byte for byte — or its computation in memory, and
//! hands numpy arrays and dicts back. The GIL is released while the
//! library computes; an observer takes it back every few thousand steps
//! to call the progress callback and to check for Ctrl-C.

use std::path::{Path, PathBuf};

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use trackdyn::error::Error;
use trackdyn::jobs;
use trackdyn::plot::FigureStyle;
use trackdyn::resources::Limits;
use trackdyn::solver::observe::{Control, Observer, StepView, StopFlag};

create_exception!(
    _core,
    TrackdynError,
    PyException,
    "Base of every trackdyn error; the message is the CLI's."
);
create_exception!(
    _core,
    ScenarioError,
    TrackdynError,
    "A scenario that cannot be read, parsed or overridden (a bad key, a bad TOML value, a missing file)."
);
create_exception!(
    _core,
    InvalidValueError,
    ScenarioError,
    "A value that breaks its rule; `field`, `value` and `rule` say which."
);
create_exception!(
    _core,
    ResourceError,
    TrackdynError,
    "Work or memory beyond a limit (the estimate is in the message)."
);
create_exception!(
    _core,
    SimulationError,
    TrackdynError,
    "A run or an analysis that failed (unstable, unphysical, not converged), naming the time and the quantity."
);
create_exception!(
    _core,
    OutputError,
    TrackdynError,
    "An output that could not be written."
);
create_exception!(
    _core,
    Interrupted,
    TrackdynError,
    "A computation stopped by Ctrl-C or by the callback; nothing was written."
);

/// The innermost cause of a job's failure.
fn root(e: &Error) -> &Error {
    match e {
        Error::Failed { cause, .. } => root(cause),
        e => e,
    }
}

/// A library error as the Python exception of its kind, with the CLI's
/// message (and `field`, `value`, `rule` for a value breaking its rule).
fn to_py_err(e: Error) -> PyErr {
    let msg = e.to_string();
    let err = match root(&e) {
        Error::Invalid { .. } | Error::Derived { .. } => InvalidValueError::new_err(msg),
        Error::Parse { .. } | Error::Override { .. } | Error::Read { .. } => {
            ScenarioError::new_err(msg)
        }
        Error::Capacity { .. } => ResourceError::new_err(msg),
        Error::Write { .. } => OutputError::new_err(msg),
        Error::Interrupted { .. } => Interrupted::new_err(msg),
        Error::Message(_) => TrackdynError::new_err(msg),
        _ => SimulationError::new_err(msg),
    };
    if let Error::Invalid { field, value, rule } = root(&e) {
        Python::attach(|py| {
            let v = err.value(py);
            let _ = v.setattr("field", field);
            let _ = v.setattr("value", value);
            let _ = v.setattr("rule", rule);
        });
    }
    err
}

trait OrPy<T> {
    fn py(self) -> PyResult<T>;
}
impl<T> OrPy<T> for trackdyn::error::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py_err)
    }
}

/// Deepest nesting of a scenario dict.
const MAX_DEPTH: usize = 32;

/// A Python value (dict, list, str, bool, int, float) as JSON, for a
/// scenario dict; anything else is refused naming where it is.
fn from_py(v: &Bound<'_, PyAny>, at: &str, depth: usize) -> PyResult<serde_json::Value> {
    use serde_json::Value;
    if depth > MAX_DEPTH {
        return Err(ScenarioError::new_err(format!(
            "{at}: nested deeper than {MAX_DEPTH} levels"
        )));
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract().map_err(|_| {
            InvalidValueError::new_err(format!(
                "invalid {at} = {}: an integer must fit in 64 bits",
                v.str().map(|s| s.to_string()).unwrap_or_default()
            ))
        })?;
        return Ok(Value::from(i));
    }
    if v.is_instance_of::<PyFloat>() {
        let x: f64 = v.extract()?;
        if !x.is_finite() {
            return Err(InvalidValueError::new_err(format!(
                "invalid {at} = {x}: must be a finite number"
            )));
        }
        return Ok(Value::from(x));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut m = serde_json::Map::new();
        for (k, x) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                ScenarioError::new_err(format!(
                    "{at}: keys must be strings, not {}",
                    k.repr().map(|r| r.to_string()).unwrap_or_default()
                ))
            })?;
            // None: the key is absent (its default applies).
            if x.is_none() {
                continue;
            }
            let here = if at.is_empty() {
                key.clone()
            } else {
                format!("{at}.{key}")
            };
            m.insert(key, from_py(&x, &here, depth + 1)?);
        }
        return Ok(Value::Object(m));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            out.push(from_py(&x?, &format!("{at}[{i}]"), depth + 1)?);
        }
        return Ok(Value::Array(out));
    }
    Err(ScenarioError::new_err(format!(
        "{at}: a {} is not a scenario value (dict, list, str, bool, int or float)",
        v.get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default()
    )))
}

/// JSON as Python objects (objects → dict, arrays → list; null → None).
fn to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if !n.is_f64() => i.into_pyobject(py)?.into_any(),
            (_, Some(x)) => x.into_pyobject(py)?.into_any(),
            _ => py.None().into_bound(py),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// `v` without the object members that are null (recursively).
fn drop_nulls(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|_, x| !x.is_null());
            m.values_mut().for_each(drop_nulls);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(drop_nulls),
        _ => {}
    }
}

fn json<T: serde::Serialize>(v: &T) -> PyResult<serde_json::Value> {
    serde_json::to_value(v).map_err(|e| TrackdynError::new_err(e.to_string()))
}

/// A scenario: loaded from a TOML file, TOML text or a dict, overridden
/// (`set`, as `--set` on the command line) and checked.
#[pyclass(module = "trackdyn._core", frozen)]
struct Scenario {
    inner: trackdyn::scenario::Scenario,
    /// The file it came from, if any (kept for the provenance and for
    /// batch jobs, which reload it per point).
    path: Option<PathBuf>,
    /// The TOML text it was parsed from (a file's or a dict's).
    text: String,
    set: Vec<String>,
    origin: String,
}

impl Scenario {
    fn parse(
        text: String,
        set: Vec<String>,
        origin: String,
        path: Option<PathBuf>,
    ) -> trackdyn::error::Result<Scenario> {
        let inner = match &path {
            Some(p) => trackdyn::scenario::Scenario::load(p, &set)?,
            None => trackdyn::scenario::Scenario::from_toml_str(&text, &set, &origin)?,
        };
        Ok(Scenario {
            inner,
            path,
            text,
            set,
            origin,
        })
    }
}

#[pymethods]
impl Scenario {
    /// Read a scenario file and apply `set` overrides (`["run.speed_kmh=80"]`).
    #[staticmethod]
    #[pyo3(signature = (path, set=None))]
    fn load(path: PathBuf, set: Option<Vec<String>>) -> PyResult<Scenario> {
        let text = trackdyn::scenario::read_limited(&path, 4 << 20).py()?;
        let origin = path.display().to_string();
        Scenario::parse(text, set.unwrap_or_default(), origin, Some(path)).py()
    }

    /// Parse TOML text (named `origin` in messages).
    #[staticmethod]
    #[pyo3(signature = (text, set=None, origin="<toml>".to_string()))]
    fn from_toml(text: String, set: Option<Vec<String>>, origin: String) -> PyResult<Scenario> {
        Scenario::parse(text, set.unwrap_or_default(), origin, None).py()
    }

    /// Build from a dict of the TOML file's tables (`{"run": {...}, "wagon": {...}}`).
    #[staticmethod]
    #[pyo3(signature = (d, set=None))]
    fn from_dict(d: &Bound<'_, PyDict>, set: Option<Vec<String>>) -> PyResult<Scenario> {
        let v = from_py(d.as_any(), "", 0)?;
        let t: toml::Value = toml::Value::try_from(&v)
            .map_err(|e| ScenarioError::new_err(format!("<dict>: {e}")))?;
        let text =
            toml::to_string(&t).map_err(|e| ScenarioError::new_err(format!("<dict>: {e}")))?;
        Scenario::parse(text, set.unwrap_or_default(), "<dict>".into(), None).py()
    }

    /// A copy with more overrides applied after this one's.
    fn with_set(&self, set: Vec<String>) -> PyResult<Scenario> {
        let mut all = self.set.clone();
        all.extend(set);
        Scenario::parse(
            self.text.clone(),
            all,
            self.origin.clone(),
            self.path.clone(),
        )
        .py()
    }

    /// The resolved scenario (every default filled in) as a dict; keys
    /// without a value (an optional key left to the planner) are left out.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let mut v = json(&self.inner.resolved())?;
        drop_nulls(&mut v);
        to_py(py, &v)
    }

    /// The resolved scenario as TOML text (`scenario.toml` of an output).
    fn to_toml(&self) -> PyResult<String> {
        self.inner.resolved().to_toml().py()
    }

    /// Inputs that run but are probably not what was meant.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings()
    }

    /// The provenance a run of it records (`run.json`): tool, version,
    /// scenario file, overrides, resolved start, monitored sleeper, …
    fn provenance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let file = self.path.as_ref().map(|p| p.display().to_string());
        let p = trackdyn::report::Provenance::new(
            &self.inner,
            &["python".to_string(), "trackdyn".to_string()],
            file.as_deref(),
            &self.set,
        );
        to_py(py, &json(&p)?)
    }

    /// The overrides applied, in order.
    #[getter]
    fn set(&self) -> Vec<String> {
        self.set.clone()
    }

    /// The title.
    #[getter]
    fn title(&self) -> String {
        self.inner.title.clone()
    }

    /// The file it was read from, or None.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    /// The run's estimate before any work: memory (bytes), steps, wall time (s).
    fn estimate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &json(&self.inner.estimate_run())?)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, origin={:?}, set={:?})",
            self.inner.title, self.origin, self.set
        )
    }
}

/// Every scenario key with its type, default and rule (as `trackdyn schema`),
/// or the JSON Schema as a dict.
#[pyfunction]
#[pyo3(signature = (json=false))]
fn schema<'py>(py: Python<'py>, json: bool) -> PyResult<Bound<'py, PyAny>> {
    if json {
        to_py(py, &trackdyn::scenario::keys::json_schema())
    } else {
        Ok(trackdyn::scenario::keys::listing()
            .into_pyobject(py)?
            .into_any())
    }
}

/// Takes the GIL back every `every` steps: calls `callback(step, steps,
/// time_s)` (a false return stops the run) and checks for Ctrl-C.
struct PyWatch {
    callback: Option<Py<PyAny>>,
    every: usize,
    steps: usize,
    error: Option<PyErr>,
    /// Raised instead of stopping the loop directly, so that a job ends
    /// as interrupted and publishes nothing.
    flag: StopFlag,
}

impl PyWatch {
    fn new(callback: Option<Py<PyAny>>, steps: usize) -> Self {
        PyWatch {
            callback,
            every: every(steps),
            steps,
            error: None,
            flag: StopFlag::default(),
        }
    }

    fn stop(&mut self, e: PyErr) -> Control {
        self.error = Some(e);
        self.flag
            .0
            .store(true, std::sync::atomic::Ordering::Relaxed);
        Control::Stop
    }
}

impl Observer for PyWatch {
    fn observe(&mut self, view: &StepView<'_>) -> Control {
        let step = view.step();
        if step % self.every != 0 && step != self.steps {
            return Control::Continue;
        }
        Python::attach(|py| {
            if let Err(e) = py.check_signals() {
                return self.stop(e);
            }
            if let Some(cb) = &self.callback {
                match cb.call1(py, (step, self.steps, view.time())) {
                    Ok(r) => {
                        let stop = r.bind(py).is_instance_of::<PyBool>()
                            && !r.extract::<bool>(py).unwrap_or(true);
                        if stop {
                            return self.stop(Interrupted::new_err(format!(
                                "stopped by the callback at t = {:.6} s; nothing was written",
                                view.time()
                            )));
                        }
                    }
                    Err(e) => return self.stop(e),
                }
            }
            Control::Continue
        })
    }
}

/// Steps between two looks at Python: about 200 per run, at least every
/// 2000 steps (a few ms) so that Ctrl-C answers at once.
fn every(steps: usize) -> usize {
    (steps / 200).clamp(1, 2000)
}

/// The limits of a call, over the CLI's defaults.
fn limits(max_memory: Option<String>, max_steps: Option<f64>) -> PyResult<Limits> {
    Limits::with(max_memory.as_deref(), max_steps, None).py()
}

fn request(sc: &Scenario, out: &Path, limits: Limits, command: &str) -> jobs::Request {
    jobs::Request {
        scenario: sc.path.clone().unwrap_or_else(|| PathBuf::from(&sc.origin)),
        set: sc.set.clone(),
        out: out.to_path_buf(),
        style: FigureStyle::default(),
        limits,
        command: vec!["python".into(), format!("trackdyn.{command}")],
    }
}

/// What a run produced: the history (numpy arrays by column name), the
/// summary (a dict, `summary.json`), the impacts, the warnings, the wall
/// times and, when written, the output directory.
#[pyclass(module = "trackdyn._core", frozen)]
struct RunResult {
    columns: Vec<String>,
    data: Vec<f64>,
    rows: usize,
    sample_interval_s: f64,
    summary: serde_json::Value,
    timing: serde_json::Value,
    warnings: Vec<String>,
    path: Option<PathBuf>,
    provenance: serde_json::Value,
}

#[pymethods]
impl RunResult {
    /// Where the run came from (`run.json`): tool, version, scenario file,
    /// overrides, resolved start and monitored sleeper.
    #[getter]
    fn provenance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.provenance)
    }
    /// Column names of the history (SI units in the names).
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }
    /// The history as one 2-D array (rows = samples, columns = `columns`).
    #[getter]
    fn history_array<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let a = PyArray1::from_slice(py, &self.data);
        a.reshape([self.rows, self.columns.len()])
    }
    /// The history as a dict of 1-D arrays by column name.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, name) in self.columns.iter().enumerate() {
            d.set_item(name, self.column(py, k))?;
        }
        Ok(d)
    }
    /// Time between two history rows (s).
    #[getter]
    fn sample_interval_s(&self) -> f64 {
        self.sample_interval_s
    }
    /// `summary.json` as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.summary)
    }
    /// Per wheel: its impacts (P1, P2 and their times) and contact losses.
    #[getter]
    fn impacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.summary["impacts"])
    }
    /// The scenario's and the model's warnings.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    /// Wall times (`timing.json`): not results, different on every run.
    #[getter]
    fn timing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.timing)
    }
    /// The output directory written, or None.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }
    /// One history column by name.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        match self.columns.iter().position(|c| c == name) {
            Some(k) => Ok(self.column(py, k)),
            None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "no history column {name:?}; columns: {}",
                self.columns.join(", ")
            ))),
        }
    }
    fn __repr__(&self) -> String {
        format!(
            "RunResult({} rows × {} columns{})",
            self.rows,
            self.columns.len(),
            self.path
                .as_ref()
                .map(|p| format!(", written to {}", p.display()))
                .unwrap_or_default()
        )
    }
}

impl RunResult {
    fn column<'py>(&self, py: Python<'py>, k: usize) -> Bound<'py, PyArray1<f64>> {
        let n = self.columns.len();
        let v: Vec<f64> = (0..self.rows).map(|r| self.data[r * n + k]).collect();
        PyArray1::from_vec(py, v)
    }

    fn of(
        out: &trackdyn::simulation::RunOutput,
        path: Option<PathBuf>,
        provenance: serde_json::Value,
    ) -> PyResult<RunResult> {
        let h = &out.history;
        Ok(RunResult {
            columns: h.names(),
            data: h.data.iter().copied().collect(),
            rows: h.len(),
            sample_interval_s: h.sample_interval_s,
            summary: json(&out.summary)?,
            timing: json(&out.timing)?,
            warnings: out.summary.warnings.clone(),
            path,
            provenance,
        })
    }
}

/// Run a scenario's time-domain simulation. With `out`, write the CLI's
/// output directory there (`history.csv`/`.npy`, `summary.json`, figures,
/// provenance; published whole or not at all).
#[pyfunction]
#[pyo3(signature = (scenario, out=None, callback=None, max_memory=None, max_steps=None))]
fn run(
    py: Python<'_>,
    scenario: &Scenario,
    out: Option<PathBuf>,
    callback: Option<Py<PyAny>>,
    max_memory: Option<String>,
    max_steps: Option<f64>,
) -> PyResult<RunResult> {
    let limits = limits(max_memory, max_steps)?;
    let steps = scenario.inner.steps();
    let mut watch = PyWatch::new(callback, steps);
    let result = py.detach(
        || -> trackdyn::error::Result<(trackdyn::simulation::RunOutput, Option<PathBuf>)> {
            match &out {
                Some(dir) => {
                    let job = jobs::Run::with_scenario(
                        request(scenario, dir, limits, "run"),
                        scenario.inner.clone(),
                    );
                    let flag = watch.flag.clone();
                    let done = job.execute(jobs::Watch {
                        observer: Some(&mut watch),
                        stop: Some(&flag),
                        ..Default::default()
                    })?;
                    Ok((done.result, Some(done.path)))
                }
                None => {
                    scenario.inner.estimate_run().check(&limits, None)?;
                    let sim = scenario.inner.build()?;
                    let mut o = sim.run(&mut [&mut watch])?;
                    let mut w = scenario.inner.warnings();
                    w.append(&mut o.summary.warnings);
                    o.summary.warnings = w;
                    Ok((o, None))
                }
            }
        },
    );
    if let Some(e) = watch.error.take() {
        return Err(e);
    }
    let (o, path) = result.py()?;
    if o.summary.stopped_early {
        return Err(Interrupted::new_err("the run stopped before its end"));
    }
    let file = scenario.path.as_ref().map(|p| p.display().to_string());
    let provenance = json(&trackdyn::report::Provenance::new(
        &scenario.inner,
        &["python".to_string(), "trackdyn.run".to_string()],
        file.as_deref(),
        &scenario.set,
    ))?;
    RunResult::of(&o, path, provenance)
}

/// The labelled natural frequencies of the coupled system up to
/// `max_frequency_hz` (and, `damped`, the state-space roots), as a dict of
/// arrays; with `out`, the CLI's `modes` directory.
#[pyfunction]
#[pyo3(signature = (scenario, max_frequency_hz=2000.0, damped=true, out=None, max_memory=None))]
fn modes<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    max_frequency_hz: f64,
    damped: bool,
    out: Option<PathBuf>,
    max_memory: Option<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let limits = limits(max_memory, None)?;
    let (modal, path) = py
        .detach(|| -> trackdyn::error::Result<_> {
            match &out {
                Some(dir) => {
                    let job = jobs::Modes::with_scenario(
                        request(scenario, dir, limits, "modes"),
                        scenario.inner.clone(),
                        max_frequency_hz,
                        damped,
                    );
                    let done = job.execute()?;
                    Ok((done.result.0, Some(done.path)))
                }
                None => {
                    scenario.inner.estimate_modes(damped).check(&limits, None)?;
                    let sim = scenario.inner.build()?;
                    let m = trackdyn::analysis::modes::ModalAnalysis::compute(
                        &sim.system,
                        max_frequency_hz,
                        damped,
                    )?;
                    Ok((m, None))
                }
            }
        })
        .py()?;
    let d = PyDict::new(py);
    let info = &modal.info;
    d.set_item("mode", info.iter().map(|m| m.mode).collect::<Vec<_>>())?;
    d.set_item(
        "frequency_hz",
        PyArray1::from_vec(py, info.iter().map(|m| m.frequency_hz).collect()),
    )?;
    d.set_item(
        "damping_ratio",
        PyArray1::from_vec(py, info.iter().map(|m| m.damping_ratio).collect()),
    )?;
    d.set_item(
        "label",
        info.iter().map(|m| m.label.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "contact_share",
        PyArray1::from_vec(py, info.iter().map(|m| m.contact_share).collect()),
    )?;
    let kin: Vec<Vec<f64>> = info.iter().map(|m| m.kinetic.clone()).collect();
    let strain: Vec<Vec<f64>> = info.iter().map(|m| m.strain.clone()).collect();
    d.set_item(
        "kinetic",
        PyArray2::from_vec2(py, &kin).map_err(|e| TrackdynError::new_err(e.to_string()))?,
    )?;
    d.set_item(
        "kinetic_groups",
        trackdyn::analysis::modes::KINETIC_GROUPS.to_vec(),
    )?;
    d.set_item(
        "strain",
        PyArray2::from_vec2(py, &strain).map_err(|e| TrackdynError::new_err(e.to_string()))?,
    )?;
    d.set_item(
        "strain_groups",
        trackdyn::analysis::modes::STRAIN_GROUPS.to_vec(),
    )?;
    d.set_item("dof_count", modal.dof_count)?;
    if let Some(roots) = &modal.damped {
        let r = PyDict::new(py);
        r.set_item(
            "frequency_hz",
            PyArray1::from_vec(py, roots.iter().map(|(x, _)| x.frequency_hz).collect()),
        )?;
        r.set_item(
            "damping_ratio",
            PyArray1::from_vec(py, roots.iter().map(|(x, _)| x.damping_ratio).collect()),
        )?;
        r.set_item(
            "damped_frequency_hz",
            PyArray1::from_vec(
                py,
                roots.iter().map(|(x, _)| x.damped_frequency_hz).collect(),
            ),
        )?;
        r.set_item(
            "overdamped",
            roots.iter().map(|(x, _)| x.overdamped).collect::<Vec<_>>(),
        )?;
        r.set_item(
            "label",
            roots.iter().map(|(_, k)| k.label()).collect::<Vec<_>>(),
        )?;
        d.set_item("damped", r)?;
    }
    d.set_item("path", path)?;
    Ok(d)
}

/// The receptance of the coupled system and of the track at the leading
/// wheel over `points` frequencies from `f_min_hz` to `f_max_hz` (default:
/// the model's), as `receptance.json`'s dict; with `out`, the CLI's
/// `receptance` directory.
#[pyfunction]
#[pyo3(signature = (scenario, out, f_min_hz=1.0, f_max_hz=None, points=2000, max_memory=None))]
fn receptance<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    out: PathBuf,
    f_min_hz: f64,
    f_max_hz: Option<f64>,
    points: usize,
    max_memory: Option<String>,
) -> PyResult<Bound<'py, PyAny>> {
    let limits = limits(max_memory, None)?;
    let path = py
        .detach(|| -> trackdyn::error::Result<PathBuf> {
            let job = jobs::Receptance::with_scenario(
                request(scenario, &out, limits, "receptance"),
                scenario.inner.clone(),
                f_min_hz,
                f_max_hz,
                points,
            );
            Ok(job.execute()?.path)
        })
        .py()?;
    read_json(py, &path.join("receptance.json"), &path)
}

/// A JSON file of an output as a dict, with its `path`.
fn read_json<'py>(py: Python<'py>, file: &Path, dir: &Path) -> PyResult<Bound<'py, PyAny>> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| OutputError::new_err(format!("cannot read {}: {e}", file.display())))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| OutputError::new_err(e.to_string()))?;
    let d = to_py(py, &v)?;
    if let Ok(dict) = d.cast::<PyDict>() {
        dict.set_item("path", dir.display().to_string())?;
    }
    Ok(d)
}

/// A batch job's scenario file: the original, or the resolved scenario
/// written into `dir` (a dict's or a text's: batch points reload it).
fn scenario_file(sc: &Scenario, dir: &Path) -> PyResult<PathBuf> {
    if let Some(p) = &sc.path {
        return Ok(p.clone());
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| OutputError::new_err(format!("cannot create {}: {e}", dir.display())))?;
    let p = dir.join("scenario-input.toml");
    std::fs::write(&p, sc.inner.resolved().to_toml().py()?)
        .map_err(|e| OutputError::new_err(format!("cannot write {}: {e}", p.display())))?;
    Ok(p)
}

/// Run `f` on `threads` threads (None: all cores).
fn on_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    match threads {
        None => Ok(f()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .build()
                .map_err(|e| TrackdynError::new_err(e.to_string()))?;
            Ok(pool.install(f))
        }
    }
}

/// `runs` Monte Carlo realisations of the scenario's random inputs (master
/// seed `seed`, draws `sample` as `--sample`), in parallel on `threads`;
/// writes the CLI's `montecarlo` directory into `out` and returns
/// `stats.json` as a dict with the per-run table (`runs.csv`'s columns as
/// arrays) under `"runs"`.
#[pyfunction]
#[pyo3(signature = (scenario, out, runs, seed=1, sample=None, quantities=None, threads=None, max_memory=None))]
#[allow(clippy::too_many_arguments)]
fn montecarlo<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    out: PathBuf,
    runs: usize,
    seed: u64,
    sample: Option<Vec<String>>,
    quantities: Option<Vec<String>>,
    threads: Option<usize>,
    max_memory: Option<String>,
) -> PyResult<Bound<'py, PyAny>> {
    let limits = limits(max_memory, None)?;
    let sample: Vec<trackdyn::batch::Sample> = sample
        .unwrap_or_default()
        .iter()
        .map(|s| trackdyn::batch::Sample::parse(s))
        .collect::<trackdyn::error::Result<_>>()
        .py()?;
    let quantities: Vec<trackdyn::batch::quantity::Quantity> = quantities
        .unwrap_or_default()
        .iter()
        .map(|s| trackdyn::batch::quantity::Quantity::parse(s))
        .collect::<trackdyn::error::Result<_>>()
        .py()?;
    let input = scenario_file(scenario, &out.with_extension("input"))?;
    let mut req = request(scenario, &out, limits, "montecarlo");
    req.scenario = input;
    let path = py
        .detach(|| {
            on_threads(threads, || -> trackdyn::error::Result<PathBuf> {
                let job = jobs::MonteCarlo::new(req, runs, seed, sample, quantities, None)?;
                Ok(job.execute(&|| {})?.path)
            })
        })?
        .py()?;
    let d = read_json(py, &path.join("stats.json"), &path)?;
    Ok(d)
}

/// A sweep of one or two scenario values (`vary` as `--vary`,
/// `"run.speed_kmh=20:150:10"`), each point run (`analysis` = "run",
/// "modes" or "receptance") in parallel on `threads`; writes the CLI's
/// `sweep` directory into `out` and returns the path.
#[pyfunction]
#[pyo3(signature = (scenario, out, vary, analysis="run".to_string(), threads=None, max_memory=None))]
fn sweep(
    py: Python<'_>,
    scenario: &Scenario,
    out: PathBuf,
    vary: Vec<String>,
    analysis: String,
    threads: Option<usize>,
    max_memory: Option<String>,
) -> PyResult<PathBuf> {
    let limits = limits(max_memory, None)?;
    let vary: Vec<trackdyn::batch::Vary> = vary
        .iter()
        .map(|v| trackdyn::batch::Vary::parse(v))
        .collect::<trackdyn::error::Result<_>>()
        .py()?;
    let analysis: trackdyn::batch::Analysis = analysis.parse().py()?;
    let input = scenario_file(scenario, &out.with_extension("input"))?;
    let mut req = request(scenario, &out, limits, "sweep");
    req.scenario = input;
    py.detach(|| {
        on_threads(threads, || -> trackdyn::error::Result<PathBuf> {
            let job = jobs::Sweep::new(req, vary, analysis, Vec::new(), None)?;
            Ok(job.execute(&|| {})?.path)
        })
    })?
    .py()
}

/// Spectra of a run (`trackdyn spectrum`): of `scenario` run here, or of
/// the run written in `from_run` (a `run` output directory), into `out`;
/// `predict` adds the frequency-domain prediction from the roughness
/// spectrum on `points` frequencies. Returns `spectrum.json` as a dict.
#[pyfunction]
#[pyo3(signature = (scenario, out, from_run=None, signals=None, predict=false, points=2000, settle_s=None, segment_s=None, f_min_hz=None, f_max_hz=None, prominence_db=6.0, callback=None, max_memory=None))]
#[allow(clippy::too_many_arguments)]
fn spectrum<'py>(
    py: Python<'py>,
    scenario: Option<&Scenario>,
    out: PathBuf,
    from_run: Option<PathBuf>,
    signals: Option<Vec<String>>,
    predict: bool,
    points: usize,
    settle_s: Option<f64>,
    segment_s: Option<f64>,
    f_min_hz: Option<f64>,
    f_max_hz: Option<f64>,
    prominence_db: f64,
    callback: Option<Py<PyAny>>,
    max_memory: Option<String>,
) -> PyResult<Bound<'py, PyAny>> {
    let limits = limits(max_memory, None)?;
    let options = jobs::SpectrumOptions {
        signals: signals.unwrap_or_default(),
        settle_s,
        segment_s,
        f_min_hz,
        f_max_hz,
        prominence_db,
        predict_points: predict.then_some(points),
    };
    let mut req = match scenario {
        Some(sc) => {
            let mut r = request(sc, &out, limits, "spectrum");
            if from_run.is_none() {
                r.scenario = scenario_file(sc, &out.with_extension("input"))?;
            }
            r
        }
        None => jobs::Request {
            scenario: PathBuf::new(),
            set: Vec::new(),
            out: out.clone(),
            style: FigureStyle::default(),
            limits,
            command: vec!["python".into(), "trackdyn.spectrum".into()],
        },
    };
    if from_run.is_some() {
        req.set = Vec::new();
    } else if scenario.is_none() {
        return Err(ScenarioError::new_err(
            "spectrum: give a scenario or from_run",
        ));
    }
    let job = jobs::Spectrum::new(req, from_run, options).py()?;
    let steps = job.steps();
    let mut watch = PyWatch::new(callback, steps);
    let flag = watch.flag.clone();
    let done = py.detach(|| {
        job.execute(jobs::Watch {
            observer: Some(&mut watch),
            stop: Some(&flag),
            ..Default::default()
        })
    });
    if let Some(e) = watch.error.take() {
        return Err(e);
    }
    let path = done.py()?.path;
    read_json(py, &path.join("spectrum.json"), &path)
}

/// A random rail profile from a roughness spectrum (`trackdyn
/// roughness`): `spectrum` a name (`"fra4"`, `"german_low"`, `"iso3095"`),
/// a CSV table or several joined by `+`; `band_m` the wavelengths kept
/// (default the spectrum's band). Returns `{"x_m", "depth_m"}` (numpy) and
/// the target one-sided PSD `S(Ω)` (m²/(rad/m)) at the wavenumbers of the
/// profile's FFT bins; with `out`, the CLI's directory (`summary.json` with
/// the rms against the target, the figures) and its summary under
/// `"summary"`.
#[pyfunction]
#[pyo3(signature = (spectrum, out=None, band_m=None, length_m=1000.0, dx_m=None, start_m=0.0, seed=1, method="fft".to_string(), cosines=1000, random_amplitudes=false, max_memory=None))]
#[allow(clippy::too_many_arguments)]
fn roughness<'py>(
    py: Python<'py>,
    spectrum: String,
    out: Option<PathBuf>,
    band_m: Option<(f64, f64)>,
    length_m: f64,
    dx_m: Option<f64>,
    start_m: f64,
    seed: u64,
    method: String,
    cosines: usize,
    random_amplitudes: bool,
    max_memory: Option<String>,
) -> PyResult<Bound<'py, PyDict>> {
    use trackdyn::jobs::roughness as rj;
    let limits = limits(max_memory, None)?;
    let s = rj::spectrum_of(&spectrum).py()?;
    let (lo, hi) = match band_m {
        Some(b) => b,
        None => rj::band_of(None, &s).py()?,
    };
    let gen = trackdyn::model::excitation::profile::Generation {
        spectrum: s,
        min_wavelength_m: lo,
        max_wavelength_m: hi,
        spacing_m: dx_m.unwrap_or((lo / 10.0).min(0.05)),
        length_m,
        start_m,
        seed,
        stream: 0,
        method: rj::method_of(&method).py()?,
        cosines,
        random_amplitudes,
    };
    let dir = out.clone().unwrap_or_default();
    let job = rj::Roughness::new(
        &spectrum,
        gen.clone(),
        dir,
        FigureStyle::default(),
        limits,
        vec!["python".into(), "trackdyn.roughness".into()],
    )
    .py()?;
    job.check().py()?;
    let (profile, path) = py
        .detach(|| -> trackdyn::error::Result<_> {
            let profile = gen.generate();
            let path = match out {
                Some(_) => Some(job.execute()?.path),
                None => None,
            };
            Ok((profile, path))
        })
        .py()?;
    let d = PyDict::new(py);
    let n = profile.depth.len();
    let x: Vec<f64> = (0..n)
        .map(|k| profile.start + k as f64 * profile.spacing)
        .collect();
    // The target at the FFT bins of the profile: Ω_k = 2π k / (n Δx).
    let omega: Vec<f64> = (1..=n / 2)
        .map(|k| 2.0 * std::f64::consts::PI * k as f64 / (n as f64 * profile.spacing))
        .collect();
    let target: Vec<f64> = omega.iter().map(|&w| gen.spectrum.psd(w)).collect();
    d.set_item("x_m", PyArray1::from_vec(py, x))?;
    d.set_item("depth_m", PyArray1::from_vec(py, profile.depth))?;
    d.set_item("wavenumber_rad_per_m", PyArray1::from_vec(py, omega))?;
    d.set_item(
        "target_psd_m2_per_rad_per_m",
        PyArray1::from_vec(py, target),
    )?;
    d.set_item("band_m", (lo, hi))?;
    if let Some(p) = path {
        let summary = read_json(py, &p.join("summary.json"), &p)?;
        d.set_item("summary", summary)?;
        d.set_item("path", p.display().to_string())?;
    }
    Ok(d)
}

/// The Python module `trackdyn._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<Scenario>()?;
    m.add_class::<RunResult>()?;
    m.add_function(wrap_pyfunction!(schema, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(receptance, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(roughness, m)?)?;
    m.add("TrackdynError", py.get_type::<TrackdynError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("InvalidValueError", py.get_type::<InvalidValueError>())?;
    m.add("ResourceError", py.get_type::<ResourceError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("OutputError", py.get_type::<OutputError>())?;
    m.add("Interrupted", py.get_type::<Interrupted>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
