#!/usr/bin/env bash
# Set-up, build, run every config in experiments/configs/thesis/ (each after the runs it needs),
# and publish the tables to results/<publish>/STEM.{md,csv,tex} and figures to results/figures/.
#   scripts/reproduce.sh [--quick]   (--quick: the configs' [quick] overrides, into results/quick/)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=()
res="$here/results"
if [ "${1:-}" = "--quick" ]; then
  quick=(--quick)
  res="$here/results/quick"
fi
"$here/scripts/setup.sh"
tb=$(date +%s)
"$here/scripts/build.sh" release imubench
echo "reproduce.sh: build took $(( $(date +%s) - tb )) s"
bin="$here/build/release/imubench"
# Every thesis config, each after the configs it needs (`needs`: calib_coverage before the
# calibration configs, detect_synthetic before the real detection configs).
mapfile -t configs < <("$bin" order "$here"/experiments/configs/thesis/*.toml)
t0=$(date +%s)
for c in "${configs[@]}"; do
  name=$(basename "$c" .toml)
  out="$res/runs/$name"
  ts=$(date +%s)
  "$bin" run "$c" --out "$out" --progress=plain "${quick[@]}"
  peak=$(python3 -c 'import json,sys; print(round(json.load(open(sys.argv[1]))["peak_rss_mib"]))' "$out/manifest.json")
  echo "reproduce.sh: $name took $(( $(date +%s) - ts )) s, peak memory $peak MiB"
  # publish every file the run lists in tables/publish.csv to results/<publish>/ (copy, then rename)
  tail -n +2 "$out/tables/publish.csv" | while IFS=, read -r file publish; do
    mkdir -p "$res/$publish"
    cp "$out/tables/$file" "$res/$publish/.$file.tmp" && mv "$res/$publish/.$file.tmp" "$res/$publish/$file"
  done
done
echo "reproduce.sh: all configs took $(( $(date +%s) - t0 )) s"
# The Wagyromag rig's own calibration in the S T M form (no fit; table T5).
"$bin" rig-calibration --out "$res/real"
# Figures: every published table, and synthesized signals with their labels (the thesis's figures).
/usr/bin/python3 "$here/scripts/plot_results.py" "$res"
# BROAD: total/heading/inclination beside the published values, and the error per trial group.
[ -f "$res/runs/orient_broad/trials.csv" ] && /usr/bin/python3 "$here/scripts/broad_report.py" "$res/runs/orient_broad" "$res"
/usr/bin/python3 "$here/scripts/plot_calibration.py" "$bin" "$res/figures"
# F4: ROC curves of the coverage check.
[ -f "$res/runs/calib_coverage/roc.csv" ] && /usr/bin/python3 "$here/scripts/plot_coverage_roc.py" "$res/runs/calib_coverage" "$res/figures/calib_coverage_roc.png"
# F5: held-out turn angles before (uncalibrated) and after each gyroscope procedure (docs/calibration-gyro.md).
[ -f "$res/runs/calib_gyro/trials.csv" ] && /usr/bin/python3 "$here/scripts/plot_calib_gyro.py" "$res/runs/calib_gyro" "$res/figures/calib_gyro_turns.png"
# Detection: input, score and marker over time at the synthetic TAGP, one figure per detector.
/usr/bin/python3 "$here/scripts/plot_detection_io.py" "$res/runs/detect_synthetic" "$res/figures" --bin "$bin" > /dev/null
# The same on one PyShoe trial and one rig recording, at each real run's TAGP (full runs only).
if [ ${#quick[@]} -eq 0 ]; then
  [ -f "$res/runs/detect_real/summary.csv" ] && /usr/bin/python3 "$here/scripts/plot_detection_io.py" "$res/runs/detect_real" \
    "$res/figures" --bin "$bin" --dataset pyshoe_vicon --recording 2017-11-22-11-22-03 > /dev/null
  [ -f "$res/runs/detect_real_rig/summary.csv" ] && /usr/bin/python3 "$here/scripts/plot_detection_io.py" "$res/runs/detect_real_rig" \
    "$res/figures" --bin "$bin" --dataset wagyromag_rig --recording pitch_fast_slow_01 > /dev/null
fi
# Detection: mean accuracy against the window and ROC at the TAGP cells, per set (from the counts).
for spec in detect_synthetic:synthetic detect_real:pyshoe_vicon detect_real_broad:broad detect_real_rig:wagyromag_rig; do
  run="$res/runs/${spec%%:*}"
  if [ -f "$run/grid.csv" ]; then /usr/bin/python3 "$here/scripts/plot_detection_curves.py" "$run" "$res/figures" "${spec##*:}"; fi
done
# Orientation: reference vs estimates on a smooth and an intense rig segment at the per-recording
# optimum of orient_real (full runs only).
if [ ${#quick[@]} -eq 0 ] && [ -f "$res/runs/orient_real/trials.csv" ]; then
  /usr/bin/python3 "$here/scripts/plot_orient_rig.py" "$res/runs/orient_real" "$res/figures" --bin "$bin" > /dev/null
fi
tmp=$(mktemp -d)
for spec in "daily_activity:0" "limb_pitch:2"; do
  scen=${spec%%:*}
  printf '[source]\nkind = "synth"\nscenario = "%s"\npreset = "thesis"\nfs_hz = 40.0\nduration_s = 60.0\n' "$scen" > "$tmp/$scen.toml"
  [ "$scen" = limb_pitch ] && printf '[synth.limb_pitch]\nintensity = "mixed"\n' >> "$tmp/$scen.toml"
  "$bin" synth "$tmp/$scen.toml" --out "$tmp/$scen.csv" --trial "${spec##*:}"
  /usr/bin/python3 "$here/scripts/plot.py" "$tmp/$scen.csv" --out "$res/figures/synth_$scen.png"
done
rm -rf "$tmp"
# Synthesizer realism (docs/synth.md): a BROAD trial's trajectory-driven twin, then real vs synthetic statistics.
[ -d "${IMUBENCH_DATA:-$here/../shared/data}/broad" ] && /usr/bin/python3 "$here/scripts/synth_twin.py" --imubench "$bin" --out "$res/synth"
/usr/bin/python3 "$here/scripts/synth_realism.py" --imubench "$bin" --out "$res/synth/realism"
# Difficulty sweeps in their --quick form (the full form: scripts/difficulty_sweeps.sh BIN results; docs/synth.md).
"$here/scripts/difficulty_sweeps.sh" "$bin" "$res" --quick
