#!/bin/sh
# Renders the README screenshots with the real window under Xvfb:
#   docs/screenshots/main.png   the bundled demo run (simulated IMU300CC cart, GyroView log, ZUPT + NHC)
#   docs/screenshots/navego.png the bundled NaveGo excerpt (free inertial, known start)
#   docs/screenshots/aided.png  a simulated rectangle cart run with ZUPT + NHC aiding
#   docs/screenshots/source.png     the demo run with the Source tab in front
#   docs/screenshots/calibrate.png  the demo run with the Calibrate tab after a capture of its first still window
#   docs/screenshots/foot.png   x-io's short walk (MIT, ../shared/data/real), foot profile, ZUPT; only when
#                               that file is there (STRAPDOWN_SHARED, default ../shared)
# usage: scripts/screenshots.sh [BUILD_DIR]   (default build/dev)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/dev}
studio=$build/app/strapdown-studio
out=$root/docs/screenshots
[ -x "$studio" ] || { echo "screenshots.sh: $studio not built (cmake --build --preset dev --target strapdown-studio)" >&2; exit 1; }
mkdir -p "$out"
run() { xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$@"; }
# Starts: resources/demo/README.md.
run --replay "$root/resources/demo/cart_rectangle_gyroview.txt" \
    --init-lla=40.752169,-89.672332,250 --init-rpy 0,0,0 --aiding zupt+nhc --screenshot "$out/main.png"
run --replay "$root/resources/demo/navego_100s_increments.txt" \
    --init-lla=-32.8307739996,-68.7927820001,700 --init-rpy 0,0,345 --screenshot "$out/navego.png"
run --simulate rectangle --aiding zupt+nhc --screenshot "$out/aided.png"
run --replay "$root/resources/demo/cart_rectangle_gyroview.txt" \
    --init-lla=40.752169,-89.672332,250 --init-rpy 0,0,0 --aiding zupt+nhc --show-source --screenshot "$out/source.png"
run --replay "$root/resources/demo/cart_rectangle_gyroview.txt" \
    --init-lla=40.752169,-89.672332,250 --init-rpy 0,0,0 --aiding zupt+nhc --show-calibrate --screenshot "$out/calibrate.png"
walk=${STRAPDOWN_SHARED:-$root/../shared}/data/real/short_walk.csv
if [ -f "$walk" ]; then
  run "$walk" --axes x,-y,-z --profile foot --aiding zupt --init-lla=51.45,-2.6,0 --screenshot "$out/foot.png"
fi
echo "wrote $out/main.png $out/navego.png $out/aided.png $out/source.png $out/calibrate.png${walk:+ (foot.png when $walk is there)}"
