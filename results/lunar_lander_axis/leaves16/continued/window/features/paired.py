"""Paired comparison of two policies on N training-range seeds of a given stream: mean of each, mean difference and its SE."""
import sys
import numpy as np
from treevo.policy import Policy
from treevo.envs import training_seeds
from treevo.evaluation import make_evaluator
from treevo.runner import EpisodeSettings


def returns(path, seeds):
    p = Policy.load(path)
    ev = make_evaluator("process", EpisodeSettings(p.env_id, 10**9), 2)
    try:
        ev.set_tree(p.tree)
        return ev.evaluate(p.tree.get_weights()[None, :], seeds).raw_returns[0]
    finally:
        ev.close()


def main():
    n, stream, a, b = int(sys.argv[1]), [int(x) for x in sys.argv[2].split(",")], sys.argv[3], sys.argv[4]
    seeds = training_seeds(stream, n)
    ra, rb = returns(a, seeds), returns(b, seeds)
    d = rb - ra
    print(f"stream {stream} n={n}: A {ra.mean():.2f} +- {ra.std()/np.sqrt(n):.2f}, B {rb.mean():.2f} +- {rb.std()/np.sqrt(n):.2f}; "
          f"B-A {d.mean():+.2f} +- {d.std(ddof=1)/np.sqrt(n):.2f} (episodes differing: {np.mean(d != 0):.2f}); "
          f"B <0: {np.mean(rb < 0):.3f}, >=200: {np.mean(rb >= 200):.3f}", flush=True)


if __name__ == "__main__":
    main()
