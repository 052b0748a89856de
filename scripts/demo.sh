#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled demo run: a simulated IMU300CC-grade test cart
# (two stop-and-go laps of a 10 m x 5 m rectangle, GyroView log, truth beside it). With a display the
# operator's window opens on it; without one the same processing runs headless and prints a summary
# and the error against truth.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-deps.sh
cmake --preset release >/dev/null
demo=resources/demo/cart_rectangle_gyroview.txt
truth=resources/demo/cart_rectangle_truth.csv
start=40.752169,-89.672332,250
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  cmake --build --preset release -j "$(nproc)" --target strapdown-studio
  exec ./build/release/app/strapdown-studio "$demo" --init-lla "$start" --init-rpy 0,0,0 --aiding zupt+nhc
fi
echo "no display: processing the demo run headless (strapdown process)"
cmake --build --preset release -j "$(nproc)" --target strapdown
./build/release/app/strapdown process "$demo" --init-lla "$start" --init-rpy 0,0,0 --aiding zupt+nhc --smooth \
  --output build/demo_solution.csv
echo "solution: build/demo_solution.csv; error against $truth:"
if command -v python3 >/dev/null; then
  python3 scripts/compare_truth.py build/demo_solution.csv "$truth" --times 30,60,90,120,131
fi
