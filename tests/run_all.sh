#!/usr/bin/env bash
# Every test, from a fresh Debian machine: installs the Debian packages that are
# missing, pip-installs treevo with its test, ray, distill and mujoco extras into .venv, then runs one
# ctest, which runs the GoogleTest units and the pytest suite, and then the
# GoogleTest units (and treevo-eval's build) again under ASan and UBSan.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

debian_packages=(g++ cmake libgtest-dev libeigen3-dev nlohmann-json3-dev graphviz)
missing=()
for package in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  if [ "$(id -u)" -ne 0 ]; then
    echo "tests/run_all.sh: missing Debian packages; run: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

python3 -m venv .venv
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install -q --upgrade pip
# mujoco: the wheels of libmujoco and Gymnasium's MuJoCo envs (seconds to install), so the native
# MuJoCo envs are tested against Gymnasium's (tests/python/test_mujoco_envs.py; skipped without it).
python -m pip install -q ".[test,ray,distill,mujoco]"

cmake --workflow --preset dev
# The C++ units only: a few minutes on two cores (the pytest suite ran above).
cmake --workflow --preset sanitize
