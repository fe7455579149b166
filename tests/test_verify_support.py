"""Synthetic plans for the verifier tests (no optimizer needed): the fixture scene, a plan.json builder,
and analytic motions (a throw, a carried ball, a hit) on Baxter at home. No tests live here."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lgp_cli.kin.fk import forward
from lgp_cli.kin.pairs import robot_of
from lgp_cli.kin.so3 import matrix_to_quat
from lgp_cli.kin.world import World

SCENE = Path(__file__).resolve().parent / "fixtures" / "verify" / "scene.g"
G = 9.81  # [m/s²]
REST = 0.74  # [m] height of a 4 cm ball resting on the table (top at .72)
ON_PLATE = 0.78  # [m] ... resting on the plate (top at .76)


@dataclass
class PlanSpec:
    """A trajectory under construction: times (T,), joints (T, J) by name, objects name -> (T, 7)."""

    times: np.ndarray
    joint_names: list[str]
    joints: np.ndarray
    objects: dict[str, np.ndarray]
    modes: list[dict] = field(default_factory=list)
    events: list[dict] = field(default_factory=list)
    settings: dict = field(default_factory=dict)
    actions: list[dict] = field(default_factory=list)  # skeleton actions, e.g. an attach at its keyframe
    entries: list[dict] = field(default_factory=list)  # skeleton entries (symbol, frames, start, end phases)

    def mode(self, frame: str, kind: str, parent: str | None, start: int, end: int) -> PlanSpec:
        self.modes.append({"frame": frame, "kind": kind, "parent": parent, "start": start, "end": end})
        return self

    def event(self, symbol: str, frames: list[str], s: int, action: int = 1) -> PlanSpec:
        self.events.append({"symbol": symbol, "frames": frames, "slice": s, "action": action})
        return self

    def action(self, text: str, s: int) -> PlanSpec:
        """Append skeleton action `text` (e.g. "attach a b baxterL") with its keyframe at slice s."""
        name, *args = text.split()
        self.actions.append({"index": len(self.actions) + 1, "action": f"({text})", "name": name, "args": args,
                             "phase": float(len(self.actions) + 1), "time": float(self.times[s]), "slice": s})
        return self

    def doc(self, scene: Path = SCENE) -> dict:
        sha = hashlib.sha256(scene.read_bytes()).hexdigest()
        return {
            "format": "lgp-plan", "version": 1, "lgp_version": "test",
            "inputs": {"scene": {"path": str(scene), "sha256": sha},
                       "domain": {"path": "domains/tool_use.g", "sha256": "0" * 64}},
            "skeleton": {"actions": self.actions, "entries": self.entries}, "levels": [], "feasible": True, "cost": 0.0,
            "trajectory": {"level": "path", "times": self.times.tolist(), "joint_names": self.joint_names,
                           "joints": self.joints.tolist(),
                           "objects": {k: v.tolist() for k, v in self.objects.items()},
                           "modes": self.modes, "events": self.events},
            "settings": self.settings, "timings": {},
        }

    def write(self, path: Path, scene: Path = SCENE) -> Path:
        path.write_text(json.dumps(self.doc(scene)))
        return path


def robot_joints(world: World) -> list[str]:
    model = world.model
    return [b.name for b in model.blocks if robot_of(model, model.index[b.frame]) is not None]


def object_frames(world: World) -> list[str]:
    """Every non-robot frame with a shape: what plan.json lists under objects."""
    model = world.model
    return [f.name for f in world.scene.frames.values()
            if f.shape is not None and robot_of(model, model.index[f.name]) is None]


def pose7(pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """(..., 3) and (..., 3, 3) -> (..., 7) x y z qw qx qy qz."""
    return np.concatenate([pos, matrix_to_quat(rot)], axis=-1)


def at_home(world: World, T: int, dt: float = 0.05) -> PlanSpec:
    """T slices, robot and every object where the scene puts them (all in their initial mode)."""
    names = robot_joints(world)
    q0 = np.array([world.model.q0[world.model.block(n).start] for n in names])
    home = world.home
    objects = {n: np.tile(pose7(home.position(n)[0], home.rotation(n)[0]), (T, 1)) for n in object_frames(world)}
    spec = PlanSpec(np.arange(T) * dt, names, np.tile(q0, (T, 1)), objects)
    for n in ("ball", "held", "puckA", "puckB"):
        spec.mode(n, "initial", "table1" if n != "held" else None, 0, T - 1)
    return spec


def _drop_modes(spec: PlanSpec, frame: str) -> None:
    spec.modes = [m for m in spec.modes if m["frame"] != frame]


def throw(world: World, flight: float = 0.55, n_flight: int = 10, g: float = G, dt: float = 0.05,
          rest_before: int = 5, rest_after: int = 5) -> PlanSpec:
    """The ball rests on the table, flies on a parabola with gravity g to the plate, rests on the plate.

    Slices 0..rest_before-1 rest (the last is the launch point), n_flight slices in the air spaced
    flight/(n_flight+1), then the landing slice and rest_after-1 more at rest on the plate.
    """
    launch = np.array([0.5, 0.5, REST])
    land = np.array([1.3, 0.5, ON_PLATE])
    h = flight / (n_flight + 1)
    t_rest = np.arange(rest_before) * dt
    t_fly = t_rest[-1] + h * np.arange(1, n_flight + 2)  # flight slices and the landing
    t_after = t_fly[-1] + dt * np.arange(1, rest_after)
    times = np.concatenate([t_rest, t_fly, t_after])
    spec = at_home(world, len(times))
    spec.times = times
    v0 = (land - launch) / flight + np.array([0.0, 0.0, 0.5 * g * flight])
    tau = (t_fly - t_rest[-1])[:, None]
    path = launch + v0 * tau - 0.5 * g * tau**2 * np.array([0.0, 0.0, 1.0])
    ball = spec.objects["ball"]
    ball[rest_before:rest_before + n_flight + 1, :3] = path
    ball[rest_before + n_flight:, :3] = land
    _drop_modes(spec, "ball")
    first_flight, landing = rest_before, rest_before + n_flight
    spec.mode("ball", "initial", "table1", 0, first_flight - 1)
    spec.mode("ball", "dynamic", None, first_flight, landing - 1)
    spec.mode("ball", "stableOn", "plate", landing, len(times) - 1)
    spec.event("above", ["ball", "plate"], landing, 2)
    return spec


def carry(world: World, T: int = 12, dt: float = 0.1) -> PlanSpec:
    """baxterL swings its arm out and up, the ball `held` following at a constant relative pose."""
    spec = at_home(world, T, dt)
    names = spec.joint_names
    w = np.linspace(0.0, 1.0, T)
    spec.joints[:, names.index("left_s0")] += 0.5 * w
    spec.joints[:, names.index("left_s1")] -= 0.3 * w
    spec.joints[:, names.index("left_e1")] -= 0.4 * w
    model = world.model
    q = np.tile(model.q0, (T, 1))
    for j, n in enumerate(names):
        q[:, model.block(n).start] = spec.joints[:, j]
    kin = forward(model, q)
    home = world.home
    Rg0, pg0 = home.rotation("baxterL")[0], home.position("baxterL")[0]
    rel_p = Rg0.T @ (home.position("held")[0] - pg0)
    rel_R = Rg0.T @ home.rotation("held")[0]
    Rg, pg = kin.rotation("baxterL"), kin.position("baxterL")
    spec.objects["held"] = pose7(pg + np.einsum("sij,j->si", Rg, rel_p), Rg @ rel_R)
    _drop_modes(spec, "held")
    spec.mode("held", "stable", "baxterL", 0, T - 1)
    return spec


def _slide(x0: float, u: float, tau: np.ndarray, mu_g: float) -> np.ndarray:
    """x(τ) = x0 + u τ - μg τ²/2 (no stop within τ)."""
    assert (u - mu_g * tau >= 0).all(), "the slide must not stop inside the plan"
    return x0 + u * tau - 0.5 * mu_g * tau**2


def hit(world: World, friction: float = 0.0, T: int = 10, s_hit: int = 4, dt: float = 0.04) -> PlanSpec:
    """puckA (2 kg) slides into puckB (1 kg) along +x; at slice s_hit they touch and exchange momentum
    (elastic: A keeps 1/3 of its discrete velocity, B gets 4/3 of it), then both slide on."""
    spec = at_home(world, T, dt)
    mu_g = friction * G
    t = spec.times
    th = t[s_hit]
    xa0, xb0 = 0.6, 0.8
    contact = xb0 - 0.04  # A's centre when the two 2 cm balls touch
    u0 = (contact - xa0 + 0.5 * mu_g * th**2) / th
    xa = np.empty(T)
    xa[:s_hit + 1] = _slide(xa0, u0, t[:s_hit + 1], mu_g)
    v_in = (xa[s_hit] - xa[s_hit - 1]) / dt  # discrete velocity into the hit
    va, vb = v_in / 3.0, 4.0 * v_in / 3.0  # discrete velocities out of it: 2 Δv_A + 1 Δv_B = 0
    tau = t[s_hit:] - th
    xa[s_hit:] = _slide(contact, va + 0.5 * mu_g * dt, tau, mu_g)
    xb = np.full(T, xb0)
    xb[s_hit:] = _slide(xb0, vb + 0.5 * mu_g * dt, tau, mu_g)
    spec.objects["puckA"][:, 0] = xa
    spec.objects["puckB"][:, 0] = xb
    _drop_modes(spec, "puckA")
    _drop_modes(spec, "puckB")
    spec.mode("puckA", "dynamicOn", "table1", 0, s_hit).mode("puckA", "dynamicOn", "table1", s_hit, T - 1)
    spec.mode("puckB", "initial", "table1", 0, s_hit).mode("puckB", "dynamicOn", "table1", s_hit, T - 1)
    spec.event("touch", ["puckA", "puckB"], s_hit, 1).event("impulse", ["puckA", "puckB"], s_hit, 1)
    if friction:
        spec.settings["friction"] = friction
    return spec
