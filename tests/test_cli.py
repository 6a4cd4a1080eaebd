"""The command line: exit codes, JSON summaries and one-line errors for bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import mujoco
import pytest

from biped_sim.cli import main


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "biped_sim.cli", *args],
        check=False,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_stability_json_has_the_promised_keys(tmp_path: Path) -> None:
    out = tmp_path / "s.json"
    assert (
        main(
            [
                "stability",
                "--kp",
                "10",
                "--kd",
                "1",
                "--kf",
                "0.1",
                "--force",
                "3,0,-2",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    report = json.loads(out.read_text())
    assert {"p2", "p1", "p0", "roots", "stable", "theta_f_deg", "model"} <= report.keys()
    assert {"M_kg", "L_m", "I_kgm2", "l_m"} <= report["model"].keys()
    assert report["stable"] is True and len(report["roots"]) == 3
    assert main(["stability", "--kf", "-0.1", "--json", str(out)]) == 0
    assert json.loads(out.read_text())["stable"] is False


def test_walking_stability_prints_and_writes_each_phase(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "w.json"
    assert main(["stability", "--phase", "single", "--kf", "-300", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert {"p2", "p1", "p0", "roots", "stable", "kf_window", "operating_point"} <= report.keys()
    assert report["stable"] is False and report["gains"]["kf"] == -300.0
    assert {"inertia", "cop_rate", "cop_accel", "q_deg"} <= report["operating_point"].keys()
    assert main(["stability", "--phase", "double"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "double support (model, payload 0 kg): phi +0.00 deg" in lines[-2]
    assert (
        "kp 15, kd 1.5, kf -150:" in lines[-1] and ": stable (stable kf window -445.5" in lines[-1]
    )


def test_run_writes_the_summary_and_exits_0_on_success(tmp_path: Path) -> None:
    out = tmp_path / "run.json"
    assert (
        main(
            ["run", "pendulum", "--seconds", "8", "--force", "2,0,0", "--quiet", "--json", str(out)]
        )
        == 0
    )
    s = json.loads(out.read_text())
    for key in ("scenario", "controller", "slope_deg", "sim_s", "wall_s", "outcome"):
        assert key in s
    assert s["outcome"] == "ok" and s["sim_s"] == pytest.approx(8.0, abs=0.01)
    assert {"theta_deg", "ankle_torque_nm", "cop_mm"} <= s["final"].keys()
    assert {"M_kg", "L_m"} <= s["model"].keys()


def test_run_exits_1_when_it_falls(tmp_path: Path) -> None:
    out = tmp_path / "run.json"
    assert main(["run", "pendulum", "--set", "balance.kf=-0.2", "--quiet", "--json", str(out)]) == 1
    s = json.loads(out.read_text())
    assert s["outcome"] == "fell" and s["fell_at_s"] > 0


def test_flags_and_set_override_the_files(tmp_path: Path) -> None:
    out = tmp_path / "run.json"
    main(
        [
            "run",
            "pendulum",
            "--seconds",
            "2",
            "--slope",
            "3",
            "--set",
            "balance.kp=12",
            "--quiet",
            "--json",
            str(out),
        ]
    )
    s = json.loads(out.read_text())
    assert s["slope_deg"] == 3.0 and s["sim_s"] == pytest.approx(2.0, abs=0.01)
    assert s["set"] == {"balance.kp": 12}


def test_the_line_and_the_plot_say_what_was_set(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    titles: list[str] = []
    monkeypatch.setattr(
        "matplotlib.figure.Figure.suptitle", lambda fig, text, **_: titles.append(text)
    )
    argv = ["run", "pendulum", "--seconds", "1", "--set", "balance.kp=12", "--set", "seed=3"]
    main([*argv, "--quiet", "--plot", str(tmp_path / "p.png")])
    assert capsys.readouterr().out.startswith("pendulum / pendulum [balance.kp=12 seed=3]: ")
    assert titles[0].endswith("\nset: balance.kp=12 seed=3")


def _strict(constant: str) -> None:
    raise ValueError(f"not JSON: {constant}")


def test_run_json_is_strict_with_undefined_values_as_null(tmp_path: Path) -> None:
    # The standing controller has no lateral reference P_d: no CoP-tracking figures.
    out = tmp_path / "run.json"
    main(["run", "stand", "--seconds", "1", "--quiet", "--json", str(out)])
    s = json.loads(out.read_text(), parse_constant=_strict)
    assert s["cop_ds_rms_mm"] is None and s["cop_ds_lag_ms"] is None
    assert all(isinstance(v, float) for v in s["final"]["cop_mm"])


def test_bench_json_has_the_promised_keys(tmp_path: Path) -> None:
    """The speeds and ratios only (a benchmark states no thresholds); a short walk, twice."""
    out = tmp_path / "bench.json"
    assert main(["bench", "--seconds", "0.3", "--repeats", "2", "--json", str(out)]) == 0
    b = json.loads(out.read_text())
    for key in ("raw_realtime", "walk_realtime", "recorded_realtime"):
        assert b[key] > 0 and len(b["samples"][key.removesuffix("_realtime")]) == 2
    assert b["walk_over_raw"] == pytest.approx(b["raw_realtime"] / b["walk_realtime"])
    assert b["recorded_over_raw"] == pytest.approx(b["raw_realtime"] / b["recorded_realtime"])
    assert b["walk_over_raw"] == pytest.approx(b["physics_over_raw"] * b["walk_over_physics"])


def test_bench_writes_its_scenarios_row_on_the_page(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("<!-- bench:start -->\n<!-- bench:end -->\n")
    for _ in range(2):
        assert main(["bench", "--seconds", "0.2", "--repeats", "1", "--page", str(page)]) == 0
    rows = [line for line in page.read_text().splitlines() if line.startswith("| flat |")]
    assert len(rows) == 1 and "0.2 s, median of 1" in rows[0] and "load" in rows[0]


def test_bench_reference_keeps_its_physics_whatever_the_scene_says(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from biped_sim.sim.model import load_scene
    from biped_sim.studies import bench

    def cheaper(kind: str) -> mujoco.MjModel:
        model = load_scene(kind)
        model.opt.timestep, model.opt.cone, model.opt.impratio = 0.001, 0, 1.0
        return model

    monkeypatch.setattr(bench, "load_scene", cheaper)
    opt = bench.reference_model().opt
    assert (opt.timestep, opt.cone, opt.impratio) == (0.0005, mujoco.mjtCone.mjCONE_ELLIPTIC, 100)


BAD_TOML = 'model = "pendulum"\nseconds = [\n'


@pytest.mark.parametrize(
    "args, expected",
    [
        (["run", "no_such_scenario"], "no_such_scenario: no such scenario file"),
        (["run", "{bad}"], "{bad}: malformed TOML"),
        (
            ["run", "pendulum", "--set", "balance.kq=1"],
            "controllers/pendulum.toml: balance.kq: unknown key",
        ),
        (
            ["run", "pendulum", "--set", 'balance.kp="x"'],
            "controllers/pendulum.toml: balance.kp: expected a valid number",
        ),
        (
            ["run", "pendulum", "--slope", "60"],
            "scenarios/pendulum.toml: slope_deg: expected less than or equal to 30",
        ),
        (
            ["run", "pendulum", "--set", "payload_kg=-1"],
            "scenarios/pendulum.toml: payload_kg: expected greater than or equal to 0",
        ),
        (["run", "pendulum", "--force", "1,2"], "--force: expected three numbers"),
        (["run", "pendulum", "--set", "kp"], "--set: kp: expected KEY=VALUE"),
        (
            ["run", "stand", "--controller", "pendulum"],
            "controllers/pendulum.toml: type: expected 'stand'",
        ),
        (
            ["stability", "--controller", "stand"],
            "controllers/stand.toml: type: expected a 'pendulum' controller",
        ),
        (
            ["stability", "--phase", "double", "--controller", "pendulum"],
            "controllers/pendulum.toml: type: expected a 'walk' controller for --phase",
        ),
        (["stability", "--payload", "1"], "--payload: expected --phase double|single with it"),
        (
            ["stability", "--phase", "single", "--force", "1,0,0"],
            "--force: expected no force with --phase",
        ),
        (
            ["stability", "--phase", "single", "--payload", "-1"],
            "--payload: expected a mass from 0 to 5 kg (got -1)",
        ),
        (["stability", "--phase", "triple"], "argument --phase: invalid choice: 'triple'"),
        (["bench", "--repeats", "0"], "--repeats: expected at least 1"),
        (["bench", "--seconds", "-1"], "--seconds: expected a positive duration"),
    ],
)
def test_bad_input_gives_one_line_and_exit_2(
    tmp_path: Path, args: list[str], expected: str
) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(BAD_TOML)
    args = [str(bad) if a == "{bad}" else a for a in args]
    expected = expected.replace("{bad}", str(bad))
    proc = cli(*args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert expected in lines[0]


def test_the_walking_criterion_judges_any_controller(capsys: pytest.CaptureFixture[str]) -> None:
    """The standing controller on a walking scenario stands still: no steps, exit 1; the
    criterion is a mean speed, so a 3 s run of the walk is judged by it too."""
    assert main(["run", "flat", "--controller", "stand", "--seconds", "3", "--quiet"]) == 1
    assert "criterion not met: no steps; speed 0.0 mm/s < 33.3 mm/s" in capsys.readouterr().out


def test_a_pendulum_that_has_not_settled_is_unsettled_not_diverged(tmp_path: Path) -> None:
    out = tmp_path / "run.json"
    assert main(["run", "pendulum", "--seconds", "3", "--quiet", "--json", str(out)]) == 1
    s = json.loads(out.read_text())
    assert s["outcome"] == "unsettled" and s["warning"] is None and s["unmet"] == ["unsettled"]


def test_list_names_every_shipped_file_with_its_first_sentence(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """`biped-sim list tunes`: a line per shipped tune spec, its name and its comment's first
    sentence (the docs pointers left out); `list` alone: the four kinds under their headings."""
    from biped_sim.cli.listing import KINDS

    assert main(["list", "tunes"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == sorted(
        p.stem for p in KINDS["tunes"].glob("*.toml")
    )
    assert lines[-1].split(None, 1)[1].startswith("The quick tune: two keys of the paper's walk")
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert all(f"{kind}:\n" in out for kind in KINDS)
    assert "\n  pendulum             The two-link model of Fig. 2 under eq. (2)," in out
    assert "(docs:" not in out.split("attribution_paper")[0]


def test_list_of_an_unknown_kind_is_one_line_exit_2() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "biped_sim.cli", "list", "robots"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1
    assert "invalid choice: 'robots'" in done.stderr
