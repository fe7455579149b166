"""`lgp show`: a scene at one configuration as a self-contained meshcat HTML page.

The page embeds meshcat's viewer script (three.js included) from the installed meshcat package and the
scene as msgpack-encoded meshcat commands, so it opens offline from file://. Each shape frame is a
meshcat path `/lgp/<group>/<frame>` placed at the frame's world pose, groups being `objects` (the
scene's own shapes), `robot` (robot visual meshes) and `collision` (robot collision shapes, hidden;
tick them in the Scene panel). Hovering a shape shows its frame, parent and shape; a legend lists the
frames with logic tags. A plan replay can reuse the same paths and animate their transforms only.
"""

from __future__ import annotations

import base64
import html
import json
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import umsgpack

from ..kin.fk import Kinematics, forward
from ..kin.meshes import MeshLibrary
from ..kin.model import KinModel, build_model
from ..kin.pairs import robot_of
from ..lang.scene import Frame, Scene, ShapeType
from .meshcat_shapes import DEFAULT_BUDGET, MeshBudget, shape_objects

with warnings.catch_warnings():  # meshcat's package import pulls in its zmq server, deprecated in pyzmq
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    from meshcat.commands import SetObject, SetProperty, SetTransform
    from meshcat.path import Path as MeshcatPath

VIEWER_JS = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"


@dataclass
class ScenePage:
    """What the page shows: commands (msgpack bytes), per-frame hover info, meshcat paths and the legend rows."""

    title: str
    commands: list[bytes] = field(default_factory=list)
    info: dict[str, str] = field(default_factory=dict)
    paths: dict[str, MeshcatPath] = field(default_factory=dict)  # drawn frame -> its meshcat path (for replays)
    legend: list[tuple[str, str, str]] = field(default_factory=list)  # (frame, tags, css colour)
    camera: tuple[tuple[float, float, float], tuple[float, float, float]] = ((3.0, -2.0, 2.2), (0.3, 0.0, 0.8))

    def __repr__(self) -> str:
        return f"ScenePage({self.title}: {len(self.commands)} commands)"


def _command(cmd) -> bytes:
    return umsgpack.packb(cmd.lower())


