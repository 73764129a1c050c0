"""The `tirerr` command line: one Typer command per stage, `run` chains them (CONTRACT: Command line)."""

from __future__ import annotations

import logging
import sys
import time
from pathlib import Path
from typing import List, Optional

import typer
from rich.console import Console
from rich.logging import RichHandler
from rich.markup import escape

from .config import Config, ConfigError, load_config
from .stages import BY_NAME, STAGES, execute, pipeline, run_dir_for

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Rolling resistance of a tyre on an uneven road by 3D explicit finite elements.",
)
console = Console(stderr=True)
log = logging.getLogger("tirerr")

SetOpt = typer.Option(None, "--set", help="Override a config key: dotted.key=value (YAML value); repeatable.")
OutOpt = typer.Option(None, "--out", help="Run folder (default <output_dir>/<name>).")
ForceOpt = typer.Option(False, "--force", help="Redo the stage even if its inputs are unchanged.")
VerboseOpt = typer.Option(False, "-v", "--verbose", help="Debug output.")


def _setup_logging(verbose: bool) -> None:
    level = logging.DEBUG if verbose else logging.INFO
    if not log.handlers:
        h = RichHandler(console=console, show_path=False, show_time=False, markup=False)
        log.addHandler(h)
    log.setLevel(level)
    log.propagate = False


def fail_input(msg: str) -> None:
    """Bad input: one line, exit status 2 (CONTRACT)."""
    console.print(f"[bold red]error:[/] {escape(msg)}", highlight=False, markup=True, soft_wrap=True)
    raise typer.Exit(2)


def _load(config: Path, sets: Optional[List[str]], out: Optional[Path], verbose: bool) -> tuple[Config, Path]:
    _setup_logging(verbose)
    cfg = load_config(config, sets or [])
    return cfg, run_dir_for(cfg, out)


def _guard(fn):
    """Turn user errors into exit 2 with one message; Ctrl-C into exit 130 without a traceback."""
    try:
        return fn()
    except ConfigError as exc:
        fail_input(str(exc))
    except KeyboardInterrupt:
        console.print("interrupted", style="yellow")
        raise typer.Exit(130)


def _stage_command(stage_name: str, before: tuple[str, ...] = (), doc: str | None = None):
    """The command of one stage; ``before``: upstream stages it runs first when their inputs
    changed (skipped otherwise)."""
    stage = BY_NAME[stage_name]

    def command(
        config: Path = typer.Argument(..., help="Run config (YAML)."),
        set_: Optional[List[str]] = SetOpt,
        out: Optional[Path] = OutOpt,
        force: bool = ForceOpt,
        verbose: bool = VerboseOpt,
    ) -> None:
        def body():
            cfg, run_dir = _load(config, set_, out, verbose)
            t0 = time.perf_counter()
            for name in before:
                execute(BY_NAME[name], cfg, run_dir, skip_unchanged=True)
            execute(stage, cfg, run_dir, force=force, skip_unchanged=False)
            log.info("%s done in %.1f s", stage.name, time.perf_counter() - t0)

        _guard(body)

    command.__doc__ = doc or f"Run the {stage_name} stage: CONFIG -> RUN/{stage.artefact}."
    return command


for _s in STAGES:
    if _s.name not in ("simulate", "steady"):
        app.command(_s.name)(_stage_command(_s.name))
app.command("steady")(_stage_command(
    "steady", ("fit-materials", "build-mesh"),
    "Flat-road rolling loss from the loaded static state (strain-cycle method, PHYSICS §5.6): "
    "CONFIG -> RUN/steady.h5 + RUN/steady.json at every speed of steady.speeds_kmh (fit-materials and "
    "build-mesh first when their inputs changed); with steady.label the ISO 28580 conditions and the "
    "EU label class."))


@app.command("simulate")
def simulate_cmd(
    config: Path = typer.Argument(..., help="Run config (YAML)."),
    set_: Optional[List[str]] = SetOpt,
    out: Optional[Path] = OutOpt,
    force: bool = ForceOpt,
    resume: bool = typer.Option(False, "--resume", help="Continue from RUN/sim_checkpoint.npz."),
    verbose: bool = VerboseOpt,
) -> None:
    """Run the simulate stage: CONFIG -> RUN/sim.h5 (+ RUN/frames.xdmf)."""

    def body():
        cfg, run_dir = _load(config, set_, out, verbose)
        t0 = time.perf_counter()
        execute(BY_NAME["simulate"], cfg, run_dir, force=force, skip_unchanged=False, resume=resume)
        log.info("simulate done in %.1f s", time.perf_counter() - t0)

    _guard(body)


@app.command("report")
def report_cmd(
    config: Path = typer.Argument(..., help="Run config (YAML)."),
    set_: Optional[List[str]] = SetOpt,
    out: Optional[Path] = OutOpt,
    force: bool = ForceOpt,
    verbose: bool = VerboseOpt,
) -> None:
    """Render RUN/report/index.html from whatever artefacts exist."""

    def body():
        cfg, run_dir = _load(config, set_, out, verbose)
        from .report.html import build_report

        path = build_report(cfg, run_dir)
        log.info("report: %s", path)

    _guard(body)


