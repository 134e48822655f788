#!/usr/bin/env python3
"""Regenerates the README performance table from the results files of `make bench`.

Reads <results>/vamm_benchmarks.json (portable release flags) and, when present,
vamm_benchmarks_native.json (-march=native), python.json (bench_python.py) and door_trial.json (vamm_sim_closed_loop:
the controller in the loop of the door scene); prints a Markdown table and writes it to <results>/performance_table.md.
"""
import argparse
import json
import pathlib
import sys

COMMAND = "make bench"
TARGET_CONTROLLER_US = 1.5
TARGET_KDL_RATIO = 5.0
TARGET_PYTHON_RATIO = 10.0
TARGET_REAL_TIME_FACTOR = 20.0


def load(path):
    return json.loads(path.read_text()) if path.exists() else None


def medians(results):
    """Median time (ns, CPU) and allocation counts per case from a Google Benchmark JSON file."""
    cases = {}
    if results is None:
        return cases
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    for run in results["benchmarks"]:
        single = run.get("run_type") == "iteration" and run.get("repetitions", 1) in (0, 1)
        if run.get("aggregate_name") != "median" and not single:
            continue
        name = run["run_name"]
        cases[name] = {
            "ns": run["cpu_time"] * scale[run["time_unit"]],
            "real_ns": run["real_time"] * scale[run["time_unit"]],
            "allocs": run.get("allocs", float("nan")),
            "role": run.get("label", ""),
        }
    return cases


def format_time(ns):
    return f"{ns:.1f} ns" if ns < 1000 else f"{ns / 1000:.2f} us"


def table(results_dir):
    portable_json = load(results_dir / "vamm_benchmarks.json")
    if portable_json is None:
        sys.exit(f"no {results_dir / 'vamm_benchmarks.json'}: run `{COMMAND}` first")
    portable = medians(portable_json)
    native = medians(load(results_dir / "vamm_benchmarks_native.json"))
    context = portable_json["context"]
    lines = [
        "| case | who | median (portable) | median (-march=native) | heap allocations / call |",
        "|---|---|---|---|---|",
    ]
    for name, case in portable.items():
        if case["role"] == "negative control" or name.startswith("BM_AllocationControl/none"):
            continue
        native_time = format_time(native[name]["ns"]) if name in native else "-"
        lines.append(
            f"| `{name}` | {case['role']} | {format_time(case['ns'])} | {native_time} | {case['allocs']:g} |"
        )
    notes = []
    controller = portable.get("BM_ControllerStep/wmm")
    kdl = portable.get("BM_KdlPinvNso/wmm")
    if controller:
        notes.append(
            f"full 1 kHz cycle `BM_ControllerStep/wmm`: {format_time(controller['ns'])} "
            f"(target <= {TARGET_CONTROLLER_US} us)"
        )
    if controller and kdl:
        notes.append(
            f"KDL `ChainIkSolverVel_pinv_nso` / our full cycle: {kdl['ns'] / controller['ns']:.1f}x "
            f"(target >= {TARGET_KDL_RATIO}x)"
        )
    python = load(results_dir / "python.json")
    if python:
        notes.append(
            f"one controller step from Python: bindings {python['binding_us']:.2f} us, plain numpy "
            f"{python['numpy_us']:.1f} us, ratio {python['ratio']:.1f}x (target >= {TARGET_PYTHON_RATIO}x)"
        )
    door = load(results_dir / "door_trial.json")
    if door:
        notes.append(
            f"controller in the loop of the MuJoCo door scene ({door['simulated_s']:.0f} s simulated): "
            f"{door['real_time_factor']:.1f}x real time (target >= {TARGET_REAL_TIME_FACTOR}x)"
        )
    machine = (
        f"Machine: {context.get('cpu_model', '?')}, {context['num_cpus']} cores at "
        f"{context['mhz_per_cpu']} MHz; {context.get('compiler', '?')}, flags `{context.get('cxx_flags', '?')}`; "
        f"{context['date'][:10]}, load average {context['load_avg'][0]:.1f} while measuring. Medians of CPU time "
        f"over the repetitions (wall time is the larger under load); command: `{COMMAND}`."
    )
    return "\n".join(lines + [""] + [f"- {note}" for note in notes] + ["", machine]) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results", nargs="?", default=pathlib.Path(__file__).parent / "results", type=pathlib.Path)
    arguments = parser.parse_args()
    text = table(arguments.results)
    (arguments.results / "performance_table.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
