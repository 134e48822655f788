"""python -m vamm.experiments NAME --out DIR [--trials N] [--seed S | --seeds LIST] [--jobs J] [--demo]
[--config FILE] [--video]"""

import argparse
import sys
import time

from . import NAMES, parse_seeds, run, run_door_sweep, table
from .common import load_config


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m vamm.experiments",
                                     description="Rerun the paper's Sec. 4 experiments in simulation.")
    parser.add_argument("name", choices=NAMES + ["all"])
    parser.add_argument("--out", required=True, help="directory for the JSON, logs and figures")
    parser.add_argument("--trials", type=int, default=None, help="trials (per scenario); default: config")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--seeds", default=None,
                        help="door only: run once per seed (e.g. 0-9 or 1,4,7) into DIR/seed<S>, and write "
                             "statistics over their single trials to DIR/door_sweep.json")
    parser.add_argument("--jobs", type=int, default=None, help="worker processes (default: CPU count)")
    parser.add_argument("--duration", type=float, default=None,
                        help="shorter trials for a quick check (s); default: the paper's lengths")
    parser.add_argument("--demo", action="store_true", help="one trial per scenario, brief output")
    parser.add_argument("--config", default=None, help="TOML file overriding parameters of config.py")
    parser.add_argument("--video", action="store_true",
                        help="also render a GIF of the first trial and a strip of snapshots (door, tracking, "
                             "hand-guiding) into DIR/video, replayed from the trial logs")
    args = parser.parse_args(argv)
    config = load_config(args.config)
    if args.seeds is not None:
        return sweep(args, config, parser)
    names = NAMES if args.name == "all" else [args.name]
    trials = 1 if args.demo else args.trials
    for name in names:
        start = time.monotonic()
        summary = run(name, args.out, trials=trials, seed=args.seed, jobs=args.jobs, duration_s=args.duration,
                      config=config)
        print(f"\n## {name} ({time.monotonic() - start:.0f} s wall; results in {args.out})\n")
        print(table(name, summary))
        if args.video and name != "estimation":
            from .video import make_video

            start = time.monotonic()
            gif, strip, frames = make_video(name, args.out, config=config)
            print(f"\nvideo: {gif} ({frames} frames), snapshots: {strip} ({time.monotonic() - start:.0f} s)")
        if args.demo and name == "door":
            rates = [summary[s]["success_rate"] for s in ("scenario1", "scenario2", "scenario3", "scenario1_fixed")]
            if min(rates) < 1.0:
                print("\ndemo: a door trial failed")
                return 1
    return 0


def sweep(args, config, parser):
    if args.name != "door" or args.demo or args.video or args.duration is not None:
        parser.error("--seeds runs the door experiment only, without --demo, --video or --duration")
    try:
        seeds = parse_seeds(args.seeds)
    except ValueError as error:
        parser.error(str(error))
    from . import door

    start = time.monotonic()
    summary = run_door_sweep(args.out, seeds, trials=args.trials, jobs=args.jobs, config=config)
    print(f"\n## door over seeds {args.seeds} ({time.monotonic() - start:.0f} s wall; results in {args.out})\n")
    print(door.sweep_table(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
