"""The `wavelander` command (installed as wavelander.cli): parse flags and Hydra overrides, compose the config,
dispatch to a stage.

Heavy libraries (torch, MuJoCo, MLflow, Hydra) are imported inside the commands, so `--help` stays fast.
"""

from __future__ import annotations

import functools
import shlex
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer
from wavelander.cli.dry_run import print_config
from wavelander.cli.given_once import check_given_once
from wavelander.cli.help import Command, groups_help, presets
from wavelander.cli.options import DryRun, Overrides, Policy, Rerun, ShippedPolicy
from wavelander.cli.rerun import interrupt_message, note_drift, rerun_folder, restored_overrides, resumed_folder
from wavelander.cli.usage import OneLineErrors

from wavelander import __version__

GROUPS_HELP = groups_help()
app = typer.Typer(
    cls=OneLineErrors,
    name="wavelander",
    help="Train, evaluate, sweep and export learned landing controllers for UAVs on wave-disturbed decks.\n\n"
    "Every command takes Hydra overrides, e.g. `wavelander train vehicle=x2 wave=60deg`.",
    epilog=GROUPS_HELP,
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
)


command = functools.partial(app.command, cls=Command, epilog=GROUPS_HELP)
"""app.command for a command that takes overrides: flags untyped in its help, the config groups listed below it."""


def _flags(settings: dict[str, object]) -> list[str]:
    from wavelander.config.compose import quote_value

    """The flags given on the command line as config overrides (None: not given), placed before the user's own
    overrides; composing them validates them and the run's config.yaml and MLflow params record them."""
    return [f"{key}={quote_value(value)}" for key, value in settings.items() if value is not None]


def _fail(message: str, code: int) -> typer.Exit:
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(code)


def _guarded(action: Callable[[], None]) -> None:
    """Run a command; user errors become one line on stderr and a non-zero exit, never a traceback."""
    from wavelander.errors import WavelanderError

    try:
        action()
    except WavelanderError as error:
        raise _fail(error.one_line(), error.exit_code) from None
    except KeyboardInterrupt as error:
        raise _fail(interrupt_message(error), 143 if type(error).__name__ == "Terminated" else 130) from None


def _compose(stage: str, overrides: list[str], rerun: Path | None = None):
    from wavelander.config import compose
    from wavelander.runtime.registry import prefer_offscreen_gl
    from wavelander.stages.composition import preflight, stage_overrides
    from wavelander.stages.flown_policy import resolve_policy

    prefer_offscreen_gl(stage)  # before the checks below import MuJoCo
    folder = rerun_folder(stage, overrides, rerun)
    given = overrides
    if folder is not None:
        overrides = restored_overrides(folder, overrides, rerun is not None)
    full = stage_overrides(stage, overrides)
    config = compose(full)
    if folder is not None:
        note_drift(folder, config, given)
    preflight(stage, config)
    config, choice = resolve_policy(stage, config)
    return config, full, choice


def _dispatch(stage: str, overrides: list[str], dry_run: bool, rerun: Path | None = None, **options: Any) -> None:
    def action() -> None:
        check_given_once(overrides)
        config, full, choice = _compose(stage, overrides, rerun)
        folder, done = resumed_folder(stage, config, full)
        if folder is not None:
            options["run_dir"] = folder
        if choice is not None:
            typer.echo(choice.line(), err=True)
        if dry_run:
            print_config(config)
            return
        if done is not None:
            typer.echo(done, err=True)
            typer.echo(f"run folder: {folder}")
            return
        from wavelander.runtime import distributed, registry

        registry.resolve(stage)
        if stage == "evaluate" and choice is not None and choice.loaded is not None:
            options["policy"] = choice.loaded  # loaded once, before the run folder exists
        run_dir = registry.run_stage(stage, config, full, argv=sys.argv, **options)
        if distributed.launched().lead:  # under torchrun the other ranks print nothing
            typer.echo(f"run folder: {run_dir}")

    _guarded(action)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"wavelander {__version__}")
        raise typer.Exit()


