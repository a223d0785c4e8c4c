#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
# Side-by-side scenario benchmarks against LIGGGHTS and Yade (bench/scenarios/README.md): installs the
# peers from Debian if missing, then runs bench/scenarios/peers.py, which writes bench/results/<machine>/.
# Usage: bench/scenarios/run.sh [BUILD_DIR] [peers.py options, e.g. --repeats 5 --cases clumps]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
shift || true
cordem="$build/bin/cordem"
[ -x "$cordem" ] || { echo "run.sh: $cordem not found; build first (make build)" >&2; exit 1; }
missing=()
command -v liggghts >/dev/null || missing+=(liggghts)
command -v yade >/dev/null || missing+=(yade)
command -v mpirun >/dev/null || missing+=(openmpi-bin)
[ -x /usr/bin/time ] || missing+=(time)
if ((${#missing[@]})); then
  if [ "$(id -u)" -ne 0 ]; then
    echo "run.sh: missing ${missing[*]}; run as root to install them with apt-get" >&2
    exit 1
  fi
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
revision=$(git describe --always --dirty 2>/dev/null || echo unknown)
echo "cordem $revision, $(liggghts -log none -h 2>/dev/null | grep -m1 -o 'LIGGGHTS-PUBLIC [0-9.]*'), $(yade --version 2>/dev/null | grep -m1 -o 'Yade version: .*'); $(nproc) cores; $(uptime)"
exec python3 bench/scenarios/peers.py --cordem "$cordem" --revision "$revision" "$@"
