#!/usr/bin/env bash
# The cost of one step of the loaded knee in kneesim (criterion, contact_step bench) and in
# MuJoCo (benches/peers/mujoco_peer.py, convex parts by CoACD), on the same STL files, and their
# ratio. Creates its own Python virtual environment in benches/peers/.venv (gitignored).
#
#   benches/peers/run.sh [TESSELLATION=20k] [FLEXION_DEG=60] [CONTACT_MODEL=rapier]
#
# KNEESIM_BENCH_CLOCK=cpu compares the threads' CPU times instead of wall-clock times.
# MUJOCO_VERSION / COACD_VERSION pin other versions than the measured ones.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tess=${1:-20k}
flex=${2:-60}
model=${3:-rapier}
venv="$here/.venv"
work="$here/.work/$tess-${flex}deg-$model"
mujoco_version=${MUJOCO_VERSION:-4.0.1}
coacd_version=${COACD_VERSION:-1.0.14}

if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import mujoco, coacd" 2>/dev/null; then
    echo "== creating $venv (mujoco $mujoco_version, coacd $coacd_version)" >&2
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet "mujoco==$mujoco_version" "coacd==$coacd_version" numpy
fi

cd "$root"
echo "== scene: $tess femoral tessellation, loaded at ${flex}°" >&2
cargo run --quiet --release --example peer_scene -- --out "$work" --tessellation "$tess" --flexion-deg "$flex" --contact "$model" >&2

echo "== kneesim: cargo bench --bench contact_step (this case only)" >&2
cargo bench --quiet --bench contact_step -- "^contact_step/(cpu/)?$model/$tess/${flex}deg\$" >&2
if [ "${KNEESIM_BENCH_CLOCK:-wall}" = cpu ]; then group=contact_step_cpu_$model; else group=contact_step_$model; fi
estimates="$root/target/criterion/$group/$tess/${flex}deg/new/estimates.json"

echo "== MuJoCo: $here/mujoco_peer.py (CoACD decomposition cached in $work)" >&2
"$venv/bin/python" "$here/mujoco_peer.py" "$work" > "$work/mujoco.json"

python3 - "$estimates" "$work/mujoco.json" "$work/scene.json" "${KNEESIM_BENCH_CLOCK:-wall}" <<'PY'
import json, sys
est, peer, scene = (json.load(open(p)) for p in sys.argv[1:4])
clock = sys.argv[4]
kneesim_us = est["mean"]["point_estimate"] / 1e3
lo, hi = (est["mean"]["confidence_interval"][k] / 1e3 for k in ("lower_bound", "upper_bound"))
mujoco_us = peer["cpu_us_per_step" if clock == "cpu" else "us_per_step"]
print(f"scene: {scene['prosthesis']} {scene['tessellation']} at {scene['flexion_deg']['seated']:.0f}° "
      f"(femur {scene['triangles']['femur']}, tibia {scene['triangles']['tibia']}, patella "
      f"{scene['triangles']['patella']} triangles; kneesim collides {scene['triangles']['kneesim_colliders']}, "
      f"MuJoCo {peer['convex_parts']} convex parts)")
print(f"kneesim ({scene['contact_model']}): {kneesim_us:9.1f} µs per step ({clock}; 95% CI {lo:.1f}–{hi:.1f})")
print(f"MuJoCo {peer['engine'].split()[-1]} (CoACD):    {mujoco_us:9.1f} µs per step ({clock}; {peer['steps']} steps; "
      f"mean {peer['mean_contacts']:.1f} contacts, tibiofemoral normal force {peer['tibiofemoral_normal_force_n']:.0f} N "
      f"(kneesim at the loaded pose: {scene['kneesim_tibiofemoral_force_n']:.0f} N), "
      f"deepest penetration {peer['deepest_penetration_mm']:.3f} mm; per run of {peer['chunk_steps']} steps: hip drop "
      f"{peer['hip_drop_mm']:.3f} mm, flexion change {peer['flexion_change_deg']:+.3f}°)")
print(f"ratio kneesim / MuJoCo: {kneesim_us / mujoco_us:.1f}")
PY
