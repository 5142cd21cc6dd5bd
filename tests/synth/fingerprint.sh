#!/usr/bin/env bash
# Writes a fingerprint of the synthesizer's output into OUT: `imubench synth` CSV + sidecar for
# every scenario x preset (and the options that change the code path: jitter, drops, disturbances,
# snr_db, foot placement, counts, model scopes, holes, gyro modes) at trials 0, 1 and 7, and the
# trials.csv of every synthetic config's --quick run (the configs named below). Run it with the binary
# before and after a change that must not alter the output, then `diff -r OUT_BEFORE OUT_AFTER`.
#   tests/synth/fingerprint.sh BIN OUT [--no-runs]
set -euo pipefail
bin=$1
out=$2
runs=${3:-}
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
mkdir -p "$out/synth" "$out/runs"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0
# one case: NAME SCENARIO PRESET [extra TOML lines...]
case_() {
  local name=$1 scen=$2 preset=$3
  shift 3
  {
    printf 'master_seed = 11\n[source]\nkind = "synth"\nscenario = "%s"\nfs_hz = 40.0\nduration_s = 30.0\npreset = "%s"\n' "$scen" "$preset"
    for l in "$@"; do printf '%s\n' "$l"; done
  } > "$tmp/$name.toml"
  for trial in 0 1 7; do
    "$bin" synth "$tmp/$name.toml" --out "$out/synth/${name}_t$trial.csv" --trial "$trial"
  done
  n=$((n + 1))
}
presets=(ideal thesis_white wagyromag wagyromag_nominal mems16 calib_thesis)
# the presets added since (absent from older binaries): FINGERPRINT_PRESETS="thesis thesis_drift rig"
presets+=(${FINGERPRINT_PRESETS:-})
for p in "${presets[@]}"; do
  case_ "da_$p" daily_activity "$p"
  for i in low high mixed; do case_ "lp_${i}_$p" limb_pitch "$p" '[synth.limb_pitch]' "intensity = \"$i\""; done
  case_ "rr_slow_$p" random_rotation_3d "$p"
  case_ "rr_fast_$p" random_rotation_3d "$p" '[synth.random_rotation_3d]' 'speed = "fast"' 'breaks = true' 'trans_acc_rms_m_s2 = 2.0'
  case_ "six_$p" calib_six_position "$p" '[synth.calib_six_position]' 'sets = 2'
  case_ "rs_$p" calib_random_static "$p" '[synth.calib_random_static]' 'sets = 2' 'n_poses = 12'
  case_ "sph_$p" calib_sphere "$p" '[synth.calib_sphere]' 'sets = 2' 'duration_s = 40.0' 'random_holes = 2'
  case_ "gyr_$p" calib_gyro_rotations "$p" '[synth.calib_gyro_rotations]' 'sets = 2' 'mode = "all"' 'n_poses = 4' 'turn_angle_err_deg = 1.0'
done
case_ counts_wagyromag daily_activity wagyromag 'output_units = "counts"'
case_ scope_cell limb_pitch thesis_white 'model_scope = "cell"'
case_ scope_fixed daily_activity mems16 'model_scope = "fixed"'
case_ timing daily_activity mems16 '[synth.timing]' 'jitter_s = 0.002' 'drop_prob = 0.01' 'drop_burst_mean = 3.0'
case_ timing_ts limb_pitch thesis_white '[synth.timing]' 'jitter_s = 0.003' 'jitter_mode = "timestamp"' 'drop_prob = 0.02'
case_ disturb random_rotation_3d mems16 '[synth.sensor.mag]' 'mag_dist_rate_per_min = 6.0'
case_ snr daily_activity thesis_white '[synth.daily_activity]' 'snr_db = 12.0'
case_ foot daily_activity mems16 '[synth.daily_activity]' 'placement = "foot"' 'weights = { walk = 0.5, run = 0.5 }'
case_ gsens daily_activity mems16 '[synth.sensor.gyr]' 'gyr_g_sens_dps_per_g = 0.1' 'gyr_temp_coeff2_dps_per_c2 = 0.001' '[synth.temperature]' 'temp_ramp_c = 3.0' 'temp_lsb_c = 0.1'
case_ holes_flag calib_sphere calib_thesis '[synth.calib_sphere]' 'sets = 1' 'hole_mode = "flag"' 'hole_ref = "acc"' 'holes = [{centre_deg = [90.0, 0.0], half_angle_deg = 30.0}]'
case_ gyr_tilt calib_gyro_rotations mems16 '[synth.calib_gyro_rotations]' 'sets = 1' 'mode = "tilt"' 'n_poses = 5'
case_ gyr_yaw calib_gyro_rotations mems16 '[synth.calib_gyro_rotations]' 'sets = 1' 'mode = "yaw"' 'n_poses = 5'
case_ rs_grav calib_random_static ideal '[synth.calib_random_static]' 'sets = 1' 'pose_dist = "gravity_uniform"'
case_ six_noturn calib_six_position wagyromag '[synth.calib_six_position]' 'sets = 1' 'ferraris_rotations = false'
echo "fingerprint.sh: $n synth cases x 3 trials"
[ "$runs" = --no-runs ] && exit 0
for c in smoke thesis/orient_synthetic thesis/orient_synthetic_3d thesis/detect_synthetic thesis/calib_acc_6pos \
         thesis/calib_acc_npos thesis/calib_mag thesis/calib_gyro thesis/calib_coverage; do
  name=$(basename "$c")
  "$bin" run "$here/experiments/configs/$c.toml" --out "$tmp/run_$name" --quick --threads 2 > /dev/null
  cp "$tmp/run_$name/trials.csv" "$out/runs/$name.trials.csv"
  [ -f "$tmp/run_$name/summary.csv" ] && cp "$tmp/run_$name/summary.csv" "$out/runs/$name.summary.csv"
  echo "fingerprint.sh: $name"
done
