"""Score policies on N training-range seeds (default_rng([99,9,1])), never held-out: mean, crash share, >=200 share."""
import sys
import numpy as np
from treevo.policy import Policy
from treevo.envs import training_seeds
from treevo.evaluation import make_evaluator
from treevo.runner import EpisodeSettings


def main():
    n = int(sys.argv[1])
    seeds = training_seeds([99, 9, 1], n)
    for path in sys.argv[2:]:
        p = Policy.load(path)
        ev = make_evaluator("process", EpisodeSettings(p.env_id, 10**9), 2)
        try:
            ev.set_tree(p.tree)
            r = ev.evaluate(p.tree.get_weights()[None, :], seeds).raw_returns[0]
        finally:
            ev.close()
        print(f"{path}: {r.mean():.2f} +- {r.std() / np.sqrt(n):.2f} (n={n}); <0: {np.mean(r < 0):.3f}; "
              f">=200: {np.mean(r >= 200):.3f}; leaves {p.tree.num_leaves}", flush=True)


if __name__ == "__main__":
    main()
