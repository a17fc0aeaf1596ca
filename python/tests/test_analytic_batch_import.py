"""The analytical model against hand values, a batch's determinism, and the OpenSim import of
the test CAMS model."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import kneesim
from conftest import REPO, SHORT_DRIVE


def test_analytic_forces_at_90_degrees_equal_the_thesis_equations_by_hand():
    # Fekete 2013, Table 3.6 fits and Eqs. 3.3, 3.9, 3.12, 3.6–3.7 at α = 90°.
    a = 90.0
    l1, l3 = 0.492 + 0.0024 * a, 0.86 - 0.0022 * a
    beta = math.radians(26.56 - 0.3861 * a)
    gamma = math.radians((0.567 - 0.0026 * a) * a)
    delta = math.radians(a) - gamma
    fpt = l1 * math.sin(gamma) / (0.1475 * math.sin(beta) + 0.11 * math.cos(beta))
    fq = l3 * math.sin(delta) / 0.164
    t = kneesim.analytic([a])
    assert float(np.asarray(t["fpt_bw"])[0]) == pytest.approx(fpt, rel=1e-9)
    assert float(np.asarray(t["fq_bw"])[0]) == pytest.approx(fq, rel=1e-9)
    assert float(np.asarray(t["ftf_bw"])[0]) == pytest.approx(4.967572842, rel=1e-8)
    # Mason et al. 2008 at 90°: M/BW = 0.5·0.45·sin45° m over L_eff = 0.02422 m (Table 2.2).
    moment = 0.5 * 0.45 * math.sin(math.radians(45.0))
    assert float(np.asarray(t["standard_fq_bw"])[0]) == pytest.approx(moment / 0.02422, rel=1e-9)
    # One angle as a number works too.
    assert float(np.asarray(kneesim.analytic(90.0)["fq_bw"])[0]) == pytest.approx(fq, rel=1e-9)
    with pytest.raises(TypeError):
        kneesim.analytic("90")


def test_analytic_default_sweep_and_range():
    t = kneesim.analytic()
    flexion = np.asarray(t["flexion_deg"])
    assert flexion[0] == 20.0 and flexion[-1] == 120.0 and len(flexion) == 101
    # Ftf grows with flexion over the squat.
    assert np.all(np.diff(np.asarray(t["ftf_bw"])) > 0.0)
    with pytest.raises(ValueError, match="130"):
        kneesim.analytic([130.0])


def short_designs(directory: Path) -> list:
    paths = []
    for name in ("multi-radius-primary", "single-radius-prototype"):
        stl = kneesim.write_design(name, directory, resolution="coarse")
        toml = stl.with_suffix(".toml")
        toml.write_text(toml.read_text(encoding="utf-8") + SHORT_DRIVE, encoding="utf-8")
        paths.append(toml)
    return paths


def test_a_batch_writes_its_report_and_does_not_depend_on_the_thread_count(tmp_path):
    inputs = short_designs(tmp_path / "designs")
    finished = []
    one = kneesim.batch(
        inputs, out=tmp_path / "one", threads=1, progress=lambda run, status: finished.append((run, status))
    )
    assert sorted(finished) == [
        ("multi-radius-primary", "complete"),
        ("multi-radius-primary", "started"),
        ("single-radius-prototype", "complete"),
        ("single-radius-prototype", "started"),
    ]
    two = kneesim.batch(inputs, out=tmp_path / "two", threads=2)
    assert (one.complete, one.partial, one.failed) == (2, 0, 0)
    for name in ("summary.csv", "report.md", "average.json"):
        assert (one.out / name).is_file(), name
    summary = one.summary
    # One row per run and side (medial, lateral, …).
    assert sorted(set(np.asarray(summary["run"]))) == [
        "multi-radius-primary",
        "single-radius-prototype",
    ]
    # Same input, same output, whatever the threads.
    assert len(one.records) == len(two.records) == 2
    for r1, r2 in zip(one.records, two.records):
        assert r1["chi_at"] == r2["chi_at"] and r1["peak_ftf_bw"] == r2["peak_ftf_bw"]
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "report.md").write_text("my own report")
    with pytest.raises(FileExistsError, match="report.md"):
        kneesim.batch(inputs, out=mine)
    assert (mine / "report.md").read_text() == "my own report"


def test_import_osim_reads_the_cams_model_and_its_six_collateral_bundles(tmp_path):
    model = REPO / "tests" / "assets" / "cams" / "cams_Mplus_right_contact.osim"
    result = kneesim.import_osim(model, out=tmp_path / "cams.toml")
    assert result.manifest == tmp_path / "cams.toml" and result.manifest.is_file()
    assert result.bundles == 6 and result.left_out == []
    # The manifest loads and the imported knee squats a little with its bundles.
    r = kneesim.squat(
        result.manifest, ligaments="full", drive={"final_flexion_deg": 25.0}, max_time_s=3.0
    )
    assert r.status == "complete"
    assert "mcl_n" in (r.forces.columns if hasattr(r.forces, "columns") else r.forces)


def test_import_osim_of_a_missing_model_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="absent.osim"):
        kneesim.import_osim(tmp_path / "absent.osim")


def test_ctrl_c_cancels_a_batch_promptly_and_says_so_in_its_records(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "batch"
    script = tmp_path / "long_batch.py"
    # The child installs Python's Ctrl-C handler itself: a process started from a background
    # job inherits SIGINT ignored, and Python then leaves it ignored (no KeyboardInterrupt).
    script.write_text(
        "import signal\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "import kneesim\n"
        "started = []\n"
        "def progress(run, status):\n"
        "    if status == 'started':\n"
        "        started.append(run)\n"
        "        if len(started) == 2:\n"
        "            print('started', flush=True)\n"
        "try:\n"
        f"    kneesim.batch(['multi-radius-primary', 'single-radius-prototype'], out={str(out)!r},\n"
        "                  threads=2, max_time_s=60.0, drive={'flexion_rate_deg_s': 10.0},\n"
        "                  progress=progress)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
        "    raise SystemExit(130)\n"
    )
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"  # both runs reported started
    time.sleep(1.0)  # seated and squatting
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    stdout, _ = p.communicate(timeout=60)
    assert p.returncode == 130 and "interrupted" in stdout, stdout
    assert time.monotonic() - sent < 10.0
    # Each run stopped at its next step and is recorded as cancelled, not as complete.
    records = sorted((out / "records").glob("*.json"))
    assert len(records) == 2
    for r in records:
        text = r.read_text(encoding="utf-8")
        assert "cancelled" in text and '"Complete"' not in text, text[:300]
