"""gs experiment control: the paper's control claims measured on the emulator's default robot.

The move suite runs on paper-4x4 with full physics and the board's default parameters (the
paper's gains and profile). The tests assert what a user relies on: the direction of the
claims the emulator reproduces (slip, accuracy, turn angle), that the figures respond to the
parameters they measure, and that the energy verdict follows the measurement.
"""
from __future__ import annotations

import json

import pytest

from emulator.experiments.control import (
    build_suite, pd_step_response, run_control_experiment, run_disturbance, run_moves, summarize,
)
from emulator.experiments.moves import MoveRig, MoveSpec, step_baseline_params
from emulator.experiments.param_overrides import parse_overrides
from emulator.maze import load_maze
from emulator.params import ParamStore
from groundstation.cli import main

pytestmark = pytest.mark.timeout(120)


@pytest.fixture(scope="module")
def maze():
    return load_maze("paper-4x4")


@pytest.fixture(scope="module")
def default_moves(maze):
    moves = run_moves(maze, ParamStore(), runs=1, seed=0)
    return {mode: summarize(rows) for mode, rows in moves["results"].items()}, moves


def test_the_suite_has_one_cell_multi_cell_moves_and_turns_both_ways(maze):
    suite = build_suite(maze)
    assert sum(1 for s in suite if s.kind == "forward" and s.amount == 1) == 4
    assert sorted(s.amount for s in suite if s.kind == "forward" and s.amount > 1) == [2, 3]
    assert sorted(s.amount for s in suite if s.kind == "turn") == [-1, -1, 1, 1]


def test_the_profile_cuts_wheel_slip_against_the_step_baseline(default_moves):
    summary, _ = default_moves
    profile, step = summary["profile"], summary["step"]
    assert step["slip_mm_per_cell"] > 5.0  # the hard start spins the tyres, the brake skids them
    assert profile["slip_mm_total"] < 0.1 * step["slip_mm_total"]  # the paper: "up to 90 %"
    assert profile["slip_mm_per_turn"] < step["slip_mm_per_turn"]


def test_position_error_within_5_mm_with_the_papers_gains(default_moves):
    summary, _ = default_moves
    profile, step = summary["profile"], summary["step"]
    assert profile["position_error_mm"]["count"] == 6
    assert profile["position_error_mm"]["worst"] <= 5.0
    assert step["position_error_mm"]["worst"] > 5.0  # the baseline overshoots: the test can fail
    assert profile["collisions"] == 0 and profile["unfinished"] == 0


def test_turn_heading_error_below_2_degrees_with_the_papers_gains(default_moves):
    summary, _ = default_moves
    assert summary["profile"]["turn_heading_error_deg"]["count"] == 4
    assert summary["profile"]["turn_heading_error_deg"]["worst"] < 2.0
    assert summary["step"]["turn_heading_error_deg"]["worst"] > 2.0


def test_energy_per_cell_is_compared_over_the_same_moves(default_moves):
    summary, moves = default_moves
    profile_rows, step_rows = moves["results"]["profile"], moves["results"]["step"]
    assert [r.spec for r in profile_rows] == [r.spec for r in step_rows]
    assert summary["profile"]["cells"] == summary["step"]["cells"] == 4 + 2 + 3
    for row in profile_rows + step_rows:
        assert row.finished and row.motor_energy_j > 0.0
        assert row.battery_energy_j > row.motor_energy_j  # the logic draws too


def test_a_faster_ramp_spends_less_energy_per_cell(maze):
    """Energy per cell follows the profile: with the paper's slow ramp the motors spend most of a
    move at a low duty cycle, where the driver's brake phase and the copper losses dominate."""
    spec = MoveSpec("forward", 2, 1, 0, 1)
    energies = {}
    for accel in (0.5, 5.0):
        params = ParamStore({"profile_accel_pwm": accel, "profile_decel_pwm": max(accel, 0.7)})
        result = MoveRig(maze, params).run(spec, params)
        assert result.position_error_mm < 10.0
        energies[accel] = result.motor_energy_j / spec.amount
    assert energies[5.0] < 0.8 * energies[0.5]


