#!/usr/bin/env bash
# Installs cordem's build and test dependencies from Debian 12 packages; safe to run repeatedly.
#   --paraview  also ParaView (pvpython) for the test that opens `collide --vtk` frames in it: several hundred MB to
#               download, so only CI (.ci/run) asks for it; without it that test is skipped.
set -euo pipefail
packages=(
  build-essential cmake g++ git pkg-config
  libeigen3-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libomp-dev
  libopenmpi-dev openmpi-bin
  libopencv-dev
  clang-14 libclang-rt-14-dev llvm-14
  python3 python3-numpy python3-matplotlib python3-dev pybind11-dev
  chromium
  liggghts  # LIGGGHTS 3.8: the export and analyse tests run it (skipped where absent)
)
for arg in "$@"; do
  case "$arg" in
    --paraview) packages+=(paraview python3-paraview) ;;
    *) echo "install-deps.sh: unknown option $arg (known: --paraview)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
