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


def test_a_directory_named_like_a_design_does_not_hide_the_design(tmp_path, monkeypatch):
    # An earlier `result.write(result.prosthesis)` leaves such a directory in the notebook's
    # working directory.
    monkeypatch.chdir(tmp_path)
    (tmp_path / "multi-radius-primary").mkdir()
    r = kneesim.squat(
        "multi-radius-primary", resolution="coarse", drive={"final_flexion_deg": 22.0}
    )
    assert r.status == "complete"


def test_write_design_never_replaces_an_edited_manifest(tmp_path):
    stl = kneesim.write_design("multi-radius-primary", tmp_path, resolution="coarse")
    # Written again unchanged: allowed (the same bytes).
    kneesim.write_design("multi-radius-primary", tmp_path, resolution="coarse")
    manifest = stl.with_suffix(".toml")
    manifest.write_text(manifest.read_text() + "\n[squat]\nmax_time_s = 3.0\n")
    with pytest.raises(FileExistsError, match="multi-radius-primary.toml"):
        kneesim.write_design("multi-radius-primary", tmp_path, resolution="coarse")
    assert manifest.read_text().endswith("max_time_s = 3.0\n")


def test_batch_inputs_one_name_an_empty_list_a_missing_file_and_a_misspelt_design(tmp_path):
    with pytest.raises(ValueError, match="empty"):
        kneesim.batch([], out=tmp_path / "empty")
    with pytest.raises(FileNotFoundError, match="nope.stl"):
        kneesim.batch(tmp_path / "nope.stl", out=tmp_path / "missing")
    with pytest.raises(FileNotFoundError, match="nostudy.toml"):
        kneesim.batch(out=tmp_path / "nostudy", study=tmp_path / "nostudy.toml")
    with pytest.raises(ValueError, match="multi-radius-primary"):
        kneesim.batch("multi-radius-primery", out=tmp_path / "typo")
    with pytest.raises(ValueError, match="threads"):
        kneesim.batch("multi-radius-primary", out=tmp_path / "threads", threads=-1)
    assert not (tmp_path / "empty").exists() and not (tmp_path / "typo").exists()


def test_settings_of_the_wrong_kind_are_refused_not_read_by_position():
    with pytest.raises(TypeError, match="post_processing"):
        kneesim.squat("multi-radius-primary", resolution="coarse", post_processing=[1.0, 2.0])
    with pytest.raises(TypeError, match="post_processing"):
        kneesim.squat("multi-radius-primary", resolution="coarse", post_processing=False)
    with pytest.raises(ValueError, match="solver"):
        kneesim.squat("multi-radius-primary", resolution="coarse", solver=(1, 2))
    with pytest.raises(ValueError, match="drive.final_flexion_deg"):
        kneesim.squat(
            "multi-radius-primary", resolution="coarse", drive={"final_flexion_deg": float("inf")}
        )
    with pytest.raises(TypeError, match="max_time_s"):
        kneesim.squat("multi-radius-primary", resolution="coarse", max_time_s=object())


def test_numpy_numbers_are_settings_like_python_ones():
    import numpy as np

    r = kneesim.squat(
        "multi-radius-primary",
        resolution="coarse",
        drive={"final_flexion_deg": np.float32(22.0)},
        solver={"pgs_iterations": np.int64(3)},
    )
    assert r.summary["provenance"]["settings"]["squat"]["drive"]["final_flexion_deg"] == 22.0


def test_an_error_in_the_manifests_own_squat_table_names_the_manifest(tmp_path):
    stl = kneesim.write_design("multi-radius-primary", tmp_path, resolution="coarse")
    manifest = stl.with_suffix(".toml")
    manifest.write_text(manifest.read_text() + "\n[squat]\nmax_tme_s = 3.0\n")
    with pytest.raises(ValueError, match=r"multi-radius-primary\.toml.*max_time_s"):
        kneesim.squat(manifest)


def test_an_upside_down_placement_is_a_kneesim_warning(tmp_path):
    stl = kneesim.write_design("multi-radius-primary", tmp_path, resolution="coarse")
    manifest = stl.with_suffix(".toml")
    text = manifest.read_text().replace(
        "\n[segments]", "\n[placement.tibia]\nxyz_body_rotation = [0, 3.0, 0]\n\n[segments]", 1
    )
    manifest.write_text(text)
    # 3 rad about the superior axis (the insert turned front to back) is not upside down: no
    # warning, whatever the squat makes of it; 3 rad about x is.
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        kneesim.squat(manifest, drive={"final_flexion_deg": 21.0}, allow_stopped=True)
    assert not [w for w in caught if issubclass(w.category, kneesim.KneesimWarning)]
    manifest.write_text(text.replace("[0, 3.0, 0]", "[3.0, 0, 0]"))
    with pytest.warns(kneesim.KneesimWarning, match=r"\[placement.tibia\]"):
        try:
            kneesim.squat(manifest, drive={"final_flexion_deg": 21.0}, allow_stopped=True)
        except ValueError:
            pass  # seating an upside-down insert may fail; the warning comes before it


def test_results_are_copies_and_a_stop_pickles_without_its_result():
    import pickle

    r = kneesim.squat(
        "multi-radius-primary", resolution="coarse", drive={"final_flexion_deg": 22.0}
    )
    f = r.forces
    f["ftf_bw"] = f["ftf_bw"] * 800.0
    assert float(r.forces["ftf_bw"][0]) < 50.0
    t = r.trajectory
    t["time_s"][0] = -5.0
    assert r.trajectory["time_s"][0] >= 0.0
    stop = pickle.loads(pickle.dumps(kneesim.SquatStopped("stopped at t = 0.5 s", r)))
    assert str(stop) == "stopped at t = 0.5 s" and stop.result is None


def test_reanalyse_refuses_what_is_not_a_squat_output(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such directory"):
        kneesim.reanalyse(tmp_path / "nowhere")
    a_file = tmp_path / "chi.csv"
    a_file.write_text("x")
    with pytest.raises(NotADirectoryError):
        kneesim.reanalyse(a_file)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(FileNotFoundError, match="trajectory.json"):
        kneesim.reanalyse(empty)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "trajectory.json").write_text("{}")
    (mine / "notes.txt").write_text("keep")
    with pytest.raises(FileExistsError):
        kneesim.reanalyse(mine)
    assert sorted(p.name for p in mine.iterdir()) == ["notes.txt", "trajectory.json"]
