"""Command line of the study runner and its report (see :mod:`agents.study`)."""

from __future__ import annotations

import argparse
import os
import sys

import yaml

os.environ.setdefault("OMP_NUM_THREADS", "1")

from agents.evaluate import UsageError, parse_env_kwargs, set_env_path


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:
        raise UsageError(message)


def _positive_int(name: str) -> object:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < (0 if name == "--seed" else 1):
            raise argparse.ArgumentTypeError(f"{name} must be >= {0 if name == '--seed' else 1}, got {value}")
        return value
    return parse


def _values(text: str, key: str) -> list:
    try:
        return [yaml.safe_load(v) for v in text.split(",")]
    except yaml.YAMLError:
        raise UsageError(f"--sweep {key}={text}: values must be comma-separated YAML scalars") from None


def _run(argv: list[str]) -> int:
    if argv[:1] == ["report"]:
        parser = _Parser(prog="python -m agents.study report", description="Write DIR/report.md from the store.")
        parser.add_argument("dir")
        parser.add_argument("--bootstrap", type=_positive_int("--bootstrap"), default=2000,
                            help="bootstrap resamples (default 2000)")
        args = parser.parse_args(argv[1:])
        from agents.study.report import write_report

        path = write_report(args.dir, n_resamples=args.bootstrap)
        print(f"wrote {path}")
        return 0
    import agents.study as study_pkg

    parser = _Parser(prog="python -m agents.study", description=study_pkg.__doc__,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("study", nargs="?", help="a study YAML file (or give --controllers and --envs)")
    parser.add_argument("--out", required=True, help="the study folder (results.sqlite, report.md)")
    parser.add_argument("--backend", choices=("local", "ray"), default="local")
    parser.add_argument("--workers", type=_positive_int("--workers"), help="parallel episodes (default: CPU count)")
    parser.add_argument("--ray-address", help="an existing Ray cluster (with --backend ray)")
    parser.add_argument("--resume", action="store_true", help="continue a stopped study in --out")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    group = parser.add_argument_group("a study without a file")
    group.add_argument("--controllers", help="comma-separated: mpc, pid, run folders, model zips")
    group.add_argument("--envs", help="comma-separated env ids")
    group.add_argument("--scenarios", help="comma-separated level names (default nominal)")
    group.add_argument("--episodes", type=_positive_int("--episodes"), default=20)
    group.add_argument("--seed", type=_positive_int("--seed"), default=0)
    group.add_argument("--max-episode-steps", type=_positive_int("--max-episode-steps"))
    group.add_argument("--env-kwarg", action="append", default=[], metavar="KEY=YAML")
    group.add_argument("--sweep", action="append", default=[], metavar="STRESSOR=V1,V2,...",
                       help="a one-stressor sweep (values in YAML), e.g. perturbation=0,0.2,0.4")
    args = parser.parse_args(argv)
    if args.study:
        given = [f"--{n.replace('_', '-')}" for n in ("controllers", "envs", "scenarios", "max_episode_steps")
                 if getattr(args, n) is not None] + (["--env-kwarg"] if args.env_kwarg else []) + (
                     ["--sweep"] if args.sweep else [])
        given += [f"--{n}" for n in ("episodes", "seed") if f"--{n}" in " ".join(argv)]
        if given:
            raise UsageError(f"{', '.join(given)}: give a study file or these options, not both")
        from agents.study.spec import load_study

        study = load_study(args.study)
    else:
        if not args.controllers or not args.envs:
            raise UsageError("give a study file, or --controllers and --envs")
        kwargs: dict = {}
        for key, value in parse_env_kwargs(args.env_kwarg):
            kwargs = set_env_path(kwargs, key, value)
        from agents.study.spec import study_from_args

        sweeps = [(key, value if isinstance(value, list) else _values(str(value), key))
                  for key, value in parse_env_kwargs(args.sweep, "--sweep")]
        study = study_from_args(args.controllers, args.envs, args.scenarios, args.episodes, args.seed,
                                args.max_episode_steps, kwargs, sweeps=sweeps)
    from agents.study.runner import describe_counts, run_study

    counts = run_study(study, args.out, backend=args.backend, workers=args.workers, ray_address=args.ray_address,
                       resume=args.resume, progress=not args.no_progress)
    print(describe_counts(counts))
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point: a user mistake prints one ``error:`` line and returns 2."""
    try:
        return _run(list(sys.argv[1:] if argv is None else argv))
    except UsageError as exc:
        print("error: " + " ".join(str(exc).split()), file=sys.stderr)  # one line
        return 2
    except KeyboardInterrupt:
        print("interrupted: stored episodes are kept; rerun with --resume to continue", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
