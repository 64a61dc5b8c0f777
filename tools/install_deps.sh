#!/usr/bin/env bash
# Installs the Debian 12 packages Surveyor needs, only those missing (so a warm machine skips apt).
set -euo pipefail
packages=(
  build-essential cmake git pkg-config python3
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libopenblas-dev libopencv-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libyaml-cpp-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev
  iproute2 clang libclang-rt-14-dev clang-format clang-tidy ninja-build
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [[ $(id -u) -eq 0 ]] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
