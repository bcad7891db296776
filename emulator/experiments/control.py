"""`gs experiment control`: the paper's control claims measured on the emulated robot.

The abstract claims: a 4x4 maze solved in 45 s on average, position accuracy of +-5 mm, an angle
deviation under 2 degrees, a PD responsiveness of 32 ms, and that trapezoidal velocity profiling
cuts wheel slip by up to 90 % and raises energy efficiency by 25 %. Here, with full physics
(docs/PHYSICS.md) and the controller's own motion code (emulator/experiments/moves.py):

- a suite of moves in the maze (one-cell moves, multi-cell moves, 90-degree turns, each from rest
  in a cell centre) with the paper's trapezoidal profile and with a step baseline (the same
  controller, the PWM stepping at once to full PWM, or with `baseline="cruise"` to the profile's
  own cruise PWM); per move the final true-pose error, wheel slip and battery energy;
- the PD straight's step response: a 16 ms short brake of the left wheel half a cell into the
  longest straight; the time until the PD error stays within 5 % of its peak;
- the time to solve paper-4x4 for the paper's five targets (emulator/device/paper_experiment.py).

Every figure is measured; the verdicts compare them with the paper's numbers and say when the
emulator does not reproduce one.
"""
from __future__ import annotations

import math
import statistics

from emulator.experiments.moves import (
    STEP_BASELINES, Disturbance, MoveResult, MoveRig, MoveSpec, longest_straight,
    step_baseline_params, straight_moves, open_cells_ahead,
)
from emulator.params import ParamStore

ONE_CELL_MOVES = 4
MULTI_CELL_MAX = 5
TURN_CELLS = 2  # 90-degree turns left and right in this many cells
SETTLE_BAND_FRACTION = 0.05
SETTLE_BAND_MIN_COUNTS = 1.0  # the encoder difference is an integer: 5 % of a small peak is < 1
BASELINE_LABELS = {"full": "step to full PWM", "cruise": "step to cruise"}
BASELINE_DESCRIPTIONS = {
    "full": "the same controller with profile_start_pwm, profile_max_pwm and turn_max_pwm 255 "
            "(PWM 0 -> 255 at once, short brake at the target)",
    "cruise": "the same controller with profile_start_pwm 255 (PWM 0 -> the profile's cruise at "
              "once, short brake at the target)",
}

PAPER = {
    "solve_4x4_mean_s": 45.0,
    "position_accuracy_mm": 5.0,
    "angle_deviation_deg": 2.0,
    "pd_response_ms": 32.0,
    "slip_reduction_pct": 90.0,
    "energy_efficiency_gain_pct": 25.0,
    # the paper's own tables, for context: Table 2 (flood fill) and Table 3 (DFS) means
    "table2_floodfill_mean_s": 15.63,
    "table3_dfs_to_target_mean_s": 33.60,
    "table3_dfs_out_and_back_mean_s": 46.57,
}


# -- the suite -------------------------------------------------------------------------------------
def build_suite(maze) -> list[MoveSpec]:
    """One-cell moves from distinct cells (the start first), one multi-cell move per length
    2..MULTI_CELL_MAX the maze has a straight for, and 90-degree turns both ways."""
    sx, sy = maze.start
    cells = [(sx, sy)] + [(x, y) for y in range(maze.height) for x in range(maze.width)
                          if (x, y) != (sx, sy)]
    one_cell = []
    for x, y in cells:
        heading = next((h for h in range(4) if open_cells_ahead(maze, x, y, h) >= 1), None)
        if heading is not None:
            one_cell.append(MoveSpec("forward", 1, x, y, heading))
        if len(one_cell) == ONE_CELL_MOVES:
            break
    if not one_cell:
        raise ValueError(f"maze {maze.name!r} has no open cell to drive into")
    multi = straight_moves(maze, range(2, min(longest_straight(maze), MULTI_CELL_MAX) + 1))
    turns = [MoveSpec("turn", quarter, spec.x, spec.y, spec.heading)
             for spec in one_cell[:TURN_CELLS] for quarter in (1, -1)]
    return one_cell + multi + turns


