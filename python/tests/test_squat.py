"""A coarse squat from Python: its invariants, and equality with the Rust example's outputs
for the same manifest."""

from __future__ import annotations

import math
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import kneesim
from conftest import REPO, rust_squat_example


def column(table, name):
    return np.asarray(table[name], dtype=float)


def test_the_short_squat_flexes_from_20_to_40_degrees(short_squat):
    assert short_squat.status == "complete", short_squat.status_message
    flexion = column(short_squat.forces, "flexion_deg")
    # Seated at 20°, driven to 40° (the drive stops within a degree past its target).
    assert abs(flexion[0] - 20.0) < 0.5
    assert 40.0 <= flexion[-1] < 41.0
    lo, hi = short_squat.summary["flexion_range_deg"]
    assert lo == pytest.approx(flexion[0], abs=1e-3) and hi == pytest.approx(flexion[-1], abs=1e-3)


def test_chi_is_reported_in_bins_within_the_flexion_travelled(short_squat):
    chi = short_squat.chi
    centres = column(chi, "flexion_deg")
    path_medial = column(chi, "chi_path_medial")
    reported = ~np.isnan(path_medial)
    assert reported.sum() >= 3
    # Every reported bin lies inside the range the knee travelled, 5° wide.
    assert np.all(centres[reported] > 20.0) and np.all(centres[reported] < 41.0)
    assert np.all(np.diff(centres) == pytest.approx(5.0))
    # Past the onset of the descent (the 20–25° bin holds the end of the hold and the drive's
    # acceleration, where the coarse mesh's contact jumps), a conforming insert slides more
    # than it rolls but the femur does not run backwards: χ_path between 0 and 1.5.
    later = reported & (centres > 25.0)
    assert later.sum() >= 2
    assert np.all((path_medial[later] > 0.0) & (path_medial[later] < 1.5))


def test_forces_are_positive_and_the_tibiofemoral_force_is_the_sum_of_the_compartments(short_squat):
    f = short_squat.forces
    ftf, medial, lateral = (column(f, n) for n in ("ftf_bw", "ftf_medial_bw", "ftf_lateral_bw"))
    loaded = column(f, "time_s") > 0.2  # after the load ramp
    for name in ("ftf_bw", "fq_bw", "fpt_bw", "fpf_bw"):
        assert np.all(column(f, name)[loaded] > 0.0), name
    # |medial + lateral| ≤ |medial| + |lateral| (vectors), and nearly equal (both vertical).
    assert np.all(ftf[loaded] <= medial[loaded] + lateral[loaded] + 1e-4)
    assert np.all(ftf[loaded] > 0.95 * (medial[loaded] + lateral[loaded]))
    # The summary's peak is the largest Ftf of the descent.
    assert short_squat.summary["peak_ftf_bw"] == pytest.approx(ftf.max(), abs=1e-4)


def test_trajectory_and_pressure_maps_are_arrays_with_their_units(short_squat):
    t = short_squat.trajectory
    n = len(t["time_s"])
    assert n == len(column(short_squat.forces, "time_s"))
    assert t["femur_position_m"].shape == (n, 3)
    q = t["tibia_orientation_wxyz"]
    assert q.shape == (n, 4)
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)
    # The ankle's and hip's reactions are recorded and finite for every sample.
    assert np.all(np.isfinite(t["ankle_reaction_n"])) and np.all(np.isfinite(t["hip_reaction_n"]))
    maps = short_squat.pressure_maps
    assert [round(m["flexion_deg"]) for m in maps] == [30]
    medial = maps[0]["medial"]
    assert medial.shape[1] == 5 and len(medial) > 10
    # Pressure × area summed over the map is the compartment's normal load (N): of the
    # order of the medial force at 30° (BW 800 N × ftf_medial_bw).
    load_n = float(np.sum(medial[:, 3] * medial[:, 4]))
    at = np.argmin(np.abs(column(short_squat.forces, "flexion_deg") - maps[0]["flexion_deg"]))
    expected = 800.0 * column(short_squat.forces, "ftf_medial_bw")[at]
    assert load_n == pytest.approx(expected, rel=0.05)


