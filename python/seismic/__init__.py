"""seismic: time histories of buildings fitted with dynamic vibration absorbers.

The same jobs as the ``seismic`` command line, from Python: every function here calls the Rust
library (``seismic._seismic``) and only converts what it returns into numpy arrays, pandas
DataFrames and plain attributes. Units are SI and named in every column and attribute
(``peak_x2_m``, ``dt_s``, ``pga_m_s2``).

>>> import seismic
>>> scenario = seismic.Scenario.load("scenarios/kobe.toml")   # doctest: +SKIP
>>> result = seismic.run(scenario)                             # doctest: +SKIP
>>> result.records[0].J1                                       # doctest: +SKIP
1.0402937479926158

Long jobs release the GIL, run on all cores (``RAYON_NUM_THREADS`` limits them) and stop on
Ctrl-C with ``KeyboardInterrupt``. Errors are raised as :class:`SeismicError` subclasses
carrying the command line's one-line message.
"""

from __future__ import annotations

import io
import json
import os
import warnings
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence

import numpy as np
import pandas as pd

from . import _seismic
from ._seismic import (
    AnalysisError,
    RecordError,
    ScenarioError,
    SeismicError,
)

__version__ = _seismic.__version__

__all__ = [
    "Scenario",
    "Record",
    "RunResult",
    "RecordResult",
    "DesignResult",
    "FrfResult",
    "IdentifyResult",
    "PushoverResult",
    "run",
    "design",
    "frf",
    "sweep",
    "pushover",
    "spectrum",
    "identify",
    "SeismicError",
    "ScenarioError",
    "RecordError",
    "AnalysisError",
    "SeismicWarning",
]


class SeismicWarning(UserWarning):
    """What makes a result doubtful (step accuracy, plausibility), as the CLI warns on stderr."""


Progress = Callable[[int, int], None]

_EXACT: Dict[str, str] = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}


def _frame(text: str, text_columns: Sequence[str] = ()) -> pd.DataFrame:
    """A CSV the library wrote, read back without rounding (its numbers are shortest round-trip;
    pandas 3 reads them so by default and deprecates the option). ``text_columns`` are kept as
    written (a record named "NA" or "0143" stays so; empty stays ""); the others are numbers,
    empty cells NaN."""
    if not text_columns:
        return pd.read_csv(io.StringIO(text), **_EXACT)
    frame = pd.read_csv(io.StringIO(text), dtype={c: str for c in text_columns}, keep_default_na=False, **_EXACT)
    for column in frame.columns:
        # (pandas 3 reads text as its "str" dtype, earlier versions as object)
        if column not in text_columns and not pd.api.types.is_numeric_dtype(frame[column]):
            frame[column] = pd.to_numeric(frame[column].astype(object).replace("", np.nan))
    return frame


#: The text columns of the sweep's J1 table.
SWEEP_TEXT_COLUMNS = ("line", "record", "design", "status", "warnings", "source")


class _NotToml(Exception):
    """A value TOML cannot hold, with its dotted key."""


def _toml_value(value: Any, key: str) -> Any:
    """``value`` as JSON-able plain data (numpy scalars and arrays converted); raises
    :class:`_NotToml` naming ``key`` for a value TOML has no form for."""
    name = key or "the scenario"
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise _NotToml(f"{name}: key {k!r} is not a string")
            out[k] = _toml_value(v, f"{key}.{k}" if key else k)
        return out
    if isinstance(value, (list, tuple)):
        return [_toml_value(v, f"{key}[{i}]") for i, v in enumerate(value)]
    if value is None:
        raise _NotToml(f"{name} is None: TOML has no null; leave the key out for its default")
    if isinstance(value, bool) or isinstance(value, str):
        return value
    if isinstance(value, int):
        if not -(2**63) <= value < 2**63:
            raise _NotToml(f"{name} = {value} is beyond TOML's 64-bit integers")
        return value
    if isinstance(value, float):
        if not np.isfinite(value):
            raise _NotToml(f"{name} = {value} is not a finite number")
        return value
    raise _NotToml(f"{name}: a {type(value).__name__} is not a TOML value (give numbers, strings, lists or dicts)")


