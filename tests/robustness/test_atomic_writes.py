"""Every file pushplan writes goes through :mod:`pushplan.output`, and a write that fails
half-way leaves no partial file and the old file intact."""

from __future__ import annotations

import ast
import os
from pathlib import Path

import pytest

import pushplan
from pushplan.cli import main
from pushplan.errors import InputError
from pushplan.output import write_atomic, write_with
from tests.conftest import EXAMPLES

SRC = Path(pushplan.__file__).resolve().parent
#: Calls that write (or move) a file: the name, and the module it must be called on (None:
#: any object, "" a bare name).
WRITERS = {"open": "", "write_text": None, "write_bytes": None, "savefig": None,
           "print_figure": None, "tofile": None, "imsave": None, "dump": None,
           "save": "np", "savez": "np", "copy": "shutil", "copyfile": "shutil",
           "copy2": "shutil", "move": "shutil", "rename": "os", "replace": "os",
           "mkstemp": "tempfile", "NamedTemporaryFile": "tempfile"}
#: The only places allowed to: the temporary file and its rename, and the writers handed to
#: write_with (module, enclosing function).
# figure_png saves into an in-memory buffer (images embedded in the report), not a file.
ALLOWED = {("output.py", "write_with"), ("output.py", "_write"), ("plotting/_common.py", "_w"),
           ("plotting/_common.py", "figure_png"), ("plotting/pushes.py", "_w")}
ANALYZE = ["analyze", "--alpha-deg", "90", "--com", "39.6,30.2", "--finger-n=-28.5,-2.5",
           "--finger-m=29.4,-2.5"]


def _writing_calls() -> set[tuple[str, str, int]]:
    found = set()
    for path in SRC.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for func in ast.walk(tree):
            if not isinstance(func, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for node in ast.walk(func):
                if not isinstance(node, ast.Call):
                    continue
                if _writes(node.func):
                    found.add((str(path.relative_to(SRC)), func.name, node.lineno))
    return found


def _writes(f: ast.expr) -> bool:
    if isinstance(f, ast.Name):
        return WRITERS.get(f.id, None) == ""
    if not isinstance(f, ast.Attribute) or f.attr not in WRITERS:
        return False
    owner = WRITERS[f.attr]
    if owner is None:
        return True
    return owner != "" and isinstance(f.value, ast.Name) and f.value.id == owner


def test_every_write_goes_through_pushplan_output():
    calls = _writing_calls()
    # The innermost function holding each call (nested writers count as themselves).
    innermost = {}
    for module, func, line in calls:
        key = (module, line)
        innermost.setdefault(key, set()).add(func)
    places = set()
    for (module, _line), funcs in innermost.items():
        allowed = {f for f in funcs if (Path(module).as_posix(), f) in ALLOWED}
        places.add((module, min(allowed) if allowed else sorted(funcs)[0]))
    assert {(Path(m).as_posix(), f) for m, f in places} <= ALLOWED, places
    # ... and the plotting writers are only ever handed to write_with.
    for module in ("_common.py", "pushes.py"):
        text = (SRC / "plotting" / module).read_text(encoding="utf-8")
        assert "write_with(path, _w" in text


def _listing(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def test_a_writer_failing_half_way_leaves_the_old_file(tmp_path):
    target = tmp_path / "plan.json"
    target.write_text("old plan")

    def half(tmp: Path) -> None:
        with open(tmp, "w") as fh:
            fh.write('{"status": "o')
        raise KeyboardInterrupt  # the user stopped the run in the middle of the write

    with pytest.raises(KeyboardInterrupt):
        write_with(target, half, force=True)
    assert _listing(tmp_path) == {"plan.json": b"old plan"}


def test_disk_full_is_one_line_and_leaves_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "plan.json"
    target.write_text("old plan")

    def full(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("pushplan.output.os.fsync", full)
    with pytest.raises(InputError, match="--output: expected a path that can be written "
                                         r"\(No space left on device\)"):
        write_atomic(target, "new plan " * 1000, force=True, field="--output")
    assert _listing(tmp_path) == {"plan.json": b"old plan"}


def test_cli_output_interrupted_by_the_file_system(tmp_path, monkeypatch, capsys):
    out = tmp_path / "plan.json"
    out.write_text("old plan")

    def fail(src: str, dst: str) -> None:  # the rename itself fails
        raise OSError(30, "Read-only file system")

    monkeypatch.setattr("pushplan.output.os.replace", fail)
    argv = ["plan", "--analytic", "--no-verify",
            str(EXAMPLES / "parts" / "paper-alpha90-row5.yaml"), "--tool",
            str(EXAMPLES / "tools" / "paper-tool.yaml"), "--pose", "0,0,0", "--uncertainty",
            "1,1,3", "--json", "-o", str(out), "--force"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "--output: expected a path that can be written (Read-only file system)" in err
    assert _listing(tmp_path) == {"plan.json": b"old plan"}


def test_figure_failing_half_way_leaves_the_old_figure(tmp_path, monkeypatch, capsys):
    from matplotlib.figure import Figure

    png = tmp_path / "fig8.png"
    png.write_bytes(b"old figure")

    def torn(self, fname, **kw):
        with open(fname, "wb") as fh:
            fh.write(b"\x89PNG\r\n\x1a\n half")
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(Figure, "savefig", torn)
    assert main([*ANALYZE, "--plot", str(png), "--force"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--plot: expected a path that can be written" in err
    assert _listing(tmp_path) == {"fig8.png": b"old figure"}


def test_successful_writes_leave_no_temporary_files(tmp_path):
    assert main([*ANALYZE, "--json", "-o", str(tmp_path / "a.json"), "--plot",
                 str(tmp_path / "a.png")]) == 0
    assert sorted(os.listdir(tmp_path)) == ["a.json", "a.png"]


def test_the_audit_sees_writes():
    def calls(code: str) -> list[bool]:
        return [_writes(n.func) for n in ast.walk(ast.parse(code)) if isinstance(n, ast.Call)]

    assert all(calls("open(p, 'w'); p.write_text(t); fig.savefig(p); shutil.copy(a, b); "
                     "os.replace(a, b); json.dump(d, fh); np.save(p, a)"))
    assert not any(calls("a.copy(); s.replace('a', 'b'); json.dumps(d); dataclasses.replace(x)"))
