"""Attachments: two pieces joined in the scene (a rigid joint with `attached=[X Y]`) or by an action
`attach X Y G` keep their relative pose from the start (or the attach keyframe) until a `break` of the
pair (its keyframe, where they are still joined) or the plan's end; and at an attach keyframe the two
regions touch (|signed distance| [m] within the tolerance).

The spans come from the scene and the skeleton's actions, not from the modes the optimizer wrote, so an
attachment dropped or cut short in the modes is still held to its pose. Actions follow
domains/tool_creation.g: `attach X Y G` and `break X Y G` name the two regions first.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ..context import Context
from ..geometry import distance_geometry, frame_distance
from ..report import Finding, Unchecked
from ..rotations import relative_angle

ATTACH, BREAK = "attach", "break"


@dataclass(frozen=True)
class Span:
    """Region `second` stays fixed to region `first` on slices start..end inclusive; `since` says why."""

    first: str
    second: str
    start: int
    end: int
    since: str  # "the scene" or "action K"


def attachment_spans(ctx: Context) -> Iterator[Span | Unchecked]:
    """Every span of an attachment over the plan, in the order the spans close."""
    opened: dict[frozenset[str], tuple[str, str, int, str]] = {
        frozenset((a.first, a.second)): (a.first, a.second, 0, "the scene") for a in ctx.scene.attachments}
    for step in ctx.plan.actions:
        if step.name not in (ATTACH, BREAK):
            continue
        text = f"{step.name} {' '.join(step.args)}"
        if len(step.args) < 2 or step.slice is None:
            yield Unchecked(f"{text} (action {step.index}): no two regions or no keyframe slice")
            continue
        x, y = step.args[:2]
        missing = [f for f in (x, y) if f not in ctx.scene.frames]
        if missing:
            yield Unchecked(f"{text} (action {step.index}): {', '.join(missing)} not in the scene")
            continue
        key, s = frozenset((x, y)), step.slice
        if key in opened:
            first, second, start, since = opened.pop(key)
            yield Span(first, second, start, s, since)
        elif step.name == BREAK:
            yield Unchecked(f"{text} (action {step.index}) at slice {s}: {x} and {y} are not attached")
        if step.name == ATTACH:
            opened[key] = (x, y, s, f"action {step.index}")
    T = ctx.plan.slices
    for first, second, start, since in opened.values():
        yield Span(first, second, start, T - 1, since)


def _drift(ctx: Context, span: Span) -> Iterator[Finding]:
    p, R = ctx.slices.relative(span.first, span.second)
    if span.since == "the scene":
        p0, R0 = (a[0] for a in ctx.home.relative(span.first, span.second))
        ref = "the scene's relative pose"
    else:
        p0, R0 = p[span.start], R[span.start]
        ref = f"slice {span.start}"
    cut = slice(span.start, span.end + 1)
    frames = (span.second, span.first)
    detail = f"attached since {span.since}, until slice {span.end}; vs {ref}"
    for kind, values in (("attached position", np.linalg.norm(p[cut] - p0, axis=1)),
                         ("attached rotation", relative_angle(R0, R[cut]))):
        k = int(np.argmax(values))
        yield Finding(kind, float(values[k]), frames, span.start + k, float(ctx.times[span.start + k]), detail=detail)


def _touch(ctx: Context, span: Span) -> Finding:
    a, b, s = span.first, span.second, span.start
    (ga, _), (gb, _) = distance_geometry(ctx.world, a), distance_geometry(ctx.world, b)
    ia, ib = ctx.slices.index(a), ctx.slices.index(b)
    hit = frame_distance(ga, gb, (ctx.slices.pos[s, ia], ctx.slices.rot[s, ia]),
                         (ctx.slices.pos[s, ib], ctx.slices.rot[s, ib]))
    return Finding("attach touch", abs(float(hit.distance)), (a, b), s, float(ctx.times[s]),
                   detail=f"signed distance {hit.distance:.3g} m at the keyframe of {span.since}")


def check_attach(ctx: Context) -> Iterator[Finding | Unchecked]:
    for span in attachment_spans(ctx):
        if isinstance(span, Unchecked):
            yield span
            continue
        yield from _drift(ctx, span)
        if span.since != "the scene":
            yield _touch(ctx, span)
