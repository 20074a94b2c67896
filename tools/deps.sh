#!/usr/bin/env bash
# Install the Debian 12 packages reemvs needs, only those that are missing.
# Sourced by tools/run.sh and tools/test.sh; safe to run on its own.
# Checks with dpkg first; runs `apt-get update` only when something is missing;
# works as root and uses sudo otherwise.
set -euo pipefail

REEMVS_PACKAGES=(
  build-essential cmake pkg-config
  libmujoco-dev libqhull-dev          # MuJoCo 2.2.2 (its CMake config needs qhull's headers)
  libeigen3-dev                       # Eigen 3.4
  libopencv-dev libopencv-contrib-dev # OpenCV 4.6 with aruco
  libosmesa6-dev                      # off-screen OpenGL
  libavformat-dev libavcodec-dev libavutil-dev libx264-164  # H.264 MP4 video
  libvisp-dev                         # ViSP 3.5, the test oracle
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy   # plots
  python3-yaml                        # the plots read scenario.resolved.yaml
  python3-dev pybind11-dev python3-pytest python3-opencv  # the Python package (python/), its tests and examples
  ffmpeg                              # ffprobe for the video test
  parallel                            # GNU parallel: the campaign test runs jobs.txt with it
  slurm-wlm munge                     # a single-node Slurm for the campaign test (tools/slurm_local.sh)
)
# What only the tests need: tools/test.sh sets REEMVS_TEST_DEPS=1 before sourcing this.
if [[ "${REEMVS_TEST_DEPS:-0}" == 1 ]]; then
  REEMVS_PACKAGES+=(
    chromium                          # the HTML reports loaded in a real browser (tests/run/check_html.py)
  )
fi

reemvs_missing_packages() {
  local p missing=()
  for p in "${REEMVS_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  echo "${missing[@]:-}"
}

reemvs_install_deps() {
  local missing
  missing=$(reemvs_missing_packages)
  if [[ -z "$missing" ]]; then
    return 0
  fi
  echo "reemvs: installing missing Debian packages: $missing" >&2
  local sudo=""
  if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  # shellcheck disable=SC2086
  $sudo apt-get install -y -qq --no-install-recommends $missing >&2
}

if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
  reemvs_install_deps
fi
