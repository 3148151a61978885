#!/usr/bin/env bash
# Installs every Debian 12 package Shared Control Studio needs to build, test and run.
# Idempotent and quiet when everything is present. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git python3 clang-format
  # core libraries
  libeigen3-dev libbullet-dev liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev
  libtinyxml-dev libtinyxml2-dev libassimp-dev libyaml-cpp-dev libsdl2-dev libsqlite3-dev
  libmeshoptimizer-dev libspdlog-dev nlohmann-json3-dev libopencv-imgproc-dev libpng-dev libssl-dev
  # GUI and rendering
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-qpa-plugins libgl-dev libgl1-mesa-dri
  qt6-charts-dev qt6-svg-dev
  libglx-mesa0 fonts-dejavu-core
  # lupdate/lrelease (qt6-l10n-tools) and their CMake package Qt6LinguistTools (qt6-tools-dev)
  qt6-l10n-tools qt6-tools-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth
  # packaging metadata validators
  desktop-file-utils appstream librsvg2-bin
  # batch sweeps on SLURM: the slurm-labelled test starts a private one-node cluster
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# A fresh machine may have empty package lists; update once, then install.
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
