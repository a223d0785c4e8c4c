#!/usr/bin/env bash
# Installs cordem's build and test dependencies from Debian 12 packages; safe to run repeatedly.
set -euo pipefail
packages=(
  build-essential cmake g++ git pkg-config
  libeigen3-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libomp-dev
  libopenmpi-dev openmpi-bin
  clang-14 libclang-rt-14-dev llvm-14
  python3 python3-numpy python3-matplotlib
  liggghts  # LIGGGHTS 3.8: the export and analyse tests run it (skipped where absent)
)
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
