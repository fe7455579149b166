"""The `lgp` command line. The only place where errors become exit statuses.

Exit status: 0 success, 1 a check failed (e.g. verify), 2 bad input, 3 no plan found.
"""

from __future__ import annotations

import json
import sys
import time

import click

from . import __version__
from .errors import LangError, LgpError
from .lang.domain import Domain, load_domain
from .lang.scene import Scene, load_scene
from .logic.problem import Problem, make_problem
from .logic.skeletons import ExpansionStats, enumerate_skeletons
from .optim.result import LEVELS

EXIT_BAD_INPUT = 2
EXIT_NO_PLAN = 3


def _fail(error: LgpError) -> None:
    positioned = isinstance(error, LangError) and error.pos is not None
    click.echo(str(error) if positioned else f"error: {error}", err=True)
    sys.exit(EXIT_BAD_INPUT)


def _load(scene_path: str, domain_path: str) -> Problem:
    try:
        scene: Scene = load_scene(scene_path)
        domain: Domain = load_domain(domain_path)
        problem = make_problem(scene, domain)
    except LgpError as exc:
        _fail(exc)
    for warning in (*scene.warnings, *domain.warnings):
        click.echo(f"warning: {warning}", err=True)
    return problem


_existing = click.Path(exists=True, dir_okay=False)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="lgp")
def main() -> None:
    """Logic-Geometric Programming: plan with tools, and make tools."""


@main.command()
@click.argument("scene", type=_existing)
@click.argument("domain", type=_existing)
def check(scene: str, domain: str) -> None:
    """Load SCENE and DOMAIN; list frames, objects, initial facts and the decisions available at the start."""
    problem = _load(scene, domain)
    frames = problem.scene.frames
    robot_links = {link for r in problem.scene.robots for link in r.links}
    joints = [f for f in frames.values() if f.joint is not None and f.joint.type.dofs > 0]
    click.echo(f"scene   {scene}: {len(frames)} frames ({len(robot_links)} robot links), "
               f"{len(joints)} moving joints")
    for robot in problem.scene.robots:
        click.echo(f"robot   {robot.name}: {robot.urdf}")
    click.echo("frames with logic tags:")
    for frame in problem.scene.logical_frames():
        shape = f"{frame.shape.type.name} {list(frame.shape.size)}" if frame.shape else "no shape"
        parent = frame.parent or "world"
        click.echo(f"  {frame.name:<14} on {parent:<14} {shape:<34} {{{', '.join(frame.logical)}}}")
    objects = sorted({f.name for f in problem.scene.logical_frames() if "object" in f.logical})
    click.echo(f"objects: {', '.join(objects) if objects else '(none)'}")
    click.echo(f"domain  {domain}: {len(problem.domain.decisions)} decision rules, {len(problem.domain.rules)} "
               f"world rules, {len(problem.domain.quit_rules)} goal rules")
    facts = problem.logic.facts_text(problem.start)
    click.echo(f"initial facts ({len(facts)}):")
    for fact in facts:
        click.echo(f"  {fact}")
    successors = problem.logic.successors(problem.start)
    click.echo(f"decisions at the start ({len(successors)}):")
    for succ in successors:
        geometry = " ".join(str(g) for g in succ.geometry)
        goal = "   [goal]" if succ.quit else ""
        click.echo(f"  {succ.decision}" + (f"   -> {geometry}" if geometry else "") + goal)


@main.command()
@click.argument("scene", type=_existing)
@click.argument("domain", type=_existing)
@click.option("--depth", "-d", type=click.IntRange(1, 12), default=3, show_default=True,
              help="Longest plan, in actions.")
