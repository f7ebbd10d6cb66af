"""Type stubs of the extension module ``seismic._seismic`` (the Rust library's bindings).

Use the ``seismic`` package: it wraps these in numpy arrays, DataFrames and result objects.
"""

from typing import Any, Callable, Dict, List, Optional, Tuple

__version__: str
MAX_SAMPLES: int
MAX_SCENARIO_BYTES: int

class SeismicError(Exception):
    """Any error of seismic."""

class ScenarioError(SeismicError):
    """A scenario that cannot be read or is invalid (names the file and key)."""

class RecordError(SeismicError):
    """A ground-motion record or measurement that cannot be read or used (names it and the line)."""

class AnalysisError(SeismicError):
    """An analysis that failed (Newton, divergence, failed sweep rows); names the record."""

class Scenario:
    """A validated scenario."""

    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def record_names(self) -> List[str]: ...
    @property
    def response_floor(self) -> int: ...

class Record:
    """A ground-motion record in m/s²."""

    @property
    def name(self) -> str: ...
    @property
    def dt_s(self) -> float: ...
    @property
    def source(self) -> str: ...
    @property
    def format(self) -> str: ...
    @property
    def pga_m_s2(self) -> float: ...
    @property
    def samples(self) -> int: ...
    def samples_bytes(self) -> bytes:
        """The samples, m/s², as little-endian float64 bytes."""

Progress = Optional[Callable[[int, int], None]]
History = Tuple[str, List[str], List[bytes]]

def load_scenario(path: str) -> Scenario: ...
def scenario_from_toml(text: str, path: str) -> Scenario: ...
def scenario_from_json(json: str, path: str) -> Scenario: ...
def record_from_samples(name: str, dt_s: float, units: str, samples: bytes) -> Record: ...
def read_record(entry: Dict[str, Any]) -> Record: ...
def run(scenario: Scenario, records: Optional[List[Record]] = None, progress: Progress = None) -> Tuple[str, List[History]]:
    """(summary.json text, [(record, history column names, columns)])."""

def design(scenario: Scenario, records: Optional[List[Record]] = None) -> Tuple[str, str, Optional[str]]:
    """(design.json, design.csv, ga_history.csv or None)."""

def frf(scenario: Scenario, records: Optional[List[Record]] = None) -> List[Tuple[str, str]]:
    """Every CSV of ``seismic frf``: (file name, text)."""

def spectrum(scenario: Scenario, records: Optional[List[Record]] = None) -> str:
    """``spectrum.csv``'s text."""

def identify(scenario: Scenario, measured: str) -> Tuple[str, str, List[str]]:
    """(identify.json, amplitude_ratio.csv, warnings)."""

def pushover(scenario: Scenario) -> Tuple[str, str]:
    """(pushover.json, pushover.csv)."""

def sweep(scenario: Scenario, records: Optional[List[Record]] = None, progress: Progress = None) -> Tuple[str, int, int]:
    """(j1_table.csv text, failed rows, rows)."""
