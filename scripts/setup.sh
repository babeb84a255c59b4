#!/usr/bin/env bash
# Installs (with apt-get, Debian 12) every package the build, the tests and the report need,
# skipping those already present. Run as root, or with sudo available.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsuitesparse-dev  # CHOLMOD: bench/core_bench.cpp's factorization comparison (core is Eigen only)
  cyclonedds-dev cyclonedds-tools
  python3 python3-matplotlib jq python3-yaml
  iproute2 systemd  # multi-host tests: ip netns/veth/tc; systemd-analyze checks emitted units
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
