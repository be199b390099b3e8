#!/usr/bin/env bash
# Installs the Debian packages a Makefile target needs, when they are missing.
#   scripts/deps.sh build|test|bench|demo|fuzz|view [...]
# Runs apt-get (through sudo when not root). Idempotent: when every package of
# the requested groups is installed it does nothing and needs no network.
set -euo pipefail
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"

# rosbash has rosrun (README, tests); ros-core-dev only recommends it.
build=(build-essential cmake catkin python3-catkin-pkg python3-empy ros-core-dev rosbash python3-roslaunch
       ros-message-generation ros-message-runtime
       ros-std-msgs libstd-msgs-dev ros-geometry-msgs libgeometry-msgs-dev
       ros-actionlib-msgs libactionlib-msgs-dev python3-actionlib-msgs
       libgtest-dev googletest libyaml-cpp-dev liburdfdom-dev liburdfdom-tools
       libbullet-dev libosmesa6-dev libeigen3-dev libopencv-dev libroslib-dev
       libtf2-msgs-dev libsensor-msgs-dev libnav-msgs-dev libvisualization-msgs-dev
       libros-rosgraph-msgs-dev ros-robot-state-publisher libactionlib-dev libtf2-ros-dev)
# Recording and viewing runs (record.launch, view_bag.launch); the tests check
# those launch files, so they need them too.
view=(rviz python3-rosbag librosbag-dev topic-tools libtopic-tools-dev xvfb)
# rostest, and Debian's stereo_image_proc (with the package.xml files that
# rospack and pluginlib need to find it and nodelet).
test=("${build[@]}" python3-rostest python3-rosunit catkin-lint clang libclang-rt-dev graphviz python3-matplotlib
      python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-tf2-ros python3-actionlib python3-std-msgs python3-visualization-msgs
      ros-stereo-image-proc libstereo-image-proc-dev libnodeletlib-tools ros-image-proc
      "${view[@]}")
bench=("${build[@]}" libbenchmark-dev)
# The demo records a bag and draws the graph, network and timeline pictures.
demo=("${build[@]}" graphviz python3-matplotlib python3-rosbag librosbag-dev topic-tools
      libtopic-tools-dev python3-std-msgs)
fuzz=(clang libclang-rt-dev libyaml-cpp-dev)

wanted=()
for group in "$@"; do
  case "$group" in
    build) wanted+=("${build[@]}") ;;
    test) wanted+=("${test[@]}") ;;
    bench) wanted+=("${bench[@]}") ;;
    demo) wanted+=("${demo[@]}") ;;
    fuzz) wanted+=("${fuzz[@]}") ;;
    view) wanted+=("${view[@]}") ;;
    *) echo "deps.sh: unknown group '$group' (build, test, bench, demo, fuzz, view)" >&2; exit 2 ;;
  esac
done

missing=()
for pkg in $(printf '%s\n' "${wanted[@]}" | sort -u); do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "deps.sh: installing ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "deps.sh: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
