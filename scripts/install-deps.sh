#!/usr/bin/env bash
# Installs every Debian package followahead needs to build, test and run. Idempotent: packages already
# present are skipped by apt. Usage: scripts/install-deps.sh [core|ros2|all]   (default: all)
#   core: compiler toolchain and the libraries the binaries link against
#   all:  core plus what the test suite drives for real: ROS 1 master, the DDS middleware of ROS 2 (Cyclone DDS
#         for fa-bridge's ros2 mode, Fast DDS for its test peer), wrk, Chromium, podman, clang/libFuzzer
#   ros2: core plus Cyclone DDS, what fa-bridge's ros2 mode builds on (the container image uses it)
set -euo pipefail
what=${1:-all}

core=(build-essential cmake ninja-build pkg-config git ca-certificates curl
  libeigen3-dev liboctomap-dev libyaml-cpp-dev nlohmann-json3-dev libvalijson-dev rapidjson-dev
  libcli11-dev libspdlog-dev libcpp-httplib-dev libboost-dev libssl-dev prometheus-cpp-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libgtest-dev libgmock-dev libbenchmark-dev)
# fa-bridge --adapter ros2: Cyclone DDS (the C library and idlc, its IDL compiler).
ros2=(cyclonedds-dev cyclonedds-tools)
extra=(clang-14 libclang-rt-14-dev clang-format-14 wrk python3 jq
  libroscpp-dev libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
  libactionlib-msgs-dev libtf2-ros-dev libtf2-geometry-msgs-dev tf2-tools
  python3-rosmaster python3-roslaunch python3-rostopic python3-rosbag python3-tf2-ros python3-tf2-msgs
  python3-geometry-msgs python3-nav-msgs python3-std-msgs python3-yaml
  "${ros2[@]}" libfastrtps-dev libfastcdr-dev fastddsgen
  chromium
  podman runc mmdebstrap uidmap python3-jsonschema strace openssl)

pkgs=("${core[@]}")
case $what in
  core) ;;
  ros2) pkgs+=("${ros2[@]}") ;;
  all) pkgs+=("${extra[@]}") ;;
  *) echo "usage: install-deps.sh [core|ros2|all]" >&2; exit 2 ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -o DPkg::Lock::Timeout=300
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends -o DPkg::Lock::Timeout=300 "${missing[@]}"
