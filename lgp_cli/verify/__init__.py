"""`lgp verify`: an independent check of a written plan from its trajectory and its scene alone.

It reads plan.json (schema-checked), rebuilds every frame's motion from the recorded joint values and
object poses, and measures each physical and geometric requirement with its own finite differences
and signed distances (sharing only the kinematics and geometry layer with the optimizer): joint
limits, the start configuration, stable/resting/flying/sliding modes, attached pieces (from the scene
and the skeleton's attach/break actions), hits, keyframe contacts and collisions between and at
slices. See `report.KINDS` for the kinds and units.
"""

from .errors import VerifyError
from .plan_file import PlanData, read_plan
from .report import KINDS, Finding, Report
from .run import DEFAULT_SUBSTEPS, DEFAULT_TOLERANCE, load_world, verify_file, verify_plan

__all__ = ["DEFAULT_SUBSTEPS", "DEFAULT_TOLERANCE", "KINDS", "Finding", "PlanData", "Report", "VerifyError",
           "load_world", "read_plan", "verify_file", "verify_plan"]
