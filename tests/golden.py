"""The outputs that the house redesign must keep: example plans, Table I, figure numbers.

``python -m tests.golden DIR`` writes them into DIR; ``tests/test_golden.py`` writes them
again into a temporary folder and compares every number with the files committed in
``tests/data/golden/`` before the redesign (to 1e-9).
"""

from __future__ import annotations

import contextlib
import io
import sys
from pathlib import Path

from pushplan.cli import main
from tests.conftest import EXAMPLES

POSE = ["--pose", "200,100,10", "--uncertainty", "1,1,3"]

# The plans the README, the demo and the tutorial show, handed out as `plan` does (verified).
DEMO_PLANS = {
    "demo-row5": ["plan", "examples/parts/paper-alpha90-row5.yaml", "--tool",
                  "examples/tools/paper-tool.yaml", "--pose", "200,100,10",
                  "--uncertainty", "2,2,5", "--target-deg", "0"],
    "demo-l-bracket": ["plan", "examples/parts/l-bracket.yaml", "--tool",
                       "examples/tools/paper-tool.yaml", "--pose", "200,100,10",
                       "--uncertainty", "1,1,3", "--resolution", "10,10"],
    "demo-trapezoid": ["plan", "examples/parts/trapezoid-plate.yaml", "--tool",
                       "examples/tools/round-fingers.json", "--pose", "250,120,15",
                       "--uncertainty", "2,2,5", "--target-deg", "0"],
}


def _run(argv: list[str]) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main(argv)
    if status not in (0, 1):
        raise RuntimeError(f"pushplan {' '.join(argv)} exited {status}")
    return out.getvalue()


def cases() -> dict[str, list[str]]:
    """Every golden output by name: the pushplan arguments that make it (``--json`` added)."""
    root = EXAMPLES.parent
    out: dict[str, list[str]] = {}
    for name, argv in DEMO_PLANS.items():
        out[name] = [str(root / a) if a.startswith("examples/") else a for a in argv]
    for part in sorted((EXAMPLES / "parts").glob("*.yaml")):
        for tool in sorted((EXAMPLES / "tools").iterdir()):
            out[f"plan-{part.stem}-{tool.stem}"] = [
                "plan", str(part), "--tool", str(tool), *POSE, "--analytic"]
    out["path-trapezoid"] = [*out["demo-trapezoid"], "--path", "{tmp}/path.json"]
    out["table1"] = ["reproduce", "table1"]
    return out


def produce(name: str, folder: Path) -> None:
    """Write the golden output ``name`` (a key of :func:`cases`, or ``figures``) into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    if name == "figures":
        _run(["figures", "--out", str(folder / "figures"), "--force"])
        for png in (folder / "figures").glob("*.png"):
            png.unlink()
        return
    argv = [a.replace("{tmp}", str(folder)) for a in cases()[name]]
    text = _run([*argv, "--json"])
    if name.startswith("path-"):
        (folder / "path.json").rename(folder / f"{name}.json")
    else:
        (folder / f"{name}.json").write_text(text)


def names() -> list[str]:
    """Every golden output's name."""
    return [*cases(), "figures"]


def write(folder: Path) -> None:
    """Write every golden output into ``folder`` (the figures as ``figures/NAME.json``)."""
    for name in names():
        produce(name, folder)


if __name__ == "__main__":
    write(Path(sys.argv[1]))
