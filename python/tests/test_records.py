"""Records from numpy arrays are the records read from files."""

import numpy as np
import pytest

import seismic
from texts import PAPER_ABSORBERS

MANUAL = (
    'name = "elcentro_file"\n'
    + PAPER_ABSORBERS
    + '[[records]]\nname = "elcentro"\nfile = "{file}"\n[analysis]\nequations = "nonlinear"\n'
)


def chopra_file(repo):
    return repo / "ground_motions" / "elcentro_1940_ns_chopra.csv"


def test_numpy_record_equals_the_file_record(repo):
    path = chopra_file(repo)
    # The file read independently of seismic: time (s), acceleration (g).
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    dt_s = data[1, 0] - data[0, 0]
    assert np.allclose(np.diff(data[:, 0]), dt_s)
    mine = seismic.Record(data[:, 1], dt_s=dt_s, units="g", name="elcentro")
    read = seismic.Record.read(path, name="elcentro")
    np.testing.assert_array_equal(mine.acc_m_s2, data[:, 1] * 9.80665)
    np.testing.assert_array_equal(mine.acc_m_s2, read.acc_m_s2)
    assert mine.dt_s == read.dt_s == pytest.approx(0.02, abs=1e-15)

    scenario = seismic.Scenario.from_toml(MANUAL.format(file=path.as_posix()))
    from_file = seismic.run(scenario).record("elcentro")
    from_numpy = seismic.run(scenario, records=[mine]).record("elcentro")
    assert from_numpy.J1 == from_file.J1
    assert from_numpy.peak_x2_m == from_file.peak_x2_m
    np.testing.assert_array_equal(from_numpy.history["x2_m"], from_file.history["x2_m"])
    assert from_numpy.source.startswith("numpy array")


def test_built_in_record_and_time_axis():
    kobe = seismic.Record.read("kobe")
    assert kobe.name == "kobe" and kobe.dt_s == 0.005 and len(kobe) == 6000
    assert kobe.pga_m_s2 == pytest.approx(8.25, abs=1e-12)  # the file's 825 cm/s2
    assert kobe.time_s[-1] == pytest.approx(5999 * 0.005)
    east_west = seismic.Record.read("kobe", column=2, name="kobe_ew")
    assert east_west.name == "kobe_ew" and east_west.pga_m_s2 != kobe.pga_m_s2


def test_records_replace_the_scenarios_and_scale(repo):
    scenario = seismic.Scenario.load(repo / "scenarios" / "elcentro.toml")
    record = seismic.Record.read("elcentro")
    half = seismic.Record(record.acc_m_s2 * 0.5, dt_s=record.dt_s, units="m/s2", name="half")
    result = seismic.run(scenario, records=[record, half])
    assert [r.name for r in result.records] == ["elcentro", "half"]
    # The uncontrolled peak of a linear bare building is proportional to the record.
    full, halved = result.records
    assert halved.peak_x2_uncontrolled_m == pytest.approx(0.5 * full.peak_x2_uncontrolled_m, rel=1e-9)


def test_array_checks_come_before_any_copy():
    limit = seismic._seismic.MAX_SAMPLES
    huge = np.broadcast_to(np.float64(0.1), (limit + 1,))  # a view: no memory behind it
    with pytest.raises(seismic.RecordError, match="above the limit"):
        seismic.Record(huge, dt_s=0.01)
    with pytest.raises(seismic.RecordError, match="masked"):
        seismic.Record(np.ma.masked_array([1.0, 2.0, 3.0], [0, 1, 0]), dt_s=0.01)
    for bad in (np.array([1 + 5j, 2, -1j]), np.array([True, False, True]), np.array(["1.0", "2"])):
        with pytest.raises(seismic.RecordError, match="not real numbers"):
            seismic.Record(bad, dt_s=0.01)
    with pytest.raises(seismic.RecordError, match="dt_s"):
        seismic.Record([0.0, 1.0], dt_s=True)
    with pytest.raises(seismic.RecordError, match="name"):
        seismic.Record([0.0, 1.0], dt_s=0.01, name=None)
    with pytest.raises(seismic.RecordError, match="beyond the floating-point range"):
        seismic.Record([1e308, -1e308], dt_s=0.01, units="g")
    # Integer, float32, strided and reversed arrays are their values.
    base = np.arange(10.0)
    for given in (np.arange(10), base.astype(np.float32), np.arange(20.0)[::2] / 2, base[::-1][::-1]):
        np.testing.assert_array_equal(seismic.Record(given, dt_s=0.01).acc_m_s2, np.asarray(given, dtype=float))
    assert seismic.Record(base, dt_s=0.01, units="cm/s2").acc_m_s2[3] == 0.03


def test_scenario_files_do_not_move_with_the_current_folder(repo, tmp_path, monkeypatch):
    monkeypatch.chdir(repo)
    scenario = seismic.Scenario.load("scenarios/manual.toml")
    before = seismic.run(scenario).records[0]
    monkeypatch.chdir(tmp_path)
    after = seismic.run(scenario).records[0]
    assert after.J1 == before.J1 and after.source == before.source


def test_record_names_stay_text_in_the_sweep_table():
    kobe = seismic.Record.read("kobe")
    scenario = seismic.Scenario.from_toml(
        MANUAL.format(file="kobe") + "[sweep]\nmu1 = [0.12]\nmu2 = [0.052]\ndesigns = ['fixed-points']\n"
    )
    records = [seismic.Record(kobe.acc_m_s2 * s, dt_s=0.005, name=n) for s, n in ((1.0, "0143"), (0.5, "NA"))]
    table = seismic.sweep(scenario, records=records)
    assert sorted(set(table["record"])) == ["0143", "NA"]
