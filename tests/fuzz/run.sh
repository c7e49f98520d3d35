#!/usr/bin/env bash
# Fuzzes the C++ policy reader (fuzz_policy.cpp) with libFuzzer under ASan and
# UBSan. Not part of CI (tests/run_all.sh): run it by hand after changing the
# readers. Installs Debian's clang if it is missing, builds into
# build/fuzz/, seeds the corpus from tests/golden/*.json (or, without that
# folder, from a policy the treevo Python package writes, or results/*/*/policy.json),
# and runs RUNS executions (default 1,000,000). Extra arguments go to libFuzzer.
#   tests/fuzz/run.sh                  # 1,000,000 runs
#   RUNS=100000 tests/fuzz/run.sh -jobs=1
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

if ! command -v clang++ >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "tests/fuzz/run.sh: clang++ is missing; run: sudo apt-get install clang" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang
fi

out=build/fuzz
mkdir -p "$out/corpus"
eigen=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
sources=(tests/fuzz/fuzz_policy.cpp cpp/tools/json_value.cpp cpp/src/*.cpp cpp/src/envs/*.cpp)
# One clang++ call (minutes): skipped while no source or header is newer than the binary.
if [ ! -x "$out/fuzz_policy" ] || [ -n "$(find tests/fuzz cpp/src cpp/include cpp/tools -newer "$out/fuzz_policy" -name '*.[ch]pp')" ]; then
  # shellcheck disable=SC2086  # $eigen is one or more flags
  clang++ -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -fno-omit-frame-pointer -Icpp/include -Icpp/tools $eigen "${sources[@]}" -o "$out/fuzz_policy"
fi

seeds=()
if [ -d tests/golden ]; then
  seeds=(tests/golden/*.json)
else
  shopt -s nullglob
  seeds=(results/*/*/policy.json)
  if ((${#seeds[@]} == 0)) && python3 -c "import treevo" 2>/dev/null; then
    python3 -c "
import gymnasium as gym, treevo
tree = treevo.Tree(4, 2, leaf='perceptron', seed=0)
tree.add_node(seed=1)
treevo.Policy(tree, gym.spaces.Discrete(2), env_id='CartPole-v1').save('$out/seed_policy.json')"
    seeds=("$out/seed_policy.json")
  fi
fi
((${#seeds[@]})) && cp "${seeds[@]}" "$out/corpus/"

"$out/fuzz_policy" -runs="${RUNS:-1000000}" -print_final_stats=1 "$@" "$out/corpus"
