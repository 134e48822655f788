"""The paper's Sec. 4 experiments in the MuJoCo harness: ``estimation`` (Table 3, Figs. 7-8),
``tracking`` (Table 1, Figs. 3-5), ``hand-guiding`` (Table 4, Figs. 9-11) and ``door`` (Table 5,
Figs. 13-15), and beyond the paper ``valve`` (a handwheel turned a quarter turn under the three laws).
Each writes ``<out>/<name>.json``, per-trial logs (NPZ) and PNG figures, and returns its summary.
Trials run through any ``concurrent.futures.Executor`` (a process pool by default); the same seed gives
the same results whatever the executor. Parameters: ``config.py`` next to this file.

    from vamm.experiments import run, run_door_sweep
    summary = run("door", "results", trials=4, seed=1, executor=my_cluster_executor)
    sweep = run_door_sweep("sweep", range(10), trials=4)  # sweep/seed0 ... seed9, sweep/door_sweep.json
"""

import pathlib

from . import common

NAMES = ["estimation", "tracking", "hand-guiding", "door", "valve"]


def _module(name):
    from . import door, estimation, hand_guiding, tracking, valve

    return {"estimation": estimation, "tracking": tracking, "hand-guiding": hand_guiding, "door": door,
            "valve": valve}[name]


def default_trials(name, config):
    section = config[name.replace("-", "_")]
    return section.get("trials_per_scenario", section.get("trials", 1))


def run(name, out, trials=None, seed=1, executor=None, jobs=None, config=None, duration_s=None,
        progress=True):
    """Run one experiment; returns its summary (the content of its JSON file)."""
    if name not in NAMES:
        raise ValueError(f"unknown experiment {name!r}: one of {', '.join(NAMES)}")
    config = config or common.load_config()
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    trials = trials or default_trials(name, config)
    return _module(name).run(config, out, trials, seed, executor=executor, jobs=jobs, duration_s=duration_s,
                             progress=progress)


def run_door_sweep(out, seeds, trials=None, executor=None, jobs=None, config=None, progress=True):
    """The door experiment once per seed, each into ``<out>/seed<S>`` exactly as a single run there, then
    statistics over their single trials (``door.sweep_summary``) into ``<out>/door_sweep.json``."""
    from . import door

    out = pathlib.Path(out)
    seeds = list(seeds)
    if not seeds:
        raise ValueError("a door sweep needs at least one seed")
    summaries = {seed: run("door", out / f"seed{seed}", trials=trials, seed=seed, executor=executor, jobs=jobs,
                           config=config, progress=progress) for seed in seeds}
    sweep = door.sweep_summary(summaries)
    common.write_json(out / "door_sweep.json", sweep)
    return sweep


def parse_seeds(text):
    """'0-9' (inclusive), '1,4,7' or a mix ('0-2,5') as a list of ints; ValueError naming the text."""
    seeds = []
    for part in text.split(","):
        first, _, last = part.strip().partition("-")
        try:
            span = range(int(first), int(last or first) + 1)
        except ValueError:
            raise ValueError(f"seeds {text!r}: expected a list such as '0-9' or '1,4,7'") from None
        if not span:
            raise ValueError(f"seeds {text!r}: the range {part.strip()!r} is empty")
        seeds.extend(span)
    return seeds


def table(name, summary):
    """The markdown table of an experiment's summary beside the paper's numbers."""
    return _module(name).table(summary)
