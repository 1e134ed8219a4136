"""The README's set-up commands are what CI runs and what a newcomer copies."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _readme_commands():
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```bash\n(.+?)\n```", text, flags=re.S)[:2]


def test_readme_opens_with_two_commands():
    main_cmd, test_cmd = _readme_commands()
    assert "pip install" in main_cmd and "constraints.txt" in main_cmd
    assert "pytest" in test_cmd and "constraints.txt" in test_cmd


def test_ci_runs_readme_test_command_verbatim():
    _, test_cmd = _readme_commands()
    assert test_cmd.strip() in (ROOT / ".ci" / "run").read_text()


def test_constraints_pin_cpu_torch_but_metadata_does_not_cap_it():
    assert "torch==2.13.0" in (ROOT / "constraints.txt").read_text()
    pyproject = (ROOT / "pyproject.toml").read_text()
    torch_reqs = re.findall(r'"torch([^"]*)"', pyproject)
    assert torch_reqs and all("<" not in r and "==" not in r for r in torch_reqs)