@click.option("--limit", "-k", type=click.IntRange(1), default=None, help="Stop after K plans.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document instead of text.")
def skeletons(scene: str, domain: str, depth: int, limit: int | None, as_json: bool) -> None:
    """List the symbolic plans that reach the goal within DEPTH actions, shortest first."""
    problem = _load(scene, domain)
    stats = ExpansionStats()
    start = time.perf_counter()
    found = []
    for skeleton in enumerate_skeletons(problem.logic, problem.start, depth, stats):
        found.append(skeleton)
        if limit is not None and len(found) >= limit:
            break
    seconds = time.perf_counter() - start
    if as_json:
        doc = {
            "scene": scene, "domain": domain, "depth": depth, "limit": limit, "count": len(found),
            "seconds": seconds, "expanded": stats.expanded, "generated": stats.generated,
            "skeletons": [{"actions": list(s.decisions),
                           "geometry": [[str(g) for g in step.geometry] for step in s.steps]} for s in found],
        }
        click.echo(json.dumps(doc, indent=2))
        return
    for skeleton in found:
        click.echo(str(skeleton))
    more = " (limit reached)" if limit is not None and len(found) >= limit else ""
    click.echo(f"# {len(found)} skeletons{more} of depth <= {depth} in {seconds:.3f} s "
               f"({stats.expanded} nodes expanded, {stats.generated} generated)", err=False)


@main.command()
@click.argument("scene", type=_existing)
@click.argument("domain", type=_existing)
@click.option("--skeleton", "-s", "skeleton_text", default=None, metavar="ACTIONS",
              help='Optimize these actions, e.g. "(grasp baxterR stick) (push stickTip redBall table1)"; '
                   "without it, search for skeletons.")
@click.option("--max-depth", type=click.IntRange(1, 8), default=6, show_default=True,
              help="Search: longest skeleton, in actions.")
@click.option("--time-limit", type=click.FloatRange(min=0, min_open=True), default=300.0, show_default=True,
              help="Search: stop after this many seconds.")
@click.option("--solutions", type=click.IntRange(1), default=1, show_default=True,
              help="Search: stop after this many path-feasible plans.")
@click.option("--quiet", "-q", is_flag=True, help="Search: no progress lines.")
@click.option("--workers", type=click.IntRange(1), default=None,
              help="Search: bounds computed in parallel processes [default: the number of cores].")
@click.option("--deterministic", is_flag=True,
              help="Search: apply every bound in submission order, path bounds too: the same bounds in the same "
                   "order on every run with this worker count, unless one reaches its time limit (slower: the "
                   "workers wait for path bounds).")
@click.option("--output", "-o", "outdir", type=click.Path(file_okay=False), default=None,
              help="Folder for plan.json, plan.txt and replay.html [default: lgp-out/SCENE-NAME].")
@click.option("--level", type=click.Choice(LEVELS), default="path", show_default=True,
              help="The highest level to compute (pose, then sequence, then path).")
@click.option("--collisions", type=click.Choice(["auto", "off", "penalty", "hard"]), default="auto",
              show_default=True, help="auto: a penalty at the sequence level, hard inequalities on the path.")
@click.option("--steps", type=click.IntRange(2, 100), default=10, show_default=True, help="Path slices per action.")
@click.option("--duration", "durations", multiple=True, metavar="ACTION=SECONDS",
              help="Phase duration of an action (repeatable), e.g. --duration throw=0.5; `drop` is the "
                   "landing of a piece broken off.")
@click.option("--friction", type=click.FloatRange(min=0), default=0.0, show_default=True,
              help="Coulomb friction coefficient of sliding objects.")
@click.option("--tolerance", type=click.FloatRange(min=0, min_open=True), default=1e-3, show_default=True,
              help="Feasibility tolerance on every constraint [m, rad, ...].")
@click.option("--max-seconds", type=click.FloatRange(min=0, min_open=True), default=60.0, show_default=True,
              help="Time limit per level.")
@click.option("--polish/--no-polish", default=False, show_default=True,
              help="Refine each feasible level with IPOPT (kept only if it stays feasible and costs less).")
