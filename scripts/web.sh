#!/usr/bin/env bash
# The decoder in the browser (web/): set up, build, test, benchmark and serve, on Debian 12.
#   scripts/web.sh install   apt: emscripten, chromium (and nodejs, npm without a node); npm ci in web/
#   scripts/web.sh build     install what is missing, build the WebAssembly decoder into build/web/dist
#   scripts/web.sh test      build, run the web tests (node: the conformance suite through the
#                            WebAssembly decoder, the three.js loader; Chromium: the viewer)
#   scripts/web.sh bench [STREAM]  decoding speed, native d3dmc-dec against node and Chromium
#   scripts/web.sh serve [PORT]    build and serve the viewer on http://localhost:PORT (8013)
#   scripts/web.sh stills          images of the results page (docs/images/), from the shared sequences
# The native build (scripts/d3dmc.sh build, in build/) is needed by test and bench.
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian's emscripten runs its JavaScript tools with node and finds Debian's node-acorn in
# /usr/share/nodejs, where a node not from Debian does not look.
export NODE_PATH="${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs"
jobs=$(( $(nproc) < 2 ? $(nproc) : 2 ))

install_missing() {
  local packages=(emscripten chromium cmake make)
  command -v node >/dev/null || packages+=(nodejs)
  command -v npm >/dev/null || packages+=(npm)
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "Installing: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}"
  fi
  # The npm packages, exactly as web/package-lock.json pins them.
  if [ ! -f web/node_modules/.package-lock.json ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
    (cd web && npm ci --no-audit --no-fund)
  fi
}

build() {
  emcmake cmake -S web -B build/web -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build/web -j"$jobs"
}

need_native() {
  [ -x build/decoder/d3dmc-dec ] || { echo "build/decoder/d3dmc-dec is missing: run scripts/d3dmc.sh build first" >&2; exit 1; }
}

case "${1:-}" in
  install) install_missing ;;
  build) install_missing; build ;;
  test)
    install_missing; build; need_native
    [ -x build/conformance/d3dmc-conformance ] || { echo "build/conformance/d3dmc-conformance is missing: run scripts/d3dmc.sh build first" >&2; exit 1; }
    node --test --test-concurrency=1 web/test/
    echo "== the conformance runner with the WebAssembly decoder"
    build/conformance/d3dmc-conformance --decoder 'node web/tools/d3dmc-dec.mjs {stream} --canonical {out} -q {args}' \
      --report build/web/conformance.json
    ;;
  bench) install_missing; build; need_native; shift; node web/tools/bench.mjs "$@" ;;
  serve) install_missing; build; node web/tools/serve.mjs build/web/dist "${2:-8013}" ;;
  stills) install_missing; build; need_native; node web/tools/stills.mjs ;;
  *) echo "usage: $0 install|build|test|bench [STREAM]|serve [PORT]|stills" >&2; exit 2 ;;
esac