class Scenario:
    """A validated scenario: the building, its absorbers, records and analysis settings.

    Build one with :meth:`load`, :meth:`from_toml` or :meth:`from_dict`; all three read the
    same schema as the command line and raise :class:`ScenarioError` with its message.
    """

    def __init__(self, inner: "_seismic.Scenario"):
        if not isinstance(inner, _seismic.Scenario):
            raise TypeError("use Scenario.load, Scenario.from_toml or Scenario.from_dict")
        self._inner = inner

    @classmethod
    def load(cls, path: "str | os.PathLike[str]") -> "Scenario":
        """Reads and validates the scenario file at ``path`` (its relative record files are
        resolved against its folder)."""
        return cls(_seismic.load_scenario(os.fspath(path)))

    @classmethod
    def from_toml(cls, text: str, path: "str | os.PathLike[str]" = "<toml>") -> "Scenario":
        """Validates scenario TOML ``text``; ``path`` names it in errors and anchors its relative
        files (its folder; the current one by default)."""
        return cls(_seismic.scenario_from_toml(text, os.fspath(path)))

    @classmethod
    def from_dict(cls, d: Dict[str, Any], path: "str | os.PathLike[str]" = "<dict>") -> "Scenario":
        """Validates a dict of the TOML schema (``{"name": ..., "absorbers": [{...}], ...}``);
        ``path`` as in :meth:`from_toml`. numpy scalars and arrays are taken as numbers and
        lists; None, NaN and other values TOML cannot hold are refused, naming the key."""
        where = os.fspath(path)
        if not isinstance(d, dict):
            raise ScenarioError(f"{where}: a scenario is a dict, not {type(d).__name__}")
        try:
            plain = _toml_value(d, "")
            text = json.dumps(plain, allow_nan=False)
        except _NotToml as e:
            raise ScenarioError(f"{where}: {e}") from None
        except RecursionError:
            raise ScenarioError(f"{where}: the dict is nested too deeply to be a scenario") from None
        return cls(_seismic.scenario_from_json(text, where))

    @property
    def name(self) -> str:
        """Its name (the CLI's default output folder is ``output/<name>/``)."""
        return self._inner.name

    @property
    def path(self) -> str:
        """The file it was read from, or the name given to its text."""
        return self._inner.path

    @property
    def text(self) -> str:
        """Its TOML text."""
        return self._inner.text

    @property
    def record_names(self) -> List[str]:
        """The names of its records, in order."""
        return self._inner.record_names

    @property
    def response_floor(self) -> int:
        """The floor whose displacement J1 measures (1-based)."""
        return self._inner.response_floor

    def __repr__(self) -> str:
        return f"Scenario(name={self.name!r}, path={self.path!r}, records={self.record_names!r})"