# -- statistics ------------------------------------------------------------------------------------
def _stats(values) -> dict:
    values = [abs(v) for v in values]
    if not values:
        return {"mean": None, "worst": None, "count": 0}
    return {"mean": statistics.fmean(values), "worst": max(values), "count": len(values)}


def _ratio(numerator: float, denominator: float):
    return numerator / denominator if denominator else None


def summarize(results: list[MoveResult]) -> dict:
    """The figures of one mode over all its moves (all runs pooled)."""
    forwards = [r for r in results if r.spec.kind == "forward"]
    turns = [r for r in results if r.spec.kind == "turn"]
    cells = sum(r.cells for r in forwards)
    return {
        "moves": len(results),
        "cells": cells,
        "turns": len(turns),
        "position_error_mm": _stats(r.position_error_mm for r in forwards),
        "one_cell_position_error_mm": _stats(r.position_error_mm for r in forwards if r.cells == 1),
        "multi_cell_position_error_mm": _stats(r.position_error_mm for r in forwards if r.cells > 1),
        "along_error_mm_signed_mean": (statistics.fmean(r.along_error_mm for r in forwards)
                                       if forwards else None),
        "straight_heading_error_deg": _stats(r.heading_error_deg for r in forwards),
        "turn_heading_error_deg": _stats(r.heading_error_deg for r in turns),
        "turn_position_drift_mm": _stats(r.position_error_mm for r in turns),
        "odometry_position_error_mm": _stats(r.odometry_position_error_mm for r in forwards),
        "turn_odometry_heading_error_deg": _stats(r.odometry_heading_error_deg for r in turns),
        "slip_mm_total": sum(r.slip_mm for r in results),
        "slip_mm_per_cell": _ratio(sum(r.slip_mm for r in forwards), cells),
        "slip_mm_per_turn": _ratio(sum(r.slip_mm for r in turns), len(turns)),
        "motor_energy_j_per_cell": _ratio(sum(r.motor_energy_j for r in forwards), cells),
        "battery_energy_j_per_cell": _ratio(sum(r.battery_energy_j for r in forwards), cells),
        "motor_energy_j_per_turn": _ratio(sum(r.motor_energy_j for r in turns), len(turns)),
        "time_s_per_cell": _ratio(sum(r.duration_s for r in forwards), cells),
        "time_s_per_turn": _ratio(sum(r.duration_s for r in turns), len(turns)),
        "collisions": sum(r.collisions for r in results),
        "unfinished": sum(not r.finished for r in results),
    }


def _percent_less(value, reference):
    """How much smaller `value` is than `reference`, in % of the reference."""
    if value is None or not reference:
        return None
    return 100.0 * (reference - value) / reference


def disturbance_response(disturbed: MoveResult, reference: MoveResult) -> list[float]:
    """Per tick, the PD error of the disturbed move minus that of the same move undisturbed
    (the dynamics are deterministic, so the difference is the disturbance's effect alone; with
    a motor mismatch the PD holds a speed-dependent error of its own, which this removes)."""
    ours, theirs = disturbed.trace.pd_error_counts, reference.trace.pd_error_counts
    return [e - (theirs[i] if i < len(theirs) else 0.0) for i, e in enumerate(ours)]