def solve(scene: str, domain: str, skeleton_text: str | None, max_depth: int, time_limit: float, solutions: int,
          quiet: bool, workers: int | None, deterministic: bool, outdir: str | None, level: str, collisions: str,
          steps: int,
          durations: tuple[str, ...], friction: float, tolerance: float, max_seconds: float, polish: bool) -> None:
    """Find and optimize plans: with --skeleton, that skeleton level by level (plan.json, plan.txt,
    replay.html in OUTDIR); without, a multi-bound tree search (OUTDIR/sol-K/..., summary.json,
    tree.json). Exit status 0 when a feasible plan was found, 3 when not."""
    from pathlib import Path

    from .kin.world import World
    from .logic.walk import StepError, follow, parse_decisions
    from .optim.build import OVERLAP_WEIGHT, Settings
    from .optim.nlp import SolverOptions
    from .optim.process import prepare_process
    from .optim.solve import level_row, optimize_skeleton
    from .output.write import write_plan

    prepare_process()
    problem = _load(scene, domain)
    table = {}
    for item in durations:
        name, sep, text = item.partition("=")
        try:
            table[name.strip()] = float(text)
        except ValueError:
            sep = ""
        if not sep or not name.strip() or table.get(name.strip(), 0) <= 0:
            raise click.BadParameter(f"'{item}': expected ACTION=SECONDS, e.g. throw=0.5", param_hint="--duration")
    weights = problem.domain.weights
    settings = Settings(steps=steps, collisions=collisions, friction=friction,
                        durations={**problem.domain.durations, **table},
                        overlap=weights.get("overlap", OVERLAP_WEIGHT))
    options = SolverOptions.as_lgp_solve(tolerance, max_seconds=max_seconds, polish=polish)
    target = Path(outdir) if outdir else Path("lgp-out") / Path(scene).stem
    if skeleton_text is None:
        import os

        _search(problem, scene, domain, target, settings, options, max_depth, time_limit, solutions, quiet,
                workers or os.cpu_count() or 1, deterministic)
        return
    try:
        steps_taken = follow(problem.logic, problem.start, parse_decisions(skeleton_text))
        if isinstance(steps_taken, StepError):
            raise LgpError(str(steps_taken))
        world = World(problem.scene)
    except LgpError as exc:
        _fail(exc)
    levels = LEVELS[: LEVELS.index(level) + 1]
    plan = optimize_skeleton(world, scene, domain, [str(s.decision) for s in steps_taken],
                             [s.geometry for s in steps_taken], levels=levels, settings=settings, options=options,
                             build_up=True)
    for result in plan.levels:
        click.echo(level_row(result))
        if not result.feasible:
            for violation in result.violations:
                click.echo(f"    violated: {violation}")
    try:
        written = write_plan(plan, target, problem.scene, meshes=world.meshes)
    except OSError as exc:
        _fail(LgpError(f"cannot write {target}: {exc.strerror or exc}"))
    click.echo(f"wrote {', '.join(str(p) for p in written)}")
    if not (plan.feasible and plan.levels[-1].level == level):
        last = plan.levels[-1]
        click.echo(f"no feasible plan: the skeleton is infeasible at the {last.level} level", err=True)
        sys.exit(EXIT_NO_PLAN)


def _search(problem: Problem, scene: str, domain: str, target, settings, options, max_depth: int,
            time_limit: float, wanted: int, quiet: bool, workers: int, deterministic: bool = False) -> None:
    """`lgp solve` without a skeleton: run the tree search and write what it found."""
    from .kin.world import World
    from .output.write import write_plan
    from .search.mbts import Search, SearchOptions
    from .search.report import failure_report, summary_document, tree_document, write_json

    world = World(problem.scene)
    interactive = sys.stderr.isatty()

    def progress(line: str) -> None:
        click.echo(("\r" + line) if interactive else line, err=True, nl=not interactive)

    search = Search(problem.logic, problem.start, world, scene, domain,
                    SearchOptions(max_depth=max_depth, time_limit=time_limit, solutions=wanted, settings=settings,
                                  solver=options, workers=workers, ordered=deterministic),
                    progress=None if quiet else progress)
    result = search.run()
    if interactive and not quiet:
        click.echo("", err=True)
    try:
        target.mkdir(parents=True, exist_ok=True)
        folders = []
        for k, solution in enumerate(result.solutions, start=1):
            folder = f"sol-{k}"
            solution.plan.search = {"found_after": solution.found_after, "node": solution.node.id,
                                    "expanded": result.stats.expanded, "nodes": result.stats.nodes}
            write_plan(solution.plan, target / folder, problem.scene, meshes=world.meshes)  # read once
            folders.append(folder)
        write_json(target / "summary.json", summary_document(result, folders))
        write_json(target / "tree.json", tree_document(result))
    except OSError as exc:
        _fail(LgpError(f"cannot write {target}: {exc.strerror or exc}"))
    if not result.solutions:
        for line in failure_report(result):
            click.echo(line, err=True)
        click.echo(f"no feasible plan found; see {target / 'tree.json'}", err=True)
        sys.exit(EXIT_NO_PLAN)
    click.echo(f"{'#':>2}  {'cost':>8}  {'found after':>11}  skeleton")
    for k, solution in enumerate(result.solutions, start=1):
        actions = " ".join(solution.plan.actions)
        click.echo(f"{k:>2}  {solution.plan.cost:8.4g}  {solution.found_after:9.1f} s  {actions}")
    click.echo(f"wrote {target}/sol-1..{len(result.solutions)}, summary.json, tree.json")


