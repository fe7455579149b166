"""The `robot NAME { urdf='...' X=<T ...> }` statement: a URDF read through yourdfpy, written out
as ordinary `body`/`joint`/`shape` statements that the scene reader then treats like any others.

Expanding to text keeps one code path for robots and hand-written scenes, and lets scene files
refer to robot links by name (`shape baxterR (right_gripper) {...}`) and edit robot joints
(`Edit right_s0 { q=.08 }`).
"""

from __future__ import annotations

import os
import sys
import sysconfig
from pathlib import Path

from ..errors import LangError
from .graph import Angle, FileToken, Graph, Node
from .parse import Expansion
from .transform import Pose, format_transform, parse_transform


def package_roots() -> list[Path]:
    """Where `package://NAME/...` may live: $LGP_PACKAGE_PATH, then the cmeel share folders."""
    roots = [Path(p) for p in os.environ.get("LGP_PACKAGE_PATH", "").split(os.pathsep) if p]
    sites = [sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"], *sys.path]
    for site in dict.fromkeys(sites):
        share = Path(site) / "cmeel.prefix" / "share"
        if share.is_dir():
            roots.append(share)
    return roots


def resolve_package_url(url: str) -> Path:
    """A filesystem path for `package://NAME/rest` or a plain path."""
    if not url.startswith("package://"):
        return Path(url)
    rest = url[len("package://"):]
    for root in package_roots():
        candidate = root / rest
        if candidate.exists():
            return candidate
    raise FileNotFoundError(f"cannot find {url} (searched {', '.join(map(str, package_roots())) or 'nothing'};"
                            " install the package or set LGP_PACKAGE_PATH)")


def _num(values) -> str:
    return "[" + " ".join(repr(float(v)) for v in values) + "]"


def _origin(matrix) -> Pose:
    """A 4x4 homogeneous matrix as a Pose."""
    import numpy as np
    from scipy.spatial.transform import Rotation

    m = np.asarray(matrix, dtype=float)
    x, y, z, w = Rotation.from_matrix(m[:3, :3]).as_quat()
    return Pose((float(m[0, 3]), float(m[1, 3]), float(m[2, 3])), (float(w), float(x), float(y), float(z)))


def _geometry(geometry, urdf_dir: Path) -> tuple[str, str] | None:
    """(shape type, attribute text) of a URDF geometry, or None when it has no usable geometry."""
    if geometry.box is not None:
        return "box", f"size={_num(geometry.box.size)}"
    if geometry.cylinder is not None:
        return "cylinder", f"size={_num([geometry.cylinder.length, geometry.cylinder.radius])}"
    if geometry.sphere is not None:
        return "sphere", f"size={_num([geometry.sphere.radius])}"
    if geometry.mesh is not None:
        name = geometry.mesh.filename
        try:
            path = resolve_package_url(name) if name.startswith("package://") else (urdf_dir / name)
        except FileNotFoundError:
            return None
        scale = geometry.mesh.scale
        extra = f" meshscale={_num(scale if hasattr(scale, '__len__') else [scale] * 3)}" if scale is not None else ""
        return "mesh", f"mesh='{path}'{extra}"
    return None


def expand_robot(node: Node) -> Expansion:
    """The `.g` text for a `robot` statement (see module docstring)."""
    import yourdfpy

    if not isinstance(node.value, Graph) or len(node.keys) != 2:
        raise LangError("a robot statement reads: robot NAME { urdf='package://...' X=<T ...> }", node.pos)
    name = node.keys[1]
    attrs = node.value
    url_value = attrs.get("urdf")
    if isinstance(url_value, FileToken):
        url = url_value.path if url_value.path.startswith("package://") else url_value.resolved()
    elif isinstance(url_value, str):
        url = url_value
    else:
        raise LangError(f"robot {name} needs urdf='package://...' or urdf='path/to/file.urdf'", node.pos)
    try:
        path = resolve_package_url(url)
    except FileNotFoundError as exc:
        raise LangError(str(exc), node.pos) from None
    if not path.is_file():
        raise LangError(f"robot {name}: no such URDF file '{path}'", node.pos)
    try:
        urdf = yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=False,
                                  filename_handler=lambda f: f)
    except Exception as exc:  # yourdfpy raises many types for a malformed file
        raise LangError(f"robot {name}: cannot read URDF '{path}': {exc}", node.pos) from None

    base = Pose()
    x_value = attrs.get("X")
    if isinstance(x_value, Angle):
        try:
            base = parse_transform(x_value.text)
        except ValueError as exc:
            raise LangError(f"robot {name}: X: {exc}", attrs.find("X").pos) from None
    prefix = attrs.get("prefix", "")
    if not isinstance(prefix, str):
        raise LangError(f"robot {name}: prefix must be a word", node.pos)

    robot = urdf.robot
    children = {j.child for j in robot.joints}
    roots = [link.name for link in robot.links if link.name not in children]
    if len(roots) != 1:
        raise LangError(f"robot {name}: URDF must have one root link, found {roots}", node.pos)
    urdf_dir = path.parent
    lines = [f"# generated from {path}"]
    for link in robot.links:
        pose = f" X={format_transform(base)}" if link.name == roots[0] else ""
        lines.append(f"body {prefix}{link.name} {{ robotLink={name}{pose} }}")
    for joint in robot.joints:
        origin = _origin(joint.origin) if joint.origin is not None else Pose()
        kind = {"revolute": "hingeX", "continuous": "hingeX", "prismatic": "transX",
                "fixed": "rigid", "floating": "free", "planar": "transXY"}.get(joint.type)
        if kind is None:
            raise LangError(f"robot {name}: joint {joint.name} has unsupported type {joint.type}", node.pos)
        parts = [f"type={kind}", f"from={format_transform(origin)}"]
        if kind in ("hingeX", "transX") and joint.axis is not None:
            parts.append(f"axis={_num(joint.axis)}")
        if joint.limit is not None and joint.type != "continuous" and joint.limit.lower is not None:
            parts.append(f"limits={_num([joint.limit.lower, joint.limit.upper])}")
        if joint.limit is not None and joint.limit.velocity is not None:
            parts.append(f"ctrl_limits={_num([joint.limit.velocity, joint.limit.effort or 0.0])}")
        if joint.mimic is not None:
            parts.append(f"mimic={prefix}{joint.mimic.joint}")
            parts.append(f"mimic_multiplier={float(joint.mimic.multiplier or 1.0)!r}")
            parts.append(f"mimic_offset={float(joint.mimic.offset or 0.0)!r}")
        ends = f"({prefix}{joint.parent} {prefix}{joint.child})"
        lines.append(f"joint {prefix}{joint.name} {ends} {{ {' '.join(parts)} }}")
    for link in robot.links:
        for kind, items in (("visual", link.visuals), ("collision", link.collisions)):
            for i, item in enumerate(items):
                geometry = _geometry(item.geometry, urdf_dir)
                if geometry is None:
                    continue
                shape_type, extra = geometry
                rel = _origin(item.origin) if item.origin is not None else Pose()
                flags = "contact" if kind == "collision" else "visual"
                color = ""
                if kind == "visual" and item.material is not None and item.material.color is not None:
                    color = f" color={_num(item.material.color.rgba)}"
                lines.append(f"shape {prefix}{link.name}_{kind}{i} ({prefix}{link.name}) "
                             f"{{ type={shape_type} {extra} rel={format_transform(rel)}{color} {flags} }}")
    return Expansion("\n".join(lines) + "\n", f"{node.pos.path if node.pos else ''}[robot {name}: {path.name}]")

