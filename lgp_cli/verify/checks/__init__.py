"""The checks of `lgp verify`, one module each, as a plain registry: name -> function(Context) that
yields Findings (and Unchecked notes). Run in this order; the report orders kinds by `report.KINDS`."""

from __future__ import annotations

from collections.abc import Callable, Iterable

from ..context import Context
from ..report import Finding, Unchecked
from .attach import check_attach
from .collisions import check_collisions
from .coverage import check_coverage
from .events import check_above, check_inside, check_touch
from .flight import check_flight
from .impulse import check_impulse
from .limits import check_joint_limits
from .rest import check_rest
from .slide import check_slide
from .stable import check_stable
from .start import check_start

Check = Callable[[Context], Iterable[Finding | Unchecked]]

CHECKS: dict[str, Check] = {
    "coverage": check_coverage,
    "joint limits": check_joint_limits,
    "start": check_start,
    "stable": check_stable,
    "attach": check_attach,
    "rest": check_rest,
    "flight": check_flight,
    "slide": check_slide,
    "impulse": check_impulse,
    "touch": check_touch,
    "inside": check_inside,
    "above": check_above,
    "collision": check_collisions,
}

__all__ = ["CHECKS", "Check"]
