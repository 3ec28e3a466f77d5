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
  valgrind
"
if [ "$(id -u)" != 0 ]; then
  echo "setup.sh: run as root (it calls apt-get)" >&2
  exit 2
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y --no-install-recommends $PKGS
