#!/usr/bin/env bash
# Installs what is missing from Debian 12's packages (idempotent), configures and builds.
# Usage: scripts/bootstrap.sh [build-dir]   (default: build)
#        scripts/bootstrap.sh --no-build    (the packages only)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libpcl-dev libopencv-dev libvtk9-dev mpi-default-dev
  libosmesa6-dev libglm-dev libopenal-dev libopenal-data libimgui-dev libglfw3-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libsndfile1-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri libglx-mesa0
  clang libclang-rt-14-dev libasan8 libubsan1 libtsan2
  slurm-wlm munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

[[ $build_dir == --no-build ]] && exit 0
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
