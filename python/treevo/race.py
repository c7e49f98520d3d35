"""A race of tree sizes by successive halving (config [race]): the size searched like a hyperparameter.

Each size in `race.sizes` is a contestant: the config as it is with `tree.nodes` set to that size, in its own
run folder (RUN/sizes/nodes-N). Rung by rung every contestant still in the race trains to the same env-step
budget of its own (`race.first_env_steps`, then `race.factor` times more each rung), best first, and the best
1/`race.eta` by best fitness so far go on; the last one left trains to the end of the race's budget (with
`race.eta = 1` every size goes on: a round robin at doubling budgets, which no unlucky ranking can end). A run
paused at a budget and resumed with a larger one continues exactly, so a contestant's run is the one it would
have been unpaused, apart from the confirmation a pause may play. The first contestant to reach the target wins.

The race's budgets (`budget.env_steps`, `seconds`, `evaluations`) are totals over its contestants, so a race
is compared with one run at the same budget. The race folder holds its config, `race.json` (every play, rewritten
after each), the best contestant's best policy in policies/best.json, and metrics.jsonl: the contestants' rows in
the order they were played, counted in the race's totals, so `treevo plot` draws the race. Resuming replays the
plays race.json holds without training (its decisions stand), then goes on.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from .atomic import atomic_write_bytes, atomic_write_text
from .config import Config, dump_config
from .progress import Progress
from .rundir import CHECKPOINT, CONFIG, METRICS, RACE, SIZES, RunDir, read_metrics
from .train import HeldInterrupt, Stopped, Summary, Trainer

_TOTALS = {"env_steps": "env_steps", "evaluations": "evaluations", "elapsed_s": "seconds"}  # Summary: budget key
_PAUSED = tuple(_TOTALS.values())  # stops at a budget, which a larger one continues


@dataclass
class Contestant:
    nodes: int
    summary: Summary | None = None  # after its latest play
    rows_played: int = 0  # of its metrics rows, those in the race's metrics

    @property
    def score(self) -> float:
        return -math.inf if self.summary is None else self.summary.best

    def spent(self, key: str) -> float:
        return 0 if self.summary is None else getattr(self.summary, key)


class Race:
    def __init__(self, config: Config, run_dir: Path, progress: Progress) -> None:
        self.config, self.run_dir, self.progress = config, Path(run_dir), progress
        self.contestants = [Contestant(n) for n in config.race.sizes]
        self.plays: list[dict[str, Any]] = []
        self.rows: list[dict[str, Any]] = []
        saved = self.run_dir / RACE
        self.saved = json.loads(saved.read_text())["plays"] if saved.exists() else []

    def folder(self, c: Contestant) -> Path:
        return self.run_dir / SIZES / f"nodes-{c.nodes}"

    def remaining(self, key: str) -> float:
        """What is left of the race's budget on `key` (a Summary field) over all contestants (inf: no limit)."""
        total = getattr(self.config.budget, _TOTALS[key])
        return math.inf if not total else total - sum(c.spent(key) for c in self.contestants)

    def contestant_config(self, c: Contestant, env_steps: float) -> Config:
        """The config `c` trains with to `env_steps` of its own: its size, and the race's budgets left (0: none)."""
        caps = {key: c.spent(key) + self.remaining(key) for key in _TOTALS}
        caps["env_steps"] = min(caps["env_steps"], env_steps)
        budget = {_TOTALS[k]: 0 if v == math.inf else v if k == "elapsed_s" else math.ceil(v) for k, v in caps.items()}
        return self.config.replace(tree=self.config.tree.replace(nodes=c.nodes), race=self.config.race.replace(sizes=()),
                                   budget=self.config.budget.replace(**budget))

    def play(self, c: Contestant, env_steps: float) -> Summary:
        """Train `c` to `env_steps` of its own (inf: to the end of the race's budgets), or replay that play."""
        rung = None if env_steps == math.inf else int(env_steps)
        if len(self.plays) < len(self.saved):  # resumed: this play happened, and its result stands
            saved = self.saved[len(self.plays)]
            if (saved["nodes"], saved["rung"]) != (c.nodes, rung):
                raise ValueError(f"{self.run_dir / RACE}: play {len(self.plays)} was {saved['nodes']} nodes to "
                                 f"{saved['rung']}, expected {c.nodes} nodes to {rung}: a race of another config")
            c.summary = Summary(self.folder(c), **saved["summary"])
            rows = read_metrics(self.folder(c))[c.rows_played:saved["rows_played"]]
        else:
            folder = self.folder(c)
            folder.mkdir(parents=True, exist_ok=True)
            resume = (folder / CHECKPOINT).exists()
            if not resume:  # stopped before its first checkpoint: it starts again, in a clean folder
                RunDir(folder).clear()
            trainer = Trainer(self.contestant_config(c, env_steps), folder, resume=resume, progress=self.progress)
            c.summary = trainer.run_loop()
            rows = read_metrics(folder)[c.rows_played:]
        self._record(c, rung, rows)
        return c.summary

    def _record(self, c: Contestant, rung: int | None, rows: list[dict[str, Any]]) -> None:
        """The play into the race's metrics, race.json and best policy, each rewritten whole and atomically."""
        others = [o for o in self.contestants if o is not c]
        before = {key: sum(o.spent(key) for o in others) for key in _TOTALS}
        before["generation"] = sum(o.spent("generations") for o in others)  # the race's generations, in play order
        self.rows += [r | {key: r[key] + before[key] for key in before} | {"contestant": c.nodes} for r in rows]
        c.rows_played += len(rows)
        s = c.summary
        assert s is not None
        self.plays.append({"nodes": c.nodes, "rung": rung, "rows_played": c.rows_played,
                           "summary": {k: v for k, v in asdict(s).items() if k != "run_dir"}})
        self.progress.note(f"race: {c.nodes} nodes to {s.env_steps:,} env steps of its own ({s.stop_reason}), "
                           f"best {s.best:.2f}")
        atomic_write_text(self.run_dir / METRICS, "".join(json.dumps(r) + "\n" for r in self.rows))
        atomic_write_text(self.run_dir / RACE, json.dumps({"sizes": list(self.config.race.sizes),
                                                           "plays": self.plays}, indent=1) + "\n")
        run, best = RunDir(self.run_dir), max(self.contestants, key=lambda o: o.score)
        source = RunDir(self.folder(best)).best_policy
        if source.exists():
            run.policies.mkdir(exist_ok=True)
            atomic_write_bytes(run.best_policy, source.read_bytes())

    def run(self) -> Summary:
        with HeldInterrupt() as held:  # a signal between two plays stops the race once the first is recorded
            return self._run(held)

    def _run(self, held: HeldInterrupt) -> Summary:
        race, text, written = self.config.race, dump_config(self.config), self.run_dir / CONFIG
        if not written.exists() or written.read_text().partition("\n")[2] != text:  # a replay keeps who made it
            RunDir(self.run_dir).write_config(text)
        alive, rung = list(self.contestants), float(race.first_env_steps)
        while True:
            last = len(alive) == 1
            for c in sorted(alive, key=lambda o: -o.score):  # stable: ties keep race.sizes' order
                reached = self.play(c, math.inf if last else rung).stop_reason == "target"
                if held.requested:
                    raise Stopped(held.signum)  # type: ignore[arg-type]
                if reached:
                    return self.summary("target", c)
                if spent := next((_TOTALS[k] for k in _TOTALS if self.remaining(k) <= 0), None):
                    return self.summary(spent)
            if last:
                return self.summary(alive[0].summary.stop_reason)  # type: ignore[union-attr]
            ahead = sorted(alive, key=lambda o: -o.score)[:max(1, math.ceil(len(alive) / race.eta))]
            alive = [c for c in ahead if c.summary.stop_reason in _PAUSED] or ahead[:1]  # type: ignore[union-attr]
            rung *= race.factor

    def summary(self, stop_reason: str, winner: Contestant | None = None) -> Summary:
        played = [c for c in self.contestants if c.summary is not None]
        best = winner or max(played, key=lambda c: c.score)
        total = {key: sum(c.spent(key) for c in played) for key in (*_TOTALS, "generations")}
        return Summary(self.run_dir, stop_reason, int(total["generations"]), int(total["evaluations"]),
                       int(total["env_steps"]), total["elapsed_s"], best.score, best.summary.nodes)  # type: ignore


def run_race(config: Config, run_dir: Path, progress: Progress | None = None) -> Summary:
    """Race `config.race.sizes` into `run_dir`: a new folder, or one a race of this config was interrupted in
    (its plays are replayed from race.json and its contestants resume where their checkpoints left them)."""
    return Race(config, run_dir, progress or Progress(quiet=True)).run()
