#!/usr/bin/env bash
# Set up, build and run d3dmc on a Debian 12 machine.
#   scripts/d3dmc.sh demo   install what is missing, build, encode and decode the bundled sample
#   scripts/d3dmc.sh test   install what is missing, build, run the whole test suite
#   scripts/d3dmc.sh build  install what is missing and build
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake make g++ clang binutils pkg-config python3 python3-dev python3-numpy pybind11-dev zlib1g-dev liblzma-dev libtinygltf-dev nlohmann-json3-dev libdraco-dev libopenmesh-dev libgtest-dev libgmock-dev libmeshoptimizer-dev libassimp-dev assimp-testmodels)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "Installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}"
}

build() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j"$(nproc)"
}

demo() {
  local out=build/demo
  mkdir -p "$out"
  echo "== encode samples/fox-walk: direct mode (every vector, 8 bits), then the RD-optimized octree (default)"
  build/encoder/d3dmc-enc samples/fox-walk -o "$out/fox-walk-direct.d3dmc" --mode direct -q -y
  build/encoder/d3dmc-enc samples/fox-walk -o "$out/fox-walk.d3dmc" --recon "$out/encoder-recon.bin" -q -y
  echo "== decode, checking every frame against its frame_md5"
  build/decoder/d3dmc-dec "$out/fox-walk.d3dmc" --verify --canonical "$out/decoded.bin" -o "$out/decoded/frame_%04d.obj" -y
  cmp "$out/encoder-recon.bin" "$out/decoded.bin"
  echo "== the decoder's output equals the encoder's reconstruction bit for bit; frames in $out/decoded/"
}

case "${1:-}" in
  demo) install_missing; build; demo ;;
  test) install_missing; build; ctest --test-dir build --output-on-failure -j"$(nproc)" ;;
  build) install_missing; build ;;
  *) echo "usage: $0 demo|test|build" >&2; exit 2 ;;
esac
