"""`make demo`: the door-opening simulation on its default scene when it is available, with its video
(GIF) and the snapshot strip at the phase boundaries A-E in <out>/video when the build renders;
otherwise the most complete example there is (and it says so)."""

import argparse
import importlib.util
import pathlib
import runpy
import sys

HERE = pathlib.Path(__file__).resolve().parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="build/demo")
    args = parser.parse_args()

    if importlib.util.find_spec("vamm.experiments") is not None:
        from vamm.experiments.__main__ import main as experiments_main

        arguments = ["door", "--out", args.out, "--trials", "1", "--demo"]
        try:
            import vamm.render  # noqa: F401
        except ImportError as error:
            print(f"demo: no video ({error})")
        else:
            arguments.append("--video")
        return experiments_main(arguments)

    examples = sorted(p for p in HERE.glob("[0-9][0-9]_*.py"))
    if not examples:
        print("demo: no simulation and no example exist yet; nothing to run")
        return 1
    latest = examples[-1]
    print(f"demo: the door simulation does not exist yet; running the most complete example, {latest.name}")
    sys.argv = [str(latest)]
    runpy.run_path(str(latest), run_name="__main__")
    return 0


if __name__ == "__main__":
    sys.exit(main())
