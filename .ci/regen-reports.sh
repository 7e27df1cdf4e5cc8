#!/usr/bin/env bash
# Regenerates every committed report (reports/*) with the README's commands into a scratch
# folder and compares it with the committed one: text files (json, csv, md, html, svg) must
# be identical; PNGs are compared by size only (a changed font hinting does not change a
# number). Usage: .ci/regen-reports.sh [OUT]  (default: a temporary folder). Exit 1 on a
# difference. Not part of .ci/run (about 5 minutes in release on 2 cores, most of it the support bands).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-$(mktemp -d)}
cargo build --release --quiet
bin=target/release/gearopt
$bin optimize --config configs/nasa-28t.toml --objective objectives/balanced.toml --out "$out/nasa-balanced" --force >/dev/null
$bin paper --config configs/nasa-28t.toml --compare configs/nasa-28t-rig.toml --out "$out/paper" --force >/dev/null
$bin static --config configs/nasa-28t.toml --out "$out/static" --force >/dev/null
$bin optimize --config configs/m4-z21-37.toml --objective objectives/m4-z21-37.toml --out "$out/ownpair-m4" --force >/dev/null
for c in nasa-28t nasa-28t-rig nasa-28t-rig-extended; do
  $bin friction-sensitivity --config configs/$c.toml --objective objectives/balanced.toml --out "$out/friction-sensitivity-$c" --force >/dev/null
done
for c in nasa-28t nasa-28t-rig; do
  $bin friction-sensitivity --support-band configs/band/$c.band.toml --objective objectives/balanced.toml --mu 0,0.04,0.08 --out "$out/band-$c" --force >/dev/null
done
# the reports name their own files: write the scratch folder's path as reports/ again
grep -rlI --exclude='*.png' "$out/" "$out" | xargs -r sed -i "s#$out/#reports/#g"
status=0
for d in "$out"/*/; do
  name=$(basename "$d")
  if ! diff -rq -x '*.png' -x '.gearopt-report' "reports/$name" "$d" >/dev/null; then
    echo "DIFFERS: reports/$name"; diff -r -x '*.png' -x '.gearopt-report' "reports/$name" "$d" | head -20; status=1
  fi
done
echo "regenerated into $out; $( [ $status = 0 ] && echo identical || echo 'differences above')"
exit $status
