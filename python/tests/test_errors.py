"""Bad input raises the module's typed exceptions with the command line's one-line messages."""

import pytest

import seismic

BASE = """
name = "bad"
[[absorbers]]
kind = "pendulum"
floor = 2
mode = 1
mass_ratio = 0.12
[[records]]
file = "kobe"
"""


def test_scenario_errors_name_the_file_and_key(tmp_path):
    with pytest.raises(seismic.ScenarioError, match=r"^<toml>: \[\[absorbers\]\] #1: .*mass_ratio = -1"):
        seismic.Scenario.from_toml(BASE.replace("mass_ratio = 0.12", "mass_ratio = -1"))
    with pytest.raises(seismic.ScenarioError, match=r"line 2, column"):
        seismic.Scenario.from_toml("name = 'x'\n[[absorbers\n")
    with pytest.raises(seismic.ScenarioError, match="missing.toml"):
        seismic.Scenario.load(tmp_path / "missing.toml")
    with pytest.raises(seismic.ScenarioError, match="unknown field `colour`"):
        seismic.Scenario.from_dict({"name": "x", "colour": "red", "records": [{"file": "kobe"}]})
    with pytest.raises(seismic.ScenarioError, match=r"records\[0\]\.file = nan is not a finite number"):
        seismic.Scenario.from_dict({"name": "x", "records": [{"file": float("nan")}]})
    # Every error is a SeismicError, the message one line.
    with pytest.raises(seismic.SeismicError) as e:
        seismic.Scenario.from_toml(BASE.replace('file = "kobe"', 'file = "kobe"\nscale = 0'))
    assert "\n" not in str(e.value)


def test_record_errors(tmp_path):
    with pytest.raises(seismic.RecordError, match="sample 3 is not finite"):
        seismic.Record([0.0, 0.1, float("nan")], dt_s=0.01)
    with pytest.raises(seismic.RecordError, match="1-D"):
        seismic.Record([[0.0, 0.1], [0.2, 0.3]], dt_s=0.01)
    with pytest.raises(seismic.RecordError, match="units"):
        seismic.Record([0.0, 0.1], dt_s=0.01, units="furlongs")
    with pytest.raises(seismic.RecordError, match="must be positive"):
        seismic.Record([0.0, 0.1], dt_s=0.0)
    with pytest.raises(seismic.RecordError, match="not real numbers"):
        seismic.Record(["a", "b"], dt_s=0.01)
    with pytest.raises(seismic.RecordError, match="nothing.txt"):
        seismic.Record.read(tmp_path / "nothing.txt")
    with pytest.raises(seismic.RecordError, match="no motion"):
        scenario = seismic.Scenario.from_toml(BASE)
        seismic.run(scenario, records=[seismic.Record([0.0] * 100, dt_s=0.01, name="still")])
    with pytest.raises(seismic.ScenarioError, match="two|distinct"):
        r = seismic.Record([0.0, 0.1, 0.0], dt_s=0.01, name="same")
        seismic.run(seismic.Scenario.from_toml(BASE), records=[r, r])


def test_analysis_error_names_the_record():
    scenario = seismic.Scenario.from_toml(BASE + '[analysis]\nmax_iterations = 1\nnewton_tolerance = 1e-15\n')
    with pytest.raises(seismic.AnalysisError, match=r"^kobe: Newton failed at t = "):
        seismic.run(scenario)


def test_measurement_error_names_the_file_and_line(tmp_path):
    measured = tmp_path / "measured.csv"
    measured.write_text("this is not a table\n")
    with pytest.raises(seismic.RecordError, match=r"measured.csv: line 1: no column"):
        seismic.identify(seismic.Scenario.from_toml(BASE), measured)


def test_failed_sweep_rows_raise_with_the_table():
    # A scale of 1e8 makes the pendulum diverge: those rows fail, the others are kept.
    text = BASE + '[sweep]\nmu1 = [0.12, 0.2]\nscales = [1.0, 1e8]\n'
    with pytest.raises(seismic.AnalysisError, match=r"^(\d+) of (\d+) sweep rows failed") as e:
        seismic.sweep(seismic.Scenario.from_toml(text))
    table = e.value.table
    failed, rows = map(int, str(e.value).split(" sweep")[0].split(" of "))
    assert rows == len(table) and failed == rows // 2
    assert list(table["status"] == "ok") == [s == 1.0 for s in table["scale"]]
    # Numbers stay numbers where failed rows leave cells empty (pandas 3 reads those as str).
    import pandas as pd

    for column in ("J1", "peak_x2_m", "mu1", "scale"):
        assert pd.api.types.is_numeric_dtype(table[column]), (column, table[column].dtype)
    assert table["J1"].isna().sum() == failed


def test_from_dict_names_the_key_and_takes_numpy_numbers():
    import numpy as np

    d = {"name": "x", "absorbers": [{"kind": "pendulum", "floor": 2, "mode": 1, "mass_ratio": None}], "records": [{"file": "kobe"}]}
    with pytest.raises(seismic.ScenarioError, match=r"absorbers\[0\]\.mass_ratio is None"):
        seismic.Scenario.from_dict(d)
    d["absorbers"][0]["mass_ratio"] = float("inf")
    with pytest.raises(seismic.ScenarioError, match=r"absorbers\[0\]\.mass_ratio = inf"):
        seismic.Scenario.from_dict(d)
    d["absorbers"][0].update(mass_ratio=np.float32(0.125), floor=np.int64(2))
    assert seismic.Scenario.from_dict(d).name == "x"
    d["building"] = {"floor_masses_kg": [[3.0], [3.0]]}
    with pytest.raises(seismic.ScenarioError, match="in the dict as TOML: `floor_masses_kg"):
        seismic.Scenario.from_dict(d)
    nested = {}
    for _ in range(5000):
        nested = {"a": nested}
    with pytest.raises(seismic.ScenarioError, match="nested too deeply"):
        seismic.Scenario.from_dict(nested)


def test_errors_pickle_as_themselves():
    import pickle

    for kind in (seismic.ScenarioError, seismic.RecordError, seismic.AnalysisError):
        again = pickle.loads(pickle.dumps(kind("message")))
        assert type(again) is kind and str(again) == "message"


def test_from_dict_keeps_every_digit():
    import tomllib

    text = BASE.replace("mass_ratio = 0.12", "mass_ratio = 0.18020679607149453")
    from_text = seismic.run(seismic.Scenario.from_toml(text)).records[0]
    from_dict = seismic.run(seismic.Scenario.from_dict(tomllib.loads(text))).records[0]
    assert from_dict.J1 == from_text.J1
    assert seismic.Scenario.from_dict(tomllib.loads(text)).text.count("0.18020679607149453") == 1