@app.callback()
def main_options(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """wavelander: learned landing on wave-disturbed platforms."""


@command()
def train(overrides: Overrides = None, config: Rerun = None, dry_run: DryRun = False) -> None:
    """Train the WaveLander policy with rsl-rl PPO (CPU preset without CUDA); resume with resume=<run>."""
    _dispatch("train", overrides or [], dry_run, rerun=config)


@command("eval")
def evaluate(
    overrides: Overrides = None,
    seeds: Annotated[int | None, typer.Option(min=1, help="Paired seeds per cell.")] = None,
    policy: Policy = None,
    traces: Annotated[int | None, typer.Option(min=0, help="Write per-step traces of the first K seeds.")] = None,
    grid: Annotated[
        str | None,
        typer.Option(help=f"Evaluation preset to run (eval=): {', '.join(presets('eval'))}; paper is the full grid."),
    ] = None,
    shards: Annotated[int | None, typer.Option(help="Jobs the paired seeds are split over (eval.shards, 1).")] = None,
    launcher: Annotated[str | None, typer.Option(help="joblib, submitit_local or submitit_slurm (shards).")] = None,
    config: Rerun = None,
    dry_run: DryRun = False,
) -> None:
    """Evaluate vertical strategies in MuJoCo on paired seeds and write the paper's table and figures."""
    extra = [f"eval={grid}"] if grid else []
    extra += _flags({"eval.seeds": seeds, "eval.policy": policy, "eval.traces": traces})
    extra += _flags({"eval.shards": shards, "eval.launcher": launcher})
    _dispatch("evaluate", extra + (overrides or []), dry_run, rerun=config)


@command()
def export(
    source: Annotated[str, typer.Argument(help="Training run folder, checkpoint file, or MLflow run id.")],
    overrides: Overrides = None,
    dry_run: DryRun = False,
) -> None:
    """Export a checkpoint to TorchScript and ONNX with the normaliser baked in."""
    named = any(o.startswith("run_name=") for o in overrides or [])
    label = {} if named else {"run_name": _export_label(source)}
    _dispatch("export", _flags({"export.source": source, **label}) + (overrides or []), dry_run)


def _export_label(source: str) -> str:
    """The export run's name: its source run folder's whole name (and the checkpoint's), not a path cut short."""
    path = Path(source)
    if path.suffix == ".pt":
        return f"export_{path.parent.parent.name}_{path.stem}"
    return f"export_{path.name}"


@command()
def ablate(
    overrides: Overrides = None,
    seeds: Annotated[int | None, typer.Option(min=1, help="Paired evaluation seeds per cell.")] = None,
    train_seeds: Annotated[int | None, typer.Option(min=1, help="Training seeds per cell.")] = None,
    launcher: Annotated[str | None, typer.Option(help="basic, joblib, submitit_local or submitit_slurm.")] = None,
    n_jobs: Annotated[int | None, typer.Option(min=1, help="Parallel cells for the joblib launcher.")] = None,
    yes: Annotated[bool, typer.Option("--yes", help="Run a sweep larger than ablation.max_cells.")] = False,
    dry_run: Annotated[bool, typer.Option("--dry-run", help="List the cells and what each runs, then exit.")] = False,
) -> None:
    """Sweep config values in Hydra syntax (a=1,2 b=range(3) c=glob(*)); train, export and evaluate each cell."""

    def action() -> None:
        from wavelander.ablation.launch import check_size, describe
        from wavelander.ablation.plan import build_plan, sweep_dir
        from wavelander.ablation.sweep import expand
        from wavelander.config import compose
        from wavelander.runtime.registry import run_stage

        flags = {"seeds": seeds, "train_seeds": train_seeds, "launcher": launcher, "n_jobs": n_jobs}
        settings = [f"ablation.{k}={v}" for k, v in flags.items() if v is not None]
        sweep = expand(settings + (overrides or []))
        config = compose(list(sweep.fixed))
        check_size(config, sweep, yes)
        plan = build_plan(config, sweep)
        if dry_run:
            describe(config, sweep, plan)
            return
        folder = sweep_dir(config, sweep)
        run_stage("ablate", config, list(sweep.fixed), argv=sys.argv, run_dir=folder, plan=plan)
        typer.echo(f"sweep folder: {folder}")

    _guarded(action)


@command()
def tune(
    overrides: Overrides = None,
    trials: Annotated[
        int | None, typer.Option(min=1, help="Finished trials the study holds (tune.trials, 20).")
    ] = None,
    seeds: Annotated[int | None, typer.Option(min=1, help="Paired tuning seeds per cell (tune.seeds, 20).")] = None,
    metric: Annotated[str | None, typer.Option(help="Objective over the cells (tune.metric, success_rate).")] = None,
    dry_run: Annotated[bool, typer.Option("--dry-run", help="List the search space and settings, then exit.")] = False,
) -> None:
    """Tune config keys with Optuna (a=interval(0.1,0.5) b=choice(x,y) c=range(1,5)) on tuning seeds of their own;
    the best overrides go to best.yaml and one line. Training keys train each trial (as ablate's cells)."""

    def action() -> None:
        from wavelander.runtime.registry import run_stage
        from wavelander.tuning.space import parse_space
        from wavelander.tuning.study import check_seeds, describe, study_dir

        flags = _flags({"tune.trials": trials, "tune.seeds": seeds, "tune.metric": metric})
        space = parse_space(flags + (overrides or []))
        config, full, _ = _compose("tune", list(space.fixed))
        check_seeds(config)
        folder = study_dir(config, space)
        if dry_run:
            typer.echo(describe(config, space, folder))
            return
        run_stage("tune", config, full, argv=sys.argv, run_dir=folder, space=space)
        typer.echo(f"study folder: {folder}")

    _guarded(action)


@command()
def reproduce(
    overrides: Overrides = None,
    seeds: Annotated[int | None, typer.Option(min=1, help="Paired seeds per cell (paper: 100).")] = None,
    policy: ShippedPolicy = None,
    extended: Annotated[
        bool, typer.Option("--extended", help="Every strategy, ship-like and out-of-band motion (eval=extended).")
    ] = False,
    dry_run: DryRun = False,
) -> None:
    """Reproduce the paper's Table II with the shipped policy: both vehicles x 30/40/60 deg x 100 paired seeds."""
    extra = ["eval=extended"] if extended else []
    extra += _flags({"eval.seeds": seeds, "eval.policy": policy})
    _dispatch("reproduce", extra + (overrides or []), dry_run)


@command()
def waves(
    overrides: Overrides = None,
    seeds: Annotated[int | None, typer.Option(min=1, help="Realisations to sample (waves.seeds, 20).")] = None,
    out: Annotated[
        Path | None, typer.Option(help="Folder for waves.json and waves.png (default: a run folder).")
    ] = None,
    duration: Annotated[
        float | None, typer.Option(min=0.1, help="Seconds per realisation (waves.duration_s, 30).")
    ] = None,
    dry_run: DryRun = False,
) -> None:
    """Sample platform-motion realisations and show their realised statistics and a figure."""
    extra = _flags({"waves.seeds": seeds, "waves.duration_s": duration})
    _dispatch("waves", extra + (overrides or []), dry_run, run_dir=out)


@command()
def fly(
    overrides: Overrides = None,
    connect: Annotated[str | None, typer.Option(help="MAVLink connection, e.g. udpin:127.0.0.1:14540.")] = None,
    policy: ShippedPolicy = None,
    autopilot: Annotated[str | None, typer.Option(help="auto, ardupilot (GUIDED) or px4 (OFFBOARD).")] = None,
    arm: Annotated[bool | None, typer.Option("--arm/--no-arm", help="Arm the vehicle before taking over.")] = None,
    failsafe: Annotated[str | None, typer.Option(help="On stale data: climb (then hold) or hold.")] = None,
    camera: Annotated[str | None, typer.Option(help="V4L2 device or video file for the tag estimate.")] = None,
    backend: Annotated[
        str | None, typer.Option(help="torchscript (policy.pt) or onnx (policy.onnx through onnxruntime).")
    ] = None,
    dry_run: DryRun = False,
) -> None:
    """Land a real or simulated vehicle: the exported policy as a MAVLink offboard node (velocity setpoints)."""
    settings = {"connect": connect, "policy": policy, "autopilot": autopilot, "arm": arm, "failsafe": failsafe}
    settings |= {"camera": camera, "backend": backend}
    extra = _flags({f"deploy.{key}": value for key, value in settings.items()})
    _dispatch("fly", extra + (overrides or []), dry_run)


@command("sim-mavlink")
def sim_mavlink(
    overrides: Overrides = None,
    with_node: Annotated[
        bool | None, typer.Option("--with-node", help="Also run `fly` against it in this process.")
    ] = None,
    connect: Annotated[str | None, typer.Option(help="Where the endpoint sends, e.g. udpout:127.0.0.1:14540.")] = None,
    autopilot: Annotated[str | None, typer.Option(help="Flavour to imitate: ardupilot or px4.")] = None,
    latency: Annotated[float | None, typer.Option(min=0.0, help="One-way latency in seconds.")] = None,
    loss: Annotated[float | None, typer.Option(min=0.0, max=0.99, help="Message loss probability.")] = None,
    perception: Annotated[
        str | None, typer.Option(help="Tag estimate from sim 'state' or rendered 'apriltag'.")
    ] = None,
    policy: Policy = None,
    dry_run: DryRun = False,
) -> None:
    """Serve our MuJoCo vehicle behind a MAVLink endpoint (MAVLink-in-the-loop, not ArduPilot or PX4 SITL)."""
    settings = {"with_node": with_node, "connect": connect, "autopilot": autopilot, "latency_s": latency, "loss": loss}
    extra = _flags({f"deploy.sim.{key}": value for key, value in {**settings, "perception": perception}.items()})
    extra += _flags({"deploy.policy": policy})
    _dispatch("sim-mavlink", extra + (overrides or []), dry_run)


@command()
def render(
    overrides: Overrides = None,
    episodes: Annotated[int | None, typer.Option(min=1, help="First K evaluation episodes to film (1).")] = None,
    perception: Annotated[
        str | None, typer.Option(help="Tag estimate from sim 'state' (default) or rendered 'apriltag'.")
    ] = None,
    fps: Annotated[int | None, typer.Option(min=1, help="Video frame rate (25).")] = None,
    width: Annotated[int | None, typer.Option(min=16, help="Frame width per view (320).")] = None,
    height: Annotated[int | None, typer.Option(min=16, help="Frame height per view (240).")] = None,
    policy: Policy = None,
    dry_run: DryRun = False,
) -> None:
    """Write an MP4 (chase camera beside the onboard camera) of the first K episodes, logged to MLflow."""
    settings = {"episodes": episodes, "perception": perception, "fps": fps, "width": width, "height": height}
    extra = _flags({f"deploy.render.{k}": v for k, v in settings.items()}) + _flags({"deploy.policy": policy})
    _dispatch("render", extra + (overrides or []), dry_run)


@command("eval-perception")
def eval_perception(
    overrides: Overrides = None,
    seeds: Annotated[int | None, typer.Option(min=1, help="Paired seeds (deploy.perception_seeds, 10).")] = None,
    policy: Policy = None,
    dry_run: DryRun = False,
) -> None:
    """Fly the same paired seeds on the simulator's tag pose and on rendered AprilTag estimates, side by side."""
    extra = _flags({"deploy.perception_seeds": seeds, "deploy.policy": policy})
    _dispatch("eval-perception", extra + (overrides or []), dry_run)


@app.command(cls=Command)
def ui(
    overrides: Overrides = None,
    port: Annotated[int, typer.Option(min=1, max=65535, help="Port on 127.0.0.1.")] = 5000,
    dry_run: Annotated[bool, typer.Option("--dry-run", help="Print the store and the address, then exit.")] = False,
) -> None:
    """Start the MLflow UI on 127.0.0.1 over the same store the runs log to (one worker, no job runner)."""

    def action() -> None:
        import os

        from wavelander.runtime.redact import redact
        from wavelander.runtime.tracking import resolve_uri
        from wavelander.runtime.ui_server import STORE_VARIABLE, check_port, serve, ui_command, ui_environment

        config, _, _ = _compose("ui", overrides or [])
        uri = resolve_uri(config.tracking, config.output_dir)
        typer.echo(f"MLflow UI for {redact(uri)} on http://127.0.0.1:{port}")
        if dry_run:
            typer.echo(f"{STORE_VARIABLE}={shlex.quote(redact(uri))} {shlex.join(ui_command(port))}")
            return
        check_port(port)
        raise typer.Exit(serve(ui_command(port), ui_environment(uri, os.environ)))

    _guarded(action)


def main() -> None:
    """Console-script and `python -m wavelander` entry point; one program name, so that shell completion
    (_WAVELANDER_COMPLETE) works for both."""
    app(prog_name="wavelander")
