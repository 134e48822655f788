"""Checked mode: turn the hot path's returned status into an exception.

Every step API (admittance ``step``, ``Controller.step``, ``TaskStack.push``, ``prioritized_velocity``,
``DoorSequencer.update`` and ``plan``, the wrench estimator) reports bad input by returning a status
(``vamm.Status`` or ``vamm.PlanStatus``, or an object with a ``status`` field) while commanding zero and
leaving its state untouched, exactly as the C++ core does. That is the right contract inside a control
loop, where an exception would stop the robot's software mid-cycle. Scripts, notebooks and tests that
would rather stop at the first bad cycle wrap the call::

    from vamm.checked import checked
    checked(controller.step(q, f_ext, p, quat, twist, x_b, xdot_b, dt))   # raises VammError unless OK

or call through :func:`call` to have the function's name in the message. :class:`VammError` is a
``ValueError`` (like the configuration errors the constructors raise) and keeps the status.
"""

import types

__all__ = ["VammError", "checked", "call"]


class VammError(ValueError):
    """A step API returned a status other than OK. ``status`` holds it, ``what`` names the call."""

    def __init__(self, status, what=""):
        self.status = status
        self.what = what
        prefix = f"{what}: " if what else ""
        super().__init__(f"vamm: {prefix}{_describe(status)}")


def _status_of(result):
    # A result object (e.g. PrioritizedVelocity) carries its status; a bare status is its own.
    return getattr(result, "status", result)


def _is_ok(status):
    name = getattr(status, "name", None)
    if name is None:
        raise TypeError(f"not a vamm status: {status!r}")
    return name == "OK"


def _describe(status):
    # str() of the bound enums is the C++ to_string() text ("non-finite input"); fall back to the name.
    text = str(status)
    name = getattr(status, "name", text)
    return text if text and not text.startswith(type(status).__name__) else name.lower().replace("_", " ")


def checked(result, what=""):
    """Returns ``result`` when its status is OK, raises :class:`VammError` otherwise."""
    status = _status_of(result)
    if not _is_ok(status):
        raise VammError(status, what)
    return result


def call(function, *args, **kwargs):
    """Calls ``function(*args, **kwargs)`` and checks its result, naming the function on failure."""
    what = getattr(function, "__name__", repr(function))
    owner = getattr(function, "__self__", None)
    if owner is not None and not isinstance(owner, types.ModuleType):
        what = f"{type(owner).__name__}.{what}"
    return checked(function(*args, **kwargs), what)
