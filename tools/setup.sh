#!/usr/bin/env bash
# Installs the Debian packages dnmpc needs, and nothing else. Idempotent; silent when
# everything is present. Runs `apt-get update` first when something is missing, since the
# package lists of a fresh machine may be empty.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsuitesparse-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  coinor-libipopt-dev
  libfastrtps-dev fastddsgen fastdds-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  libssl-dev openssl
  iproute2 procps nftables
  libcpp-httplib-dev chromium
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
