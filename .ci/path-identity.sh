#!/usr/bin/env bash
# Byte-identity of the dynamic outputs with `[contact] extent = "path"` (issue 24 item 3).
#
#   .ci/path-identity.sh BIN OUTDIR
#
# runs `simulate` (both formulations, involute and long relief), a short `sweep` and `static`
# with binary BIN on configs/nasa-28t.toml and configs/nasa-28t-rig.toml, writing every
# output under OUTDIR. Run it once with the binary before a change and once after with the
# SAME OUTDIR path (the JSON lists the files it wrote by path; move the first run away):
#   .ci/path-identity.sh old-bin /tmp/pid && mv /tmp/pid /tmp/pid-before
#   .ci/path-identity.sh new-bin /tmp/pid && diff -r /tmp/pid-before /tmp/pid
# No output may differ (CSV, JSON, and the PNG/SVG figures, which are deterministic).
set -euo pipefail
bin=$1
out=$2
mkdir -p "$out"
for cfg in nasa-28t nasa-28t-rig; do
  c=configs/$cfg.toml
  mkdir -p "$out/$cfg"
  for relief in none long; do
    for form in linear separation; do
      d=$out/$cfg/simulate-$relief-$form
      "$bin" simulate --config "$c" --relief "$relief" --formulation "$form" --out "$d" --force --json > "$d.json"
    done
  done
  "$bin" sweep --config "$c" --relief all --torque-range 300lbin:500lbin:100lbin --speed 4875rpm \
    --out "$out/$cfg/sweep" --force --json > "$out/$cfg/sweep.json"
  "$bin" static --config "$c" --relief all --torque 400lbin --out "$out/$cfg/static" --force --json > "$out/$cfg/static.json"
done
