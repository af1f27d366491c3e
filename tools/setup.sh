#!/usr/bin/env bash
# Installs the Debian packages walkthrough needs (when missing), then configures and
# builds it in Release into build/. Usage: tools/setup.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make pkg-config
  libembree-dev libtbb-dev libopenexr-dev libpng-dev libconcurrentqueue-dev libreaderwriterqueue-dev
  libgtest-dev libtinyobjloader-dev nlohmann-json3-dev libcli11-dev libfftw3-dev
  libopenimageio-dev
  ffmpeg gnuplot-nox)
# Not installed here: fuzzing (tools/fuzz/run-fuzzers.sh) also needs clang libclang-rt-14-dev.
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Built for this machine's CPU (the frames are the same bits as a portable build's:
# CMakeLists.txt); pass -DWT_NATIVE=OFF for a package that runs on any x86-64.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DWT_NATIVE=ON "$@"
cmake --build build -j2