def pd_step_response(disturbed: MoveResult, reference: MoveResult, period_ms: int) -> dict:
    """From a recorded move with a disturbance and the same move without it: the peak of the
    disturbance's effect on the PD error, the time to it, the latency of the first correction
    and the time until the effect stays within 5 % of the peak (at least one count), all from
    the disturbance's first tick, while the profile and PD drive; times in whole control ticks
    of `period_ms` (the traces have one row per tick)."""
    trace = disturbed.trace
    if trace is None or True not in trace.disturbed or reference.trace is None:
        raise ValueError("pd_step_response needs two recorded moves, one with a disturbance")
    start = trace.disturbed.index(True)
    end = start
    while end < len(trace.running) and trace.running[end]:
        end += 1
    errors = disturbance_response(disturbed, reference)[start:end]
    peak_index = max(range(len(errors)), key=lambda i: abs(errors[i])) if errors else 0
    peak = abs(errors[peak_index]) if errors else 0.0
    band = max(SETTLE_BAND_FRACTION * peak, SETTLE_BAND_MIN_COUNTS)
    last_outside = max((i for i, e in enumerate(errors) if abs(e) > band), default=-1)
    settled = last_outside + 1 < len(errors)
    disturbance_ticks = sum(trace.disturbed)
    reference_pwm = reference.trace
    correction_index = next((i for i in range(start + disturbance_ticks, end)
                             if trace.pwm_left[i] - trace.pwm_right[i]
                             != reference_pwm.pwm_left[i] - reference_pwm.pwm_right[i]), None)
    return {
        "peak_error_counts": peak,
        "time_to_peak_ms": float(peak_index * period_ms),
        "first_correction_ms": (None if correction_index is None
                                else float((correction_index - start) * period_ms)),
        "settle_band_counts": band,
        "settle_time_ms": float((last_outside + 1) * period_ms) if settled else None,
        "settled": settled,
        "disturbance_ms": disturbance_ticks * period_ms,
        "final_heading_error_deg": disturbed.heading_error_deg,
        "final_cross_error_mm": disturbed.cross_error_mm,
    }


# -- the experiment -----------------------------------------------------------------------------
def run_moves(maze, params: ParamStore, runs: int, seed: int, config=None,
              record: bool = False, left_pwm_scale: float = 1.0, baseline: str = "full") -> dict:
    """The suite `runs` times with the profile and the `baseline` step ("full" or "cruise",
    emulator/experiments/moves.py); each run on a fresh robot seeded `seed + run`."""
    suite = build_suite(maze)
    stepped = step_baseline_params(params, baseline)
    results = {"profile": [], "step": []}
    for run in range(runs):
        for mode, mode_params in (("profile", params), ("step", stepped)):
            rig = MoveRig(maze, params, config=config, seed=seed + run,
                          left_pwm_scale=left_pwm_scale)
            for spec in suite:
                results[mode].append(rig.run(spec, mode_params, mode, record=record and run == 0))
    return {"suite": suite, "results": results}


def run_disturbance(maze, params: ParamStore, seed: int, config=None,
                    left_pwm_scale: float = 1.0) -> tuple[MoveResult, MoveResult]:
    """The longest straight of the suite (profile mode) with the left wheel short-braked for one
    tick half a cell in, and the same move undisturbed; both recorded."""
    suite = build_suite(maze)
    straight = max((s for s in suite if s.kind == "forward"), key=lambda s: s.amount)
    rig = MoveRig(maze, params, config=config, seed=seed, left_pwm_scale=left_pwm_scale)
    rig.geometry.load(params)
    disturbance = Disturbance(wheel="left", after_counts=rig.geometry.cell_counts_q4 / 32, ticks=1)
    disturbed = rig.run(straight, params, "profile", disturbance=disturbance, record=True)
    reference = MoveRig(maze, params, config=config, seed=seed,
                        left_pwm_scale=left_pwm_scale).run(straight, params, "profile", record=True)
    return disturbed, reference


def run_solve(runs: int, seed: int, overrides: dict) -> dict:
    from emulator.device.paper_experiment import run_paper_experiment
    rows = []
    for run in range(runs):
        rows += run_paper_experiment(seed=seed + run, overrides=overrides)

    def mean(values):
        values = [v for v in values if v is not None]
        return statistics.fmean(values) if values else None

    flood = [r for r in rows if r["algorithm"] == "floodfill"]
    dfs = [r for r in rows if r["algorithm"] == "dfs"]
    return {
        "rows": rows,
        "floodfill_to_target_mean_s": mean(r["time_to_target_s"] for r in flood),
        "dfs_to_target_mean_s": mean(r["time_to_target_s"] for r in dfs),
        "dfs_out_and_back_mean_s": mean(
            r["time_to_target_s"] + r["time_back_s"] for r in dfs
            if r["time_to_target_s"] is not None and r["time_back_s"] is not None),
        "floodfill_successes": sum(r["success"] for r in flood),
        "dfs_successes": sum(r["success"] for r in dfs),
        "runs_per_algorithm": len(flood),
    }


