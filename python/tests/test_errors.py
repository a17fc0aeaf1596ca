"""Bad input raises the right Python exception with kneesim's message naming the file and the
fix; a health stop raises kneesim.SquatStopped with the partial result."""

from __future__ import annotations

from pathlib import Path

import pytest

import kneesim


def test_a_missing_file_is_file_not_found_naming_it(tmp_path):
    missing = tmp_path / "absent.stl"
    with pytest.raises(FileNotFoundError, match="absent.stl"):
        kneesim.squat(missing)


def test_a_manifest_naming_a_missing_stl_is_file_not_found_naming_the_stl(tmp_path):
    manifest = tmp_path / "knee.toml"
    manifest.write_text('stl = "nowhere.stl"\n')
    with pytest.raises(FileNotFoundError, match="nowhere.stl"):
        kneesim.squat(manifest)


def test_an_unknown_design_name_lists_the_shipped_ones():
    with pytest.raises(ValueError, match="multi-radius-primary"):
        kneesim.squat("multi-radius-primery")


def test_an_unknown_setting_is_a_value_error_with_the_nearest_name():
    with pytest.raises(ValueError, match="max_time_s"):
        kneesim.squat("multi-radius-primary", resolution="coarse", max_tme_s=2.0)


def test_a_setting_out_of_range_is_a_value_error_naming_it():
    with pytest.raises(ValueError, match="pgs_iterations"):
        kneesim.squat("multi-radius-primary", resolution="coarse", solver={"pgs_iterations": 10**9})


def test_non_finite_and_none_settings_are_value_errors():
    with pytest.raises(ValueError, match="finite"):
        kneesim.squat("multi-radius-primary", resolution="coarse", max_time_s=float("nan"))
    with pytest.raises(ValueError, match="max_time_s"):
        kneesim.squat("multi-radius-primary", resolution="coarse", max_time_s=None)


def test_a_file_that_is_not_an_stl_is_a_value_error_naming_it(tmp_path):
    bad = tmp_path / "notes.stl"
    bad.write_text("these are my notes, not a mesh")
    with pytest.raises(ValueError, match="notes.stl"):
        kneesim.squat(bad)


def test_a_run_out_of_time_raises_squat_stopped_with_the_partial_result():
    with pytest.raises(kneesim.SquatStopped, match="max_time_s") as stopped:
        kneesim.squat("multi-radius-primary", resolution="coarse", max_time_s=0.5)
    partial = stopped.value.result
    assert partial.status == "stopped"
    assert len(partial.trajectory["time_s"]) > 0
    # Or kept as a result.
    r = kneesim.squat(
        "multi-radius-primary", resolution="coarse", max_time_s=0.5, allow_stopped=True
    )
    assert r.status == "stopped" and "0.5" in r.status_message
