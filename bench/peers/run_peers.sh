#!/usr/bin/env bash
# rockdem side by side with the peer DEM codes from Debian (ESyS-Particle, YADE, LAMMPS, LIGGGHTS) on the
# same specimens, the same time step and the same platen loading; see docs/performance.md
# ("How to measure", "Against the peers") and bench/peers/peers.py.
#   bench/peers/run_peers.sh                         # install, build, specimens, every case, 3 runs each
#   bench/peers/run_peers.sh --quick                 # 1 run each, fewer steps (development)
#   bench/peers/run_peers.sh --cases A2k,B49k        # a subset of A2k, A96k, B49k, M1
#   bench/peers/run_peers.sh --codes rockdem,lammps  # a subset of rockdem, esys, yade, lammps, liggghts
#   bench/peers/run_peers.sh --runs 5 --runs-1m 1    # runs per configuration (the 1M-sphere case apart)
#   bench/peers/run_peers.sh --steps-scale 0.1       # every case's steps x 0.1 (a loaded machine)
#   bench/peers/run_peers.sh --threads 1             # thread/rank counts (default 1,2)
#   bench/peers/run_peers.sh --omp-wait-policy passive  # OpenMP waiting for rockdem and YADE (default auto:
#                                                    # passive only when the machine is loaded)
# Work folder (specimens, inputs, runs, results.json, peers_table.md): build-peers/work
# (ROCKDEM_PEERS_WORK=DIR to change it; ROCKDEM_BIN=FILE to use a rockdem already built). The specimens are built once and reused.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
BUILD=build-peers
WORK=${ROCKDEM_PEERS_WORK:-$ROOT/$BUILD/work}

# 1. The peers from Debian (and GNU time for the peak memory), only when missing.
PKGS="esys-particle python3-gengeo yade lammps liggghts openmpi-bin time"
missing=""
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  echo "== installing:$missing"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y $missing
fi

# 2. rockdem, Release (ROCKDEM_BIN=path/to/rockdem uses a binary already built instead).
if [ -n "${ROCKDEM_BIN:-}" ]; then
  BIN=$(realpath "$ROCKDEM_BIN")
else
  LAUNCHER=""; command -v ccache >/dev/null && LAUNCHER="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DROCKDEM_BUILD_TESTS=OFF $LAUNCHER >/dev/null
  cmake --build "$BUILD" --target rockdem
  BIN=$ROOT/$BUILD/rockdem
fi

echo "== versions: $(dpkg-query -W -f='${Package} ${Version}; ' esys-particle yade lammps liggghts openmpi-bin 2>/dev/null)"
echo "== rockdem $(git -C "$ROOT" rev-parse --short HEAD)$(git -C "$ROOT" diff --quiet -- src apps || echo '+local changes')"

# 3. The shared specimens, once (rockdem packs the cells; the driver tiles them and lists the bonds).
python3 bench/peers/peers.py specimens "$WORK" "$BIN"

# 4. Every code on every case it can run, 1 and 2 threads/ranks; the table.
python3 bench/peers/peers.py run "$WORK" "$BIN" "$@"