@app.command("run")
def run_cmd(
    config: Path = typer.Argument(..., help="Run config (YAML)."),
    set_: Optional[List[str]] = SetOpt,
    out: Optional[Path] = OutOpt,
    force: bool = ForceOpt,
    resume: bool = typer.Option(False, "--resume", help="Continue an interrupted simulate stage from "
                                "RUN/sim_checkpoint.npz when there is one (afresh, with a warning, if "
                                "its inputs changed)."),
    verbose: bool = VerboseOpt,
) -> None:
    """Every stage in order, skipping those whose inputs are unchanged; then the report."""

    def body():
        cfg, run_dir = _load(config, set_, out, verbose)
        t0 = time.perf_counter()
        for stage in pipeline(cfg):
            extra = {}
            if stage.name == "simulate" and resume and (run_dir / "sim_checkpoint.npz").is_file():
                extra.update(resume=True, resume_or_fresh=True)
            # a config whose own road is one of characterize's flat-road runs gets that run's
            # artefacts (the same inputs hash) instead of simulating it again
            subruns = tuple(sorted((run_dir / "characterize").glob("flat_*kmh")))
            execute(stage, cfg, run_dir, force=force, skip_unchanged=True, reuse_from=subruns, **extra)
        from .report.html import build_report

        path = build_report(cfg, run_dir)
        console.print(f"report written: {path.resolve()}  ({time.perf_counter() - t0:.0f} s)")

    _guard(body)


@app.command("verify")
def verify_cmd(
    case: Optional[List[str]] = typer.Option(None, "--case", help="Run only this case (repeatable)."),
    list_: bool = typer.Option(False, "--list", help="List the case names."),
    json_out: Optional[Path] = typer.Option(None, "--json", help="Also write the rows as JSON (the run report shows runs/verify.json)."),
) -> None:
    """The built-in verification cases: a table; exit 1 if any fails."""

    def body():
        from .solver import verify

        if list_:
            for name in verify.CASES:
                typer.echo(name)
            return
        unknown = [c for c in case or [] if c not in verify.CASES]
        if unknown:
            raise ConfigError(f"--case {unknown[0]}: unknown case; allowed: {', '.join(verify.CASES)}")
        rows = verify.run_cases(case or None)
        typer.echo(verify.format_table(rows))
        if json_out:
            from .artefacts import write_json

            write_json(json_out, rows)
        if any(r["status"] != "PASS" for r in rows):
            raise typer.Exit(1)

    _guard(body)


@app.command("bench")
def bench_cmd(
    json_out: Optional[Path] = typer.Option(None, "--json", help="Write the figures as JSON here."),
    n_elements: int = typer.Option(50000, "--elements", min=8, help="Hexahedra in the block mesh."),
    tyre: Optional[Path] = typer.Option(None, "--tyre", help="Time the tyre model of this run folder instead: ms per step on 1 and 2 threads and each part's share."),
    hourglass_form: Optional[str] = typer.Option(None, "--hourglass-form", help="With --tyre: time this hourglass form (stiffness | physical) instead of the run's."),
) -> None:
    """Solver benchmark: ns per element-cycle, 2-thread speed-up, compile time (or, with
    --tyre RUN, the tyre model's step and its parts)."""

    def body():
        import json

        from .artefacts import check_artefact, write_json
        from .solver.bench import run_bench

        if tyre is not None:
            from .sim.bench import format_tyre_bench, tyre_bench

            for name in ("materials.h5", "mesh.h5", "road.h5"):
                check_artefact(Path(tyre) / name)
            if hourglass_form not in (None, "stiffness", "physical"):
                raise ConfigError(f"--hourglass-form {hourglass_form}: allowed: stiffness, physical")
            res = tyre_bench(Path(tyre), hourglass_form=hourglass_form)
            typer.echo(format_tyre_bench(res))
        else:
            res = run_bench(n_elements=n_elements)
            typer.echo(json.dumps(res, indent=2))
        if json_out:
            write_json(json_out, res)

    _guard(body)


@app.command("sweep")
def sweep_cmd(
    sweep: Path = typer.Argument(..., help="Sweep file (YAML)."),
    set_: Optional[List[str]] = SetOpt,
    out: Optional[Path] = OutOpt,
    force: bool = ForceOpt,
    verbose: bool = VerboseOpt,
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address tcp://HOST:PORT."),
) -> None:
    """One run per grid point, then RUN_SWEEP/summary.csv and a sweep report."""

    def body():
        _setup_logging(verbose)
        from .post.sweep import run_sweep

        path = run_sweep(sweep, sets=set_ or [], out=out, force=force, scheduler=scheduler)
        console.print(f"sweep summary: {path}")

    _guard(body)


def main() -> None:  # pragma: no cover - console entry for `python -m tirerr_cli`
    app()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
