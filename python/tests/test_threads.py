"""Long jobs release the GIL, report progress, and stop on Ctrl-C."""

import signal
import subprocess
import sys
import threading
import time

import seismic
from texts import lines_sweep



def long(n, design="fixed-points"):
    """2 records x 2 lines x n points of the paper's case, nonlinear."""
    return lines_sweep("long", n, design)


def test_progress_reaches_every_point_design():
    calls = []
    table = seismic.sweep(seismic.Scenario.from_toml(long(20)), progress=lambda d, n: calls.append((d, n)))
    assert len(table) == 2 * 2 * 20
    assert calls[-1] == (40, 40)  # 40 point-designs, each run under both records
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))


def test_other_threads_run_during_a_sweep():
    scenario = seismic.Scenario.from_toml(long(30))
    worker = threading.Thread(target=seismic.sweep, args=(scenario,))
    worker.start()
    time.sleep(0.05)
    spins = 0
    while worker.is_alive():
        spins += 1  # this thread holds the GIL only if the sweep released it
    worker.join()
    # Held for the whole sweep (~2 s), the GIL would leave this loop a handful of turns.
    assert spins > 100_000, spins


def assert_ctrl_c_stops(tmp_path, text, call):
    """Runs `seismic.<call>(scenario)` on `text` in a child Python, sends it SIGINT 1.5 s in,
    and asserts that it ends with KeyboardInterrupt within 5 s."""
    script = tmp_path / "job.py"
    script.write_text(
        "import seismic, signal, sys\n"
        # Python turns SIGINT into KeyboardInterrupt only where its parent did not ignore the
        # signal (a job started in the background of a shell does): install it whatever.
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"s = seismic.Scenario.from_toml({text!r})\n"
        "print('started', flush=True)\n"
        "try:\n"
        f"    seismic.{call}(s)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
        "    sys.exit(3)\n"
        "print('finished', flush=True)\n"
    )
    child = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.5)  # well into a job of ~20 s or more
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    stopped_s = time.monotonic() - sent
    assert child.returncode == 3 and out.strip() == "interrupted", (out, err)
    assert stopped_s < 5.0, stopped_s


def test_ctrl_c_interrupts_a_sweep(tmp_path):
    assert_ctrl_c_stops(tmp_path, long(300), "sweep")


def test_one_jobs_interrupt_leaves_another_jobs_alone():
    # B's progress callback raises, which stops B; A's sweep, running meanwhile, must not fail.
    scenario = seismic.Scenario.from_toml(long(30))
    results = {}

    def a():
        results["a"] = seismic.sweep(scenario)

    def b():
        try:
            seismic.sweep(scenario, progress=lambda done, total: 1 / 0)
        except ZeroDivisionError:
            results["b"] = "stopped"

    ta, tb = threading.Thread(target=a), threading.Thread(target=b)
    ta.start()
    time.sleep(0.3)
    tb.start()
    ta.join()
    tb.join()
    assert results["b"] == "stopped"
    assert (results["a"]["status"] == "ok").all() and len(results["a"]) == 2 * 2 * 30


def test_ctrl_c_interrupts_a_genetic_algorithm(tmp_path):
    ga = long(3, "ga") + "[design]\npopulation = 400\nmax_generations = 20000\nstall_generations = 20000\n"
    assert_ctrl_c_stops(tmp_path, ga, "design")
