"""``pushplan sweep`` on Dask: 1 worker and 2 give the same rows, a cluster started on the
loopback address runs it by address, a resumed run computes nothing done, rows agree with
``pushplan plan`` and ``pushplan simulate`` run apart, the guaranteed tier holds in the
simulator, and bad options exit 2 with one line."""

from __future__ import annotations

import io
import json
import math
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from pushplan.cli import main
from pushplan.sweep import SWEEP_COLUMNS, TaskOutcome, map_tasks
from tests.conftest import EXAMPLES

CAT = EXAMPLES / "catalogue"
TOOL = str(EXAMPLES / "tools" / "paper-tool.yaml")
PARTS = ("paper-alpha90-row5.yaml", "trapezoid-80-70x45.yaml")
TRIALS = "10"
EXE = str(Path(sys.executable).parent / "pushplan")
#: A T bracket whose stem is too narrow for the paper's fingers: every corner's facets are
#: too short for a rest (planning it raises in the worker: an error row).
NARROW_T = """name: narrow-t
outline_mm: [[33, 0], [57, 0], [57, 50], [90, 50], [90, 70], [0, 70], [0, 50], [33, 50]]
mass:
  body: {areal_density_g_per_mm2: 0.02}
"""


def _catalogue(folder: Path, parts=PARTS, extra: bool = True) -> Path:
    """A list file of ``parts`` (and, with ``extra``, a part that cannot be planned and a
    file that does not load)."""
    lines = [f"{CAT / p}" for p in parts]
    if extra:
        (folder / "narrow-t.yaml").write_text(NARROW_T)
        (folder / "broken.yaml").write_text("name: broken\noutline_mm: [[0, 0], [1, 0]]\n")
        lines += ["narrow-t.yaml", "broken.yaml  # does not load"]
    path = folder / "parts.txt"
    path.write_text("# sweep test catalogue\n" + "\n".join(lines) + "\n")
    return path


def _sweep(capsys: pytest.CaptureFixture[str], cat: Path, out: Path, *more: str) -> dict:
    args = ["sweep", str(cat), "--tool", TOOL, "--mu-contact", "0", "0.3", "--trials", TRIALS,
            "-o", str(out), "--json", *more]
    assert main(args) == 0
    return json.loads(capsys.readouterr().out)


def _rows(path: Path) -> list[dict]:
    return pq.read_table(path).to_pylist()


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


