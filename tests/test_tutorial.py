"""docs/tutorial.md, run as written: every command in order, in an empty folder.

The folder holds nothing but a link to the repository's ``examples/`` (the tutorial's
commands name files there). Each ``$`` command of a ``console`` block runs in a shell in
that folder, with this environment's ``pushplan`` and ``python3`` first on the PATH, and
what it prints (standard output and error, as a terminal shows them) must be what the
tutorial shows: the same words, and every number equal to the last digit shown (one unit
of it, for rounding on another machine). The Python block of §5 runs as a script in the
same folder and must write the path file it names.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import EXAMPLES

TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"
NUMBER = re.compile(r"[-−]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _blocks(kind: str) -> list[str]:
    text = TUTORIAL.read_text()
    return re.findall(rf"```{kind}\n(.*?)```", text, flags=re.S)


def _steps() -> list[tuple[str, list[str]]]:
    """(command, the output lines shown after it) for every ``$`` line, in order."""
    steps: list[tuple[str, list[str]]] = []
    for block in _blocks("console"):
        lines = block.splitlines()
        i = 0
        while i < len(lines):
            line = lines[i]
            assert line.startswith("$ "), f"a console block starts with a command: {line!r}"
            cmd = line[2:]
            while cmd.endswith("\\"):
                i += 1
                cmd = cmd[:-1] + " " + lines[i].strip()
            i += 1
            out = []
            while i < len(lines) and not lines[i].startswith("$ "):
                out.append(lines[i])
                i += 1
            steps.append((cmd, out))
    return steps


def _same(shown: str, got: str) -> bool:
    """The same words, and each number equal to one unit of its last shown digit."""
    if NUMBER.sub("#", shown).split() != NUMBER.sub("#", got).split():
        return False
    for a, b in zip(NUMBER.findall(shown), NUMBER.findall(got), strict=True):
        a, b = a.replace("−", "-"), b.replace("−", "-")
        mantissa = a.split("e")[0]
        digits = len(mantissa.split(".")[1]) if "." in mantissa else 0
        scale = 10 ** int(a.split("e")[1]) if "e" in a else 1
        if abs(float(a) - float(b)) > 1.0001 * 10 ** -digits * scale:
            return False
    return True


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("tutorial")
    (d / "examples").symlink_to(EXAMPLES.resolve(), target_is_directory=True)
    return d


def _env(folder: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env.pop("COLUMNS", None)
    env["MPLBACKEND"] = "Agg"
    return env


@pytest.mark.slow
def test_the_tutorial_runs_as_written(folder):
    steps = _steps()
    assert len(steps) >= 8
    env = _env(folder)
    for cmd, shown in steps:
        run = subprocess.run(["bash", "-c", cmd], cwd=folder, env=env, capture_output=True,
                             text=True, timeout=900)
        # A script reads the exit status: 0 for an ok plan (1 for a no-plan, 2 bad input).
        assert run.returncode == 0, (cmd, run.stdout, run.stderr)
        got = (run.stdout + run.stderr).strip()
        want = "\n".join(shown).strip()
        assert _same(want, got), f"$ {cmd}\n--- the tutorial shows:\n{want}\n--- got:\n{got}"
    # §5, the same from Python, in the same folder.
    (code,) = _blocks("python")[-1:]
    (folder / "path.json").unlink()
    run = subprocess.run([sys.executable, "-c", code], cwd=folder, env=env,
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr
    assert (folder / "path.json").exists()
