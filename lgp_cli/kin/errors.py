"""The kinematics layer's error type (a subclass of the project's root error)."""

from __future__ import annotations

from ..errors import LgpError


class KinError(LgpError):
    """A frame tree that cannot be built or switched: unknown frames, loops, unsupported joints."""
