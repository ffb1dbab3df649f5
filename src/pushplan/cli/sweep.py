"""``pushplan sweep``: plan every part of a catalogue with every tool and μ_c, on Dask.

The work is :func:`pushplan.sweep.run_sweep`; this module reads and checks the options.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from ..errors import InputError, OutputExistsError
from ._common import MAX_SEED, MAX_TRIALS, emit, parse_count, parse_number, parse_numbers

__all__ = ["register", "run"]

#: Library field names and the options that set them (error messages name the option).
_FIELDS = {"output": "--output", "scheduler": "--scheduler", "mu_contact": "--mu-contact",
           "tool": "--tool", "workers": "--workers", "timeout": "--timeout"}


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sweep", help="plan every part of a catalogue with every tool and μ_c, on Dask",
        description="One row per part × tool × μ_c: the best corner, γ (eq. 16), ψ, the "
                    "tolerated uncertainty scale of each tier (eqs. 2-7, guaranteed, "
                    "simulated), the Monte Carlo success rate and entropy, the push distance "
                    "and the seconds taken, into a Parquet file with an HTML summary beside "
                    "it (docs/sweep.md). Runs on a local Dask cluster of processes, or on "
                    "the cluster of --scheduler.")
    p.add_argument("catalogue", metavar="CATALOGUE",
                   help="a folder of part files, or a list file (one part path a line)")
    p.add_argument("--tool", required=True, nargs="+", metavar="TOOL",
                   help="tool files (YAML or JSON)")
    p.add_argument("--mu-contact", nargs="+", metavar="MU",
                   help="finger frictions μ_c (default: each tool file's, else 0)")
    p.add_argument("--uncertainty", default="2,2,5", metavar="EX,EY,ETHETA_DEG",
                   help="the pose uncertainty every part is planned for: mm, mm, degrees "
                        "(default 2,2,5)")
    p.add_argument("--tier", choices=("guaranteed", "simulated"), default="guaranteed",
                   help="the dearest tier computed: guaranteed (eqs. 2-7 and the capture set "
                        "proven for every support pressure; about a second a row) or "
                        "simulated (also the simulated capture set: minutes a row; "
                        "default guaranteed)")
    p.add_argument("--resolution", metavar="MM,DEG", default="5,5",
                   help="the guaranteed capture set's grid spacing (default 5,5)")
    p.add_argument("--sim-resolution", metavar="MM,DEG", default="10,10",
                   help="the simulated capture set's grid spacing, with --tier simulated "
                        "(default 10,10)")
    p.add_argument("--trials", default="50", metavar="N",
                   help=f"Monte Carlo pushes per row, 0 to {MAX_TRIALS:,} (default 50; 0: none)")
    p.add_argument("--seed", default="0", metavar="S",
                   help=f"the Monte Carlo's random seed, 0 to {MAX_SEED} (default 0)")
    p.add_argument("--pressure", choices=("uniform", "com", "random"), default="random",
                   help="the Monte Carlo's support pressure (default random: one drawn per "
                        "push, as pushplan simulate)")
    p.add_argument("--workers", metavar="N",
                   help="worker processes of the local cluster (default: the CPU count)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on the Dask cluster of this scheduler (tcp://HOST:8786) "
                        "instead of a local one")
    p.add_argument("--timeout", default="5", metavar="SECONDS",
                   help="how long to wait for --scheduler to answer (default 5)")
    p.add_argument("-o", "--output", required=True, metavar="FILE.parquet",
                   help="the Parquet file of rows; the HTML summary goes next to it "
                        "(FILE.html)")
    p.add_argument("--resume", action="store_true",
                   help="keep the rows of an existing --output computed with the same part "
                        "and tool files, μ_c and options; compute only the others")
    p.add_argument("--force", action="store_true",
                   help="overwrite an existing --output (and its HTML) and compute every row")
    p.add_argument("--json", action="store_true", help="print the run's summary as JSON")
    p.set_defaults(func=run)


def _options(args: argparse.Namespace) -> Any:
    from ..sweep import SweepOptions

    ex, ey, et = parse_numbers("--uncertainty", args.uncertainty, 3, "ex,ey,etheta_deg")
    if min(ex, ey, et) < 0 or et >= 90:
        raise InputError("--uncertainty", args.uncertainty,
                         "three half-widths >= 0 (mm, mm, degrees below 90)")
    grids = []
    for option, text in (("--resolution", args.resolution),
                         ("--sim-resolution", args.sim_resolution)):
        res = parse_numbers(option, text, 2, "mm,deg")
        if min(res) <= 0:
            raise InputError(option, text, "two grid spacings > 0 (mm,deg)")
        grids.append((res[0], res[1]))
    return SweepOptions(uncertainty=(ex, ey, et),
                        trials=parse_count("--trials", args.trials, 0, MAX_TRIALS),
                        seed=parse_count("--seed", args.seed, 0, MAX_SEED),
                        pressure=args.pressure, tier=args.tier, resolution=grids[0],
                        sim_resolution=grids[1])


def run(args: argparse.Namespace) -> int:
    from ..mechanics.stage2 import check_friction
    from ..sweep import run_sweep

    options = _options(args)
    mus = None
    if args.mu_contact is not None:
        mus = [check_friction("--mu-contact", parse_number("--mu-contact", m))
               for m in args.mu_contact]
    workers = None if args.workers is None else parse_count("--workers", args.workers, 1, 1024)
    timeout = parse_number("--timeout", args.timeout)
    if timeout <= 0:
        raise InputError("--timeout", args.timeout, "a number of seconds > 0")
    if args.scheduler is not None and "://" not in args.scheduler and ":" not in args.scheduler:
        raise InputError("--scheduler", args.scheduler,
                         "a scheduler address with its port, e.g. tcp://HOST:8786")
    try:
        result = run_sweep(args.catalogue, args.tool, args.output, mu_contact=mus,
                           options=options, resume=args.resume, force=args.force,
                           workers=workers, scheduler=args.scheduler, timeout=timeout,
                           progress=not args.json)
    except OutputExistsError as exc:
        raise OutputExistsError(exc.path, "--output") from None
    except InputError as exc:
        if exc.field not in _FIELDS:
            raise
        raise InputError(_FIELDS[exc.field], exc.value, exc.expected) from None
    rows = result.rows
    ok = sum(1 for r in rows if r["error"] is None and r["status"] == "ok")
    per_row = [r["seconds"] for r in rows if r["error"] is None and r["seconds"]]
    data = {"rows": len(rows), "computed": result.computed, "reused": result.reused,
            "errors": result.errors, "ok": ok, "output": result.output, "html": result.html,
            "seconds": result.seconds,
            "row_seconds_mean": sum(per_row) / len(per_row) if per_row else math.nan,
            "tier": options.tier, "resolution": list(options.resolution),
            "sim_resolution": list(options.sim_resolution),
            "trials": options.trials}
    table = (f"rows      {len(rows)} ({result.computed} computed, {result.reused} reused, "
             f"{result.errors} with an error; {ok} plans ok)\n"
             f"time      {result.seconds:.1f} s\n"
             f"output    {result.output}\n"
             f"summary   {result.html}\n")
    if args.json:
        data["row_seconds_mean"] = None if math.isnan(data["row_seconds_mean"]) else \
            data["row_seconds_mean"]
    emit(argparse.Namespace(json=args.json, output=None, force=False), data, table)
    if result.errors and not args.json:
        sys.stderr.write(f"{result.errors} rows with an error: see the 'error' column\n")
    return 0
