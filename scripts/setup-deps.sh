#!/usr/bin/env bash
# Installs the Debian 12 packages that the build, every test, the demo, packaging, the screenshot
# scripts and the asan/fuzz presets need, only those missing (apt-get; sudo when not root).
# Checked on a minimal Debian 12 root by scripts/fresh-machine-check.sh (what CI runs).
set -euo pipefail

packages=(
  # toolchain: compiler, build system; dpkg-dev brings dpkg-shlibdeps for the package's Depends
  build-essential cmake ninja-build pkg-config dpkg-dev
  # libraries (CMakeLists.txt, tests/, bench/): Eigen, GoogleTest/Mock, Google Benchmark
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  # Qt 6: Widgets, Charts (its CMake package needs Qt6OpenGL), SerialPort, Svg, Test (in qt6-base-dev)
  qt6-base-dev qt6-charts-dev qt6-serialport-dev qt6-svg-dev libqt6opengl6-dev libgl-dev
  # fonts: the offscreen window and the PDF report draw text
  fontconfig fonts-dejavu-core
  # packaging.deb (cpack -G DEB needs `file`; dpkg-deb is in dpkg)
  file
  # PdfReport.PagesRenderAndAreNotBlank renders the PDF back with pdftoppm
  poppler-utils
  # scripts/demo.sh and scripts/screenshots.sh: the window under Xvfb; scripts/*.py
  xvfb xauth python3
  # fuzz preset (clang + libFuzzer runtime); the asan preset uses g++'s sanitizers (in build-essential)
  clang libclang-rt-14-dev llvm
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup-deps: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
