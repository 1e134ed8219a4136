"""Train an RL controller for the AUV and compare it with the MPC and LOS/PID baselines.

    python train.py                                   # PPO on auv_env/Waypoint-v1, hong2022, +/-20 % randomisation
    python train.py --algo sac --env auv_env/DepthHeading-v3 --timesteps 100000
    python train.py --algo recurrent_ppo --scenario moderate     # LSTM policy on the level's distribution
    python train.py --hp learning_rate=lin_3e-4 --hp policy_kwargs="{net_arch: [128, 128]}"
    python train.py --resume runs/ppo_Waypoint-v1_...   # continue (after Ctrl-C / SIGTERM too)
    python -m agents.evaluate runs/ppo_Waypoint-v1_... --perturbation 0.4

Every option is checked before anything is written; a mistake prints one line ``error: ...`` and exits with 2.
Ctrl-C or SIGTERM saves the run (exit status 128 + signal number); ``--resume`` continues it.
The library is ``agents.training``; configs are ``agents/configs/<algo>.yaml`` (RL Zoo layout).
"""

from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")

ALGOS = ("ppo", "sac", "td3", "recurrent_ppo")


class _Parser(argparse.ArgumentParser):
    """argparse with the project's one-line ``error: ...`` (exit status 2)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        """Print one line and exit 2."""
        print(f"error: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The command-line options."""
    p = _Parser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--algo", choices=ALGOS, help="algorithm (default: ppo; a resumed run keeps its own)")
    p.add_argument("--env", help="environment id (default: auv_env/Waypoint-v1)")
    p.add_argument("--config", help="YAML config keyed by env id (default: agents/configs/<algo>.yaml)")
    p.add_argument("--hp", action="append", default=[], metavar="KEY=VALUE",
                   help="hyperparameter override, YAML value (repeatable)")
    p.add_argument("--coefficients", help="coefficient set name or TOML path (default: hong2022)")
    randomization = p.add_mutually_exclusive_group()
    randomization.add_argument("--perturbation", type=float, help="+/- relative randomisation (config: 0.2)")
    randomization.add_argument("--randomization", help="randomisation spec as YAML, e.g. \"{covariance: {scale: 1}}\"")
    p.add_argument("--disturbance", help="sway disturbance: none, constant, sinusoid, ou, or a YAML mapping")
    p.add_argument("--scenario", metavar="LEVEL", help="train on a scenario level's distribution (env keyword)")
    p.add_argument("--timesteps", type=int, help="training steps (default: the config's n_timesteps)")
    p.add_argument("--n-envs", type=int, help="parallel environments (default: the config's)")
    p.add_argument("--seed", type=int, help="seed (default 0)")
    p.add_argument("--run-dir", help="new run folder (default: runs/<algo>_<env>_<time>_s<seed>)")
    p.add_argument("--resume", metavar="RUN_DIR", help="continue a run from its newest saved model")
    p.add_argument("--device", default="cpu", help="torch device (default: cpu)")
    p.add_argument("--threads", type=int, default=1, help="torch threads (small MLPs: 1)")
    p.add_argument("--baselines", default="mpc,pid", help="comma-separated baselines for the final table, or none")
    p.add_argument("--eval-episodes", type=int, help="evaluation episodes (default: the config's)")
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    return p


def main(argv: list[str] | None = None) -> int:
    """Parse, then call agents.training.train; returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help, or a parse error already printed as one line
        return int(exc.code or 0)
    from agents.training import ConfigError, TrainingInterrupted, _parse_value, parse_overrides, train

    try:
        env_overrides = {}
        if args.coefficients:
            env_overrides["coefficients"] = args.coefficients
        if args.perturbation is not None:
            env_overrides["perturbation"] = args.perturbation
        if args.randomization:
            env_overrides["randomization"] = _parse_value(args.randomization)
            env_overrides["perturbation"] = None
        if args.disturbance:
            env_overrides["disturbance"] = _parse_value(args.disturbance)
        if args.scenario:
            env_overrides["scenario"] = args.scenario
        baselines = [] if args.baselines.strip() in ("", "none") else [b.strip() for b in args.baselines.split(",")]
        train(args.algo, args.env, config_file=args.config, overrides=parse_overrides(args.hp),
              env_overrides=env_overrides, timesteps=args.timesteps, n_envs=args.n_envs, seed=args.seed,
              run_dir=args.run_dir, resume=args.resume, device=args.device, threads=args.threads,
              baselines=baselines, eval_episodes=args.eval_episodes, progress_bar=not args.no_progress,
              command=[sys.executable, *sys.argv] if argv is None else ["train.py", *argv])
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except TrainingInterrupted as exc:
        print(f"{exc}\nresume with: python train.py --resume {exc.folder}", file=sys.stderr)
        return 128 + exc.signum
    except KeyboardInterrupt:  # a second Ctrl-C, or one outside training (the run is saved where it could be)
        print("error: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
