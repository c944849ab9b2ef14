"""Command line: ``taichi-sph run | check | list``."""
import argparse
import sys
from pathlib import Path

from . import config


def _case_args(p):
    p.add_argument("case", help="case file (YAML)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key, e.g. --set viscosity.alpha=0.01 (repeatable)")
    p.add_argument("--arch", choices=["cpu", "gpu"], help="override the case's arch")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="taichi-sph", description="Weakly-compressible SPH with verified viscous terms")
    sub = ap.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a case headless: frames, diagnostics, snapshots, metrics")
    _case_args(run)
    run.add_argument("--out", help="run folder (default runs/<case name>); an existing one is never overwritten")
    run.add_argument("--overwrite", action="store_true", help="replace an existing run folder")
    check = sub.add_parser("check", help="validate a case and print what it will compute")
    _case_args(check)
    ls = sub.add_parser("list", help="list the cases in a folder")
    ls.add_argument("folder", nargs="?", default="cases")
    return ap


def _load(args):
    overrides = list(args.overrides) + ([f"arch={args.arch}"] if args.arch else [])
    return config.load(args.case, overrides)


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        if args.command == "list":
            return _list(Path(args.folder))
        cfg = _load(args)
        if args.command == "check":
            return _check(cfg)
        from .runner import SimulationError, run
        try:
            run(cfg, args.out or Path("runs") / cfg.name, overwrite=args.overwrite)
        except SimulationError as err:
            print(f"taichi-sph: run failed: {err}", file=sys.stderr)
            return 2
        return 0
    except config.ConfigError as err:
        print(f"taichi-sph: error: {err}", file=sys.stderr)
        return 1


def _check(cfg) -> int:
    from .runner import describe, make_solver
    print(config.dump(cfg), end="")
    print("---")
    scene, solver = make_solver(cfg)
    for line in describe(cfg, scene, solver):
        print(line)
    return 0


def _list(folder: Path) -> int:
    files = sorted(folder.glob("*.yaml"))
    if not files:
        print(f"taichi-sph: no cases in {folder}", file=sys.stderr)
        return 1
    for f in files:
        try:
            cfg = config.load(f)
            summary = (cfg.description.strip().split(". ")[0] if cfg.description else "")
            print(f"{f.stem:24s} {cfg.dim}-D  viscosity {cfg.viscosity.model:12s} {summary}")
        except config.ConfigError as err:
            print(f"{f.stem:24s} INVALID: {err}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
