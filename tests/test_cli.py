"""The ``minimax-track`` command: the quadrotor job writes its files (with and without
plots), ``python -m minimax_track`` runs, and ``study`` is forwarded (or fails clearly)."""

import csv
import json
import os
import subprocess
import sys
import types

import pytest

from minimax_track import cli

PNGS = ("quadrotor_references.png", "quadrotor_errors.png", "quadrotor_trajectory.png",
        "quadrotor_estimators.png", "quadrotor_guarantees.png", "quadrotor_preview.png")


def _check_results(out, runs):
    with open(os.path.join(out, "quadrotor_results.json")) as fh:
        res = json.load(fh)
    assert [r["run"] for r in res["runs"]] == runs
    assert res["paper"]["gamma"] == 3.2825
    a = res["designs"]["A"]
    assert a["gamma"] > 0 and {m["states"][0] for m in a["marginal_modes"]} == {"u", "v"}
    assert a["estimator_radius"] == pytest.approx(1.0, abs=1e-6)
    with open(os.path.join(out, "quadrotor_runs.csv")) as fh:
        rows = list(csv.DictReader(fh))
    assert [r["run"] for r in rows] == runs
    assert float(rows[0]["gamma"]) == pytest.approx(a["gamma"])
    with open(os.path.join(out, "quadrotor_table.txt")) as fh:
        assert "3.2825" in fh.read()
    with open(os.path.join(out, "quadrotor_guarantees.txt")) as fh:
        text = fh.read()
    assert "What minimax buys" in text and "LQG servo" in text
    with open(os.path.join(out, "quadrotor_preview.txt")) as fh:
        assert "(reach)" in fh.read()
    with open(os.path.join(out, "quadrotor_preview.csv")) as fh:
        rows = list(csv.DictReader(fh))
    assert {int(r["Np"]) for r in rows} >= {0, 10, 40, 160}
    assert {r["case"] for r in rows} >= {"linear, no noise", "linear+w"}
    assert res["preview"]["rows"] and set(res["preview"]["reach"]) == {"minimax", "2 gamma"}


def test_quadrotor_no_plots(tmp_path, capsys):
    out = str(tmp_path / "res")
    rc = cli.main(["quadrotor", "--out", out, "--duration", "2", "--no-plots", "--seed", "3",
                   "--no-nonlinear", "--no-variants"])
    assert rc == 0
    captured = capsys.readouterr()
    assert "paper" in captured.out and "gamma" in captured.out  # the table on stdout
    assert "What minimax buys" in captured.out
    assert "[2/3] run 'linear'" in captured.err  # progress on stderr
    _check_results(out, ["linear", "linear+w"])
    assert not any(f.endswith(".png") for f in os.listdir(out))


def test_quadrotor_with_plots(tmp_path):
    out = str(tmp_path / "res")
    assert cli.main(["quadrotor", "--out", out, "--duration", "3", "--quiet"]) == 0
    from minimax_track.scenarios.quadrotor_spiral import RUNS
    _check_results(out, [r[0] for r in RUNS])
    for name in PNGS:
        with open(os.path.join(out, name), "rb") as fh:
            data = fh.read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000, name


def test_quadrotor_no_guarantees(tmp_path):
    out = str(tmp_path / "res")
    assert cli.main(["quadrotor", "--out", out, "--duration", "1", "--no-plots", "--quiet",
                     "--no-nonlinear", "--no-variants", "--no-guarantees", "--no-preview"]) == 0
    assert not os.path.exists(os.path.join(out, "quadrotor_guarantees.txt"))
    assert not os.path.exists(os.path.join(out, "quadrotor_preview.txt"))


def test_bad_arguments(capsys):
    assert cli.main(["quadrotor", "--duration", "0", "--no-plots"]) == 2
    assert "--duration" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main([])  # a subcommand is required


def test_python_dash_m(tmp_path):
    out = str(tmp_path / "res")
    proc = subprocess.run(
        [sys.executable, "-m", "minimax_track", "quadrotor", "--out", out, "--duration", "1",
         "--no-plots", "--no-nonlinear", "--no-variants", "--no-guarantees", "--no-preview"],
        capture_output=True, text=True, timeout=120, env=os.environ.copy())
    assert proc.returncode == 0, proc.stderr
    assert "azimuth error" in proc.stdout
    assert os.path.exists(os.path.join(out, "quadrotor_results.json"))


def test_study_is_forwarded(monkeypatch):
    seen = []
    fake_cli = types.SimpleNamespace(main=lambda argv: seen.append(argv) or 0)
    monkeypatch.setitem(sys.modules, "minimax_track.study", types.SimpleNamespace(cli=fake_cli))
    assert cli.main(["study", "conf.toml", "--workers", "2"]) == 0
    assert seen == [["conf.toml", "--workers", "2"]]


def test_study_missing_module(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "minimax_track.study", None)  # import fails
    assert cli.main(["study", "x.toml"]) == 2
    assert "not available" in capsys.readouterr().err


def test_missing_extra_is_one_line(monkeypatch, tmp_path, capsys):
    # matplotlib hidden: the quadrotor job with plots says which extra to install, in one
    # line on stderr, and exits 2 (no traceback).
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    rc = cli.main(["quadrotor", "--out", str(tmp_path), "--duration", "1", "--no-nonlinear",
                   "--no-variants", "--no-guarantees", "--no-preview", "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1
    assert err[0].startswith("minimax-track: ") and 'pip install "minimax_track[plot]"' in err[0]


def test_version_prints_the_package_version(capsys):
    import minimax_track
    with pytest.raises(SystemExit) as exc:
        cli.main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"minimax-track {minimax_track.__version__}"


def test_study_help_describes_the_toml_format(capsys):
    pytest.importorskip("pandas")
    with pytest.raises(SystemExit) as exc:
        cli.main(["study", "--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    for section in ("[study]", "[fixed]", "[grid]", "[random]", "[random.params]"):
        assert section in text, section
    for key in ("function =", "out =", "executor =", "loguniform", "num =", "step ="):
        assert key in text, key


def test_a_resumed_study_says_what_was_stored_and_what_ran(tmp_path, capsys):
    pytest.importorskip("pandas")
    (tmp_path / "pf.py").write_text("def f(a):\n    return {'b': 2 * a}\n")
    toml = tmp_path / "s.toml"
    toml.write_text('[study]\nfunction = "pf.py:f"\nout = "r.parquet"\nexecutor = "serial"\n'
                    '[grid]\na = [1, 2, 3]\n')
    assert cli.main(["study", str(toml), "--no-progress"]) == 0
    first = capsys.readouterr()
    assert "resuming" not in first.err
    assert "3 points: 3 ok, 0 error, 0 lost (0 stored already, 3 run now)" in first.out
    # two more points: the three stored ones are reused, only the new two run
    toml.write_text(toml.read_text().replace("[1, 2, 3]", "[1, 2, 3, 4, 5]"))
    assert cli.main(["study", str(toml), "--no-progress"]) == 0
    second = capsys.readouterr()
    assert "resuming" in second.err and "3 of 5 points stored already, running 2" in second.err
    assert "5 points: 5 ok, 0 error, 0 lost (3 stored already, 2 run now)" in second.out
    assert cli.main(["study", str(toml), "--no-progress", "--no-resume"]) == 0
    assert "(0 stored already, 5 run now)" in capsys.readouterr().out
