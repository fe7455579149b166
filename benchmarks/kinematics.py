"""Kinematics and geometry speed: Baxter (the shipped setup, 14 arm DoFs) with three objects in three
modes (a ball held by the right gripper: free joint; a hook lying on the table: x, y, yaw; a box in
flight: free joint), 100 slices at once; and single signed-distance queries with witness points.
Medians over repeated single calls, first with the default allocator, then with `keep_freed_memory()`
(what the solver's entry point should call; see lgp_cli/kin/memory.py).

    .venv/bin/python benchmarks/kinematics.py [--runs 300] [--slices 100]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from machine import describe

from lgp_cli.kin.distance import DistanceQuery
from lgp_cli.kin.fk import forward
from lgp_cli.kin.memory import keep_freed_memory
from lgp_cli.kin.switch import apply_switch, free_flight, free_relative
from lgp_cli.kin.world import World
from lgp_cli.lang.scene import load_scene

ROOT = Path(__file__).resolve().parent.parent
OBJECTS = """
body redBall { type=ssBox size=[.06 .06 .06 .02] color=[1 0 0] contact, logical={ object } }
joint (table1 redBall) { from=<T t(0 0 .02) t(0 .7 .03)> type=JT_rigid }
body nostick {}
shape stick (nostick) { type=ssBox size=[.8 .025 .04 .01] contact, logical={ object } }
shape stickTip (nostick) { rel=<T t(.4 .1 0) d(90 0 0 1)> type=ssBox size=[.2 .026 .04 .01] contact,
                           logical={ object } }
joint (table1 nostick) { from=<T t(0 0 .02) t(-.2 -.7 .02)> type=JT_rigid }
body box1 { type=ssBox size=[.1 .1 .1 .01] contact, logical={ object } }
joint (table1 box1) { from=<T t(0 0 .02) t(.3 0 .05)> type=JT_rigid }
"""


def median_us(fn: Callable[[], object], runs: int, warmup: int = 20) -> float:
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e6


def build(scene_path: Path) -> tuple[World, object]:
    world = World(load_scene(scene_path))
    model = apply_switch(world.model, free_relative("redBall", "baxterR"))
    model = apply_switch(model, world.place_on("stick", "table1"))  # the hook, re-rooted at its shaft
    model = apply_switch(model, free_flight("box1"))
    return world, model


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=300)
    parser.add_argument("--slices", type=int, default=100)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scene_path = Path(tmp) / "bench.g"
        scene_path.write_text(f"Include='{ROOT / 'scenes/robots/baxter.g'}'\n{OBJECTS}")
        world, model = build(scene_path)
    S = args.slices
    rng = np.random.default_rng(0)
    q = np.tile(model.q0, (S, 1)) + 0.2 * rng.standard_normal((S, model.n_vars))
    queried = ["baxterR", "baxterL", "redBall", "stick", "stickTip", "box1"]
    every = list(range(len(model.frames)))

    def fk_all():
        kin = forward(model, q)
        return kin, kin.link_jacobian, kin.pos, kin.rot  # every nonzero link Jacobian column, every frame pose

    kin = fk_all()[0]
    ball, stick = world.shape("redBall"), world.shape("stickTip")
    query = DistanceQuery(ball.geometry, stick.geometry)
    Rb, pb = kin.rotation(ball.index)[0], kin.position(ball.index)[0]
    Rs, ps = kin.rotation(stick.index)[0], kin.position(stick.index)[0]
    hit = query(Rb, pb, Rs, ps)
    pair_set = world.pair_set(model)
    kin1 = forward(model, q[:1])

    cases = [
        (f"forward(): poses and twists of all {model.n_links} links", lambda: forward(model, q), None),
        ("forward + all link Jacobians + all frame poses", fk_all, 2000.0),
        (f"  dense pos+ang Jacobians of {len(queried)} frames (S, 6, 3, n)",
         lambda: (kin.jacobian_pos(queried), kin.jacobian_ang(queried)), None),
        (f"  dense pos+ang Jacobians of all {len(every)} frames",
         lambda: (kin.jacobian_pos(every), kin.jacobian_ang(every)), None),
        ("signed distance + witness points, one pair (ssBox-ssBox)", lambda: query(Rb, pb, Rs, ps), 20.0),
        (f"  all {len(pair_set.pairs)} collision pairs of one slice, per pair",
         lambda: pair_set.distances(kin1), None),
    ]
    print(f"machine: {describe()}")
    print(f"model: {model!r} ({len(model.frames)} frames, {S} slices), redBall-stickTip distance {hit.distance:.4f} m")
    print(f"{'':58} {'default malloc':>16} {'keep_freed_memory':>18}  target")
    results = {label: [median_us(fn, args.runs)] for label, fn, _ in cases}
    keep_freed_memory()
    for label, fn, _ in cases:
        results[label].append(median_us(fn, args.runs))
    for label, _, target in cases:
        a, b = results[label]
        if "per pair" in label:
            a, b = a / len(pair_set.pairs), b / len(pair_set.pairs)
        unit = "us" if max(a, b) < 1000 else "ms"
        scale = 1.0 if unit == "us" else 1e-3
        goal = "" if target is None else (f"< {target:g} us" if target < 1000 else f"< {target / 1000:g} ms")
        print(f"{label:<58} {a * scale:>13.3f} {unit} {b * scale:>15.3f} {unit}  {goal}")
    print(f"(medians of {args.runs} single calls after 20 warm-up calls)")


if __name__ == "__main__":
    main()
