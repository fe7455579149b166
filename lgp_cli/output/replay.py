"""replay.html: the plan's trajectory as a self-contained meshcat animation (opens offline from file://).

The page is `lgp show`'s scene page (same meshcat paths `/lgp/<group>/<frame>`, geometry sent once)
plus one meshcat `set_animation` command: per moving shape frame a position and a quaternion track
keyed at the slice times [s], so only transforms are animated. Pose of a shape frame per slice: the
recorded world pose if the trajectory lists the frame (`trajectory.objects`), else the recorded pose of
its nearest listed ancestor times the frame's fixed offset below it, else forward kinematics of the
scene's model at q(slice) (robot joints by name from `trajectory.joints`, every other joint at home).

A panel lists the actions with their keyframe times and marks the current one from the animation clock;
clicking an action jumps there. `replay.html#t=1.5` opens paused at t = 1.5 s (screenshots, links).
The animation holds the final state for `HOLD` seconds, then loops.
"""

from __future__ import annotations

import html
import json
import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import umsgpack

from ..kin.fk import forward
from ..kin.meshes import MeshLibrary
from ..kin.model import KinModel, build_model
from ..kin.so3 import matrix_to_quat, quat_to_matrix
from ..lang.scene import Scene
from ..optim.result import Plan, Trajectory
from .meshcat_shapes import DEFAULT_BUDGET, MeshBudget
from .plan_json import OutputError, usable_trajectory
from .plan_text import trailer
from .scene_html import ScenePage, _command, _matrix, build_page, render_page

with warnings.catch_warnings():  # meshcat's package import pulls in its zmq server, deprecated in pyzmq
    warnings.simplefilter("ignore", DeprecationWarning)
    from meshcat.animation import Animation, AnimationClip, AnimationTrack
    from meshcat.commands import SetAnimation, SetTransform

HOLD = 1.0  # [s] the final state stays on screen this long before the animation loops
STILL = 1e-9  # [m or quaternion units] a frame moving less than this over the plan is not animated


@dataclass
class ReplayPage:
    """The scene page with the animation appended, and what the action panel shows."""

    page: ScenePage
    actions: list[tuple[str, float | None]] = field(default_factory=list)  # (action text, keyframe time [s])
    duration: float = 0.0  # [s] last slice time
    verdict: str = ""  # plan.txt's trailer, e.g. "cost = 1.234 (path level, feasible)"
    animated: int = 0  # shape frames with tracks

    def __repr__(self) -> str:
        return f"ReplayPage({len(self.actions)} actions, {self.duration:.3g} s, {self.animated} animated frames)"


def configurations(model: KinModel, traj: Trajectory) -> np.ndarray:
    """(T, n) model configurations: q0 with the trajectory's robot joints set by name per slice."""
    labels = {label: i for i, label in enumerate(model.var_names)}
    Q = np.repeat(model.q0[None], len(traj.times), axis=0)  # a copy even for one slice (np.tile returns q0 itself)
    unknown = [n for n in traj.joint_names if n not in labels]
    if unknown:
        known = ", ".join(model.var_names[:12]) + (", ..." if len(model.var_names) > 12 else "")
        raise OutputError(f"trajectory joint '{unknown[0]}' is not a joint of the scene; known: {known or 'none'}")
    cols = [labels[n] for n in traj.joint_names]
    Q[:, cols] = traj.joints
    return Q


def _anchor(scene: Scene, name: str, listed: dict) -> str | None:
    """The frame itself or its nearest ancestor with recorded poses, or None."""
    frame = scene.frames.get(name)
    while frame is not None:
        if frame.name in listed:
            return frame.name
        frame = scene.frames.get(frame.parent) if frame.parent else None
    return None


def _continuous(quat: np.ndarray) -> np.ndarray:
    """(T, K, 4) with signs flipped so consecutive quaternions have a non-negative dot product."""
    dots = np.sum(quat[1:] * quat[:-1], axis=-1)  # (T-1, K)
    sign = np.concatenate((np.ones((1,) + dots.shape[1:]), np.cumprod(np.where(dots < 0, -1.0, 1.0), axis=0)))
    return quat * sign[..., None]


