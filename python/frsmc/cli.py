"""The ``frsmc`` command line.

Subcommands:

``frsmc reproduce [--out DIR] [--format png|pdf] [--force] [--quiet]``
    The paper's Figures 6-14, the root loci, a comparison figure, the REMUS 100 autopilots
    (FRSMC against the baseline, ``vehicle.json``) and ``report.json`` / ``report.md`` with
    every claim checked (see :mod:`frsmc.paper.reproduce`).
``frsmc run SCENARIO.toml [--out DIR] [--csv-every N] [--format png|pdf] [--force] [--quiet]``
    Simulate a scenario file (linear, or a vehicle scenario); write the time series (CSV
    every 10th sample by default, NPZ every sample), ``metrics.json`` with units (per
    channel for a vehicle), the design table, the standard plots and a copy of the scenario
    file. Files are created new,
    never through a link; existing ones are replaced only with ``--force``.
``frsmc design SCENARIO.toml``
    Print the design table (Steps 1-6) and the resulting surface and control law.
``frsmc sil SCENARIO.toml [--latency N] [--loss P] [--seed S] [--timeout S] [--controller CMD]``
    Software-in-the-loop: the scenario's autopilot in a controller process over UDP
    (:mod:`frsmc.sil`); prints the missed samples per channel and whether the run equals the
    in-process one.
``frsmc replay CONTROLLER RUN_DIR``
    Step a controller file on a run's records (``frsmc run ... --out RUN_DIR``) and print per
    channel whether its commands equal the recorded ones bit for bit (:func:`frsmc.sil.replay`);
    exit status 1 when they differ.
``frsmc sweep [FILE.toml | --scenario FILE.toml|steering|diving] [--range KEY=LO:HI ...] ...``
    Monte Carlo robustness sweep of any scenario file (:mod:`frsmc.sweep`), in process, on
    ``--dask-local N`` processes or a Dask cluster at ``--scheduler tcp://HOST:8786``.

``run``, ``sweep`` and ``reproduce`` check every output file before they run, replace an
existing one only with ``--force`` and never write through a link (``frsmc._files``).

Exit status: 0 on success (also when some claims of ``reproduce`` fail: they are reported),
1 when ``replay``'s commands differ from the recorded ones, 2 on a bad input or an
unwritable output, 3 when a run diverges, 130 on Ctrl-C.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

__all__ = ["main", "build_parser", "make_progress"]


def __getattr__(name: str) -> object:
    # the run files' writer is the library's (frsmc.run_files); the CLI's old names of it
    if name in ("write_run", "RUN_FILES", "CSV_EVERY", "csv_text", "npz_bytes"):
        from . import run_files

        return getattr(run_files, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# ---------------------------------------------------------------- progress


def _label(item: Any) -> str:
    if isinstance(item, tuple) and len(item) == 4:  # a claims task
        return str(item[2])
    if isinstance(item, tuple) and item and isinstance(item[0], str):
        return item[0]
    return ""


def make_progress(quiet: bool = False) -> Callable[..., Iterable[Any]]:
    """A ``progress(iterable, total=None, desc="")`` wrapper for long commands.

    Uses ``tqdm`` (the ``progress`` extra) on standard error when it is installed, plain
    lines ``desc: [i/n] label`` otherwise, and nothing with ``quiet``.

    Parameters
    ----------
    quiet : bool
        Show nothing.

    Returns
    -------
    callable
        With ``tqdm.tqdm``'s ``(iterable, total=, desc=)`` signature; yields the items.
    """
    have_tqdm = importlib.util.find_spec("tqdm") is not None

    def progress(
        iterable: Iterable[Any], total: int | None = None, desc: str = ""
    ) -> Iterator[Any]:
        items = list(iterable)
        n = total if total is not None else len(items)
        if quiet:
            yield from items
            return
        if have_tqdm:
            tqdm = importlib.import_module("tqdm").tqdm
            bar = tqdm(items, total=n, desc=desc, file=sys.stderr, unit="step", leave=False)
            try:
                for item in bar:
                    bar.set_postfix_str(_label(item), refresh=False)
                    yield item
            finally:
                bar.close()
            print(f"{desc}: {n} done", file=sys.stderr, flush=True)
            return
        for i, item in enumerate(items, 1):
            print(f"{desc}: [{i}/{n}] {_label(item)}", file=sys.stderr, flush=True)
            yield item

    return progress


# ---------------------------------------------------------------- reproduce


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from .paper.reproduce import check_dpi, reproduce

    check_dpi(args.dpi)
    report = reproduce(
        args.out,
        fmt=args.format,
        dpi=args.dpi,
        progress=make_progress(args.quiet),
        figures=args.figures,
        force=args.force,
    )
    claims = report["claims"]
    passed = sum(1 for c in claims if c["passed"])
    failed = len(claims) - passed
    for c in claims:
        if not c["passed"]:
            print(f"FAILED {c['name']}: {c['criterion']}", file=sys.stderr)
    print(
        f"wrote {len(report['figures'])} figures, report.json, report.md and vehicle.json "
        f"to {args.out}"
    )
    print(f"{passed} claims passed, {failed} failed")
    return 0


# ---------------------------------------------------------------- run


def _cmd_run(args: argparse.Namespace) -> int:
    import warnings

    from ._files import new_file, refuse_existing
    from .errors import FrsmcWarning
    from .paper.reproduce import check_dpi
    from .run_files import write_run
    from .scenario_file import load_scenario
    from .simulate import simulate

    check_dpi(args.dpi)
    scenario = load_scenario(args.scenario)
    source = Path(args.scenario).read_bytes()  # before anything in --out is replaced
    out = Path(args.out) if args.out else Path(f"{Path(args.scenario).stem}-run")
    copy = out / "scenario.toml"
    names = scenario.run_files
    # every output checked before the run, not after minutes of it
    refuse_existing([*(out / n.format(fmt=args.format) for n in names), copy], args.force)
    progress = make_progress(args.quiet)
    steps = [("simulating", None), ("writing", None)]
    result = None
    checks: list[str] = []
    for name, _ in progress(steps, total=len(steps), desc="frsmc run"):
        if name == "simulating":
            # The run checks are printed below as part of the summary, not as Python
            # warnings pointing into the installed package.
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", FrsmcWarning)
                result = simulate(scenario)
            for w in caught:
                if issubclass(w.category, FrsmcWarning):
                    checks.append(str(w.message))
                else:
                    warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        else:
            files = write_run(
                result,
                out,
                fmt=args.format,
                dpi=args.dpi,
                force=args.force,
                csv_every=args.csv_every,
            )
            with new_file(copy, binary=True, force=args.force) as fh:
                fh.write(source)  # what was run, beside its results
            files.append(copy)
    assert result is not None  # the steps ran in order
    for line in result.summary_lines():
        print(line)
    for message in checks:
        print(f"warning: {message}")
    print(f"wrote {len(files)} files to {out}")
    return 0


# ---------------------------------------------------------------- design


def _cmd_design(args: argparse.Namespace) -> int:
    from .errors import ConfigError
    from .scenario_file import load_scenario

    scenario = load_scenario(args.scenario)
    print(scenario.design_text())
    if args.schedule == "speed":
        vehicle = getattr(scenario, "vehicle", None)
        if vehicle is None:
            raise ConfigError(
                "--schedule speed: the scenario file flies no vehicle (a [vehicle] table)",
                field="schedule",
            )
        from .vehicles.schedule import speed_schedule

        print("\nspeed schedule (vehicles/schedule.py):\n" + speed_schedule(vehicle).table())
    return 0


# ---------------------------------------------------------------- export


def _cmd_export(args: argparse.Namespace) -> int:
    from .scenario_file import load_scenario
    from .vehicles.controller_file import read_controller

    scenario = load_scenario(args.scenario)
    out = Path(args.out) if args.out else Path(args.scenario).with_suffix(".frsmc")
    scenario.export_controller(out, force=args.force)  # the single loop refuses (System)
    info = read_controller(out)  # read back as the vehicle's runtime reads it
    names = ", ".join(scenario.channel_names)
    print(
        f"wrote {out}: controller file version {info['version']}, {len(info['channels'])} "
        f"channels ({names}), T = {info['sample_time']:g} s"
    )
    return 0


# ---------------------------------------------------------------- sil


def _cmd_sil(args: argparse.Namespace) -> int:
    import shlex

    from . import sil
    from .scenario_file import load_scenario

    scenario = load_scenario(args.scenario)
    controller = shlex.split(args.controller) if args.controller else None
    out = sil.run(
        scenario,
        latency=args.latency,
        loss=args.loss,
        seed=args.seed,
        timeout=args.timeout,
        controller=controller,
    )
    print(f"SIL over UDP on the loopback: latency {args.latency} samples, loss {args.loss:g}")
    for name in out.samples:
        print(
            f"  {name}: {out.samples[name]} samples, {out.lost[name]} lost, "
            f"{out.missed[name]} missed (the last command held)"
        )
    same = "yes, bit for bit" if out.identical else "no"
    print(f"equals the in-process run: {same}")
    return 0


def _cmd_replay(args: argparse.Namespace) -> int:
    from . import sil

    out = sil.replay(args.controller, args.run)
    print(f"replay of {args.run} through {args.controller} (T = {out.sample_time:g} s)")
    for name, c in out.channels.items():
        k = c.first_difference
        if k is None:
            print(f"  {name}: {c.samples} samples, every command bit-identical")
        else:
            print(
                f"  {name}: {c.samples} samples, differs from sample {k} "
                f"(t = {k * out.sample_time:g} s), largest difference {c.max_difference:.3g}"
            )
    print(f"equals the recorded commands: {'yes, bit for bit' if out.identical else 'no'}")
    return 0 if out.identical else 1


# ---------------------------------------------------------------- parser


def _sweep_available() -> bool:
    return importlib.util.find_spec("frsmc.sweep") is not None


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``frsmc`` argument parser.

    Parameters
    ----------
    command : str, optional
        The subcommand about to run. ``frsmc.sweep`` is imported (and builds its own
        parser) only when it is ``"sweep"``; otherwise ``sweep`` is listed by name.
    """
    from . import __version__
    from .run_files import CSV_EVERY

    parser = argparse.ArgumentParser(
        prog="frsmc",
        description="FRSMC heading and depth autopilots (Kuo, Huang & Yu 2009): reproduce "
        "the paper, run and design scenario files.",
    )
    parser.add_argument("--version", action="version", version=f"frsmc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser(
        "reproduce",
        help="the paper's Figures 6-14, root loci, a comparison and report.json/report.md",
        description="Run the paper's experiments, draw Figures 6-14, the root loci and a "
        "comparison figure, and check every claim (report.json, report.md). Exits 0 even "
        "when claims fail; they are reported.",
    )
    p.add_argument("--out", default="frsmc-reproduce", help="output folder (default: %(default)s)")
    p.add_argument("--format", choices=("png", "pdf"), default="png", help="figure format")
    p.add_argument("--dpi", type=int, default=110, help="PNG resolution (default: %(default)s)")
    p.add_argument(
        "--figures",
        nargs="+",
        metavar="NAME",
        default=None,
        help="draw only these figures (e.g. fig06_steering_heading root_locus_diving); the "
        "report is always complete",
    )
    p.add_argument(
        "--force", action="store_true", help="replace output files that exist (never via links)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_cmd_reproduce)

    p = sub.add_parser(
        "run",
        help="simulate a scenario file: CSV/NPZ time series, metrics.json, plots",
        description="Simulate SCENARIO.toml (schema: docs/scenario-files.md) and write "
        "timeseries.csv, timeseries.npz, metrics.json, design.txt and the plots.",
    )
    p.add_argument("scenario", metavar="SCENARIO.toml")
    p.add_argument(
        "--out",
        default=None,
        help="output folder (default: the scenario file's name without .toml and with -run, "
        "in the current folder: heading.toml -> ./heading-run)",
    )
    p.add_argument(
        "--csv-every",
        type=int,
        default=CSV_EVERY,
        metavar="N",
        help="write every Nth recorded sample (and the last) to timeseries.csv (default: "
        "%(default)s; 1 writes every sample; timeseries.npz always has every sample)",
    )
    p.add_argument("--format", choices=("png", "pdf"), default="png", help="plot format")
    p.add_argument("--dpi", type=int, default=110, help="PNG resolution (default: %(default)s)")
    p.add_argument(
        "--force", action="store_true", help="replace output files that exist (never via links)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_cmd_run)

    p = sub.add_parser(
        "design",
        help="print the Steps 1-6 design table and the surface of a scenario file",
        description="Print the design table (Steps 1-6 for method = root_locus) and the "
        "resulting sliding surface, nominal control and sliding poles.",
    )
    p.add_argument("scenario", metavar="SCENARIO.toml")
    p.add_argument(
        "--schedule",
        choices=("speed",),
        help="for a vehicle file, also the channels designed across the speed envelope",
    )
    p.set_defaults(func=_cmd_design)

    p = sub.add_parser(
        "export",
        help="write the controller file of a vehicle scenario's autopilot (for the C runtime)",
    )
    p.add_argument("scenario", help="a vehicle scenario file (TOML)")
    p.add_argument("-o", "--out", help="the controller file (default: the scenario's name, .frsmc)")
    p.add_argument("--force", action="store_true", help="replace the file if it exists")
    p.set_defaults(func=_cmd_export)

    p = sub.add_parser(
        "sil",
        help="software-in-the-loop: a vehicle scenario with its autopilot in a controller "
        "process over UDP",
        description="Run SCENARIO.toml with its autopilot's controller file in a separate "
        "controller process, exchanging measurements and commands over UDP on the loopback "
        "(docs/deploy.md); print the missed samples and whether the run equals the "
        "in-process one.",
    )
    p.add_argument("scenario", metavar="SCENARIO.toml")
    p.add_argument(
        "--latency", type=int, default=0, metavar="N", help="samples of latency (default: 0)"
    )
    p.add_argument(
        "--loss", type=float, default=0.0, metavar="P", help="packet loss probability (default: 0)"
    )
    p.add_argument("--seed", type=int, default=0, help="the losses' seed (default: 0)")
    p.add_argument(
        "--timeout", type=float, default=2.0, metavar="S", help="longest wait for an answer (s)"
    )
    p.add_argument(
        "--controller",
        metavar="CMD",
        help="the controller process's command line (default: python -m frsmc.sil; e.g. "
        "target/release/frsmc-sil-controller)",
    )
    p.set_defaults(func=_cmd_sil)

    p = sub.add_parser(
        "replay",
        help="step a controller file on a recorded run and compare its commands, bit for bit",
        description="Step CONTROLLER (a controller file) on the records of RUN_DIR (written by "
        "`frsmc run SCENARIO.toml --out RUN_DIR` with record_every = 1) and print, per channel, "
        "the samples and whether the commands equal the recorded ones bit for bit (else the "
        "first differing sample and the largest difference); exit 1 when they differ.",
    )
    p.add_argument("controller", metavar="CONTROLLER", help="a controller file (frsmc export)")
    p.add_argument("run", metavar="RUN_DIR", help="a run folder (frsmc run --out)")
    p.set_defaults(func=_cmd_replay)

    if _sweep_available():
        if command == "sweep":
            importlib.import_module("frsmc.sweep").add_parser(sub)
        else:
            sub.add_parser(
                "sweep", help="Monte Carlo robustness sweep of any scenario (frsmc sweep --help)"
            )
    return parser


def _command(argv: Sequence[str]) -> str | None:
    return next((a for a in argv if not a.startswith("-")), None)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``frsmc`` console script.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (``sys.argv[1:]`` when omitted).

    Returns
    -------
    int
        Exit status: 0 success, 1 a replay that differs, 2 bad input or unwritable output,
        3 divergence.
    """
    import matplotlib

    matplotlib.use("Agg")  # no display needed; figures are written to files
    from .errors import DivergenceError, FrsmcError

    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(_command(argv))
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except KeyboardInterrupt:
        print(f"frsmc {args.command}: interrupted", file=sys.stderr)
        return 130
    except DivergenceError as exc:
        print(f"frsmc {args.command}: diverged: {exc}", file=sys.stderr)
        return 3
    except FrsmcError as exc:
        print(f"frsmc {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"frsmc {args.command}: error: {exc}", file=sys.stderr)
        return 2