def _matrix(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _group(frame: Frame, in_robot: bool) -> str:
    if not in_robot:
        return "objects"
    return "robot" if frame.shape.visual_only or frame.shape.type == ShapeType.marker else "collision"


def _describe(frame: Frame, link: str) -> str:
    shape = frame.shape
    size = " ".join(f"{s:g}" for s in shape.size)
    text = f"{frame.name} on {frame.parent or 'world'}"
    if link not in ("world", frame.name, frame.parent):
        text += f" (link {link})"
    text += f" | {shape.type.name}" + (f" [{size}]" if size else "")
    if shape.mesh:
        text += f" {Path(shape.mesh).name}"
    if frame.logical:
        text += " {" + ", ".join(frame.logical) + "}"
    return text


def _css(rgba: tuple[float, ...] | None) -> str:
    if rgba is None:
        return "#b3b3b3"
    return "#" + "".join(f"{int(round(255 * min(max(c, 0), 1))):02x}" for c in rgba[:3])


def build_page(scene: Scene, model: KinModel, kin: Kinematics | None = None, meshes: MeshLibrary | None = None,
               budget: MeshBudget = DEFAULT_BUDGET) -> ScenePage:
    """The page of a scene at slice 0 of `kin` (default: the model's home configuration)."""
    kin = kin if kin is not None else forward(model)
    meshes = meshes if meshes is not None else MeshLibrary()
    page = ScenePage(title=scene.path)
    simplified: dict = {}
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    frames = [f for f in scene.frames.values() if f.shape is not None]
    idx = model.frame_index([f.name for f in frames])
    R, p = kin.rotation(idx)[0], kin.position(idx)[0]
    for k, frame in enumerate(frames):
        in_robot = robot_of(model, int(idx[k])) is not None
        group = _group(frame, in_robot)
        path = MeshcatPath(("lgp", group, frame.name))
        objects = shape_objects(frame.shape, meshes, budget, cache=simplified)
        for j, obj in enumerate(objects):
            page.commands.append(_command(SetObject(obj, path=path.append(f"part{j}"))))
        if not objects:
            continue
        page.commands.append(_command(SetTransform(_matrix(R[k], p[k]), path)))
        page.info[frame.name] = _describe(frame, model.link_name(frame.name))
        page.paths[frame.name] = path
        if group != "collision":
            lo, hi = np.minimum(lo, p[k]), np.maximum(hi, p[k])
    page.commands.append(_command(SetProperty("visible", False, MeshcatPath(("lgp", "collision")))))
    for frame in scene.frames.values():
        if frame.logical:
            colour = frame.shape.color if frame.shape is not None else None
            page.legend.append((frame.name, ", ".join(frame.logical), _css(colour)))
    if np.isfinite(lo).all():
        centre = (lo + hi) / 2
        extent = max(float(np.max(hi - lo)), 1.0)
        eye = centre + extent * np.array([0.95, -0.6, 0.75])  # in front of the robot (+x), to its right
        page.camera = (tuple(float(v) for v in eye), tuple(float(v) for v in centre))
    return page


_STYLE = """
body { margin: 0; font: 13px/1.35 system-ui, sans-serif; }
#meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }
#lgp-legend { position: absolute; left: 8px; top: 8px; background: rgba(255,255,255,.85); padding: 6px 10px;
  border-radius: 4px; max-height: 60vh; overflow: auto; pointer-events: none; }
#lgp-legend h1 { font-size: 14px; margin: 0 0 4px 0; }
#lgp-legend .sw { display: inline-block; width: 10px; height: 10px; margin-right: 6px; border: 1px solid #555; }
#lgp-tip { position: absolute; display: none; background: rgba(20,20,20,.85); color: #fff; padding: 3px 7px;
  border-radius: 3px; pointer-events: none; white-space: nowrap; }
"""

_SCRIPT = """
(function () {
  function bytes(b64) { const s = atob(b64); const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i); return out; }
  for (const c of LGP_COMMANDS) viewer.handle_command_bytearray(bytes(c));
  const [eye, target] = LGP_CAMERA;  // world z-up; meshcat's camera lives in a y-up frame
  viewer.camera.position.set(eye[0], eye[2], -eye[1]);
  viewer.controls.target.set(target[0], target[2], -target[1]);
  viewer.controls.update();
  viewer.set_dirty();
  const THREE = MeshCat.THREE, ray = new THREE.Raycaster(), mouse = new THREE.Vector2();
  const tip = document.getElementById("lgp-tip"), canvas = viewer.renderer.domElement;
  const root = viewer.scene_tree.find(["lgp"]).object;
  function shown(o) { for (; o; o = o.parent) if (!o.visible) return false; return true; }
  canvas.addEventListener("mousemove", function (ev) {
    const r = canvas.getBoundingClientRect();
    mouse.set(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
    ray.setFromCamera(mouse, viewer.camera);
    const hit = ray.intersectObject(root, true).find(h => h.object.isMesh && shown(h.object));
    let name = null;
    for (let o = hit ? hit.object : null; o; o = o.parent) if (LGP_INFO[o.name]) { name = o.name; break; }
    if (!name) { tip.style.display = "none"; return; }
    tip.textContent = LGP_INFO[name];
    tip.style.left = (ev.clientX + 14) + "px"; tip.style.top = (ev.clientY + 10) + "px";
    tip.style.display = "block";
  });
})();
"""


def render_page(page: ScenePage, *, heading: str = "lgp show", style: str = "", overlay: str = "",
                script: str = "") -> str:
    """The HTML document (viewer script and scene inline; no network access needed).

    A plan replay adds its own CSS (`style`), HTML panel (`overlay`) and JS (`script`, run after the
    scene's commands, with `viewer` loaded).
    """
    rows = "".join(f'<div><span class="sw" style="background:{html.escape(c)}"></span>{html.escape(n)} '
                   f'<small>{{{html.escape(t)}}}</small></div>' for n, t, c in page.legend)
    commands = json.dumps([base64.b64encode(c).decode("ascii") for c in page.commands])
    return "\n".join([
        "<!DOCTYPE html>", "<html>", "<head>", '<meta charset="utf-8">',
        f"<title>{html.escape(heading)} {html.escape(page.title)}</title>", f"<style>{_STYLE}{style}</style>",
        "</head>", "<body>",
        '<div id="meshcat-pane"></div>',
        f'<div id="lgp-legend"><h1>{html.escape(Path(page.title).name)}</h1>{rows}'
        "<div><small>hover a shape for its frame; Scene panel (top right): every frame, collision shapes"
        "</small></div></div>",
        '<div id="lgp-tip"></div>', overlay,
        f"<script>{VIEWER_JS.read_text()}</script>",
        '<script>var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));</script>',
        f"<script>const LGP_COMMANDS = {commands};\nconst LGP_INFO = {json.dumps(page.info)};\n"
        f"const LGP_CAMERA = {json.dumps(page.camera)};\n{_SCRIPT}\n{script}</script>",
        "</body>", "</html>", ""])


def write_scene_html(scene: Scene, path: str | Path, values: Mapping[str, float | Sequence[float]] | None = None,
                     budget: MeshBudget = DEFAULT_BUDGET) -> tuple[int, np.ndarray]:
    """Write the page of `scene` with joints set by name (others at home) to `path`.

    Returns (size [bytes], the configuration shown). The file is written under a temporary name and
    renamed, so a failure never leaves a partial page.
    """
    model = build_model(scene)
    q = model.configuration(values or {})
    text = render_page(build_page(scene, model, forward(model, q), budget=budget))
    target = Path(path)
    tmp = target.with_name(target.name + ".part")
    try:
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(target)
    finally:
        tmp.unlink(missing_ok=True)
    return target.stat().st_size, q