def run_control_experiment(maze, overrides: dict | None = None, runs: int = 3, seed: int = 0,
                           record: bool = False, solve: bool = True, config=None,
                           mismatch_pct: float = 0.0, baseline: str = "full") -> dict:
    """Everything `gs experiment control` prints; with `record`, the moves of the first run and
    the disturbance run keep their traces (report["traces"]). `mismatch_pct`: the left motor
    that much weaker than the right in the move suite (0 = the emulator's default robot).
    `baseline`: the step the profile is compared with, "full" (0 -> 255 PWM) or "cruise"
    (0 -> the profile's cruise PWM); report["step"] holds its figures."""
    if runs < 1:
        raise ValueError(f"runs = {runs}: at least 1")
    if baseline not in STEP_BASELINES:
        raise ValueError(f"baseline {baseline!r}: expected one of {', '.join(STEP_BASELINES)}")
    if not 0.0 <= mismatch_pct < 100.0:
        raise ValueError(f"motor mismatch {mismatch_pct} %: must be in 0..100")
    overrides = dict(overrides or {})
    params = ParamStore(overrides)
    stepped_params = step_baseline_params(params, baseline)
    scale = 1.0 - mismatch_pct / 100.0
    moves = run_moves(maze, params, runs, seed, config=config, record=record,
                      left_pwm_scale=scale, baseline=baseline)
    profile = summarize(moves["results"]["profile"])
    step = summarize(moves["results"]["step"])
    disturbed, undisturbed = run_disturbance(maze, params, seed, config=config,
                                             left_pwm_scale=scale)
    pd = pd_step_response(disturbed, undisturbed, int(params["control_period_ms"]))
    solve_figures = run_solve(runs, seed, overrides) if solve else None
    comparison = {
        "slip_reduction_pct": _percent_less(profile["slip_mm_total"], step["slip_mm_total"]),
        "slip_per_cell_reduction_pct": _percent_less(profile["slip_mm_per_cell"],
                                                     step["slip_mm_per_cell"]),
        "motor_energy_per_cell_change_pct": -_percent_less(profile["motor_energy_j_per_cell"],
                                                           step["motor_energy_j_per_cell"]),
        "battery_energy_per_cell_change_pct": -_percent_less(profile["battery_energy_j_per_cell"],
                                                             step["battery_energy_j_per_cell"]),
        "energy_efficiency_gain_pct": 100.0 * (step["motor_energy_j_per_cell"]
                                               / profile["motor_energy_j_per_cell"] - 1.0),
    }
    report = {
        "maze": maze.name, "runs": runs, "seed": seed, "overrides": overrides,
        "motor_mismatch_pct": mismatch_pct,
        "baseline": {"name": baseline, "label": BASELINE_LABELS[baseline],
                     "description": BASELINE_DESCRIPTIONS[baseline],
                     "parameters": {name: stepped_params[name] for name in (
                         "profile_start_pwm", "profile_max_pwm", "turn_max_pwm")}},
        "parameters": {name: params[name] for name in (
            "kp_straight", "kd_straight", "kp_rotation", "kd_rotation", "profile_start_pwm",
            "profile_max_pwm", "profile_accel_pwm", "profile_decel_pwm", "profile_decel_counts",
            "turn_max_pwm", "control_period_ms")},
        "suite": [{"label": s.label, "kind": s.kind, "amount": s.amount, "cell": [s.x, s.y],
                   "heading": s.heading} for s in moves["suite"]],
        "moves": {mode: [_move_row(r) for r in rows] for mode, rows in moves["results"].items()},
        "profile": profile, "step": step, "comparison": comparison,
        "pd_step_response": pd, "solve": solve_figures, "paper": PAPER,
    }
    report["claims"] = claims(report)
    if record:
        report["traces"] = {
            "moves": {mode: [r for r in rows if r.trace is not None]
                      for mode, rows in moves["results"].items()},
            "disturbance": (disturbed, undisturbed),
        }
    return report