def test_chi_and_forces_equal_the_rust_examples_files_for_the_same_manifest(
    short_squat, short_squat_manifest, tmp_path
):
    out = tmp_path / "rust"
    run = subprocess.run(
        [str(rust_squat_example()), str(short_squat_manifest), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert (out / "chi.csv").read_text(encoding="utf-8") == short_squat.chi_csv
    assert (out / "forces.csv").read_text(encoding="utf-8") == short_squat.forces_csv


def test_write_gives_the_usual_output_directory_and_refuses_a_users_directory(short_squat, tmp_path):
    out = short_squat.write(tmp_path / "out")
    for name in ("chi.csv", "forces.csv", "summary.json", "trajectory.json", "chi.png"):
        assert (out / name).is_file(), name
    assert (out / "chi.csv").read_text(encoding="utf-8") == short_squat.chi_csv
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    with pytest.raises(FileExistsError, match="notes.txt"):
        short_squat.write(mine)
    assert (mine / "notes.txt").read_text() == "keep me"


def test_keyword_settings_override_the_manifest_and_nested_tables_keep_their_other_keys(
    short_squat_manifest,
):
    r = kneesim.squat(
        short_squat_manifest,
        drive={"final_flexion_deg": 25.0},
        post_processing={"bin_width_deg": 2.0},
    )
    flexion = column(r.forces, "flexion_deg")
    assert 25.0 <= flexion[-1] < 26.0
    assert r.summary["bin_width_deg"] == 2.0
    # The manifest's other drive keys stay (its max_time_s = 3 and gain 10 mm/°, its mode).
    squat = r.summary["provenance"]["settings"]["squat"]
    assert squat["drive"]["final_flexion_deg"] == 25.0
    assert squat["drive"]["gain_mm_per_deg"] == 10.0 and squat["drive"]["mode"] == "controlled"
    assert squat["max_time_s"] == 3.0


def test_the_gil_is_released_while_simulating():
    done = threading.Event()
    result = {}

    def work():
        result["r"] = kneesim.squat(
            "multi-radius-primary", resolution="coarse", drive={"final_flexion_deg": 30.0}
        )
        done.set()

    thread = threading.Thread(target=work)
    ticks = 0
    thread.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    thread.join()
    assert result["r"].status == "complete"
    # With the GIL held for the whole squat, this thread could not have run meanwhile.
    assert ticks > 50, ticks


def test_ctrl_c_stops_a_squat_promptly_with_keyboard_interrupt(tmp_path):
    script = tmp_path / "long_squat.py"
    # Python's Ctrl-C handler installed by the child itself: started from a background job it
    # would inherit SIGINT ignored.
    script.write_text(
        "import signal\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "import kneesim, time\n"
        "t = time.monotonic()\n"
        "said = []\n"
        "def running(p):\n"
        "    if not said:\n"
        "        said.append(1)\n"
        "        print('started', flush=True)\n"
        "try:\n"
        "    kneesim.squat('multi-radius-primary', max_time_s=60.0,\n"
        "                  drive={'flexion_rate_deg_s': 10.0}, progress=running)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted after', round(time.monotonic() - t, 2), flush=True)\n"
        "    raise SystemExit(130)\n"
    )
    import signal
    import sys

    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"  # the squat's first progress report
    time.sleep(0.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 130, out
    assert "interrupted after" in out
    # The run stops at its next step (the waiting thread looks every 50 ms).
    assert time.monotonic() - sent < 5.0


def test_progress_reports_the_running_squat_and_an_exception_in_it_stops_the_squat():
    seen = []
    r = kneesim.squat(
        "multi-radius-primary",
        resolution="coarse",
        drive={"final_flexion_deg": 30.0},
        progress=seen.append,
    )
    times = [p["time_s"] for p in seen]
    assert times == sorted(times) and len(seen) >= 5
    # About every 0.05 s of simulated time, up to the end of the run.
    assert np.allclose(np.diff(times), 0.05, atol=1e-3)
    assert seen[-1]["flexion_deg"] > 25.0 and seen[-1]["steps"] > 0
    assert r.status == "complete"

    calls_after = []

    def stop(p):
        if p["time_s"] > 0.1:
            calls_after.append(p["time_s"])
            raise ValueError("enough")

    started = time.monotonic()
    with pytest.raises(ValueError, match="enough"):
        # 60 s of simulated time at 10 °/s: only a working cancel returns within seconds.
        kneesim.squat(
            "multi-radius-primary",
            resolution="coarse",
            max_time_s=60.0,
            drive={"flexion_rate_deg_s": 10.0},
            progress=stop,
        )
    assert time.monotonic() - started < 10.0
    assert len(calls_after) == 1, calls_after


def test_reanalyse_rewrites_the_report_as_a_squat_with_those_settings_would(short_squat_manifest, tmp_path):
    first = kneesim.squat(short_squat_manifest)
    out = first.write(tmp_path / "out")
    summary = kneesim.reanalyse(out, bin_width_deg=2.0)
    assert summary["bin_width_deg"] == 2.0
    fresh = kneesim.squat(short_squat_manifest, post_processing={"bin_width_deg": 2.0})
    # The trajectory read back from trajectory.json gives the same χ, byte for byte.
    assert (out / "chi.csv").read_text(encoding="utf-8") == fresh.chi_csv
    with pytest.raises(FileNotFoundError):
        kneesim.reanalyse(tmp_path / "nowhere")


def test_wear_is_reported_and_reanalysed_with_other_coefficients(short_squat, tmp_path):
    wear = short_squat.summary["wear"]
    assert wear["law"] == "archard"
    medial, lateral, patellar = wear["compartments"]
    assert medial["compartment"] == "medial" and medial["volume_mm3_per_mc"] > 0.0
    assert abs(wear["tibial_volume_mm3_per_mc"] - medial["volume_mm3_per_mc"] - lateral["volume_mm3_per_mc"]) < 1e-9
    out = short_squat.write(tmp_path / "out")
    assert (out / "wear.csv").is_file() and (out / "wear_tibia.vtp").is_file()
    # Archard's volume is linear in its factor: a third of the factor, a third of the wear.
    k = 1.066e-6 / 3.0
    again = kneesim.reanalyse(out, wear={"archard_factor_mm3_per_nm": k})["wear"]
    assert again["compartments"][0]["volume_mm3_per_mc"] == pytest.approx(medial["volume_mm3_per_mc"] / 3.0, rel=1e-9)
    with pytest.raises(ValueError, match="archard_factor"):
        kneesim.reanalyse(out, wear={"archard_factor": 1e-6})
    with pytest.raises(TypeError, match="wear"):
        kneesim.squat("multi-radius-primary", wear=[1, 2])
