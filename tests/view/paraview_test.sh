#!/bin/sh
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
# `collide --vtk` frames of a rig collision opened by ParaView's Python (paraview_check.py). ParaView's Debian build
# draws through X even to load a state, so pvpython runs under xvfb-run where there is no display.
# usage: paraview_test.sh CORDEM PVPYTHON XVFB_RUN WORKDIR    (exit 77: no pvpython, the test is skipped)
set -eu
cordem=$1 pvpython=$2 xvfb=$3 work=$4
if ! command -v "$pvpython" >/dev/null 2>&1; then
  echo "pvpython not found: skipped (.ci/run installs paraview)"
  exit 77
fi
rm -rf "$work"
"$cordem" collide --angle 60 --velocity 0.9 --cor 0.45 --mode rig --a 19.15 --beta 47.6 --out "$work" --vtk >/dev/null
check="$(dirname "$0")/paraview_check.py"
if [ -z "${DISPLAY:-}" ] && command -v "$xvfb" >/dev/null 2>&1; then
  exec "$xvfb" -a "$pvpython" "$check" "$work"
fi
exec "$pvpython" "$check" "$work"
