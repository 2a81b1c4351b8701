"""`gearstudy …` command line: thin wrappers over the package (one line of error on bad input)."""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np


def _pair(args):
    from .params import GearPair, parse_override

    values = dict(parse_override(text) for text in args.set)
    if args.backlash is not None:
        values["backlash_m"] = args.backlash
    if args.speed_rpm is not None:
        values["speed_rpm"] = args.speed_rpm
    if getattr(args, "mesh_damping", None):
        values["mesh_damping"] = args.mesh_damping
    return GearPair().replace(**values)


def _finite_or_none(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer)):
        return _finite_or_none(obj.item())
    return _finite_or_none(obj)


def cmd_case(args) -> int:
    from .solver import simulate

    pair = _pair(args)
    res = simulate(pair)
    out = res.summary()
    out.update(backlash_m=pair.backlash_m, speed_rpm=pair.speed_rpm,
               speed_rpm_source="option" if args.speed_rpm is not None else "assumption (default)")
    if args.json:
        print(json.dumps(_jsonable(out), allow_nan=False))
    else:
        print(f"{res.status}: {res.regime}, {res.motion}, DTE {res.dte_min_m:.4g} … {res.dte_max_m:.4g} m, "
              f"impacts/period drive {out['impacts_per_period']['drive']:g} back "
              f"{out['impacts_per_period']['back']:g}, LLE {res.lle_per_s:.4g} ± {res.lle_error_per_s:.2g} 1/s, "
              f"transient {res.transient_s:.3g} s, mesh {res.mesh_hz:g} Hz")
    return 0 if res.status != "failed" else 3


def cmd_sweep(args) -> int:
    from .bifurcation import sweep
    from .tables import write_table

    if not (args.points >= 2):
        raise ValueError(f"--points = {args.points}: allowed >= 2")
    if not args.start < args.stop:
        raise ValueError(f"--from {args.start:g} must be smaller than --to {args.stop:g}")
    values = np.linspace(args.start, args.stop, args.points)
    progress = lambda done, total: print(f"sweep {args.param}: {done}/{total}", file=sys.stderr)
    df = sweep(_pair(args), args.param, values, args.direction, progress=progress)
    write_table(df, args.out)
    print(args.out)
    return 0


def cmd_stage(args) -> int:
    from . import study

    inputs = {}
    for key, *paths in args.input:
        inputs.setdefault(key, []).extend(paths)
    study.run_stage(args.stage, args.config, args.out, chunk=args.chunk, name=args.name, inputs=inputs,
                    template=args.template, style=args.style)
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="gearstudy", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    def pair_options(p):
        p.add_argument("--backlash", type=float, help="backlash b (m), half-width of the dead zone")
        p.add_argument("--speed-rpm", type=float, help="input speed n1 (rpm); default 1500 (assumption)")
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="override a parameter by the paper's symbol (I1 I2 rb1 rb2 kt1 kt2 ct1 ct2 "
                            "cm km em er T1 T2 z1 phi)")
        p.add_argument("--mesh-damping", choices=("always", "contact"))

    p = sub.add_parser("case", help="simulate one case and print its steady state")
    pair_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_case)

    p = sub.add_parser("sweep", help="bifurcation sweep with continuation")
    pair_options(p)
    p.add_argument("--param", required=True, choices=("backlash", "backlash_m", "cm", "speed_rpm",
                                                      "damping_scale"))
    p.add_argument("--from", dest="start", type=float, required=True)
    p.add_argument("--to", dest="stop", type=float, required=True)
    p.add_argument("--points", type=int, required=True)
    p.add_argument("--direction", default="both", choices=("up", "down", "both"))
    p.add_argument("--out", required=True, help="output table (.parquet or .csv)")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("stage", help="one workflow stage driven by a config file (used by Snakemake)")
    p.add_argument("stage")
    p.add_argument("--config", required=True)
    p.add_argument("--out", required=True, nargs="+")
    p.add_argument("--chunk", type=int, default=None, help="chunk index (grid, speed)")
    p.add_argument("--name", default=None, help="figure case or bifurcation parameter")
    p.add_argument("--input", nargs="+", action="append", default=[], metavar=("KEY", "PATH"),
                   help="named upstream files: --input KEY PATH [PATH ...] (repeatable; the rule's named inputs)")
    p.add_argument("--template", default=None, help="report template (report stage)")
    p.add_argument("--style", default=None, help="report stylesheet (report stage)")
    p.set_defaults(func=cmd_stage)

    args = parser.parse_args(argv)
    if getattr(args, "param", None) == "backlash":
        args.param = "backlash_m"
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError, KeyError) as exc:
        print(f"gearstudy: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
