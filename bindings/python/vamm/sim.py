"""MuJoCo 2.2 simulation of the mecanum WMM with the Kinova Gen3, the default door or valve and box obstacles.

Script a scene step by step::

    import vamm.sim
    sim = vamm.sim.load("door")                 # or "hand_guiding", "valve", or a path to an MJCF file
    sim.command(v)                              # v = [4 wheel speeds; 7 arm joint velocities]
    sim.step()                                  # one control period (1 ms)
    sim.q, sim.tool_pose, sim.measurement.estimated_wrench, sim.door_angle

Conventions are the library's: q = [x, y, theta, q1..q7]; quaternions [w, x, y, z]; wrenches
[f; tau] that the environment exerts on the robot at the tool point, world axes.
"""

import pathlib

import numpy as np

from . import _core

try:
    from ._core import _sim as _native
except ImportError as error:  # the extension was built without MuJoCo
    raise ImportError("vamm was built without the MuJoCo harness (libmujoco-dev 2.2 not found)") from error

from ._core._sim import *  # noqa: F401,F403
from ._core._sim import (  # noqa: F401
    DivergenceError,
    SceneSpec,
    Simulation,
    SimulationError,
    SimulationOptions,
)

__all__ = [name for name in dir(_native) if not name.startswith("_")] + ["load", "models_dir", "hold_reference"]


def models_dir() -> str:
    """The MJCF models shipped with the package (next to this file), else the compiled-in source tree."""
    packaged = pathlib.Path(__file__).resolve().parent / "models"
    if (packaged / "wmm.xml").is_file():
        return str(packaged)
    return _native.default_models_dir()


def load(scene="door", options=None, **option_fields) -> Simulation:
    """A Simulation of a named scene ("door", "hand_guiding", "valve"), a SceneSpec, or an MJCF file path.

    ``options`` is a SimulationOptions (default: the stated model errors and sensor noise); keyword
    arguments set its fields, e.g. ``load("door", seed=3)``. ``options="ideal"`` selects
    SimulationOptions.ideal().
    """
    if options is None:
        options = SimulationOptions()
    elif options == "ideal":
        options = SimulationOptions.ideal()
    for field, value in option_fields.items():
        if not hasattr(options, field):
            raise ValueError(f"SimulationOptions has no field {field!r}")
        setattr(options, field, value)
    if not options.models_dir:
        options.models_dir = models_dir()
    if isinstance(scene, SceneSpec):
        return Simulation(scene, options)
    named = {"door": SceneSpec.door_opening, "hand_guiding": SceneSpec.hand_guiding,
             "valve": SceneSpec.valve_turning}
    if scene in named:
        return Simulation(named[scene](), options)
    path = pathlib.Path(scene)
    if not path.is_file():
        raise ValueError(f"unknown scene {scene!r}: use 'door', 'hand_guiding', 'valve', a SceneSpec or an MJCF file")
    return Simulation(str(path), options)


def hold_reference(sim: Simulation, duration: float) -> dict:
    """References that hold the present tool pose and base position for ``duration`` seconds, as the
    keyword arguments of run_trial (one row per control period)."""
    rows = int(round(duration / sim.control_period))
    position, quaternion = sim.tool_pose
    return {
        "ee_pose": np.tile(np.concatenate([position, quaternion]), (rows, 1)),
        "ee_twist": np.zeros((rows, 6)),
        "base": np.tile(sim.q[:2], (rows, 1)),
        "base_rate": np.zeros((rows, 2)),
    }


del _core
