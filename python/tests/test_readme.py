"""The book's "From Python" example (docs/src/python.md) runs as it stands and prints the CLI's J1."""

import json
import os
import re
import shutil
import subprocess
import sys


def readme_example(repo):
    text = (repo / "docs" / "src" / "python.md").read_text()
    section = text.split("# From Python", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_example_runs(cli, repo, tmp_path):
    code = readme_example(repo)
    shutil.copytree(repo / "scenarios", tmp_path / "scenarios")
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    cli("run", "scenarios/kobe.toml", "--out", tmp_path / "cli")
    expected = json.loads((tmp_path / "cli" / "summary.json").read_text())["records"][0]
    assert f"J1 = {expected['J1']:.4f}: peak x2 {expected['peak_x2_m']:.4f} m" in done.stdout, done.stdout
    png = tmp_path / "kobe_normalised.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    assert "J1 at half scale = " in done.stdout
    # The sweep's table: three mass ratios, one design, one record.
    rows = done.stdout.split("mu1", 1)[1].splitlines()[1:]
    assert [r.split()[0] for r in rows] == ["0", "1", "2"], done.stdout