@pytest.fixture(scope="module")
def one_worker(tmp_path_factory):
    """The sweep of the test catalogue on a local cluster of one worker process."""
    folder = tmp_path_factory.mktemp("sweep")
    cat = _catalogue(folder)
    out = folder / "one.parquet"
    proc = subprocess.run([EXE, "sweep", str(cat), "--tool", TOOL, "--mu-contact", "0", "0.3",
                           "--trials", TRIALS, "--workers", "1", "-o", str(out), "--json"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return folder, cat, out, json.loads(proc.stdout)


def test_rows_columns_and_errors_as_data(one_worker):
    folder, _, out, summary = one_worker
    rows = _rows(out)
    assert [c for c, _ in SWEEP_COLUMNS] == pq.read_schema(out).names
    # part × tool × μ_c: 4 parts (two that fail) × 1 tool × 2 μ_c.
    assert len(rows) == summary["rows"] == 8
    assert summary["computed"] == 6 and summary["reused"] == 0 and summary["errors"] == 4
    assert [(Path(r["part"]).name, r["mu_contact"]) for r in rows] == [
        (p, mu) for p in (*PARTS, "narrow-t.yaml", "broken.yaml") for mu in (0.0, 0.3)]
    for r in rows[:4]:
        assert r["error"] is None and r["scale_simulated"] is None  # not asked for
        assert r["tier"] == "guaranteed" and r["trials"] == 10
        assert 0 <= r["success_rate"] <= 1 and r["seconds"] > 0
    narrow = rows[4]
    assert narrow["error"].startswith("InputError: part: expected a part with at least one "
                                      "corner that the tool can hold")
    assert narrow["corner_index"] is None and narrow["success_rate"] is None
    broken = rows[6]
    assert "broken.yaml" in broken["error"] and broken["gamma_deg"] is None
    page = (folder / "one.html").read_text()
    assert page.count('src="data:image/png;base64,') == 2
    assert "8 rows" in page and "4 with an error" in page


def test_one_worker_and_two_give_the_same_rows(one_worker, tmp_path, capsys):
    _, cat, out1, _ = one_worker
    out2 = tmp_path / "two.parquet"
    summary = _sweep(capsys, cat, out2, "--workers", "2")
    assert summary["computed"] == 6
    a, b = _rows(out1), _rows(out2)
    assert len(a) == len(b) == 8
    for ra, rb in zip(a, b, strict=True):
        for col, _ in SWEEP_COLUMNS:
            if col != "seconds":
                assert _same(ra[col], rb[col]), (ra["part"], col, ra[col], rb[col])


def test_run_on_a_cluster_started_on_the_loopback_address(one_worker, tmp_path, capsys):
    from distributed import LocalCluster

    _, _, out1, _ = one_worker
    cat = _catalogue(tmp_path, parts=PARTS[1:], extra=False)
    out = tmp_path / "cluster.parquet"
    # A scheduler and a worker (a thread of this process) on the loopback address, by TCP.
    with LocalCluster(host="127.0.0.1", protocol="tcp://", n_workers=1, threads_per_worker=1,
                      processes=False, dashboard_address="127.0.0.1:0") as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        summary = _sweep(capsys, cat, out, "--scheduler", address)
        assert cluster.scheduler.transition_counter > 0  # the tasks ran on this scheduler
    assert summary["computed"] == 2 and summary["errors"] == 0
    mine = {r["mu_contact"]: r for r in _rows(out)}
    local = {r["mu_contact"]: r for r in _rows(out1) if r["part"].endswith(PARTS[1])}
    for mu in (0.0, 0.3):
        for col, _ in SWEEP_COLUMNS:
            if col != "seconds":
                assert _same(mine[mu][col], local[mu][col]), (mu, col)


def test_resume_computes_nothing_done(one_worker, tmp_path, capsys):
    _, cat, out1, _ = one_worker
    out = tmp_path / "resume.parquet"
    out.write_bytes(out1.read_bytes())
    before = _rows(out)
    # Without --resume or --force the existing output is refused.
    assert main(["sweep", str(cat), "--tool", TOOL, "--mu-contact", "0", "0.3", "-o",
                 str(out), "--trials", TRIALS]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--output" in err and "--force" in err
    # Resumed: the error rows are computed again (2 tasks: the narrow T bracket's; the
    # broken file fails to load before any task), every other row is kept as it was.
    summary = _sweep(capsys, cat, out, "--resume", "--workers", "1")
    assert summary["computed"] == 2 and summary["reused"] == 4
    after = _rows(out)
    for ra, rb in zip(before, after, strict=True):
        if ra["error"] is None:
            assert ra == rb  # the seconds too: not computed again
    # A third μ_c: only its 4 new rows are sent to the workers (2 loadable parts ... plus
    # the narrow T's two error rows for μ_c 0 and 0.3 again and its new one).
    summary = _sweep(capsys, cat, out, "--resume", "--workers", "1",
                     "--mu-contact", "0", "0.3", "0.1")
    assert summary["reused"] == 4 and summary["computed"] == 2 + 3
    rows = _rows(out)
    assert len(rows) == 12
    kept = {(r["part"], r["mu_contact"]): r["seconds"] for r in rows}
    for r in before:
        if r["error"] is None:
            assert kept[(r["part"], r["mu_contact"])] == r["seconds"]
    # Other options are other rows: a new uncertainty computes every loadable row again.
    summary = _sweep(capsys, cat, out, "--resume", "--workers", "1", "--uncertainty", "1,1,3")
    assert summary["reused"] == 0 and summary["computed"] == 6
    assert len(_rows(out)) == 12 + 8  # the earlier options' rows are kept


def _cli_json(*args: str) -> dict:
    proc = subprocess.run([EXE, *args, "--json"], capture_output=True, text=True, timeout=300)
    assert proc.returncode in (0, 1), proc.stderr
    return json.loads(proc.stdout)


@pytest.mark.parametrize("part, mu", [(PARTS[1], "0"), (PARTS[1], "0.3")])
def test_rows_agree_with_plan_and_simulate_run_apart(one_worker, part, mu):
    _, _, out1, _ = one_worker
    row = next(r for r in _rows(out1) if r["part"].endswith(part) and r["mu_contact"] ==
               float(mu))
    common = [str(CAT / part), "--tool", TOOL, "--pose", "0,0,0", "--uncertainty", "2,2,5",
              "--mu-contact", mu, "--analytic", "--no-verify"]
    plan = _cli_json("plan", *common)
    assert row["corner_index"] == plan["corner_index"]
    assert row["gamma_deg"] == pytest.approx(plan["gamma_deg"], abs=1e-9)
    assert row["psi_deg"] == pytest.approx(plan["push_direction_deg"], abs=1e-9)
    assert row["alpha_deg"] == pytest.approx(plan["alpha_deg"], abs=1e-9)
    assert row["scale_analytic"] == pytest.approx(plan["scale"], abs=1e-9)
    assert row["status"] == plan["status"]
    assert row["push_distance_mm"] == pytest.approx(plan["push_distance_mm"], rel=1e-9)
    # The Monte Carlo pushes the plan's distance when it is below the capture travel cap.
    assert row["push_distance_mc_travel_mm"] == pytest.approx(row["push_distance_mm"])
    sim = _cli_json("simulate", *common, "--trials", TRIALS, "--seed", "0")
    assert row["success_rate"] == pytest.approx(sim["success_rate"], abs=1e-12)
    assert row["entropy_bits"] == pytest.approx(sim["entropy_bits"], abs=1e-9)


@pytest.mark.parametrize("case, expect", [
    ("missing", "CATALOGUE: expected a folder of part files or a list file"),
    ("empty", "CATALOGUE: expected a folder with at least one part file"),
    ("mu", "--mu-contact: expected"),
    ("mu-word", "--mu-contact: expected a number, got 'abc'"),
    ("trials", "--trials: expected an integer from 0"),
    ("scheduler", "--scheduler: expected the address of a running Dask scheduler"),
    ("scheduler-port", "--scheduler: expected a scheduler address with its port"),
    ("list-entry", "parts.txt:2: expected the path of an existing part file"),
])
def test_bad_options_exit_2_with_one_line(tmp_path, capsys, case, expect):
    cat = str(CAT / PARTS[0])
    args = {"mu": ["--mu-contact", "-0.5"], "mu-word": ["--mu-contact", "abc"],
            "trials": ["--trials", "-1"],
            "scheduler": ["--scheduler", "tcp://127.0.0.1:9", "--timeout", "1"],
            "scheduler-port": ["--scheduler", "somewhere"]}.get(case, [])
    if case == "missing":
        cat = str(tmp_path / "nothing")
    elif case == "empty":
        (tmp_path / "empty").mkdir()
        (tmp_path / "empty" / "notes.txt").write_text("no parts here\n")
        cat = str(tmp_path / "empty")
    elif case == "list-entry":
        (tmp_path / "parts.txt").write_text(f"{CAT / PARTS[0]}\nno-such-part.yaml\n")
        cat = str(tmp_path / "parts.txt")
    argv = ["sweep", cat, "--tool", TOOL, "-o", str(tmp_path / "r.parquet"), *args]
    if case == "mu":
        argv = ["sweep", cat, "--tool", TOOL, "-o", str(tmp_path / "r.parquet"),
                "--mu-contact=-0.5"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert expect in err, err
    assert not (tmp_path / "r.parquet").exists()


def test_map_tasks_keeps_order_and_captures_errors():
    out = map_tasks(math.sqrt, [9.0, -1.0, 16.0], workers=0, progress=False)
    assert [o.value for o in out] == [3.0, None, 4.0]
    assert out[1].error == "ValueError: math domain error" and not out[1].ok
    assert isinstance(out[0], TaskOutcome) and out[0].ok and out[0].seconds >= 0


def test_simulated_tier_against_plan_capture_sets_run_apart(one_worker, tmp_path, capsys):
    """--tier simulated: the simulated scale and the capture push distance equal those of
    ``pushplan plan --capture-sets --no-cache`` (its own capture set, computed apart) on the
    same grid; the guaranteed scale stays that of its own finer grid."""
    _, _, out1, _ = one_worker
    cat = _catalogue(tmp_path, parts=PARTS[1:], extra=False)
    out = tmp_path / "simulated.parquet"
    summary = _sweep(capsys, cat, out, "--mu-contact", "0", "--tier", "simulated",
                     "--sim-resolution", "20,20", "--trials", "0", "--workers", "1")
    assert summary["computed"] == 1 and summary["errors"] == 0
    (row,) = _rows(out)
    assert row["success_rate"] is None and row["entropy_bits"] is None  # --trials 0
    plan = _cli_json("plan", str(CAT / PARTS[1]), "--tool", TOOL, "--pose", "0,0,0",
                     "--uncertainty", "2,2,5", "--mu-contact", "0", "--capture-sets",
                     "--resolution", "20,20", "--corner", str(row["corner_index"]),
                     "--no-verify", "--no-cache")
    assert row["scale_simulated"] == pytest.approx(plan["tiers"]["simulated"]["scale"],
                                                   abs=1e-9)
    assert row["scale_simulated"] > 1.0
    assert row["push_distance_capture_mm"] == pytest.approx(plan["push_distance_mm"], rel=1e-9)
    fine = next(r for r in _rows(out1) if r["part"].endswith(PARTS[1]) and r["mu_contact"] == 0)
    # (The guaranteed tier of this corner is empty since it takes no eqs. 2-7 start unproven:
    # tests/mechanics/test_robust.py checks that tier against the simulator.)
    assert row["scale_guaranteed"] == fine["scale_guaranteed"]


def test_an_interrupted_sweep_resumes_where_it_stopped(tmp_path, monkeypatch):
    """Interrupted after its first row, the sweep has saved that row; the resumed run
    computes only the three others (counted by the calls of the row function)."""
    import pushplan.sweep as sweep

    cat = _catalogue(tmp_path, extra=False)
    out = tmp_path / "interrupted.parquet"
    calls: list[str] = []
    real = sweep.sweep_row
    interrupt = [True]

    def row(task):
        if interrupt[0] and len(calls) == 1:
            raise KeyboardInterrupt
        calls.append(f"{Path(task.part_label).name}@{task.mu_contact:g}")
        return real(task)

    monkeypatch.setattr(sweep, "sweep_row", row)
    opts = sweep.SweepOptions(trials=0)
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(cat, [TOOL], out, mu_contact=[0.0, 0.3], options=opts, workers=0,
                        save_every=0.0, progress=False)
    saved = _rows(out)
    assert [(Path(r["part"]).name, r["mu_contact"]) for r in saved] == [(PARTS[0], 0.0)]
    calls.clear()
    interrupt[0] = False
    res = sweep.run_sweep(cat, [TOOL], out, mu_contact=[0.0, 0.3], options=opts, workers=0,
                          resume=True, progress=False)
    assert res.computed == 3 and res.reused == 1
    assert calls == [f"{PARTS[0]}@0.3", f"{PARTS[1]}@0", f"{PARTS[1]}@0.3"]
    assert _rows(out)[0] == saved[0]


def test_a_scheduler_without_workers_exits_2(tmp_path, capsys):
    from distributed import LocalCluster

    with LocalCluster(host="127.0.0.1", protocol="tcp://", n_workers=0, processes=False,
                      dashboard_address="127.0.0.1:0") as cluster:
        assert main(["sweep", str(CAT / PARTS[1]), "--tool", TOOL, "-o",
                     str(tmp_path / "r.parquet"), "--scheduler", cluster.scheduler_address,
                     "--timeout", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "--scheduler: expected a Dask scheduler with at least one worker (none joined " \
           "within 1 s)" in err
    assert not (tmp_path / "r.parquet").exists()


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_on_a_terminal_only(monkeypatch):
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    map_tasks(math.sqrt, [1.0, 4.0, 9.0], workers=0, label="work")
    assert "work [" in term.getvalue() and "3/3" in term.getvalue()
    quiet = _Terminal()
    monkeypatch.setattr(sys, "stderr", quiet)
    map_tasks(math.sqrt, [1.0], workers=0, progress=False)  # as under --json
    assert quiet.getvalue() == ""
    pipe = io.StringIO()
    monkeypatch.setattr(sys, "stderr", pipe)
    map_tasks(math.sqrt, [1.0], workers=0)
    assert pipe.getvalue() == ""


def test_a_catalogue_of_drawings_and_meshes(tmp_path, capsys):
    """A folder of a DXF, an SVG, an STL and a part file: every format pushplan reads is a
    row; the DXF bracket's row equals that of the part file typed by hand from it."""
    out = tmp_path / "drawings.parquet"
    summary = _sweep(capsys, EXAMPLES / "drawings", out, "--mu-contact", "0.3", "--trials", "0",
                     "--workers", "1")
    assert summary["rows"] == 4 and summary["errors"] == 0
    rows = {Path(r["part"]).name: r for r in _rows(out)}
    assert set(rows) == {"cover-plate.svg", "sheet-bracket.dxf", "sheet-bracket.yaml",
                         "wedge-block.stl"}
    dxf, typed = rows["sheet-bracket.dxf"], rows["sheet-bracket.yaml"]
    assert dxf["corner_index"] == typed["corner_index"]
    for col in ("gamma_deg", "psi_deg", "scale_analytic", "scale_guaranteed",
                "push_distance_mm"):
        assert dxf[col] == pytest.approx(typed[col], rel=1e-9, abs=1e-9), col
