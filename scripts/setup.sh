#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the tests and the
# post-processing scripts need. Idempotent and quiet when all is present.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libtbb-dev libhdf5-dev zlib1g-dev libdeflate-dev nlohmann-json3-dev libspdlog-dev
  catch2 libcli11-dev libbenchmark-dev
  python3 python3-h5py python3-numpy python3-matplotlib python3-jsonschema python3-scipy
  python3-xarray python3-h5netcdf
  libcpp-httplib-dev chromium chromium-driver python3-selenium
  libopenmpi-dev openmpi-bin
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