def frame_poses(scene: Scene, model: KinModel, traj: Trajectory, names: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """World positions (T, K, 3) [m] and quaternions (T, K, 4) (w, x, y, z) of frames `names` per slice."""
    kin = forward(model, configurations(model, traj))
    pos = np.array(kin.position(names)).reshape(len(traj.times), len(names), 3)
    rot = np.array(kin.rotation(names)).reshape(len(traj.times), len(names), 3, 3)
    for k, name in enumerate(names):
        anchor = _anchor(scene, name, traj.objects)
        if anchor is None:
            continue
        rec = np.asarray(traj.objects[anchor], dtype=float)  # (T, 7)
        q = rec[:, 3:] / np.linalg.norm(rec[:, 3:], axis=1, keepdims=True)
        Ra = quat_to_matrix(q)  # (T, 3, 3)
        if anchor == name:
            pos[:, k], rot[:, k] = rec[:, :3], Ra
            continue
        Ra0, pa0 = kin.rotation(anchor)[0], kin.position(anchor)[0]  # the fixed offset, from the model
        rel_R, rel_p = Ra0.T @ rot[0, k], Ra0.T @ (pos[0, k] - pa0)
        pos[:, k], rot[:, k] = rec[:, :3] + Ra @ rel_p, Ra @ rel_R
    return pos, _continuous(matrix_to_quat(rot))


def _animation(page: ScenePage, names: list[str], times: np.ndarray, pos: np.ndarray,
               quat: np.ndarray) -> tuple[bytes | None, int]:
    """The set_animation command (msgpack, single-precision floats) for the frames that move, and
    set_transform commands placing the still ones at their recorded pose; returns (command, count)."""
    moving = (np.ptp(pos, axis=0).max(axis=-1) > STILL) | (np.ptp(quat, axis=0).max(axis=-1) > STILL)  # (K,)
    keys = [float(t) for t in times] + [float(times[-1]) + HOLD]
    anim = Animation(default_framerate=1)  # fps 1: key times are seconds
    for k, name in enumerate(names):
        path = page.paths[name]
        if not moving[k]:
            page.commands.append(_command(SetTransform(_matrix(quat_to_matrix(quat[0, k]), pos[0, k]), path)))
            continue
        p = pos[:, k].tolist()
        q = quat[:, k][:, [1, 2, 3, 0]].tolist()  # three.js order x, y, z, w
        clip = AnimationClip(fps=1)
        clip.tracks["position"] = AnimationTrack("position", "vector3", keys, p + p[-1:])
        clip.tracks["quaternion"] = AnimationTrack("quaternion", "quaternion", list(keys), q + q[-1:])
        anim.clips[path] = clip
    if not anim.clips:
        return None, 0
    command = SetAnimation(anim, play=True, repetitions=math.inf).lower()
    return umsgpack.packb(command, force_float_precision="single"), len(anim.clips)


def build_replay(plan: Plan, scene: Scene, model: KinModel | None = None, meshes: MeshLibrary | None = None,
                 budget: MeshBudget = DEFAULT_BUDGET) -> ReplayPage:
    """The replay of `plan` in `scene` (the scene the plan was optimized in). Without a usable
    trajectory the page shows the scene at home with the action list and the verdict."""
    model = model if model is not None else build_model(scene)
    traj = usable_trajectory(plan)
    kin = forward(model, configurations(model, traj)[:1]) if traj is not None else None
    page = build_page(scene, model, kin, meshes, budget)
    page.title = plan.scene
    out = ReplayPage(page, verdict=trailer(plan)[0].removeprefix("; "))
    keyframes = traj.keyframes if traj is not None else ()
    for k, text in enumerate(plan.actions):
        s = keyframes[k] if k < len(keyframes) else None
        out.actions.append((text, float(traj.times[s]) if s is not None and 0 <= s < len(traj.times) else None))
    if traj is None:
        return out
    names = list(page.paths)
    pos, quat = frame_poses(scene, model, traj, names)
    command, out.animated = _animation(page, names, np.asarray(traj.times, dtype=float), pos, quat)
    if command is not None:
        page.commands.append(command)
    out.duration = float(traj.times[-1])
    return out


_STYLE = """
#lgp-plan { position: absolute; right: 8px; bottom: 8px; background: rgba(255,255,255,.9); padding: 6px 10px;
  border-radius: 4px; max-height: 35vh; overflow: auto; min-width: 280px; }
#lgp-plan ol { margin: 4px 0; padding-left: 22px; font-family: ui-monospace, monospace; }
#lgp-plan li { cursor: pointer; padding: 0 4px; border-radius: 3px; }
#lgp-plan li.past { color: #888; }
#lgp-plan li.now { background: #ffd54a; color: #000; font-weight: bold; }
#lgp-plan .t { color: #666; font-size: 11px; margin-left: 6px; }
#lgp-clock { font-variant-numeric: tabular-nums; }
"""

_SCRIPT = """
(function () {
  const A = viewer.animator, R = LGP_REPLAY;
  const rows = Array.from(document.querySelectorAll("#lgp-plan li"));
  const clock = document.getElementById("lgp-clock");
  function now() {  // [s] the animation clock, without the final hold
    let t = 0;
    for (const a of A.actions) t = Math.max(t, a.time);
    return Math.min(t, R.duration);
  }
  function current(t) {  // action k runs from keyframe k-1 to keyframe k
    for (let k = 0; k < R.times.length; k++) if (R.times[k] !== null && t <= R.times[k] + 1e-6) return k;
    return -1;
  }
  function seek(t) { A.pause(); A.seek(Math.max(0, t)); }
  rows.forEach((row, k) => row.addEventListener("click", () => { if (R.times[k] !== null) seek(R.times[k]); }));
  const m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
  if (m && A.actions.length) seek(parseFloat(m[1]));
  function tick() {
    const t = now(), k = current(t);
    rows.forEach((row, i) => {
      row.classList.toggle("now", i === k);
      row.classList.toggle("past", k < 0 ? R.times[i] !== null : i < k);
    });
    clock.textContent = "t = " + t.toFixed(2) + " / " + R.duration.toFixed(2) + " s" + (k < 0 ? "  (done)" : "");
    document.body.dataset.lgpTime = t.toFixed(3);
    document.body.dataset.lgpAction = String(k + 1);
    requestAnimationFrame(tick);
  }
  tick();
})();
"""


def render_replay(replay: ReplayPage) -> str:
    """The HTML document: scene, animation, action panel (everything inline)."""
    rows = "".join(
        f'<li>{html.escape(text)}<span class="t">{"" if t is None else f"{t:.2f} s"}</span></li>'
        for text, t in replay.actions)
    overlay = (f'<div id="lgp-plan"><b>plan</b> <span id="lgp-clock"></span><ol>{rows}</ol>'
               f"<small>{html.escape(replay.verdict)}; click an action to jump to its keyframe; "
               "Animations panel (top right): play, pause, time</small></div>")
    data = {"duration": replay.duration, "times": [t for _, t in replay.actions]}
    script = f"const LGP_REPLAY = {json.dumps(data)};\n{_SCRIPT}"
    return render_page(replay.page, heading="lgp replay", style=_STYLE, overlay=overlay, script=script)


def replay_html(plan: Plan, scene: Scene, budget: MeshBudget = DEFAULT_BUDGET,
                meshes: MeshLibrary | None = None) -> str:
    """build_replay + render_replay: the text of replay.html (`meshes`: a library shared by several
    replays of one scene, which then read each mesh file once)."""
    return render_replay(build_replay(plan, scene, meshes=meshes, budget=budget))
