"""Scene files as a frame tree: frames with relative poses, optional joints, shapes and logic tags.

Statements are interpreted as RAI does, by kind and regardless of file order: every `body`, then
every `frame` (and NEW-dialect `name (parent): {...}` frame), then every `shape`, then every `joint`.
A joint statement `joint [NAME] (FROM TO) { from=A to=B }` puts the joint on TO (TO's parent becomes
FROM with pre-joint pose A), so a frame's world pose is `X_parent * Q * J(q)`; when `to=B` is given an
intermediate frame carries the joint and TO hangs below it at B.

Tool pieces: shapes tagged `attachable` are regions where pieces may join; `mate=LABEL` on such a
shape restricts it to regions with the same label. Two pieces that start joined hang one below the
other by a rigid joint that names the touching regions: `joint (A B) { type=rigid attached=[XA YB] }`
with XA on A's side and YB on B's side (a `Scene.attachments` entry).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

from ..errors import LangError, SourcePos
from .graph import Angle, FileToken, Graph, Node
from .parse import read_graph
from .transform import Pose, parse_transform, pose_from_numbers, quat_from_axis_angle
from .urdf import expand_robot

DEFAULT_MASS = 1.0  # [kg] of a frame without `mass=`: RAI's unit masses


class ShapeType(Enum):
    box = 0
    sphere = 1
    capsule = 2
    mesh = 3
    cylinder = 4
    marker = 5
    pointCloud = 7
    ssCvx = 8
    ssBox = 9


class JointType(Enum):
    hingeX = 0
    hingeY = 1
    hingeZ = 2
    transX = 3
    transY = 4
    transZ = 5
    transXY = 6
    trans3 = 7
    transXYPhi = 8
    universal = 9
    rigid = 10
    quatBall = 11
    phiTransXY = 12
    XBall = 13
    free = 14

    @property
    def dofs(self) -> int:
        return {0: 1, 1: 1, 2: 1, 3: 1, 4: 1, 5: 1, 6: 2, 7: 3, 8: 3, 9: 2, 10: 0, 11: 4, 12: 3, 13: 5,
                14: 7}[self.value]


def _enum_by_name(enum: type[Enum], value: object, prefix: str, what: str, pos: SourcePos | None) -> Enum:
    """`ST_box`, `box`, `0` and `0.` all name the same member."""
    if isinstance(value, float) and value == int(value):
        try:
            return enum(int(value))
        except ValueError:
            pass
    elif isinstance(value, str):
        name = value[len(prefix):] if value.startswith(prefix) else value
        if name in enum.__members__:
            return enum.__members__[name]
    known = ", ".join(f"{prefix}{m}" for m in enum.__members__)
    raise LangError(f"unknown {what} {_show(value)}; known: {known} (or their numbers)", pos)


def _show(value: object) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    return f"'{value}'" if isinstance(value, str) else repr(value)


@dataclass(frozen=True)
class Shape:
    type: ShapeType
    size: tuple[float, ...]
    color: tuple[float, ...] | None = None
    mesh: str | None = None
    meshscale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    contact: bool = False
    visual_only: bool = False

    @property
    def radius(self) -> float:
        """Sphere-swept radius [m] (ssBox, capsule, sphere), 0 otherwise."""
        if self.type in (ShapeType.ssBox, ShapeType.ssCvx) and len(self.size) >= 4:
            return self.size[3]
        if self.type in (ShapeType.sphere, ShapeType.capsule, ShapeType.cylinder):
            return self.size[-1]
        return 0.0


@dataclass(frozen=True)
class Joint:
    type: JointType
    name: str | None = None
    q: tuple[float, ...] = ()
    limits: tuple[float, ...] | None = None
    axis: tuple[float, float, float] | None = None  # for 1-dof joints; None = the type's own axis
    ctrl_H: float = 1.0
    ctrl_limits: tuple[float, ...] | None = None
    mimic: str | None = None
    mimic_multiplier: float = 1.0  # q = multiplier * q[mimic] + offset (URDF <mimic>)
    mimic_offset: float = 0.0
    robot: bool = False


@dataclass
class Frame:
    name: str
    parent: str | None = None
    Q: Pose = field(default_factory=Pose)  # relative pose to the parent, before the joint
    joint: Joint | None = None
    shape: Shape | None = None
    mass: float | None = None
    logical: tuple[str, ...] = ()
    mate: str | None = None  # mating label of an attachable region (`mate=A`); None = unlabelled
    attrs: Graph | None = field(default=None, repr=False)  # every attribute as written
    pos: SourcePos | None = field(default=None, repr=False)
    X: Pose | None = field(default=None, repr=False)  # absolute pose when given (X=), before linking


@dataclass(frozen=True)
class Attachment:
    """Regions `first` (on the FROM side) and `second` (on the TO side) of the rigid joint on frame `joint`
    touch and start attached: the two pieces form one tool until a break."""

    first: str
    second: str
    joint: str
    pos: SourcePos | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Robot:
    name: str
    urdf: str
    links: tuple[str, ...]


@dataclass
class Scene:
    path: str
    frames: dict[str, Frame]
    robots: list[Robot] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    attachments: list[Attachment] = field(default_factory=list)

    def children(self, name: str) -> list[Frame]:
        return [f for f in self.frames.values() if f.parent == name]

    def world_pose(self, name: str) -> Pose:
        """X at the joints' initial values (fixed joints only move with q; here q = the scene's q)."""
        chain: list[Frame] = []
        frame: Frame | None = self.frames[name]
        while frame is not None:
            chain.append(frame)
            frame = self.frames[frame.parent] if frame.parent else None
        pose = Pose()
        for f in reversed(chain):
            pose = pose * f.Q
        return pose

    def logical_frames(self) -> list[Frame]:
        return [f for f in self.frames.values() if f.logical]

    def __repr__(self) -> str:
        return f"Scene({self.path}: {len(self.frames)} frames, {len(self.robots)} robots)"


# attribute name -> (kinds allowed, allowed array lengths or None)
_POSE_ATTRS = ("X", "pose", "Q", "rel", "from", "A", "to", "B")
_KNOWN_ATTRS = {
    "type", "shape", "joint", "size", "color", "mesh", "meshscale", "contact", "fixed", "mass", "q",
    "limits", "ctrl_limits", "ctrl_H", "mimic", "robot", "logical", "axis", "BinvA", "visual",
    "robotLink", "urdf", "prefix", "inertia", "mimic_multiplier", "mimic_offset", "mate", "attached",
    *_POSE_ATTRS,
}
_ARRAY_LENGTHS = {"color": (3, 4), "axis": (3,), "meshscale": (1, 3), "size": (1, 2, 3, 4)}
_SIZE_LENGTHS = {
    ShapeType.box: (3, 4), ShapeType.ssBox: (4,), ShapeType.sphere: (1, 4), ShapeType.capsule: (2, 4),
    ShapeType.cylinder: (2, 4), ShapeType.marker: (1, 3, 4), ShapeType.ssCvx: (1, 4), ShapeType.mesh: (0, 1, 2, 3, 4),
    ShapeType.pointCloud: (0, 1, 2, 3, 4),
}

STATEMENTS = ("body", "frame", "shape", "joint", "robot")


class _SceneBuilder:
    def __init__(self, graph: Graph, path: str) -> None:
        self.graph = graph
        self.frames: dict[str, Frame] = {}
        self.scene = Scene(path, self.frames, warnings=list(graph.warnings))
        self.attached: list[tuple[Node, str, str, str]] = []  # (node of attached=, first, second, joint frame)

    # -- attribute access with checks ----------------------------------------------------
    def _numbers(self, node: Node, lengths: tuple[int, ...] | None = None) -> tuple[float, ...]:
        value = node.value
        if isinstance(value, float) and not isinstance(value, bool):
            numbers: tuple[float, ...] = (value,)
        elif isinstance(value, tuple) and all(isinstance(v, float) for v in value):
            numbers = value
        else:
            raise LangError(f"'{node.key}' needs numbers, e.g. {node.key}=[1 2 3]; got {_show(value)}", node.pos)
        if lengths is not None and len(numbers) not in lengths:
            want = " or ".join(map(str, lengths))
            raise LangError(f"'{node.key}' takes {want} numbers, got {len(numbers)}", node.pos)
        return numbers

    def _pose(self, node: Node) -> Pose:
        try:
            if isinstance(node.value, Angle):
                return parse_transform(node.value.text)
            if isinstance(node.value, tuple):
                return pose_from_numbers(node.value)
            if isinstance(node.value, str):
                return parse_transform(node.value)
        except ValueError as exc:
            raise LangError(f"'{node.key}': {exc}", node.pos) from None
        raise LangError(f"'{node.key}' needs a transform such as <T t(0 0 1) d(90 0 0 1)>", node.pos)

    def _check_attrs(self, attrs: Graph, statement: str) -> None:
        for node in attrs:
            if node.key in _KNOWN_ATTRS or not node.keys:
                continue
            close = difflib.get_close_matches(node.key, sorted(_KNOWN_ATTRS), n=1)
            if close:
                self.scene.warnings.append(f"{node.pos}: unknown attribute '{node.key}' in {statement}; "
                                           f"did you mean '{close[0]}'? (kept as a custom attribute)")
        for key, lengths in _ARRAY_LENGTHS.items():
            node = attrs.find(key)
            if node is not None:
                self._numbers(node, lengths)

    def _shape(self, attrs: Graph, type_key: str, pos: SourcePos | None) -> Shape | None:
        type_node = attrs.find(type_key)
        if type_node is None:
            return None
        shape_type = _enum_by_name(ShapeType, type_node.value, "ST_", "shape type", type_node.pos)
        size_node = attrs.find("size")
        size = self._numbers(size_node) if size_node is not None else ()
        allowed = _SIZE_LENGTHS[shape_type]
        if len(size) not in allowed and not (size == () and shape_type in (ShapeType.marker,)):
            where = size_node.pos if size_node is not None else type_node.pos
            want = " or ".join(map(str, allowed))
            raise LangError(f"a {shape_type.name} needs size with {want} numbers, got {len(size)}", where)
        mesh = None
        mesh_node = attrs.find("mesh")
        if mesh_node is not None:
            if isinstance(mesh_node.value, FileToken):
                mesh = mesh_node.value.resolved()
            elif isinstance(mesh_node.value, str):
                mesh = mesh_node.value
            else:
                raise LangError("'mesh' needs a file name: mesh='file.stl'", mesh_node.pos)
        if shape_type == ShapeType.mesh and mesh is None:
            raise LangError("a mesh shape needs mesh='file'", type_node.pos)
        scale_node = attrs.find("meshscale")
        scale = self._numbers(scale_node, (1, 3)) if scale_node is not None else (1.0,)
        color_node = attrs.find("color")
        contact_node = attrs.find("contact")
        contact = contact_node is not None and contact_node.value not in (False, 0.0)
        return Shape(
            type=shape_type,
            size=size,
            color=self._numbers(color_node, (3, 4)) if color_node is not None else None,
            mesh=mesh,
            meshscale=(scale * 3)[:3] if len(scale) == 1 else (scale[0], scale[1], scale[2]),
            contact=contact,
            visual_only=attrs.find("visual") is not None,
        )

    def _joint(self, attrs: Graph, type_key: str, name: str | None, pos: SourcePos | None,
               default: JointType | None) -> Joint | None:
        type_node = attrs.find(type_key)
        if type_node is None and default is None:
            return None
        jtype = default if type_node is None else _enum_by_name(JointType, type_node.value, "JT_", "joint type",
                                                                 type_node.pos)
        q_node = attrs.find("q")
        q = self._numbers(q_node) if q_node is not None else ()
        if q and jtype.dofs == 0:
            raise LangError(f"a {jtype.name} joint has no q; to freeze a joint at a value v keep its type and "
                            "give limits=[v v] q=v", q_node.pos)
        if q and len(q) != jtype.dofs:
            raise LangError(f"a {jtype.name} joint has {jtype.dofs} degrees of freedom; q has {len(q)} numbers",
                            q_node.pos)
        limits_node = attrs.find("limits")
        limits = self._numbers(limits_node) if limits_node is not None else None
        if limits is not None and len(limits) % 2:
            raise LangError("'limits' needs pairs [lo hi ...]", limits_node.pos)
        if limits is not None and limits and jtype.dofs and len(limits) not in (2, 2 * jtype.dofs):
            raise LangError(f"a {jtype.name} joint needs {2 * jtype.dofs} limit values, got {len(limits)}",
                            limits_node.pos)
        axis_node = attrs.find("axis")
        axis = self._numbers(axis_node, (3,)) if axis_node is not None else None
        if axis is not None and max(abs(a) for a in axis) == 0.0:
            raise LangError("'axis' must not be zero", axis_node.pos)
        h_node = attrs.find("ctrl_H")
        cl_node = attrs.find("ctrl_limits")
        mimic_node = attrs.find("mimic")
        mult_node, off_node = attrs.find("mimic_multiplier"), attrs.find("mimic_offset")
        return Joint(
            type=jtype,
            name=name,
            q=q,
            limits=limits,
            axis=(axis[0], axis[1], axis[2]) if axis is not None else None,
            ctrl_H=self._numbers(h_node, (1,))[0] if h_node is not None else 1.0,
            ctrl_limits=self._numbers(cl_node) if cl_node is not None else None,
            mimic=str(mimic_node.value) if mimic_node is not None else None,
            mimic_multiplier=self._numbers(mult_node, (1,))[0] if mult_node is not None else 1.0,
            mimic_offset=self._numbers(off_node, (1,))[0] if off_node is not None else 0.0,
            robot=attrs.find("robot") is not None,
        )

    def _logical(self, attrs: Graph) -> tuple[str, ...]:
        node = attrs.find("logical")
        if node is None:
            return ()
        if isinstance(node.value, Graph):
            return tuple(n.key for n in node.value if n.keys and n.value is True)
        if isinstance(node.value, tuple) and all(isinstance(v, str) for v in node.value):
            return node.value
        raise LangError("'logical' needs a set of tags, e.g. logical={ object, pusher }", node.pos)

    def _mass(self, attrs: Graph) -> float | None:
        node = attrs.find("mass")
        if node is None:
            return None
        (mass,) = self._numbers(node, (1,))
        if mass <= 0:
            raise LangError("'mass' must be positive [kg]", node.pos)
        return mass

    def _new_frame(self, name: str, node: Node, parent: str | None) -> Frame:
        if name in self.frames:
            first = self.frames[name].pos
            raise LangError(f"frame '{name}' is defined twice (first at {first})", node.pos)
        frame = Frame(name=name, parent=parent, pos=node.pos,
                      attrs=node.value if isinstance(node.value, Graph) else None)
        self.frames[name] = frame
        return frame

    def _parent_name(self, node: Node, count: tuple[int, ...]) -> list[str]:
        if len(node.parents) not in count:
            want = " or ".join(map(str, count))
            raise LangError(f"'{node.keys[0]}' takes {want} parent(s) in ( ), got {len(node.parents)}", node.pos)
        names = []
        for p in node.parents:
            if p.key not in self.frames:
                raise LangError(f"'{p.key}' is not a frame (it must be a body, frame, shape or robot link)",
                                node.pos)
            names.append(p.key)
        return names

    # -- statements --------------------------------------------------------------------
    def build(self) -> Scene:
        groups: dict[str, list[Node]] = {k: [] for k in STATEMENTS}
        for node in self.graph:
            head = node.keys[0] if node.keys else ""
            if head in groups:
                if not isinstance(node.value, Graph):
                    node.value = Graph(owner=node) if node.value is True else node.value
                if not isinstance(node.value, Graph):
                    raise LangError(f"a {head} statement needs attributes in {{ }}", node.pos)
                groups[head].append(node)
            elif len(node.keys) == 1 and isinstance(node.value, Graph):
                groups["frame"].append(node)  # NEW dialect: every named node is a frame
            else:
                known = ", ".join(STATEMENTS)
                raise LangError(f"unknown scene statement '{' '.join(node.keys) or '(...)'}'; known: {known}, "
                                "or NAME (PARENT) { ... }", node.pos)
        for node in groups["robot"]:
            links = tuple(n.keys[1] for n in groups["body"] if isinstance(n.value, Graph)
                          and n.value.get("robotLink") == node.keys[1] and len(n.keys) > 1)
            urdf = node.value.get("urdf")
            self.scene.robots.append(Robot(node.keys[1], getattr(urdf, "path", str(urdf)), links))
        for node in groups["body"]:
            self._body(node)
        for node in groups["frame"]:
            self._frame(node)
        for node in groups["shape"]:
            self._shape_statement(node)
        for node in groups["joint"]:
            self._joint_statement(node)
        self._resolve_absolute_poses()
        self._check_mimics()
        self._check_attachments()
        return self.scene

    def _name(self, node: Node, statement: str) -> str:
        names = node.keys[1:] if node.keys and node.keys[0] == statement else node.keys
        if len(names) != 1:
            raise LangError(f"a {statement} statement needs one name: {statement} NAME ...", node.pos)
        return names[0]

    def _body(self, node: Node) -> None:
        attrs: Graph = node.value
        self._check_attrs(attrs, "body")
        frame = self._new_frame(self._name(node, "body"), node, None)
        if node.parents:
            raise LangError("a body has no parent; use frame NAME (PARENT) or a joint", node.pos)
        self._common(frame, attrs, shape_key="shape" if attrs.find("shape") else "type")

    def _frame(self, node: Node) -> None:
        attrs: Graph = node.value
        self._check_attrs(attrs, "frame")
        name = node.keys[1] if node.keys[0] == "frame" and len(node.keys) == 2 else node.keys[-1]
        if node.keys[0] == "frame" and len(node.keys) != 2:
            raise LangError("a frame statement needs one name: frame NAME (PARENT) { ... }", node.pos)
        parent = self._parent_name(node, (0, 1))
        frame = self._new_frame(name, node, parent[0] if parent else None)
        self._common(frame, attrs, shape_key="shape")
        frame.joint = self._joint(attrs, "joint", None, node.pos, None)

    def _shape_statement(self, node: Node) -> None:
        attrs: Graph = node.value
        self._check_attrs(attrs, "shape")
        parent = self._parent_name(node, (0, 1))
        frame = self._new_frame(self._name(node, "shape"), node, parent[0] if parent else None)
        self._common(frame, attrs, shape_key="type")
        if frame.shape is None:
            raise LangError("a shape statement needs type=... (ST_box, ST_ssBox, ST_sphere, ...)", node.pos)

    def _common(self, frame: Frame, attrs: Graph, shape_key: str) -> None:
        for key in ("Q", "rel"):
            node = attrs.find(key)
            if node is not None:
                frame.Q = self._pose(node)
        for key in ("X", "pose"):
            node = attrs.find(key)
            if node is not None:
                frame.X = self._pose(node)
        frame.shape = self._shape(attrs, shape_key, frame.pos)
        frame.mass = self._mass(attrs)
        frame.logical = self._logical(attrs)
        frame.mate = self._mate(attrs, frame)

    def _mate(self, attrs: Graph, frame: Frame) -> str | None:
        node = attrs.find("mate")
        if node is None:
            return None
        if not isinstance(node.value, str) or not node.value:
            raise LangError("'mate' needs a label, e.g. mate=A", node.pos)
        if "attachable" not in frame.logical:
            self.scene.warnings.append(f"{node.pos}: mate={node.value} on '{frame.name}', which is not tagged "
                                       "attachable (the label has no effect)")
        return node.value

    def _joint_statement(self, node: Node) -> None:
        attrs: Graph = node.value
        self._check_attrs(attrs, "joint")
        if len(node.keys) > 2:
            raise LangError("a joint statement reads: joint [NAME] (FROM TO) { type=... }", node.pos)
        name = node.keys[1] if len(node.keys) == 2 else None
        src, dst = self._parent_name(node, (2,))
        joint = self._joint(attrs, "type", name, node.pos, JointType.hingeX)
        pre = Pose()
        for key in ("from", "A"):
            if attrs.find(key) is not None:
                pre = self._pose(attrs.find(key))
        post = Pose()
        for key in ("to", "B"):
            if attrs.find(key) is not None:
                post = self._pose(attrs.find(key))
        if attrs.find("BinvA") is not None:
            post = pre.inverse()
        child = self.frames[dst]
        if child.joint is not None:
            raise LangError(f"frame '{dst}' already has a joint (from {child.joint.name or 'an earlier joint'})",
                            node.pos)
        if self._is_ancestor(dst, src):
            raise LangError(f"joint ({src} {dst}) would close a loop: '{dst}' is above '{src}'", node.pos)
        if joint.type.dofs == 1 and joint.limits is not None and joint.limits[0] == joint.limits[1]:
            pre = pre * _motion_1dof(joint, joint.limits[0])  # no room to move: rigid at that value
            joint = Joint(JointType.rigid, name=joint.name, robot=joint.robot)
        if post.is_identity():
            child.parent, child.Q, child.joint, child.X = src, pre, joint, None
            carrier_name = dst
        else:
            carrier = self._new_frame(name or f"{src}>{dst}", node, src)
            carrier.Q, carrier.joint = pre, joint
            child.parent, child.Q, child.joint, child.X = carrier.name, post, None, None
            carrier_name = carrier.name
        self._attached(attrs, joint, carrier_name)

    def _attached(self, attrs: Graph, joint: Joint, carrier: str) -> None:
        """`attached=[X Y]` of a joint statement, kept until every joint is known (see _check_attachments)."""
        node = attrs.find("attached")
        if node is None:
            return
        value = node.value
        if not (isinstance(value, tuple) and len(value) == 2 and all(isinstance(v, str) for v in value)):
            raise LangError("'attached' names the two touching regions: attached=[REGION_OF_FROM REGION_OF_TO]",
                            node.pos)
        if joint.type is not JointType.rigid:
            raise LangError(f"'attached' needs a rigid joint (pieces start fixed to each other), not {joint.type.name}",
                            node.pos)
        self.attached.append((node, value[0], value[1], carrier))

    def _is_ancestor(self, maybe_ancestor: str, name: str) -> bool:
        frame: Frame | None = self.frames[name]
        while frame is not None:
            if frame.name == maybe_ancestor:
                return True
            frame = self.frames.get(frame.parent) if frame.parent else None
        return False

    def _resolve_absolute_poses(self) -> None:
        """Frames given by `X=` under a parent get Q = X_parent^-1 X (parents first)."""
        done: set[str] = set()

        def visit(name: str) -> None:
            if name in done:
                return
            frame = self.frames[name]
            if frame.parent:
                visit(frame.parent)
            if frame.X is not None:
                frame.Q = (self.scene.world_pose(frame.parent).inverse() * frame.X) if frame.parent else frame.X
            done.add(name)

        for name in list(self.frames):
            visit(name)

    def _link(self, name: str) -> str:
        """The nearest ancestor-or-self frame with a joint (or the root): the piece a shape belongs to."""
        frame = self.frames[name]
        while frame.joint is None and frame.parent:
            frame = self.frames[frame.parent]
        return frame.name

    def _check_attachments(self) -> None:
        """Each `attached=[X Y]`: X, Y attachable shapes, X on the joint's parent piece, Y on its child piece."""
        for node, first, second, carrier in self.attached:
            for region in (first, second):
                frame = self.frames.get(region)
                if frame is None:
                    close = difflib.get_close_matches(region, list(self.frames), n=1)
                    hint = f"; did you mean '{close[0]}'?" if close else ""
                    raise LangError(f"attached region '{region}' is not a frame{hint}", node.pos)
                if frame.shape is None or "attachable" not in frame.logical:
                    raise LangError(f"attached region '{region}' must be a shape tagged attachable "
                                    "(logical={ attachable })", node.pos)
            parent = self.frames[carrier].parent
            if self._link(second) != carrier:
                raise LangError(f"attached region '{second}' is not on the joint's child piece "
                                f"(the frames below '{carrier}' without a joint of their own)", node.pos)
            if parent is None or self._link(first) != self._link(parent):
                raise LangError(f"attached region '{first}' is not on the joint's parent piece "
                                f"(the piece of '{parent}')", node.pos)
            self.scene.attachments.append(Attachment(first, second, carrier, node.pos))

    def _check_mimics(self) -> None:
        names = {f.joint.name for f in self.frames.values() if f.joint is not None and f.joint.name}
        for frame in self.frames.values():
            if frame.joint is not None and frame.joint.mimic and frame.joint.mimic not in names:
                raise LangError(f"joint mimics unknown joint '{frame.joint.mimic}'", frame.pos)


_UNIT_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _motion_1dof(joint: Joint, value: float) -> Pose:
    """The transform a hinge or prismatic joint applies at `value` [rad or m]."""
    axis = joint.axis or _UNIT_AXES[joint.type.name[-1]]
    if joint.type.name.startswith("hinge"):
        return Pose(quat=quat_from_axis_angle(value, axis))
    n = sum(a * a for a in axis) ** 0.5
    return Pose((axis[0] * value / n, axis[1] * value / n, axis[2] * value / n))


def build_scene(graph: Graph, path: str = "<scene>") -> Scene:
    return _SceneBuilder(graph, path).build()


def load_scene(path: str | Path) -> Scene:
    """Read a scene file (robots expanded from their URDF) into a Scene; raises LangError."""
    graph = read_graph(path, expanders={"robot": expand_robot})
    return build_scene(graph, str(path))
