#!/usr/bin/env bash
# The main job: the paper's nine-condition maize campaign on the built-in data (Table 1 and Table 2 of
# Wang et al. 2020), the example collision at 60 deg and 0.9 m/s, and the report with figures.
# Results land in results/paper/. Re-running resumes from the campaign journal.
set -euo pipefail
build=${1:-build}
cordem="$build/bin/cordem"
out=results/paper
mkdir -p "$out"
# The calibration against the measured post-collision velocities (the paper's Tables 5-8, built in): per condition the
# input COR and the long-axis pitch at impact (docs/calibration.md, --method measured).
"$cordem" calibrate --method measured --out "$out" --jobs "$(nproc)"

# Example collision (Figs. 5-10): 60 deg / 0.9 m/s at its calibrated input COR, pitch and camera window; the 5
# verification repeats, whose first (a scattered, not a mirrored, collision) is exported for the figures.
read -r cor pitch camera < <(awk -F, 'NR==1{for(i=1;i<=NF;i++) h[$i]=i; next}
  $h["impact_angle_deg"]==60 && $h["impact_velocity_m_s"]==0.9 {print $h["calibrated_cor"], $h["pitch_deg"], $h["camera_centre_ms"]}' \
  "$out/calibration.csv")
mkdir -p "$out/collisions"
"$cordem" collide --angle 60 --velocity 0.9 --cor "$cor" --pitch "$pitch" --camera-centre "$camera" --repeats 5 \
  --out "$out/collisions/60deg_0.9ms" | tee "$out/collisions/example.txt"
python=python3
/usr/bin/python3 -c 'import matplotlib' 2>/dev/null && python=/usr/bin/python3
"$cordem" report "$out" --python "$python"
echo "results in $out (calibration.csv, report/report.html)"