class Record:
    """A ground-motion record: accelerations in m/s² at a constant step.

    ``Record(acc, dt_s=0.01, units="g", name="mine")`` takes a 1-D array of samples in
    ``units`` (``"g"``, ``"m/s2"`` or ``"cm/s2"``); :meth:`read` reads a file (or a built-in
    name such as ``"kobe"``) as a scenario's ``[[records]]`` entry would. Pass records to
    :func:`run`, :func:`sweep`, ... to use them in place of the scenario's own.
    """

    def __init__(self, acc: "Sequence[float] | np.ndarray", dt_s: float, units: str = "m/s2", name: str = "record"):
        if not isinstance(name, str):
            raise RecordError(f"name = {name!r}: give the record's name as a string")
        if isinstance(dt_s, (bool, np.bool_)) or not isinstance(dt_s, (int, float, np.integer, np.floating)):
            raise RecordError(f"{name}: dt_s = {dt_s!r} is not a number of seconds")
        if not isinstance(units, str):
            raise RecordError(f"{name}: units = {units!r}: give \"g\", \"m/s2\" or \"cm/s2\"")
        if np.ma.isMaskedArray(acc) and np.ma.getmaskarray(acc).any():
            raise RecordError(f"{name}: the samples are a masked array with masked values: fill or remove them first")
        try:
            samples = np.asarray(acc)
        except (TypeError, ValueError) as e:
            raise RecordError(f"{name}: the samples are not numbers: {e}") from None
        if samples.dtype.kind not in "iuf":
            raise RecordError(f"{name}: the samples are not real numbers (numpy dtype {samples.dtype}): give floats")
        if samples.ndim != 1:
            raise RecordError(f"{name}: the samples must be a 1-D array, not of shape {samples.shape}")
        if samples.size > _seismic.MAX_SAMPLES:
            raise RecordError(f"{name}: {samples.size} samples, above the limit of {_seismic.MAX_SAMPLES}")
        try:
            dt = float(dt_s)
        except OverflowError:
            raise RecordError(f"{name}: dt_s = {dt_s!r} is beyond the floating-point range") from None
        data = np.ascontiguousarray(samples, dtype="<f8").tobytes()
        self._inner = _seismic.record_from_samples(name, dt, units, data)

    @classmethod
    def read(
        cls,
        file: "str | os.PathLike[str]",
        *,
        name: Optional[str] = None,
        format: Optional[str] = None,
        column: Optional[int] = None,
        units: Optional[str] = None,
        dt_s: Optional[float] = None,
        scale: float = 1.0,
    ) -> "Record":
        """Reads a record file, or a built-in record by name (``"kobe"``, ``"elcentro"``), with
        the keys of a ``[[records]]`` entry; the format is recognised from the file unless
        given."""
        shown = os.fsdecode(os.fspath(file))
        if not shown:
            raise RecordError("Record.read: give the file (a path, or a built-in name such as \"kobe\")")
        if isinstance(scale, bool) or not isinstance(scale, (int, float, np.integer, np.floating)) or not np.isfinite(scale):
            raise RecordError(f"{shown}: scale = {scale!r} must be a finite number")
        entry: Dict[str, Any] = {"file": shown, "scale": float(scale)}
        for key, value in (("name", name), ("format", format), ("column", column), ("units", units), ("dt_s", dt_s)):
            if value is not None:
                try:
                    entry[key] = _toml_value(value, key)
                except _NotToml as e:
                    raise RecordError(f"{shown}: {e}") from None
        record = cls.__new__(cls)
        record._inner = _seismic.read_record(entry)
        return record

    @property
    def name(self) -> str:
        """Its name."""
        return self._inner.name

    @property
    def dt_s(self) -> float:
        """Sample step, s."""
        return self._inner.dt_s

    @property
    def source(self) -> str:
        """Where it came from."""
        return self._inner.source

    @property
    def format(self) -> str:
        """The format it was read as (``"samples"`` for an array)."""
        return self._inner.format

    @property
    def acc_m_s2(self) -> np.ndarray:
        """The accelerations, m/s² (scaled as read)."""
        return np.frombuffer(self._inner.samples_bytes(), dtype="<f8").copy()

    @property
    def time_s(self) -> np.ndarray:
        """The sample times, s."""
        return np.arange(len(self)) * self.dt_s

    @property
    def pga_m_s2(self) -> float:
        """Peak ground acceleration, m/s²."""
        return self._inner.pga_m_s2

    def __len__(self) -> int:
        return self._inner.samples

    def __repr__(self) -> str:
        return f"Record(name={self.name!r}, dt_s={self.dt_s!r}, samples={len(self)}, pga_m_s2={self.pga_m_s2:.4g})"


def _records(records: "Optional[Iterable[Record]]") -> "Optional[List[_seismic.Record]]":
    if records is None:
        return None
    if isinstance(records, Record):
        records = [records]
    out = []
    for r in records:
        if not isinstance(r, Record):
            raise RecordError(f"records must be seismic.Record objects, not {type(r).__name__}")
        out.append(r._inner)
    return out


def _progress(progress: Optional[Progress]) -> Optional[Progress]:
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be a callable (done, total), not {type(progress).__name__}")
    return progress


def _scenario(scenario: Scenario) -> "_seismic.Scenario":
    if not isinstance(scenario, Scenario):
        raise ScenarioError(f"expected a seismic.Scenario, not {type(scenario).__name__} (use Scenario.load)")
    return scenario._inner


class _Fields:
    """Attributes from a dict of the JSON summary; the dict itself is ``summary``."""

    def __init__(self, summary: Dict[str, Any]):
        self.summary = summary

    def __getattr__(self, key: str) -> Any:
        summary = self.__dict__.get("summary", {})
        if key in summary:
            return summary[key]
        raise AttributeError(f"{type(self).__name__} has no field {key!r} (fields: {', '.join(summary)})")

    def __dir__(self) -> List[str]:
        return sorted(set(super().__dir__()) | set(self.__dict__.get("summary", {})))


