#!/usr/bin/env bash
# Installs every Debian package hapnav needs to build, test, benchmark and plot.
# Idempotent: packages already present are skipped; safe to run twice.
set -euo pipefail

PACKAGES=(
  # toolchain (clang-format: the house style, .clang-format, checked by the test suite)
  build-essential cmake ninja-build pkg-config ccache clang-format
  # haptics core
  libeigen3-dev
  # command line
  libcli11-dev libfmt-dev
  # slave robot, tissue and files: physics, URDF, meshes, scenarios, medical volumes (ITK;
  # nifticlib for NIfTI-2, which ITK 5.2 does not read; zlib, which nifticlib's headers include)
  libbullet-dev liburdfdom-dev libassimp-dev libyaml-cpp-dev libinsighttoolkit5-dev libnifti2-dev zlib1g-dev
  # perception: region labelling and registration, offscreen OpenGL through EGL (Mesa's
  # llvmpipe when there is no GPU; no display needed)
  libopencv-dev libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri
  # the live window (`hapnav live`): GLFW and Dear ImGui (its GLFW and OpenGL 3 backends are in
  # libimgui.a); Xvfb and xauth for `xvfb-run`, under which the window's tests run headless
  libglfw3-dev libimgui-dev xvfb xauth
  # study statistics: Student's t and normal distributions (Boost.Math, header-only)
  libboost-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # plots (Debian's python, not a user's pyenv)
  python3 python3-matplotlib python3-numpy
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# Refresh the package lists when they are missing or older than a day, and once more if an
# install from stale lists fails.
if [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mtime -1 2>/dev/null | head -1)" ]; then
  $SUDO apt-get update
fi
if ! $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; then
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
echo "setup: done"
