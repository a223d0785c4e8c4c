#!/bin/sh
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
# `collide --vtk` frames of a rig collision opened by ParaView's Python (paraview_check.py); no display needed.
# usage: paraview_test.sh CORDEM PVPYTHON WORKDIR    (exit 77: no pvpython, the test is skipped)
set -eu
cordem=$1 pvpython=$2 work=$3
if ! command -v "$pvpython" >/dev/null 2>&1; then
  echo "pvpython not found: skipped (.ci/run installs paraview)"
  exit 77
fi
rm -rf "$work"
"$cordem" collide --angle 60 --velocity 0.9 --cor 0.45 --mode rig --a 59.8 --beta 49.672 --out "$work" --vtk >/dev/null
exec "$pvpython" "$(dirname "$0")/paraview_check.py" "$work"
