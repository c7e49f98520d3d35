"""What an exported policy costs: `treevo export --to c` against treevo-eval, per action.

    python benchmarks/export.py [--repeats 5] [--seconds 0.5]

For each committed LunarLander, BipedalWalker and swing-up policy: the size of the header `treevo export
POLICY --to c` writes (its comment with the rules included), the `size` (text + data + bss) of the header
compiled alone with `cc -std=c99 -Os`, and the ns per action of NAME_act compiled with -O2 beside
`treevo-eval --bench` (Policy::act, the C++ core), both over 4096 observations uniform in [-1, 1], the two
alternating within each repeat. Prints medians over repeats and their ratio; the machine is noisy, so
compare the ratios of one run. treevo-eval is $TREEVO_EVAL, else the newest build/*/cpp/tools/ one, else
the one on PATH.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from treevo import Policy, __version__

REPO = Path(__file__).resolve().parents[1]
POLICIES = ["results/lunar_lander/perceptron_leaf/policy.json", "results/lunar_lander/simplified/policy.json",
            "results/lunar_lander/axis_refined/policy.json", "results/bipedal_walker/ars_linear_leaf/policy.json",
            "results/bipedal_walker/simplified/policy.json", "results/cartpole_swingup/grown/policy.json"]

# A pool of observations as treevo-eval's bench draws them (uniform in [-1, 1]; its own generator), acted on
# pass after pass until the time is spent; the sink keeps the compiler from dropping the work.
DRIVER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "policy.h"
#define POOL 4096
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main(int argc, char **argv) {
    static double obs[POOL][TREEVO_POLICY_OBSERVATION_DIM];
    double action[TREEVO_POLICY_ACTION_DIM], sink = 0.0, budget = atof(argv[1]), start, elapsed;
    unsigned long long state = 88172645463325252ULL, acts = 0;
    int i, j;
    (void)argc;
    for (i = 0; i < POOL; ++i)
        for (j = 0; j < TREEVO_POLICY_OBSERVATION_DIM; ++j) {
            state ^= state << 13; state ^= state >> 7; state ^= state << 17;
            obs[i][j] = -1.0 + 2.0 * (double)(state >> 11) / 9007199254740992.0;
        }
    for (i = 0; i < POOL; ++i) { treevo_policy_act(obs[i], action); sink += action[0]; }
    start = now();
    do {
        for (i = 0; i < POOL; ++i) { treevo_policy_act(obs[i], action); sink += action[0]; }
        acts += POOL;
        elapsed = now() - start;
    } while (elapsed < budget);
    printf("%.3f %g\n", 1e9 * elapsed / (double)acts, sink);
    return 0;
}
"""


def find_treevo_eval() -> Path:
    if os.environ.get("TREEVO_EVAL"):
        return Path(os.environ["TREEVO_EVAL"])
    built = [p for p in REPO.glob("build/*/cpp/tools/treevo-eval") if os.access(p, os.X_OK)]
    found = max(built, key=lambda p: p.stat().st_mtime) if built else shutil.which("treevo-eval")
    if not found:
        raise SystemExit("benchmarks/export.py: no treevo-eval (build the C++ project, or set TREEVO_EVAL)")
    return Path(found)


def object_size(header: Path, work: Path) -> int | None:
    """text + data + bss of the header compiled alone with -Os (None without binutils' size)."""
    obj = work / "policy.o"
    subprocess.run(["cc", "-std=c99", "-Os", "-x", "c", "-c", str(header), "-o", str(obj)], check=True)
    if not shutil.which("size"):
        return None
    return int(subprocess.run(["size", str(obj)], capture_output=True, text=True, check=True)
               .stdout.splitlines()[1].split()[3])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seconds", type=float, default=0.5, help="time per measurement")
    parser.add_argument("--policies", nargs="+", default=POLICIES)
    args = parser.parse_args()
    evaluator = find_treevo_eval()
    cc = subprocess.run(["cc", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    print(f"treevo {__version__}, {cc}, {platform.machine()}; medians of {args.repeats} repeats of "
          f"{args.seconds} s")
    print(f"{'policy':<42} {'nodes':>5} {'header B':>8} {'-Os B':>6} | {'C ns':>7} {'eval ns':>7} | {'eval/C':>6}")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for name in args.policies:
            path = REPO / name
            policy = Policy.load(path)
            header = work / "policy.h"  # as the command writes it: the rules in its comment count in its size
            subprocess.run([sys.executable, "-m", "treevo", "export", name, "--to", "c", "-o", str(header),
                            "--overwrite"], check=True, capture_output=True, cwd=REPO)
            size = object_size(header, work)
            (work / "bench.c").write_text(DRIVER)
            subprocess.run(["cc", "-std=c99", "-O2", "-o", str(work / "bench"), str(work / "bench.c"), "-lm"],
                           check=True, cwd=work)
            c_ns, eval_ns = [], []
            for _ in range(args.repeats):
                c_ns.append(float(subprocess.run([str(work / "bench"), str(args.seconds)], capture_output=True,
                                                 text=True, check=True).stdout.split()[0]))
                report = subprocess.run([str(evaluator), str(path), "--bench", "--seconds", str(args.seconds),
                                         "--json"], capture_output=True, text=True, check=True).stdout
                eval_ns.append(json.loads(report)["ns_per_activation"])
            c, e = statistics.median(c_ns), statistics.median(eval_ns)
            print(f"{name.removeprefix('results/').removesuffix('/policy.json'):<42} {policy.tree.num_nodes:>5} "
                  f"{header.stat().st_size:>8} {size if size is not None else '-':>6} | {c:>7.1f} {e:>7.1f} | "
                  f"{e / c:>6.2f}")


if __name__ == "__main__":
    main()
