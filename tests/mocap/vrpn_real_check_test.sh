#!/usr/bin/env bash
# ctest's mocap_vrpn_real_check: scripts/vrpn-real-check.sh against the real vrpn_server when
# SWARM_VRPN_SOURCE names a vrpn source tree (github.com/vrpn/vrpn), else exit 77 (skipped).
# CI is always skipped: its network reaches only the Debian and npm registries, not GitHub, and
# vrpn is no Debian package. Optional: VRPN_BUILD_DIR (keep vrpn_server's build), VRPN_COMMIT.
set -euo pipefail
if [[ -z ${SWARM_VRPN_SOURCE:-} ]]; then
  echo "skipped: set SWARM_VRPN_SOURCE to a vrpn source tree to run the bridge against vrpn_server"
  exit 77
fi
exec "$(dirname "$0")/../../scripts/vrpn-real-check.sh" "$SWARM_VRPN_SOURCE"