def test_the_energy_verdict_follows_the_measurement(maze):
    report = run_control_experiment(maze, runs=1, solve=False)
    claim = next(c for c in report["claims"] if c["claim"].startswith("energy"))
    gain = report["comparison"]["energy_efficiency_gain_pct"]
    profile_j = report["profile"]["motor_energy_j_per_cell"]
    step_j = report["step"]["motor_energy_j_per_cell"]
    assert gain == pytest.approx(100.0 * (step_j / profile_j - 1.0))
    expected = "yes" if gain >= 25.0 else ("direction only" if gain > 0 else "no")
    assert claim["reproduced"] == expected
    slip = next(c for c in report["claims"] if c["claim"].startswith("slip"))
    assert slip["reproduced"] == "yes"


def test_step_baseline_steps_to_the_cruise_pwm_at_once(maze):
    params = ParamStore()
    baseline = step_baseline_params(params)
    assert params["profile_start_pwm"] == 30  # the original is untouched
    result = MoveRig(maze, params).run(MoveSpec("forward", 1, 0, 0, 0), baseline, record=True)
    driven = [pwm for pwm in result.trace.pwm_left if pwm != 0]
    assert driven[0] == params["profile_max_pwm"]  # no ramp


def test_pd_step_response_settles_and_fails_without_the_pd(maze):
    response = pd_step_response(*run_disturbance(maze, ParamStore(), seed=0), 16)
    assert response["peak_error_counts"] >= 5
    assert response["first_correction_ms"] == 16.0  # the next control tick reacts
    assert response["settled"] and 16.0 < response["settle_time_ms"] < 1000.0
    no_pd = ParamStore({"kp_straight": 0.0, "kd_straight": 0.0})
    open_loop = pd_step_response(*run_disturbance(maze, no_pd, seed=0), 16)
    assert not open_loop["settled"]  # nothing steers the error back: the measurement can fail


def test_parameter_overrides_are_checked_by_the_schema():
    assert parse_overrides(["kp_straight=2.0", "profile_max_pwm=200.4"]) == {
        "kp_straight": 2.0, "profile_max_pwm": 200.0}
    cases = {"kp_straigt=1": "did you mean kp_straight", "kp_straight=99": "takes 0..50",
             "kp_straight=fast": "is not a number", "kp_straight": "expected NAME=VALUE",
             "kp_straight=nan": "not a number"}
    for item, message in cases.items():
        with pytest.raises(ValueError, match=message):
            parse_overrides([item])


def test_cli_prints_json_with_the_overrides_in_force(capsys):
    assert main(["experiment", "control", "--runs", "1", "--no-solve", "--json",
                 "--set", "kp_rotation=8", "--set", "turn_max_pwm=60", "--mismatch", "5"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["overrides"] == {"kp_rotation": 8.0, "turn_max_pwm": 60.0}
    assert report["parameters"]["kp_rotation"] == 8.0
    assert report["motor_mismatch_pct"] == 5.0
    assert report["profile"]["straight_heading_error_deg"]["worst"] > 0.05  # the weak motor pulls
    assert {c["claim"] for c in report["claims"]} >= {"position accuracy", "PD responsiveness"}
    assert report["solve"] is None


def test_cli_refuses_a_bad_override_in_one_line(capsys):
    assert main(["experiment", "control", "--set", "kp_straight=99"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "kp_straight" in err and "0..50" in err


def test_cli_full_report_with_plots_and_the_solve(tmp_path, capsys):
    assert main(["experiment", "control", "--runs", "1", "--plot", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "The paper's claims (abstract) beside ours:" in out
    assert "4x4 maze solved, mean" in out and "flood fill to target (5/5 runs succeed)" in out
    for name in ("moves-maze", "profile-speed", "step-speed", "profile-pwm", "profile-ir",
                 "disturbance-pd_error", "profile-vs-step", "speed-profile-vs-step"):
        data = (tmp_path / f"{name}.png").read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, name
