"""The verifier's error type: a plan file that cannot be read or does not fit its scene (exit status 2)."""

from __future__ import annotations

from ..errors import LgpError


class VerifyError(LgpError):
    """Unreadable plan: bad JSON, a schema violation, a missing scene, names the scene does not know."""
