"""vamm: variable admittance control and prioritized redundancy resolution for mobile manipulators.

The numerical core is the C++ header-only library; this package exposes it through ``vamm._core``.
Quaternions are ``[w, x, y, z]``; twists and wrenches ``[linear; angular]`` in world axes.
"""

from ._core import *  # noqa: F401,F403
from ._core import __version__  # noqa: F401
from . import checked  # noqa: F401