@main.command()
@click.argument("scene", type=_existing)
@click.option("--output", "-o", type=click.Path(dir_okay=False), default=None,
              help="HTML file to write [default: SCENE's name with .html, in the current directory].")
@click.option("--q", "joints", multiple=True, metavar="NAME=VALUE",
              help="Set a joint (repeatable). VALUE is a number [rad or m], or comma-separated numbers for a "
                   "multi-DoF joint; other joints stay at the scene's q.")
def show(scene: str, output: str | None, joints: tuple[str, ...]) -> None:
    """Write SCENE as a self-contained 3D page (meshcat HTML, opens offline from file://)."""
    from pathlib import Path

    from .output.scene_html import write_scene_html

    values: dict[str, list[float]] = {}
    for item in joints:
        name, sep, text = item.partition("=")
        try:
            values[name.strip()] = [float(v) for v in text.split(",")] if sep and name.strip() else []
        except ValueError:
            values[name.strip()] = []
        if not values[name.strip()]:
            raise click.BadParameter(f"'{item}': expected NAME=VALUE, e.g. --q right_s0=0.3", param_hint="--q")
    target = Path(output) if output else Path(Path(scene).stem + ".html")
    try:
        loaded = load_scene(scene)
        size, _ = write_scene_html(loaded, target, values)
    except LgpError as exc:
        _fail(exc)
    except OSError as exc:
        _fail(LgpError(f"cannot write {target}: {exc.strerror or exc}"))
    for warning in loaded.warnings:
        click.echo(f"warning: {warning}", err=True)
    click.echo(f"wrote {target} ({size / 1e6:.1f} MB, {len(loaded.frames)} frames)")


@main.command()
@click.argument("plan", type=click.Path(dir_okay=False))
@click.option("--tolerance", type=click.FloatRange(min=0, min_open=True), default=1e-3, show_default=True,
              help="Largest violation accepted, in each check's unit (m, rad, m/s, kg·m/s).")
@click.option("--substeps", type=click.IntRange(1), default=1, show_default=True,
              help="Collision points interpolated inside each interval between slices (1 = the midpoint).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document instead of text.")
def verify(plan: str, tolerance: float, substeps: int, as_json: bool) -> None:
    """Check PLAN (a plan.json) from its trajectory and scene alone: joint limits, modes, physics, contacts,
    collisions. Prints the largest violation of each kind; exit 0 valid, 1 invalid, 2 unreadable input."""
    from .verify import verify_file
    from .verify.plan_file import NoTrajectory

    try:
        report = verify_file(plan, tolerance=tolerance, substeps=substeps)
    except NoTrajectory as exc:
        click.echo(json.dumps({"plan": plan, "valid": False, "error": str(exc)}, indent=2) if as_json
                   else f"INVALID: {exc}")
        sys.exit(1)
    except LgpError as exc:
        _fail(exc)
    for warning in report.warnings:
        click.echo(f"warning: {warning}", err=True)
    click.echo(json.dumps(report.to_json(), indent=2) if as_json else report.to_text())
    sys.exit(0 if report.valid else 1)


if __name__ == "__main__":  # pragma: no cover
    main()