def _move_row(result: MoveResult) -> dict:
    return {"move": result.spec.label, "cell": [result.spec.x, result.spec.y],
            "heading": result.spec.heading, "duration_s": result.duration_s,
            "along_error_mm": result.along_error_mm, "cross_error_mm": result.cross_error_mm,
            "position_error_mm": result.position_error_mm,
            "heading_error_deg": result.heading_error_deg,
            "odometry_position_error_mm": result.odometry_position_error_mm,
            "odometry_heading_error_deg": result.odometry_heading_error_deg,
            "slip_mm": result.slip_mm,
            "motor_energy_j": result.motor_energy_j, "battery_energy_j": result.battery_energy_j,
            "collisions": result.collisions, "finished": result.finished}


# -- the claims ----------------------------------------------------------------------------------
def claims(report: dict) -> list[dict]:
    """One row per claim of the abstract: the paper's figure, ours, and whether ours bears it out."""
    profile, comparison, pd = report["profile"], report["comparison"], report["pd_step_response"]
    rows = []
    solve = report["solve"]
    if solve is not None:
        mean_s = solve["floodfill_to_target_mean_s"]
        all_ok = solve["floodfill_successes"] == solve["runs_per_algorithm"]
        rows.append(_claim(
            "4x4 maze solved, mean", "45 s",
            f"{_num(mean_s, 's')} flood fill to target "
            f"({solve['floodfill_successes']}/{solve['runs_per_algorithm']} runs succeed); DFS "
            f"{_num(solve['dfs_to_target_mean_s'], 's')} out, "
            f"{_num(solve['dfs_out_and_back_mean_s'], 's')} out and back",
            "yes" if mean_s is not None and mean_s <= PAPER["solve_4x4_mean_s"] and all_ok else "no",
            "the abstract's 45 s matches no table: Table 2 (flood fill) averages 15.6 s, Table 3 "
            "(DFS) 33.6 s out and 46.6 s out and back"))
    worst_mm = profile["position_error_mm"]["worst"]
    rows.append(_claim(
        "position accuracy", "+-5 mm",
        f"worst {_num(worst_mm, 'mm')}, mean {_num(profile['position_error_mm']['mean'], 'mm')} "
        f"over {profile['position_error_mm']['count']} forward moves",
        "yes" if worst_mm is not None and worst_mm <= PAPER["position_accuracy_mm"] else "no",
        "true pose of the physics after each move from rest in a cell centre"))
    worst_deg = profile["turn_heading_error_deg"]["worst"]
    rows.append(_claim(
        "angle deviation (turns)", "< 2 deg",
        f"worst {_num(worst_deg, 'deg')}, mean {_num(profile['turn_heading_error_deg']['mean'], 'deg')} "
        f"over {profile['turn_heading_error_deg']['count']} turns of 90 deg",
        "yes" if worst_deg is not None and worst_deg < PAPER["angle_deviation_deg"] else "no", ""))
    settle = pd["settle_time_ms"]
    rows.append(_claim(
        "PD responsiveness", "32 ms",
        f"settles within 5 % in {_num(settle, 'ms', 0)} (peak {pd['peak_error_counts']:.0f} counts "
        f"at {pd['time_to_peak_ms']:.0f} ms; first correction {_num(pd['first_correction_ms'], 'ms', 0)})",
        "yes" if settle is not None and settle <= PAPER["pd_response_ms"] else "no",
        f"after a {pd['disturbance_ms']} ms short brake of the left wheel; the paper does not say "
        "what its 32 ms measures"))
    slip = comparison["slip_reduction_pct"]
    rows.append(_claim(
        "slip reduction by the profile", "up to 90 %",
        f"{_num(slip, '%', 1)} ({report['profile']['slip_mm_total']:.1f} vs "
        f"{report['step']['slip_mm_total']:.1f} mm over all moves)",
        _direction_verdict(slip, PAPER["slip_reduction_pct"]),
        f"against the baseline {report['baseline']['label']}"))
    gain = comparison["energy_efficiency_gain_pct"]
    rows.append(_claim(
        "energy efficiency gain by the profile", "+25 %",
        f"{_num(gain, '%', 1, signed=True)} (motor energy per cell "
        f"{report['profile']['motor_energy_j_per_cell']:.2f} vs "
        f"{report['step']['motor_energy_j_per_cell']:.2f} J)",
        _direction_verdict(gain, PAPER["energy_efficiency_gain_pct"]),
        f"cells per joule of motor energy, equal moves, against the baseline "
        f"{report['baseline']['label']}; negative: the profile uses more"))
    return rows


