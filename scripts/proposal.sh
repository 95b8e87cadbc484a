#!/usr/bin/env bash
# Produce docs/proposal.md: build what is missing, then run d3dmc-proposal on eval/ctc/tools.ctc.
# Every coding tool of the encoder's tool table is switched off from all tools and on from the
# paper (BD-rates on KG and D_A, encode and decode time ratios), and all tools are compared with
# the FAMC anchors. One to two minutes on two cores.
#   scripts/proposal.sh [--no-build]
# D3DMC_SHARED_DATA=DIR points at the real sequences when they are not in ../shared/data, and
# D3DMC_SHARED_ANCHORS=DIR at the FAMC anchors when they are not in ../shared/anchors.
set -euo pipefail
cd "$(dirname "$0")/.."

now() { date +%s.%N; }
seconds_between() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

ctc=eval/ctc/tools.ctc
out=docs/proposal
csv=$out/proposal.csv
page=docs/proposal.md
start=$(now)

if [ "${1:-}" != "--no-build" ]; then
  echo "== build (installs what is missing, as scripts/d3dmc.sh build does)"
  scripts/d3dmc.sh build
fi
built=$(now)

echo "== proposal sweep of $ctc, tables and $page"
mkdir -p "$out"
rm -f "$out"/*.svg
roots=()
if [ -n "${D3DMC_SHARED_DATA:-}" ]; then roots+=(--data-root "$D3DMC_SHARED_DATA"); fi
if [ -n "${D3DMC_SHARED_ANCHORS:-}" ]; then roots+=(--famc-root "$D3DMC_SHARED_ANCHORS"); fi
machine="$(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'))"
if [ -r /etc/os-release ]; then machine="$machine, $(. /etc/os-release && echo "$PRETTY_NAME")"; fi
machine="$machine, g++ $(g++ -dumpfullversion), CMake Release build"
machine="$machine, load average $(cut -d' ' -f1 /proc/loadavg) when it started"
build/eval/d3dmc-proposal "$ctc" -o "$csv" "${roots[@]}" --page "$page" --plots "$out" \
  --command scripts/proposal.sh --ctc-name "$ctc" \
  --machine "$machine" --date "$(date -u +%Y-%m-%d)" \
  --build-seconds "$(seconds_between "$start" "$built")" --start-time "$start"
echo "== wrote $page, $csv and the plots in $out/ in $(seconds_between "$start" "$(now)") s"
