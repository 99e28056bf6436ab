#!/bin/sh
# Installs capstep's build and test dependencies from Debian 12 packages. Installs only what is
# missing; works as root or through sudo. Used by both README commands and by .ci/run.
set -eu
PKGS="build-essential cmake pkg-config git clang libclang-rt-14-dev
libeigen3-dev libode-dev liburdfdom-dev libyaml-cpp-dev libcli11-dev
libgtest-dev libgmock-dev googletest libbenchmark-dev
liborocos-kdl-dev libkdl-parser-dev rt-tests gnuplot-nox libassimp-dev libtinyxml2-dev
qemu-system-x86 cpio libzstd-dev nlohmann-json3-dev"
missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
# Node.js and npm run the independent reader tests (@mcap/core, @foxglove/ws-protocol; the live
# stream needs no library: tools/telemetry/websocket.cpp); a Node.js from elsewhere (e.g. a newer
# one that brings its own npm) is kept.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing="$missing nodejs npm"
fi
if [ -z "$missing" ]; then
  echo "install-deps: all packages present"
  exit 0
fi
if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
echo "install-deps: installing:$missing"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing
