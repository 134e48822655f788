"""Offscreen rendering of the MuJoCo scenes (OSMesa, on the CPU)::

    import vamm.sim, vamm.render
    sim = vamm.sim.load("door")
    renderer = vamm.render.Renderer(sim, width=640, height=480)
    renderer.set_state(sim)                       # a copy: rendering never writes the simulation
    image = renderer.render(vamm.render.Camera(distance=3.5, azimuth=215, elevation=-25))
    # (480, 640, 3) uint8, rows top-down

The renderer has its own copy of the state, so joints can also be set one by one
(``renderer.set_joint("door_hinge", 0.3)``), which is how vamm.experiments.video replays a trial's log.
"""

try:
    from ._core import _render as _native
except ImportError as error:  # the extension was built without MuJoCo or without OSMesa
    raise ImportError("vamm was built without offscreen rendering (needs MuJoCo and OSMesa, "
                      "Debian libosmesa6-dev; CMake option VAMM_SIM_RENDER)") from error

from ._core._render import Camera, Renderer  # noqa: F401

__all__ = ["Camera", "Renderer"]
