#!/usr/bin/env bash
# Produce docs/results.md: build what is missing, run the RD sweep of eval/ctc/main.ctc (every
# d3dmc coder and baseline on the real sequences), compute the BD-rates, draw the RD plots
# (docs/results/*.svg) and write the page; then docs/proposal.md, the coding tools one by one
# and against FAMC (scripts/proposal.sh). A few minutes on two cores.
#   scripts/results.sh
# D3DMC_SHARED_DATA=DIR points at the real sequences when they are not in ../shared/data, and
# D3DMC_SHARED_ANCHORS=DIR at the FAMC anchors when they are not in ../shared/anchors.
# Without the shared sequences (a fresh clone, or D3DMC_SHARED_DATA naming a folder that does
# not exist) the same conditions run on the bundled samples/
# only, and the page goes to build/sample-results/ instead of docs/ (which keeps the page of the
# full run); the FAMC comparison of scripts/proposal.sh, which needs the anchors, is skipped.
set -euo pipefail
cd "$(dirname "$0")/.."

now() { date +%s.%N; }
seconds_between() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

ctc=eval/ctc/main.ctc
out=docs/results
csv=$out/results.csv
page=docs/results.md
start=$(now)

data_root=()
proposal_link=(--proposal-link proposal.md)
shared=${D3DMC_SHARED_DATA:-../shared/data}
if [ -d "$shared" ]; then
  if [ -n "${D3DMC_SHARED_DATA:-}" ]; then data_root=(--data-root "$D3DMC_SHARED_DATA"); fi
else
  # The sequences of the CTC that samples/ has, with its data root pointed there (relative to
  # the CTC written in build/sample-results/).
  out=build/sample-results
  mkdir -p "$out"
  sample_ctc=$out/main-samples.ctc
  awk -v samples="$(pwd)/samples" '
    /^\[sequence / { name = $2; sub(/\]$/, "", name); skip = system("test -d \"" samples "/" name "\"") != 0 }
    /^\[/ && !/^\[sequence / { skip = 0 }
    /^data_root *=/ { print "data_root = ../../samples"; next }
    /^title *=/ { print "title = the conditions of main.ctc on the bundled samples only"; next }
    !skip { print }' "$ctc" > "$sample_ctc"
  kept=$(grep -c '^\[sequence ' "$sample_ctc" || true)
  if [ "$kept" -eq 0 ]; then echo "results.sh: no sequence of $ctc is in samples/" >&2; exit 1; fi
  echo "== $shared is absent: running $ctc on the bundled samples only ($(grep '^\[sequence ' "$sample_ctc" | tr -d '[]' | cut -d' ' -f2 | tr '\n' ' '))"
  echo "   the page goes to $out/results.md; docs/results.md is left as it is"
  ctc=$sample_ctc
  csv=$out/results.csv
  page=$out/results.md
  sample_run=1
  proposal_link=()
fi

echo "== build (installs what is missing, as scripts/d3dmc.sh build does)"
scripts/d3dmc.sh build
built=$(now)

echo "== sweep $ctc"
mkdir -p "$out"
build/eval/d3dmc-sweep "$ctc" -o "$csv" "${data_root[@]}"
swept=$(now)

echo "== BD-rates, plots and $page"
rm -f "$out"/*.svg
machine="$(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'))"
if [ -r /etc/os-release ]; then machine="$machine, $(. /etc/os-release && echo "$PRETTY_NAME")"; fi
machine="$machine, g++ $(g++ -dumpfullversion), CMake Release build"
machine="$machine, load average $(cut -d' ' -f1 /proc/loadavg) when it started"
# The still images of the viewer (scripts/web.sh stills) are not part of the sweep: their
# section of the page is kept as it was.
stills=""
if [ -f "$page" ]; then stills=$(awk '/^## Still images/ { keep = 1 } keep' "$page"); fi
build/eval/d3dmc-report "$ctc" "$csv" "${data_root[@]}" --plots "$out" --page "$page" \
  --command scripts/results.sh --ctc-name "$ctc" "${proposal_link[@]}" \
  --sweep-command "build/eval/d3dmc-sweep $ctc -o $csv" \
  --machine "$machine" --date "$(date -u +%Y-%m-%d)" \
  --build-seconds "$(seconds_between "$start" "$built")" \
  --sweep-seconds "$(seconds_between "$built" "$swept")" \
  --wall-seconds "$(seconds_between "$start" "$(now)")"
if [ -n "$stills" ]; then printf '\n%s\n' "$stills" >> "$page"; fi
echo "== wrote $page, $csv and the plots in $out/ in $(seconds_between "$start" "$(now)") s"

if [ -n "${sample_run:-}" ]; then
  echo "== scripts/proposal.sh skipped: it needs the shared sequences and the FAMC anchors"
  exit 0
fi
scripts/proposal.sh --no-build
