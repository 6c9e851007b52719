#!/usr/bin/env bash
# Installs every Debian 12 package the project needs. Idempotent: when all
# packages are already present it only runs dpkg-query and exits (< 1 s).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libbullet-dev            # ships the -float64 libraries we link
  libsqlite3-dev sqlite3
  nlohmann-json3-dev
  libcli11-dev
  libfmt-dev
  coinor-libipopt-dev      # Ipopt 3.11 with MUMPS
  liburdfdom-dev libtinyxml-dev   # urdfdom headers include tinyxml
  libgtest-dev libgmock-dev
  libbenchmark-dev
  chromium                 # headless: tests/analysis/report_test.cc renders the HTML report
  nodejs npm               # build time: npm ci + esbuild bundle the replay page (analysis/replay/web)
)

missing=()
for p in "${PACKAGES[@]}"; do
  # A Node.js from elsewhere (e.g. NodeSource's nodejs, which bundles npm
  # and conflicts with Debian's npm package) serves as well.
  case "$p" in
    nodejs) command -v node >/dev/null 2>&1 && continue ;;
    npm) command -v npm >/dev/null 2>&1 && continue ;;
  esac
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install_deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
