#!/bin/sh
# Renders docs/screenshots/report.png: page 3 (velocity and position) of the PDF report of the bundled
# demo run, made into a run folder with four annotations (two markers, two ranges) so they show.
# usage: scripts/report_screenshot.sh [BUILD_DIR]   (default build/dev; needs python3 and pdftoppm)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/dev}
cli=$build/app/strapdown
[ -x "$cli" ] || { echo "report_screenshot.sh: $cli not built" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cli" convert "$root/resources/demo/cart_rectangle_gyroview.txt" --output "$work/si.csv" >/dev/null
mkdir "$work/cart_demo_run"
# samples.csv in the run layout (docs/run-format.md) and a run.json with the start and the annotations.
python3 - "$work" <<'PY'
import csv, json, sys
work = sys.argv[1]
rows = list(csv.reader(open(f"{work}/si.csv")))[1:]
with open(f"{work}/cart_demo_run/samples.csv", "w") as out:
    out.write("host_time_s,time_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_m_s,dvel_y_m_s,dvel_z_m_s,"
              "gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,temperature_c,"
              "raw_gyro_x,raw_gyro_y,raw_gyro_z,raw_accel_x,raw_accel_y,raw_accel_z,raw_temperature,raw_timer,flags\n")
    prev = 0.0
    for r in rows:
        t = float(r[0]); dt = t - prev; prev = t
        g = [float(x) for x in r[1:4]]; a = [float(x) for x in r[4:7]]
        vals = [t + 0.5, t, dt] + [x * dt for x in g] + [x * dt for x in a] + g + a + [float(r[7])]
        out.write(",".join(repr(v) for v in vals) + ",0,0,0,0,0,0,0,0,16\n")
meta = {"format": "strapdown-run", "format_version": 1, "state": "closed", "software_version": "demo",
        "source": "replay", "device": {"port": "/dev/ttyUSB0", "serial_number": "", "vid_pid": "0403:6001",
        "protocol": "crossbow-dmu-scaled", "baud": 38400},
        "initial": {"lat_deg": 40.752169, "lon_deg": -89.672332, "height_m": 250, "vel_n_m_s": [0, 0, 0],
                    "roll_deg": 0, "pitch_deg": 0, "yaw_deg": 0},
        "calibration": {}, "thresholds": {},
        "annotations": [{"time_s": 10.0, "text": "push off"}, {"start_s": 22.6, "end_s": 26.8, "label": "corner 1 stop"},
                        {"time_s": 68.3, "text": "lap 2"}, {"start_s": 125.0, "end_s": 134.4, "label": "final rest"}],
        "counters": {"samples": len(rows)}}
json.dump(meta, open(f"{work}/cart_demo_run/run.json", "w"), indent=2)
PY
: > "$work/cart_demo_run/raw.bin"
(cd "$work" && "$cli" export cart_demo_run --aiding zupt+nhc --smooth --pdf report.pdf >/dev/null)
pdftoppm -png -r 75 -f 3 -l 3 -singlefile "$work/report.pdf" "$root/docs/screenshots/report"
echo "wrote $root/docs/screenshots/report.png"
