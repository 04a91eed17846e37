"""The ``geodetics`` command line: view (default), table, figures, simulate, presets.

Bad options end with exit status 2 and a one-line reason on stderr (no traceback).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

import numpy as np

__all__ = ["build_parser", "main"]

from .presets import CONSTANT_KEYS

CONSTANT_OPTIONS = (*CONSTANT_KEYS, "split")


class CliError(Exception):
    """A bad option or input: reported as one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    """argparse, but a bad option is one line on stderr and exit status 2 (no usage dump)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="geodetics",
        description=(
            "Incompressible test bodies and gyroscopes moving on a sphere "
            "(Kovalchuk, Golubowska & Rozko). Without a subcommand: start the viewer."
        ),
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    view = sub.add_parser("view", help="start the interactive web viewer (the default)")
    add_view_arguments(view)

    table = sub.add_parser("table", help="the paper's section 6 table, recomputed (or the same for a preset)")
    table.add_argument("--format", default="text", choices=("text", "csv", "markdown", "json"))
    table.add_argument("--preset", help="a preset name or TOML file instead of the paper's case")

    figures = sub.add_parser("figures", help="render the paper's seven figures (PNG, and SVG with --svg)")
    figures.add_argument("--out", required=True, help="output directory")
    figures.add_argument("--svg", action="store_true", help="also write SVG files")
    figures.add_argument("--preset", help="draw the same set for a preset (name or TOML file)")

    sim = sub.add_parser("simulate", help="write a trajectory to .csv, .json or .npz")
    sim.add_argument("--preset", default="paper", help="preset name or TOML file (default: paper)")
    sim.add_argument("--t-start", type=float, help="first time (default: the preset's t_start)")
    sim.add_argument("--t-end", type=float, help="last time (default: one translational period later)")
    sim.add_argument("--samples", type=int, default=500, help="number of samples (default 500)")
    sim.add_argument("--model", choices=("gyroscope", "incompressible"), help="override the preset's model")
    sim.add_argument(
        "--method",
        choices=("auto", "exact", "numerical"),
        default="auto",
        help="internal motion: exact (elliptic functions), numerical (DOP853) or auto (exact where it applies)",
    )
    for name in CONSTANT_OPTIONS:
        sim.add_argument(f"--{name}", type=float, metavar="X", help=f"override the constant {name}")
    sim.add_argument("--out", required=True, help="output file (.csv, .json or .npz)")

    sub.add_parser("presets", help="list the presets with their titles")
    return parser


def add_view_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--host", default="127.0.0.1", help="interface to serve on (default 127.0.0.1; 0.0.0.0 opens it to the network)"
    )
    p.add_argument("--port", type=int, default=8080, help="port (default 8080; the next free one is taken if busy)")
    p.add_argument("--preset", default="paper", help="preset to open on (default: paper)")


def _load(name: str | None):  # type: ignore[no-untyped-def]
    from .presets import load_preset

    return load_preset(name or "paper")


def cmd_table(args: argparse.Namespace) -> int:
    from .table import paper_table, preset_table, render

    table = paper_table() if args.preset is None else preset_table(_load(args.preset))
    sys.stdout.write(render(table, args.format))
    return 0


def cmd_figures(args: argparse.Namespace) -> int:
    from .figures import paper_figures, preset_figures, render_figures

    specs = paper_figures() if args.preset is None else preset_figures(_load(args.preset))
    for path in render_figures(specs, args.out, svg=args.svg):
        print(path)
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:

    from .export import write_trajectory

    preset = _load(args.preset)
    setup = preset.setup
    overrides = {k: getattr(args, k) for k in CONSTANT_OPTIONS if getattr(args, k) is not None}
    if args.model:
        overrides["model"] = args.model
    if (
        setup.model == "gyroscope"
        and "split" in overrides
        and "C3" not in overrides
        and overrides.get("model", "gyroscope") == "gyroscope"
    ):
        overrides["C3"] = setup.gyroscope_C3_for_split(overrides.pop("split"))
    setup = setup.with_(**overrides)
    if setup.model == "gyroscope":
        setup = setup.with_(split=setup.gyroscope_split())
    if args.samples < 2:
        raise CliError(f"--samples must be at least 2, got {args.samples}")
    t0 = setup.t_start if args.t_start is None else args.t_start
    t1 = t0 + setup.period() if args.t_end is None else args.t_end
    if not (math.isfinite(t0) and math.isfinite(t1)):
        raise CliError("--t-start and --t-end must be finite")
    if t1 <= t0:
        raise CliError(f"--t-end ({t1:g}) must be greater than --t-start ({t0:g})")
    from .export import FORMATS

    if not any(args.out.lower().endswith(ext) for ext in FORMATS):
        raise CliError(f"--out must end in one of {', '.join(FORMATS)}, got {args.out!r}")
    params, state = setup.build()
    times = np.linspace(t0, t1, args.samples)
    traj = _simulate_with_progress(params, state, times, setup.model, args.method)
    meta = {"preset": preset.name, "model": setup.model, "setup": dict(vars(setup)), "method": traj.method}
    path = write_trajectory(traj, args.out, meta)
    print(f"wrote {len(traj)} samples ({traj.method}) to {path}", file=sys.stderr)
    return 0


def _simulate_with_progress(params, state, times: np.ndarray, model: str, method: str = "auto"):  # type: ignore[no-untyped-def]
    """simulate(); a long forward run is done in pieces, each started from the last state
    of the one before, with a progress bar when stderr is a terminal."""
    import physics as ph

    n_pieces = times.size // 20_000
    if n_pieces < 2 or not sys.stderr.isatty() or times[0] < 0.0:
        return ph.simulate(params, state, times, model, method=method)
    from tqdm import tqdm

    parts, t_anchor = [], 0.0
    for piece in tqdm(np.array_split(times, n_pieces), desc="simulate", unit="piece", file=sys.stderr):
        rel = np.concatenate([[0.0], piece - t_anchor]) if piece[0] - t_anchor > 0.0 else piece - t_anchor
        traj = ph.simulate(params, state, rel, model, method=method)
        keep = slice(1, None) if rel.size > piece.size else slice(None)
        parts.append((piece, traj, keep))
        j = -1
        state = ph.State(**{n: float(getattr(traj, n)[j]) for n in ph.trajectory.COLUMNS if n != "t"})
        t_anchor = float(piece[-1])
    cols = {"t": np.concatenate([p for p, _, _ in parts])}
    for n in ph.trajectory.COLUMNS[1:]:
        cols[n] = np.concatenate([getattr(tr, n)[keep] for _, tr, keep in parts])
    return ph.Trajectory(**cols, params=params, model=model, method=parts[0][1].method)


def cmd_presets(args: argparse.Namespace) -> int:
    from .presets import list_presets, load_preset

    names = list_presets()
    width = max(len(n) for n in names)
    for n in names:
        p = load_preset(n)
        print(f"{n:<{width}}  {p.setup.model:<14}  {p.title}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    if not argv or argv[0].startswith("--host") or argv[0].startswith("--port") or argv[0].startswith("--preset"):
        argv = ["view", *argv]
    args = parser.parse_args(argv)
    handlers = {"table": cmd_table, "figures": cmd_figures, "simulate": cmd_simulate, "presets": cmd_presets}
    try:
        if args.command == "view":
            from .presets import load_preset
            from .viewer import serve

            load_preset(args.preset)  # a bad preset is an error before the server starts
            return serve(host=args.host, port=args.port, preset=args.preset)
        return handlers[args.command](args)
    except (CliError, ValueError, OSError) as err:
        print(f"geodetics {args.command}: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
