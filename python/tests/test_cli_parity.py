"""The Python module computes what the command line computes: the same J1, to the last digit."""

import csv
import json
import sys

import numpy as np
import pandas as pd
import pytest

import seismic
from texts import lines_sweep


def read_csv(path):
    """A CSV read back exactly (pandas 3 reads round-trip by default and deprecates the option)."""
    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    return pd.read_csv(path, **exact)

# A small sweep of the paper's case: 5 points of each mass ratio, fixed points, both records.
SWEEP = lines_sweep("small_sweep", 5)


def test_kobe_j1_equals_the_cli_summary(cli, repo, tmp_path):
    cli("run", "scenarios/kobe.toml", "--out", tmp_path)
    expected = json.loads((tmp_path / "summary.json").read_text())
    with pytest.warns(seismic.SeismicWarning):
        result = seismic.run(seismic.Scenario.load(repo / "scenarios" / "kobe.toml"))
    kobe = result.record("kobe")
    # The paper's Kobe case: J1 from the CLI's file, compared as floats (every digit).
    assert kobe.J1 == expected["records"][0]["J1"]
    assert kobe.j1 == kobe.J1
    skip = {"elapsed_s"}  # wall time differs between two runs
    for key, value in expected["records"][0].items():
        if key not in skip:
            assert getattr(kobe, key) == value, key
    for key in ("frequencies_hz", "equivalent_masses_kg", "absorbers", "integrator", "equations"):
        assert getattr(result, key) == expected[key], key
    # The time history: the CLI's kobe.csv holds the same numbers rounded to 12 significant
    # digits (its documented precision), column for column.
    csv = read_csv(tmp_path / "kobe.csv")
    frame = kobe.to_pandas()
    assert list(frame.columns) == list(csv.columns)
    assert len(frame) == len(csv) == 6000
    twelve_digits = np.vectorize(lambda x: float(f"{x:.11e}"))
    for column in csv.columns:
        np.testing.assert_array_equal(twelve_digits(frame[column]), csv[column], err_msg=column)


def test_sweep_dataframe_equals_the_cli_table(cli, tmp_path):
    path = tmp_path / "small_sweep.toml"
    path.write_text(SWEEP)
    cli("sweep", path, "--out", tmp_path / "out")
    with pytest.warns(seismic.SeismicWarning, match="rows carry warnings"):
        table = seismic.sweep(seismic.Scenario.load(path))
    assert len(table) == 2 * (5 + 5)  # two records, two lines of 5 points
    assert (table["status"] == "ok").all()
    # Cell for cell against the CLI's file as Python's csv module reads it: text as written,
    # numbers equal to every digit (empty cells NaN).
    with open(tmp_path / "out" / "j1_table.csv", newline="") as f:
        header, *rows = list(csv.reader(f))
    assert list(table.columns) == header and len(rows) == len(table)
    for i, row in enumerate(rows):
        for column, cell in zip(header, row):
            value = table[column].iloc[i]
            if column in seismic.SWEEP_TEXT_COLUMNS:
                assert value == cell, (i, column)
            elif cell == "":
                assert np.isnan(value), (i, column)
            else:
                assert float(value) == float(cell), (i, column)


def test_from_dict_and_from_toml_equal_load(repo):
    if sys.version_info < (3, 11):
        pytest.skip("tomllib (the reference TOML reader) needs Python 3.11")
    import tomllib

    path = repo / "scenarios" / "kobe.toml"
    text = path.read_text()
    with pytest.warns(seismic.SeismicWarning):
        j1_file = seismic.run(seismic.Scenario.load(path)).records[0].J1
        j1_text = seismic.run(seismic.Scenario.from_toml(text)).records[0].J1
        j1_dict = seismic.run(seismic.Scenario.from_dict(tomllib.loads(text))).records[0].J1
    assert j1_file == j1_text == j1_dict


def timeless(d):
    """`d` without its wall times (elapsed_s), which differ between two runs."""
    if isinstance(d, dict):
        return {k: timeless(v) for k, v in d.items() if k != "elapsed_s"}
    if isinstance(d, list):
        return [timeless(v) for v in d]
    return d


def test_design_frf_and_spectrum_equal_the_cli_files(cli, repo, tmp_path):
    path = repo / "scenarios" / "elcentro.toml"
    scenario = seismic.Scenario.load(path)
    cli("design", path, "--out", tmp_path / "design")
    d = seismic.design(scenario)
    assert timeless(d.summary) == timeless(json.loads((tmp_path / "design" / "design.json").read_text()))
    pd.testing.assert_frame_equal(d.table, read_csv(tmp_path / "design" / "design.csv"), check_exact=True)
    cli("frf", path, "--out", tmp_path / "frf")
    f = seismic.frf(scenario)
    assert "frequency_hz" in f.curves.columns and "bare_building" in f.curves.columns
    for name, table in f.tables.items():
        pd.testing.assert_frame_equal(table, read_csv(tmp_path / "frf" / name), check_exact=True, obj=name)
    cli("spectrum", path, "--out", tmp_path / "spectrum")
    pd.testing.assert_frame_equal(
        seismic.spectrum(scenario), read_csv(tmp_path / "spectrum" / "spectrum.csv"), check_exact=True
    )


def test_pushover_and_yielding_storeys_equal_the_cli_files(cli, repo, tmp_path):
    # The yielding example: its capacity curve, and each record's storeys and energy balance.
    scenario = seismic.Scenario.load(repo / "scenarios" / "yielding.toml")
    cli("pushover", "scenarios/yielding.toml", "--out", tmp_path / "pushover")
    push = seismic.pushover(scenario)
    expected = json.loads((tmp_path / "pushover" / "pushover.json").read_text())
    for key in ("peak_base_shear_n", "roof_displacement_at_peak_m"):
        assert getattr(push, key) == expected[key], key
    curve = read_csv(tmp_path / "pushover" / "pushover.csv")
    assert list(push.curve.columns) == list(curve.columns)
    assert push.curve.columns[:3].tolist() == ["roof_displacement_m", "base_shear_n", "drift1_m"]
    np.testing.assert_array_equal(push.curve.to_numpy(), curve.to_numpy())

    cli("run", "scenarios/yielding.toml", "--out", tmp_path / "run")
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())["records"][0]
    record = seismic.run(scenario).record("elcentro_x2")
    for key in ("storeys", "storeys_uncontrolled", "energy"):
        assert getattr(record, key) == summary[key], key
    assert record.storeys[0]["ductility"] > 1.0
