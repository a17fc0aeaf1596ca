"""Shared fixtures: a coarse default design with a short controlled drive (20° → 40°, a second
or so of simulation), written as a manifest the Rust example can read too."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import kneesim

REPO = Path(__file__).resolve().parents[2]

SHORT_DRIVE = """
[squat]
max_time_s = 3.0

[squat.drive]
mode = "controlled"
flexion_rate_deg_s = 50.0
final_flexion_deg = 40.0
settle_s = 0.15
gain_mm_per_deg = 10.0
integral_time_s = 0.2
derivative_time_s = 0.05
"""


@pytest.fixture(scope="session")
def short_squat_manifest(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The coarse default (4 mm edges) with the short drive appended to its manifest."""
    directory = tmp_path_factory.mktemp("coarse")
    stl = kneesim.write_design("multi-radius-primary", directory, resolution="coarse")
    manifest = stl.with_suffix(".toml")
    manifest.write_text(manifest.read_text(encoding="utf-8") + SHORT_DRIVE, encoding="utf-8")
    return manifest


@pytest.fixture(scope="session")
def short_squat(short_squat_manifest: Path) -> kneesim.SquatResult:
    return kneesim.squat(short_squat_manifest)


def rust_squat_example() -> Path:
    """The Rust `squat` example: $KNEESIM_SQUAT_EXAMPLE (CI sets it), else the newer of the
    workspace's debug and release builds (`cargo test` builds the debug one). Missing is a
    failure, not a skip: the comparison is the point of the test."""
    given = os.environ.get("KNEESIM_SQUAT_EXAMPLE")
    candidates = [Path(given)] if given else [
        REPO / "target" / "debug" / "examples" / "squat",
        REPO / "target" / "release" / "examples" / "squat",
    ]
    built = [c for c in candidates if c.is_file()]
    if built:
        return max(built, key=lambda c: c.stat().st_mtime)
    pytest.fail(
        "the Rust squat example is not built: run `cargo build --example squat` "
        f"(looked for {', '.join(map(str, candidates))})"
    )