def _claim(claim, paper, measured, reproduced, note) -> dict:
    return {"claim": claim, "paper": paper, "measured": measured, "reproduced": reproduced,
            "note": note}


def _direction_verdict(value, paper_value) -> str:
    if value is None:
        return "no data"
    if value >= paper_value:
        return "yes"
    if value > 0:
        return "direction only"
    return "no"


def _num(value, unit: str, digits: int = 2, signed: bool = False) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    text = f"{value:+.{digits}f}" if signed else f"{value:.{digits}f}"
    return f"{text} {unit}" if unit != "%" else f"{text} %"


# -- text output ---------------------------------------------------------------------------------
def format_report(report: dict) -> str:
    profile, step = report["profile"], report["step"]
    suite = report["suite"]
    kinds = {"one": sum(1 for s in suite if s["kind"] == "forward" and s["amount"] == 1),
             "multi": [s["amount"] for s in suite if s["kind"] == "forward" and s["amount"] > 1],
             "turns": sum(1 for s in suite if s["kind"] == "turn")}
    overrides = ", ".join(f"{k}={v:g}" for k, v in report["overrides"].items()) or "none"
    p = report["parameters"]
    mismatch = (f", left motor {report['motor_mismatch_pct']:g} % weaker"
                if report["motor_mismatch_pct"] else "")
    lines = [
        f"gs experiment control: maze {report['maze']}, {report['runs']} run(s), seed "
        f"{report['seed']}, overrides: {overrides}{mismatch}",
        f"parameters: kp_straight {p['kp_straight']:g}, kd_straight {p['kd_straight']:g}, "
        f"kp_rotation {p['kp_rotation']:g}, kd_rotation {p['kd_rotation']:g}; profile start "
        f"{p['profile_start_pwm']:g} +{p['profile_accel_pwm']:g}/-{p['profile_decel_pwm']:g} "
        f"per tick, cruise {p['profile_max_pwm']:g} (turns {p['turn_max_pwm']:g}), decel "
        f"{p['profile_decel_counts']:g} counts before the target, {p['control_period_ms']:g} ms tick",
        f"moves per run: {kinds['one']} one-cell, {len(kinds['multi'])} multi-cell "
        f"({', '.join(str(n) for n in kinds['multi']) or 'none'} cells), {kinds['turns']} turns "
        "of 90 deg; each from rest in a cell centre, errors from the physics' true pose",
        f"step baseline ({report['baseline']['name']}): {report['baseline']['description']}",
        "",
        f"{'':38}{'profile':>16}{report['baseline']['label']:>18}",
    ]

    def row(label, key, sub=None, unit="", digits=2):
        def cell(summary):
            value = summary[key] if sub is None else summary[key][sub]
            return "-" if value is None else f"{value:.{digits}f}{unit}"
        lines.append(f"{label:38}{cell(profile):>16}{cell(step):>18}")

    row("position error, one cell: mean", "one_cell_position_error_mm", "mean", " mm")
    row("position error, one cell: worst", "one_cell_position_error_mm", "worst", " mm")
    row("position error, multi-cell: mean", "multi_cell_position_error_mm", "mean", " mm")
    row("position error, multi-cell: worst", "multi_cell_position_error_mm", "worst", " mm")
    row("overshoot along the move (mean)", "along_error_mm_signed_mean", None, " mm")
    row("heading error after turns: mean", "turn_heading_error_deg", "mean", " deg")
    row("heading error after turns: worst", "turn_heading_error_deg", "worst", " deg")
    row("heading error after straights: worst", "straight_heading_error_deg", "worst", " deg")
    row("position drift in turns: worst", "turn_position_drift_mm", "worst", " mm")
    row("odometry position error: worst", "odometry_position_error_mm", "worst", " mm")
    row("odometry heading error, turns: worst", "turn_odometry_heading_error_deg", "worst", " deg")
    row("wheel slip per cell", "slip_mm_per_cell", None, " mm")
    row("wheel slip per turn", "slip_mm_per_turn", None, " mm")
    row("motor energy per cell", "motor_energy_j_per_cell", None, " J", 3)
    row("battery energy per cell (with logic)", "battery_energy_j_per_cell", None, " J", 3)
    row("motor energy per turn", "motor_energy_j_per_turn", None, " J", 3)
    row("time per cell", "time_s_per_cell", None, " s")
    row("time per turn", "time_s_per_turn", None, " s")
    row("collisions", "collisions", None, "", 0)
    c = report["comparison"]
    lines += [
        "",
        f"slip: the profile cuts it by {_num(c['slip_reduction_pct'], '%', 1)} over all moves "
        f"({_num(c['slip_per_cell_reduction_pct'], '%', 1)} per cell)",
        f"energy per cell with the profile: motor {_num(c['motor_energy_per_cell_change_pct'], '%', 1, True)}, "
        f"battery incl. logic {_num(c['battery_energy_per_cell_change_pct'], '%', 1, True)} against "
        f"the {report['baseline']['label']} (efficiency "
        f"{_num(c['energy_efficiency_gain_pct'], '%', 1, True)})",
    ]
    pd = report["pd_step_response"]
    lines += [
        f"PD straight step response (left wheel short-braked {pd['disturbance_ms']} ms half a cell "
        f"into the longest straight): peak {pd['peak_error_counts']:.0f} counts at "
        f"{pd['time_to_peak_ms']:.0f} ms, first correction at {_num(pd['first_correction_ms'], 'ms', 0)}, "
        f"within 5 % (+-{pd['settle_band_counts']:.1f} counts) from {_num(pd['settle_time_ms'], 'ms', 0)}",
    ]
    solve = report["solve"]
    if solve is not None:
        lines.append(
            f"paper-4x4, targets (0,3) (3,0) (1,2) (2,0) (3,3), {solve['runs_per_algorithm']} runs "
            f"each: flood fill {_num(solve['floodfill_to_target_mean_s'], 's')} to the target "
            f"(paper Table 2: 15.63 s), DFS {_num(solve['dfs_to_target_mean_s'], 's')} out "
            f"(paper 33.60 s) and {_num(solve['dfs_out_and_back_mean_s'], 's')} out and back "
            f"(paper 46.57 s); successes {solve['floodfill_successes']} + {solve['dfs_successes']}"
            f" of {2 * solve['runs_per_algorithm']}")
    lines += ["", "The paper's claims (abstract) beside ours:",
              f"{'claim':38}{'paper':>12}  {'reproduced':<15}measured"]
    for claim in report["claims"]:
        lines.append(f"{claim['claim']:38}{claim['paper']:>12}  {claim['reproduced']:<15}"
                     f"{claim['measured']}")
        if claim["note"]:
            lines.append(f"{'':67}({claim['note']})")
    return "\n".join(lines) + "\n"
