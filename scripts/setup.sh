#!/usr/bin/env bash
# Installs (with apt-get, Debian 12) every package the build, the tests and the report need,
# skipping those already present, then the npm packages of the JavaScript tests (tests/js,
# npm ci from its package-lock.json). Run as root, or with sudo available.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsuitesparse-dev  # CHOLMOD: bench/core_bench.cpp's factorization comparison (core is Eigen only)
  cyclonedds-dev cyclonedds-tools
  python3 python3-matplotlib jq python3-yaml
  iproute2 systemd  # multi-host tests: ip netns/veth/tc; systemd-analyze checks emitted units
  libzstd-dev liblz4-dev zlib1g-dev     # run.mcap (runlog/)
  libwebsocketpp-dev libasio-dev        # swarm view's WebSocket and HTTP server
  chromium                              # the browser test of swarm view's page
  clang-14 libfuzzer-14-dev  # scripts/fuzz.sh (libFuzzer, ASan, UBSan), scripts/sanitize.sh
  zstd                       # bench/chaos_check.py decompresses run.mcap's chunks
  libssl-dev                 # swarm keys: DDS Security certificates and signed documents (security/)
)
# Node.js and npm for tests/js: the machine's own if it has one (Node 20: playwright-core needs
# it), else Debian's (Node 18: enough for the MCAP and WebSocket tests).
command -v node >/dev/null || packages+=(nodejs npm)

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

# The JavaScript tests' reference clients (@mcap/core, @foxglove/ws-protocol, playwright-core):
# exactly the locked versions, into tests/js/node_modules. Never a browser download: the tests
# drive Debian's /usr/bin/chromium.
js_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../tests/js" && pwd)
if [[ ! -d $js_dir/node_modules/@mcap/core ]] || [[ $js_dir/package-lock.json -nt $js_dir/node_modules ]]; then
  echo "setup: npm ci in $js_dir"
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --prefix "$js_dir" --no-audit --no-fund --loglevel=error
  touch "$js_dir/node_modules"
else
  echo "setup: tests/js node_modules up to date"
fi
