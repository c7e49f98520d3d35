"""Tree against network, side by side: treevo's default config against rl-baselines3-zoo's network (issue #39).

    python benchmarks/vs_nn.py [--tasks pendulum] [--methods net tree] [--seeds 0 1 2] [--steps N]
                               [--net-seconds S | tree] [--episodes 100] [--set KEY=VALUE ...]
                               [--out results/vs_nn] [--runs runs/vs_nn] [--replace]

Needs the baselines extra for the network (`pip install .[baselines]`: stable-baselines3, sb3-contrib, torch);
`--methods tree` runs without it. The MuJoCo tasks (swimmer, hopper, half_cheetah) need the mujoco extra too.
For each task, method and seed:

- net: the zoo's best algorithm for the task with the zoo's tuned hyperparameters (ZOO, copied from the zoo's
  hyperparams/*.yml, not fetched), trained on Gymnasium's env for the zoo's budget in env steps (or --steps).
  Every `check` env steps a callback plays CHECK_EPISODES deterministic episodes on training-range seeds; at a
  mean >= the threshold it confirms on CONFIRM_EPISODES more, and the first confirmed check gives the env steps
  and seconds to the threshold (seconds of training: the checks' own time is left out). Training goes on to the
  budget, or with --net-seconds until that many seconds of training: "tree" gives each seed the tree's own
  seconds to its threshold, what the network has after the same minutes (the tree's row must come first).
- tree: the task's default config (configs/*.toml) with `seed`, `evaluation.workers=1` and any --set, trained
  until its confirmed target or budget; its steps and seconds to the threshold are the run's at a stop on target.

Both are then scored on --episodes held-out episodes of Gymnasium's env (treevo's held-out seeds, 2^31 + i,
the ones `treevo eval` plays; the network deterministic), their trainable parameters counted (the network's
deployed actor; the critics it trains beside it in `trained_params`), and their time per action measured at
batch 1 on one thread: the tree's `Policy.act` and `treevo-eval --bench`, the network's `model.predict` (what a
Python controller calls) and its bare forward pass under `torch.no_grad`. Rows go to OUT.md and OUT.json
(atomically, after every run: an interrupted benchmark keeps what finished, and a row already there is not
run again unless --replace; each write reads OUT.json afresh, so two runs of the benchmark on one OUT keep each
other's rows). A network's run checkpoints every 10 minutes and on a stopping signal (SIGINT, SIGTERM, SIGHUP), into
RUNS/TASK-net-seedS-BUDGET; the same command resumes it (the model and its replay buffer, not the random streams).
Run it niced, nothing else on the machine: the times are this machine's.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from treevo import Policy, held_out_seeds
from treevo.atomic import atomic_write_text
from treevo.config import load_config
from treevo.held_out import evaluate_policy
from treevo.rundir import RunDir, read_metrics
from treevo.train import HeldInterrupt, Stopped
from treevo import seeds

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))
from compare import completed_run  # noqa: E402  one rule for reading a run back, resuming or starting it
from export import find_treevo_eval  # noqa: E402  one way to find treevo-eval

# rl-baselines3-zoo's tuned entries (hyperparams/td3.yml, sac.yml, tqc.yml, ppo.yml; the zoo names the v2 Box2D envs
# and Pendulum-v0 where Gymnasium has v3 and v1). "lin_X" is the zoo's linear schedule from X to 0.
ZOO = {
    "pendulum": ("TD3", {"n_timesteps": 20_000, "gamma": 0.98, "buffer_size": 200_000, "learning_starts": 10_000,
                         "noise_type": "normal", "noise_std": 0.1, "gradient_steps": -1, "train_freq": (1, "episode"),
                         "learning_rate": 1e-3, "policy_kwargs": {"net_arch": [400, 300]}}),
    "lunar_lander": ("PPO", {"n_envs": 16, "n_timesteps": 1_000_000, "n_steps": 1024, "batch_size": 64,
                             "gae_lambda": 0.98, "gamma": 0.999, "n_epochs": 4, "ent_coef": 0.01}),
    # The zoo's SAC and TQC entries for LunarLanderContinuous share every hyperparameter; SAC's two critics train
    # about 1.9x faster here than TQC's quantile critics (34 against 17.7 env steps/s), and the issue allows either.
    "lunar_lander_continuous": ("SAC", {"n_timesteps": 500_000, "learning_rate": "lin_7.3e-4",
                                        "buffer_size": 1_000_000, "batch_size": 256, "ent_coef": "auto",
                                        "gamma": 0.99, "tau": 0.01, "train_freq": 1, "gradient_steps": 1,
                                        "learning_starts": 10_000, "policy_kwargs": {"net_arch": [400, 300]}}),
    "bipedal_walker": ("TQC", {"n_timesteps": 500_000, "learning_rate": 7.3e-4, "buffer_size": 300_000,
                               "batch_size": 256, "ent_coef": "auto", "gamma": 0.98, "tau": 0.02, "train_freq": 64,
                               "gradient_steps": 64, "learning_starts": 10_000, "use_sde": True,
                               "policy_kwargs": {"log_std_init": -3, "net_arch": [400, 300]}}),
}
# The zoo's TD3 for MuJoCo (its `mujoco-defaults` anchor, applied to every *-v3 MuJoCo task; Swimmer adds gamma),
# run on Gymnasium's v5 envs: the same robots and rewards.
MUJOCO_TD3 = {"n_timesteps": 1_000_000, "learning_starts": 10_000, "noise_type": "normal", "noise_std": 0.1,
              "train_freq": 1, "gradient_steps": 1, "learning_rate": 1e-3, "batch_size": 256,
              "policy_kwargs": {"net_arch": [400, 300]}}
ZOO |= {"swimmer": ("TD3", {**MUJOCO_TD3, "gamma": 0.9999}), "hopper": ("TD3", MUJOCO_TD3),
        "half_cheetah": ("TD3", MUJOCO_TD3)}
# Per task: treevo's default config, Gymnasium's env both are scored on, and the threshold ("solved"; Pendulum
# registers none: -160 is the held-out mean its config aims at, beside the zoo's best, TD3's -151.9; the MuJoCo
# tasks' are ARS's, which their configs train to: Gymnasium's own are not what either side aims at).
TASKS = {
    "pendulum": ("configs/pendulum.toml", "Pendulum-v1", -160.0),
    "lunar_lander": ("configs/lunar_lander.toml", "LunarLander-v3", 200.0),
    "lunar_lander_continuous": ("configs/lunar_lander_continuous.toml", "LunarLanderContinuous-v3", 200.0),
    "bipedal_walker": ("configs/bipedal_walker.toml", "BipedalWalker-v3", 300.0),
    "swimmer": ("configs/swimmer.toml", "Swimmer-v5", 325.0),
    "hopper": ("configs/hopper.toml", "Hopper-v5", 3120.0),
    "half_cheetah": ("configs/half_cheetah.toml", "HalfCheetah-v5", 3430.0),
}
METHODS = ("net", "tree")
CHECK_EPISODES, CONFIRM_EPISODES, CHECKS_PER_BUDGET, MIN_CHECK_EVERY = 10, 50, 40, 200
TIMING_OBSERVATIONS, TIMING_SECONDS = 256, 0.5
CHECKPOINT_SECONDS = 600.0  # a network run's checkpoint interval (NetCheckpoint): at most 10 minutes lost


def fail(message: str) -> None:
    raise SystemExit(f"benchmarks/vs_nn.py: {message}")


def per_call_seconds(act, observations: list[np.ndarray], seconds: float) -> float:
    """Seconds per call of act(obs), passing over `observations` until `seconds` are spent (after one warm pass)."""
    for obs in observations:
        act(obs)
    calls, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        for obs in observations:
            act(obs)
        calls += len(observations)
    return elapsed / calls


def observations_of(env_id: str, count: int) -> list[np.ndarray]:
    """Real observations (a random policy's, on training-range seeds) to time the policies on."""
    import gymnasium as gym

    env, found = gym.make(env_id), []
    for seed in seeds.draw(seeds.timing(0), count):
        obs, _ = env.reset(seed=seed)
        for _ in range(np.random.default_rng(seed).integers(0, 50)):
            obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
            if terminated or truncated:
                obs, _ = env.reset(seed=seed)
        found.append(np.asarray(obs, dtype=np.float32))
        if len(found) == count:
            break
    env.close()
    return found


# --- the network ---------------------------------------------------------------------------------------------

def sb3():
    try:
        import sb3_contrib
        import stable_baselines3
        import torch
    except ImportError as error:
        fail(f"the network side needs the baselines extra (pip install .[baselines]): {error}")
    return stable_baselines3, sb3_contrib, torch


def algorithm(task: str):
    """The zoo's algorithm class for `task` (sb3-contrib's TQC, or stable-baselines3's)."""
    stable_baselines3, sb3_contrib, _ = sb3()
    algo = ZOO[task][0]
    return getattr(sb3_contrib, algo, None) or getattr(stable_baselines3, algo)


def make_env(task: str, seed: int):
    """Gymnasium's env for `task`, vectorised as the zoo trains it (n_envs), seeded."""
    from stable_baselines3.common.env_util import make_vec_env

    return make_vec_env(TASKS[task][1], n_envs=ZOO[task][1].get("n_envs", 1), seed=seed)


def make_model(task: str, seed: int, env):
    """The zoo's algorithm and hyperparameters for `task`, on `env` (make_env's), seeded."""
    from stable_baselines3.common.noise import NormalActionNoise

    zoo = ZOO[task][1]
    kwargs = {k: v for k, v in zoo.items() if k not in ("n_timesteps", "n_envs", "noise_type", "noise_std")}
    if isinstance(kwargs.get("learning_rate"), str):
        start = float(kwargs["learning_rate"].removeprefix("lin_"))
        kwargs["learning_rate"] = lambda progress: progress * start  # progress runs from 1 to 0
    if zoo.get("noise_type") == "normal":
        actions = env.action_space.shape[0]
        kwargs["action_noise"] = NormalActionNoise(np.zeros(actions), zoo["noise_std"] * np.ones(actions))
    return algorithm(task)("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **kwargs)


def deterministic_returns(model, env_id: str, episode_seeds: list[int]) -> np.ndarray:
    import gymnasium as gym

    env, returns = gym.make(env_id), []
    for seed in episode_seeds:
        obs, _ = env.reset(seed=seed)
        total, done = 0.0, False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            total, done = total + float(reward), terminated or truncated
        returns.append(total)
    env.close()
    return np.asarray(returns)


class NetCheckpoint:
    """A network run's checkpoint in RUNS/TASK-net-seedS-BUDGET: the model, its replay buffer (off-policy
    algorithms) and the callback's progress (checks, the threshold's step, training seconds so far).

    A zoo budget trains for hours here, so a run checkpoints every CHECKPOINT_SECONDS and on a stopping signal,
    and the same command resumes it. progress.json is written last and names the files of its checkpoint, so a
    crash mid-save leaves the previous checkpoint whole. A resume continues the model and its buffer, not the
    random streams: it is not the run it would have been without the stop, and its row counts the resumes.
    """

    def __init__(self, path: Path) -> None:
        self.path = path

    @property
    def progress_file(self) -> Path:
        return self.path / "progress.json"

    def progress(self) -> dict | None:
        return json.loads(self.progress_file.read_text()) if self.progress_file.exists() else None

    def save(self, model, progress: dict, buffer: bool = True) -> None:
        """`buffer` False: the model alone, for a finished run (its buffer is hundreds of MB). Each file is
        written beside its name and renamed over it, so a name progress.json gives is always a whole file."""
        self.path.mkdir(parents=True, exist_ok=True)
        for stale in self.path.glob("*.part"):  # a save a second signal cut short
            stale.unlink()
        steps = int(model.num_timesteps)
        files = {"model": f"model-{steps}.zip"}
        model.save(self.path / f"{files['model']}.part")
        if buffer and hasattr(model, "save_replay_buffer"):
            files["replay_buffer"] = f"replay_buffer-{steps}.pkl"
            model.save_replay_buffer(self.path / f"{files['replay_buffer']}.part")
        for name in files.values():
            os.replace(self.path / f"{name}.part", self.path / name)
        atomic_write_text(self.progress_file, json.dumps({**progress, "num_timesteps": steps, "files": files}))
        # Every other checkpoint file goes: the last checkpoint's, and a save cut between its renames and
        # progress.json, which no progress.json names.
        for leftover in [*self.path.glob("model-*.zip"), *self.path.glob("replay_buffer-*.pkl")]:
            if leftover.name not in files.values():
                leftover.unlink()

    def load(self, cls, env):
        """The model (of algorithm `cls`, on `env`) and the progress of the last checkpoint."""
        progress = self.progress()
        model = cls.load(self.path / progress["files"]["model"], env=env, device="cpu")
        if "replay_buffer" in progress["files"]:
            model.load_replay_buffer(self.path / progress["files"]["replay_buffer"])
        return model, progress


def threshold_callback(task: str, seed: int, every: int, seconds: float | None = None,
                       checkpoint: NetCheckpoint | None = None, interrupt=None, progress: dict | None = None):
    """A callback that records the first env step count (and training seconds) at a confirmed threshold, and
    ends training after `seconds` of it (None: no limit); with `checkpoint`, saves the run every
    CHECKPOINT_SECONDS and when `interrupt` (a train.HeldInterrupt) holds a signal, and ends training then.
    `progress` is a checkpoint's, to go on from."""
    from stable_baselines3.common.callbacks import BaseCallback

    _, env_id, threshold = TASKS[task]

    class Threshold(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            p = progress or {}
            self.next_check, self.checks = p.get("next_check", every), p.get("checks", 0)
            self.reached: tuple[int, float] | None = tuple(p["reached"]) if p.get("reached") else None
            self.before = p.get("training_seconds", 0.0)
            self.resumes = p.get("resumes", -1) + (0 if p.get("finished") else 1)  # a finished run is read back
            self.last, self.check_seconds, self.stopped = "", 0.0, False
            self.start = self.saved_at = time.perf_counter()

        def training_seconds(self) -> float:
            """This run's, over every session: the checks' and checkpoints' own time left out."""
            return self.before + time.perf_counter() - self.start - self.check_seconds

        def save(self, finished: bool = False) -> None:
            began = time.perf_counter()
            checkpoint.save(self.model, {"algorithm": ZOO[task][0],
                                         "next_check": self.next_check, "checks": self.checks, "reached": self.reached,
                                         "training_seconds": self.training_seconds(), "resumes": self.resumes,
                                         "finished": finished}, buffer=not finished)
            self.saved_at = time.perf_counter()
            self.check_seconds += self.saved_at - began

        def _on_step(self) -> bool:
            if seconds is not None and self.training_seconds() >= seconds:
                return False  # the same minutes as the tree's: training ends here
            if checkpoint is not None and (interrupt.requested
                                           or time.perf_counter() - self.saved_at >= CHECKPOINT_SECONDS):
                self.save()
                if interrupt.requested:
                    self.stopped = True
                    return False
            if self.num_timesteps < self.next_check:
                return True
            self.next_check += every
            if self.reached is None:
                began = time.perf_counter()
                self.checks += 1
                checked = seeds.draw(seeds.net_check(seed, self.checks), CHECK_EPISODES)
                mean = deterministic_returns(self.model, env_id, checked).mean()
                if mean >= threshold:
                    confirm = seeds.draw(seeds.net_confirmation(seed, self.checks), CONFIRM_EPISODES)
                    if deterministic_returns(self.model, env_id, confirm).mean() >= threshold:
                        self.reached = (self.num_timesteps, self.training_seconds())
                self.check_seconds += time.perf_counter() - began
                self.last = f"check {mean:.1f}"
            # a zoo budget trains for an hour or more: say where it is
            print(f"{env_id} net seed {seed}: {self.num_timesteps:,} env steps, {self.last}"
                  f"{', threshold reached' if self.reached else ''}, {self.training_seconds():.0f} s",
                  file=sys.stderr, flush=True)
            return True

    return Threshold()


def run_net(task: str, seed: int, steps: int | None, episodes: int, budget_seconds: float | None = None,
            trees_seconds: bool = False, runs: Path | None = None) -> dict:
    """The network trained for `steps` (None: the zoo's) or `budget_seconds` of training, whichever ends first
    (`trees_seconds`: they are the tree's own, and the row says so), scored and timed. With `runs`, the run
    checkpoints there (NetCheckpoint) and a checkpoint found there is resumed; a signal stops it with
    train.Stopped after its checkpoint."""
    _, _, torch = sb3()
    torch.set_num_threads(1)
    budget = steps or ZOO[task][1]["n_timesteps"]
    env = make_env(task, seed)
    checkpoint, held = None, contextlib.nullcontext()
    if runs is not None:
        checkpoint = NetCheckpoint(runs / (f"{task}-net-seed{seed}-{budget}"
                                           + (f"-{budget_seconds:g}s" if budget_seconds is not None else "")))
        checkpoint.path.mkdir(parents=True, exist_ok=True)
        # held while this process trains there: a second one would delete its checkpoint files (NetCheckpoint.save)
        held = RunDir(checkpoint.path).locked("vs_nn.py's network run")
    with held:
        return _train_and_score(task, seed, budget, episodes, budget_seconds, trees_seconds, env, checkpoint)


def _train_and_score(task: str, seed: int, budget: int, episodes: int, budget_seconds: float | None,
                     trees_seconds: bool, env, checkpoint: NetCheckpoint | None) -> dict:
    """run_net's run in its held folder: resumed or made, trained, checkpointed, scored and timed."""
    _, _, torch = sb3()
    _, env_id, threshold = TASKS[task]
    algo, zoo = ZOO[task]
    progress = None
    saved = checkpoint.progress() if checkpoint is not None else None
    if saved is not None:
        # a checkpoint from before progress.json named its algorithm is taken to be the task's of today
        made_by = saved.get("algorithm", algo)
        if made_by != algo:
            fail(f"{checkpoint.path} holds a {made_by} run, but the zoo's algorithm for {task} is now {algo}; "
                 f"remove it or choose another --runs")
        model, progress = checkpoint.load(algorithm(task), env)
        print(f"{env_id} net seed {seed}: resuming {checkpoint.path} at {model.num_timesteps:,} env steps",
              file=sys.stderr, flush=True)
    else:
        model = make_model(task, seed, env)
    every = max(budget // CHECKS_PER_BUDGET, MIN_CHECK_EVERY)
    read_back = (progress or {}).get("finished", False)
    with HeldInterrupt() as interrupt:
        callback = threshold_callback(task, seed, every, budget_seconds, checkpoint, interrupt, progress)
        if not read_back:
            model.learn(total_timesteps=budget - model.num_timesteps, callback=callback,
                        reset_num_timesteps=progress is None)
    if interrupt.requested:  # in training (checkpointed there), or after its last step: checkpoint now
        if checkpoint is not None and not callback.stopped and not read_back:
            callback.save()
        raise Stopped(interrupt.signum)
    seconds = progress["training_seconds"] if read_back else callback.training_seconds()
    if checkpoint is not None and not read_back:
        callback.save(finished=True)  # the finished model stays beside its row, and its buffer goes
    returns = deterministic_returns(model, env_id, held_out_seeds(0, episodes))
    policy = model.policy
    actor = [p for name, p in policy.named_parameters()
             if "target" not in name and not name.startswith(("critic", "value_net", "mlp_extractor.value_net"))]
    observations = observations_of(env_id, TIMING_OBSERVATIONS)
    policy.set_training_mode(False)

    def forward(obs):
        with torch.no_grad():
            policy._predict(torch.as_tensor(obs[None, :]), deterministic=True)

    label = f"{algo} (net)" if budget == zoo["n_timesteps"] else f"{algo} (net, {budget:,} steps: reduced)"
    if budget_seconds is not None:
        label = f"{algo} (net, the tree's seconds)" if trees_seconds else f"{algo} (net, {budget_seconds:g} s)"
    return {**score_row(task, label, seed, returns, threshold), "budget_steps": budget,
            "budget_seconds": budget_seconds,
            "env_steps": int(model.num_timesteps), "seconds": seconds, "resumes": callback.resumes,
            "steps_to_threshold": callback.reached[0] if callback.reached else None,
            "seconds_to_threshold": callback.reached[1] if callback.reached else None,
            "params": sum(p.numel() for p in actor),
            "trained_params": sum(p.numel() for name, p in policy.named_parameters() if "target" not in name),
            "us_python": 1e6 * per_call_seconds(lambda o: model.predict(o, deterministic=True), observations,
                                                TIMING_SECONDS),
            "us_native": 1e6 * per_call_seconds(forward, observations, TIMING_SECONDS)}


# --- the tree ------------------------------------------------------------------------------------------------

def run_tree(task: str, seed: int, overrides: list[str], episodes: int, runs: Path) -> dict:
    config_path, env_id, threshold = TASKS[task]
    run_dir = runs / f"{task}-tree-seed{seed}"
    config = load_config(REPO / config_path, [f"seed={seed}", "evaluation.workers=1", *overrides])
    state = completed_run(run_dir, config, f"vs_nn.py: {{run_dir}} holds a finished run of another config than "
                          f"{config_path} with {overrides}; remove it or choose another --runs")
    last = read_metrics(run_dir)[-1]
    policy_path = run_dir / "policies" / "best.json"
    policy = Policy.load(policy_path)
    report = evaluate_policy(policy, env_id, episodes=episodes, workers=1)
    on_target = state.stop_reason == "target"
    observations = observations_of(env_id, TIMING_OBSERVATIONS)
    bench = subprocess.run([str(find_treevo_eval()), str(policy_path), "--bench", "--seconds", str(TIMING_SECONDS),
                            "--json"], capture_output=True, text=True, check=True).stdout
    return {**score_row(task, "tree", seed, report.returns, threshold), "budget_steps": None,
            "env_steps": last["env_steps"], "seconds": last["elapsed_s"],
            "steps_to_threshold": last["env_steps"] if on_target else None,
            "seconds_to_threshold": last["elapsed_s"] if on_target else None,
            "params": int(policy.tree.num_weights), "trained_params": int(policy.tree.num_weights),
            "nodes": int(policy.tree.num_nodes),
            "us_python": 1e6 * per_call_seconds(policy.act, observations, TIMING_SECONDS),
            "us_native": 1e-3 * json.loads(bench)["ns_per_activation"]}


# --- the table -----------------------------------------------------------------------------------------------

def score_row(task: str, method: str, seed: int, returns: np.ndarray, threshold: float) -> dict:
    return {"task": task, "env_id": TASKS[task][1], "method": method, "seed": seed, "episodes": len(returns),
            "mean": float(np.mean(returns)), "std": float(np.std(returns)), "min": float(np.min(returns)),
            "threshold": threshold, "share_above": float(np.mean(returns >= threshold))}


def cell(value, fmt: str, missing: str = "not reached") -> str:
    return missing if value is None else format(value, fmt)


def table(rows: list[dict], note: str) -> str:
    """The markdown page: one row per run, then per task and method the medians over seeds."""
    lines = ["# Tree against network (benchmarks/vs_nn.py)", "", note, "",
             "| task | method | seed | held-out | min | share >= threshold | env steps to threshold | "
             "seconds to threshold | env steps | seconds | params | µs/action (Python) | µs/action (native) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['env_id']} | {r['method']} | {r['seed']} | {r['mean']:.1f} ± {r['std']:.1f} | "
                     f"{r['min']:.1f} | {100 * r['share_above']:.0f} % | {cell(r['steps_to_threshold'], ',')} | "
                     f"{cell(r['seconds_to_threshold'], '.1f')} | {r['env_steps']:,} | {r['seconds']:.1f} | "
                     f"{r['params']:,} | {r['us_python']:.1f} | {r['us_native']:.2f} |")
    lines += ["", "| task | method | runs | median held-out | reached | median env steps to threshold | "
              "median seconds to threshold | params | µs/action (Python) | µs/action (native) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    groups: dict[tuple[str, str], list[dict]] = {}
    for r in rows:
        groups.setdefault((r["env_id"], r["method"]), []).append(r)
    for (env_id, method), mine in groups.items():
        reached = [r for r in mine if r["steps_to_threshold"] is not None]
        median = lambda key, rs=mine: statistics.median(r[key] for r in rs)  # noqa: E731
        lines.append(f"| {env_id} | {method} | {len(mine)} | {median('mean'):.1f} | {len(reached)}/{len(mine)} | "
                     f"{cell(median('steps_to_threshold', reached) if reached else None, ',.0f')} | "
                     f"{cell(median('seconds_to_threshold', reached) if reached else None, '.1f')} | "
                     f"{median('params'):,.0f} | {median('us_python'):.1f} | {median('us_native'):.2f} |")
    return "\n".join(lines) + "\n"


def write(rows: list[dict], out: Path, note: str) -> None:
    atomic_write_text(out.parent / f"{out.name}.md", table(rows, note))  # not with_suffix: a dot may be in a name
    atomic_write_text(out.parent / f"{out.name}.json", json.dumps(rows, indent=1) + "\n")


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tasks", nargs="+", default=["pendulum"], help=f"of {sorted(TASKS)}")
    parser.add_argument("--methods", nargs="+", default=list(METHODS), help=f"of {list(METHODS)}")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--steps", type=int, help="the network's budget in env steps instead of the zoo's")
    parser.add_argument("--net-seconds", help="also end the network's training after this many seconds of it, or "
                        "'tree': after the tree's seconds to its threshold (its whole run's if it missed), from the "
                        "tree's row for the task and seed")
    parser.add_argument("--episodes", type=int, default=100, help="held-out episodes per run")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a tree config override")
    parser.add_argument("--out", default="results/vs_nn", help="writes OUT.md and OUT.json")
    parser.add_argument("--replace", action="store_true", help="run the given tasks, methods and seeds again even "
                        "where OUT holds their rows, and replace those (a tree's after its config changed: give a "
                        "fresh --runs too, or its finished run is read back)")
    parser.add_argument("--runs", default="runs/vs_nn", help="the run folders: the tree's (RUNS/TASK-tree-seedS) and "
                        "the network's checkpoints (RUNS/TASK-net-seedS-BUDGET), which the same command resumes")
    args = parser.parse_args(argv)
    for name, given, allowed in (("--tasks", args.tasks, TASKS), ("--methods", args.methods, METHODS)):
        unknown = [x for x in given if x not in allowed]
        if unknown:
            fail(f"{name}: unknown {unknown}, expected some of {sorted(allowed)}")
    if args.steps is not None and args.steps < 1:
        fail(f"--steps: expected a positive number of env steps, got {args.steps}")
    if args.episodes < 1:
        fail(f"--episodes: expected at least 1, got {args.episodes}")
    if args.net_seconds not in (None, "tree"):
        try:
            seconds = float(args.net_seconds)
        except ValueError:
            seconds = math.nan
        if not seconds > 0 or math.isinf(seconds):
            fail(f"--net-seconds: expected a positive number of seconds or 'tree', got {args.net_seconds!r}")
        args.net_seconds = seconds
    return args


def net_seconds(args: argparse.Namespace, rows: list[dict], task: str, seed: int, saved: Path) -> float | None:
    """The network's training seconds for a task and seed: --net-seconds's, or the tree's from its row."""
    if args.net_seconds != "tree":
        return args.net_seconds  # None, or the seconds parse read
    tree = [r for r in rows if r["task"] == task and r["method"] == "tree" and r["seed"] == seed
            and r["episodes"] == args.episodes]
    if not tree:
        fail(f"--net-seconds tree: {saved} has no tree row for {task} seed {seed}; run --methods tree net")
    return tree[-1]["seconds_to_threshold"] or tree[-1]["seconds"]


def finished(row: dict, task: str, method: str, seed: int, args: argparse.Namespace, seconds: float | None) -> bool:
    """Whether `row` is this run's, done before: a tree's for the task and seed, or a network's at its budget."""
    if (row["task"], row["seed"], row["episodes"], row["method"] == "tree") != (task, seed, args.episodes,
                                                                                method == "tree"):
        return False
    return method == "tree" or (row["budget_steps"] == (args.steps or ZOO[task][1]["n_timesteps"])
                                and row.get("budget_seconds") == seconds)


def saved_rows(saved: Path) -> list[dict]:
    return json.loads(saved.read_text()) if saved.exists() else []


def main(argv: list[str] | None = None) -> None:
    args = parse(argv)
    out = Path(args.out)
    if "net" in args.methods:
        sb3()  # say at once, not after the first tree run, that the extra is missing
    saved = out.parent / f"{out.name}.json"
    rows = saved_rows(saved)
    note = (f"{platform.node()}, {platform.machine()}, {os.cpu_count()} cores; one thread per run; held-out: "
            f"{args.episodes} episodes on treevo's held-out seeds; the network's budget is the zoo's where its row does "
            f"not say reduced or give seconds.")
    # the tree first where the network's seconds are the tree's
    methods = sorted(args.methods, key=lambda m: m != "tree") if args.net_seconds == "tree" else args.methods
    for task in args.tasks:
        for method in methods:
            for seed in args.seeds:
                seconds = None if method == "tree" else net_seconds(args, rows, task, seed, saved)
                if not args.replace and any(finished(r, task, method, seed, args, seconds) for r in rows):
                    continue
                try:
                    row = (run_net(task, seed, args.steps, args.episodes, seconds, args.net_seconds == "tree",
                                   Path(args.runs))
                           if method == "net" else run_tree(task, seed, args.set, args.episodes, Path(args.runs)))
                except Stopped as stop:
                    print(f"vs_nn.py: stopped by {stop}, {task} {method} seed {seed}; the same command resumes it "
                          f"from its last checkpoint in {args.runs}", file=sys.stderr)
                    sys.exit(128 + stop.signum)
                # Read again before writing: another run of this benchmark on the same OUT (a network's takes
                # hours) keeps the rows it wrote meanwhile; this run's own row, if there (--replace), gives way.
                rows = [r for r in saved_rows(saved) if not finished(r, task, method, seed, args, seconds)] + [row]
                write(rows, out, note)
                print(f"{row['env_id']} {row['method']} seed {seed}: {row['mean']:.1f} ± {row['std']:.1f}, "
                      f"threshold at {row['steps_to_threshold']} steps, {row['params']} params, "
                      f"{row['us_python']:.1f} / {row['us_native']:.2f} µs per action", flush=True)
    write(saved_rows(saved), out, note)


if __name__ == "__main__":
    main()
