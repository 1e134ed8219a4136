"""Robustness studies: controllers x tasks x scenario levels x stressor sweeps, in parallel, into SQLite.

    python -m agents.study STUDY.yaml --out DIR [--backend local|ray] [--workers N] [--ray-address ADDR] [--resume]
    python -m agents.study --controllers mpc,pid,RUN_DIR --envs ID[,ID...] [--scenarios nominal,hard]
        [--episodes 20] [--seed 0] [--max-episode-steps N] [--env-kwarg KEY=YAML ...] --out DIR
    python -m agents.study report DIR        # DIR/report.md, DIR/figures/*.png, DIR/episodes.csv

The study file's schema is in :mod:`agents.study.spec`, the store's tables in :mod:`agents.study.store`, the
report's statistics in :mod:`agents.study.report`. Every episode is scored by :func:`agents.evaluate.run_episodes`
(a trained policy's episodes in chunks through the task's native vector env when the study sets ``batch_episodes``).
"""

from agents.study.runner import run_study
from agents.study.spec import Study, StudyError, load_study, study_from_args, study_from_dict

__all__ = ["Study", "StudyError", "load_study", "run_study", "study_from_args", "study_from_dict"]
