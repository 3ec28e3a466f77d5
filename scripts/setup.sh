#!/bin/sh
# Installs every Debian 12 package kneexo needs to build, test and render.
# Idempotent: run as root; apt-get skips what is already installed.
set -eu
PKGS="
  build-essential cmake pkg-config git
  libbullet-dev
  libassimp-dev
  libyaml-dev
  libcjson-dev
  libpng-dev
  libosmesa6-dev
  libavcodec-dev libavformat-dev libavutil-dev
  ffmpeg
  gnuplot-nox
  libfreetype-dev fonts-dejavu-core
  libx11-dev xvfb xauth
  clang libclang-rt-14-dev
  valgrind
  procps time
  chromium chromium-driver python3 python3-selenium
  libsqlite3-dev sqlite3
  slurmctld slurmd slurm-client munge
"
if [ "${1:-}" = "--check" ]; then
  # exit 0 when every package is installed, 1 otherwise (no root needed)
  for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
      echo "missing: $p"; exit 1; }
  done
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "setup.sh: run as root (it calls apt-get)" >&2
  exit 2
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y --no-install-recommends $PKGS