class RecordResult(_Fields):
    """One record's results: the fields of its entry in ``summary.json`` as attributes
    (``J1``, ``peak_x2_m``, ``pga_m_s2``, ``step_s``, ``warnings``, ...) and its time history
    at the record samples (``history``, one numpy array per column of the CLI's
    ``<record>.csv``)."""

    def __init__(self, summary: Dict[str, Any], columns: List[str], values: List[List[float]]):
        super().__init__(summary)
        self.history: Dict[str, np.ndarray] = {c: np.frombuffer(v, dtype="<f8").copy() for c, v in zip(columns, values)}

    @property
    def j1(self) -> float:
        """J1: peak response-floor displacement with absorbers over the peak without (-)."""
        return self.summary["J1"]

    def to_pandas(self) -> pd.DataFrame:
        """The time history as a DataFrame, the columns of the CLI's ``<record>.csv``."""
        return pd.DataFrame(self.history)

    def __repr__(self) -> str:
        return f"RecordResult(name={self.summary.get('name')!r}, J1={self.summary.get('J1')!r})"


class RunResult(_Fields):
    """What :func:`run` computed: the top-level fields of ``summary.json`` as attributes
    (``frequencies_hz``, ``absorbers``, ``integrator``, ...) and one :class:`RecordResult` per
    record in ``records``."""

    def __init__(self, summary: Dict[str, Any], histories: List[Any]):
        super().__init__(summary)
        self.records: List[RecordResult] = [
            RecordResult(s, columns, values) for s, (_, columns, values) in zip(summary["records"], histories)
        ]

    def record(self, name: str) -> RecordResult:
        """The result under the record named ``name``."""
        for r in self.records:
            if r.summary["name"] == name:
                return r
        raise KeyError(f"no record {name!r} (records: {', '.join(r.summary['name'] for r in self.records)})")

    def to_pandas(self) -> pd.DataFrame:
        """One row per record: its scalar summary fields (J1, peaks, steps, ...) and its warnings
        joined by "; "."""
        rows = []
        for r in self.records:
            row = {k: v for k, v in r.summary.items() if not isinstance(v, (list, dict))}
            row["warnings"] = "; ".join(r.summary.get("warnings", []))
            rows.append(row)
        return pd.DataFrame(rows)

    def __repr__(self) -> str:
        j1 = ", ".join(f"{r.summary['name']}: J1={r.summary['J1']:.6g}" for r in self.records)
        return f"RunResult(scenario={self.summary.get('scenario')!r}, {j1})"


def _warn(messages: Iterable[str], where: str) -> None:
    for m in messages:
        warnings.warn(f"{where}: {m}", SeismicWarning, stacklevel=3)


def run(scenario: Scenario, records: "Optional[Iterable[Record]]" = None, progress: Optional[Progress] = None) -> RunResult:
    """``seismic run``: designs the absorbers, runs every record with and without them, and
    measures J1. ``records`` replaces the scenario's records; ``progress(done, total)`` is
    called as records finish. Warnings come as :class:`SeismicWarning`."""
    summary, histories = _seismic.run(_scenario(scenario), _records(records), _progress(progress))
    result = RunResult(json.loads(summary), histories)
    for r in result.records:
        _warn(r.summary.get("warnings", []), r.summary["name"])
    return result


class DesignResult(_Fields):
    """What :func:`design` computed: the fields of ``design.json`` as attributes, the
    comparison table ``table`` (``design.csv``) and the GA's history ``ga_history``
    (``ga_history.csv``; None where no GA ran)."""

    def __init__(self, summary: Dict[str, Any], table: pd.DataFrame, ga_history: Optional[pd.DataFrame]):
        super().__init__(summary)
        self.table = table
        self.ga_history = ga_history

    def to_pandas(self) -> pd.DataFrame:
        """The comparison table (``design.csv``)."""
        return self.table


def design(scenario: Scenario, records: "Optional[Iterable[Record]]" = None) -> DesignResult:
    """``seismic design``: the absorbers designed by each of the scenario's methods, compared."""
    summary, table, ga = _seismic.design(_scenario(scenario), _records(records))
    return DesignResult(json.loads(summary), _frame(table), None if ga is None else _frame(ga))


class FrfResult:
    """What :func:`frf` computed: ``curves`` (``frf.csv``: frequency_hz, the bare building and
    each design's amplitude ratio) and ``tables``, every CSV the CLI writes by file name
    (families as μ varies, GA histories)."""

    def __init__(self, tables: Dict[str, pd.DataFrame]):
        self.tables = tables
        self.curves = tables["frf.csv"]

    def to_pandas(self) -> pd.DataFrame:
        """The curves (``frf.csv``)."""
        return self.curves


def frf(scenario: Scenario, records: "Optional[Iterable[Record]]" = None) -> FrfResult:
    """``seismic frf``: amplitude ratios of the small-angle system, bare and with each design."""
    files = _seismic.frf(_scenario(scenario), _records(records))
    return FrfResult({name: _frame(text) for name, text in files})


def spectrum(scenario: Scenario, records: "Optional[Iterable[Record]]" = None) -> pd.DataFrame:
    """``seismic spectrum``: the records' response spectra (``spectrum.csv``)."""
    return _frame(_seismic.spectrum(_scenario(scenario), _records(records)))


class IdentifyResult(_Fields):
    """What :func:`identify` fitted: the fields of ``identify.json`` as attributes and the
    measured and fitted amplitude ratios ``amplitude_ratio`` (``amplitude_ratio.csv``)."""

    def __init__(self, summary: Dict[str, Any], amplitude_ratio: pd.DataFrame):
        super().__init__(summary)
        self.amplitude_ratio = amplitude_ratio


def identify(scenario: Scenario, measured: "str | os.PathLike[str]") -> IdentifyResult:
    """``seismic identify``: fits the scenario's ``[identify]`` parameters to the measurement
    file ``measured``."""
    summary, table, notes = _seismic.identify(_scenario(scenario), os.fspath(measured))
    _warn(notes, "identify")
    return IdentifyResult(json.loads(summary), _frame(table))


class PushoverResult(_Fields):
    """What :func:`pushover` computed: the fields of ``pushover.json`` as attributes
    (``peak_base_shear_n``, ``roof_displacement_at_peak_m``, ...) and the capacity curve
    ``curve`` (``pushover.csv``: ``roof_displacement_m``, ``base_shear_n``, ``drift1_m`` ...)."""

    def __init__(self, summary: Dict[str, Any], curve: pd.DataFrame):
        super().__init__(summary)
        self.curve = curve

    def to_pandas(self) -> pd.DataFrame:
        """The capacity curve (``pushover.csv``)."""
        return self.curve

    def __repr__(self) -> str:
        return (f"PushoverResult(peak_base_shear_n={self.summary.get('peak_base_shear_n')!r}, "
                f"roof_displacement_at_peak_m={self.summary.get('roof_displacement_at_peak_m')!r}, points={len(self.curve)})")


def pushover(scenario: Scenario) -> PushoverResult:
    """``seismic pushover``: static pushover of the bare building by the scenario's
    ``[pushover]`` (P-Delta included), displacement-controlled on the roof. Reads no records."""
    summary, curve = _seismic.pushover(_scenario(scenario))
    return PushoverResult(json.loads(summary), _frame(curve))


def sweep(scenario: Scenario, records: "Optional[Iterable[Record]]" = None, progress: Optional[Progress] = None) -> pd.DataFrame:
    """``seismic sweep``: J1 over the scenario's ``[sweep]`` of mass ratios, designs and
    scales, in parallel; the J1 table (the CLI's ``j1_table.csv``) as a DataFrame.
    ``progress(done, total)`` is called as point-designs finish. When rows fail, raises
    :class:`AnalysisError` whose ``table`` holds every row (see its ``status`` column)."""
    text, failed, rows = _seismic.sweep(_scenario(scenario), _records(records), _progress(progress))
    table = _frame(text, SWEEP_TEXT_COLUMNS)
    warned = int((table["warnings"] != "").sum())
    if warned:
        _warn([f"{warned} of {rows} rows carry warnings (see the table's warnings column)"], "sweep")
    if failed:
        error = AnalysisError(f"{failed} of {rows} sweep rows failed; the others are in the error's table (status column)")
        error.table = table
        raise error
    return table
