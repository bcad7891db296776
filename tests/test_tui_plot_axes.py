"""Plots never put two units on one scale: wheel speed (mm/s) on the left axis, the profile's
target (pwm) on its own right axis; every axis says its unit; the calibration chart names both
of its axes."""
from __future__ import annotations

import pytest

import protocol
from emulator.maze import load_maze
from emulator.physics.ir_model import raw_to_distance_mm
from groundstation.tui import view_for_maze
from groundstation.tui.app import GroundStationApp
from groundstation.tui.widgets.plot import render_plot
from tests.tui_sources import ScriptedSource

pytestmark = pytest.mark.timeout(60)


def rows_of(text) -> list[str]:
    return text.plain.splitlines()


def test_a_second_unit_gets_its_own_axis_and_range():
    speed = [(t / 10, 500.0) for t in range(100)]              # flat at 500 mm/s
    target = [(t / 10, 0.6 * t) for t in range(101)]           # 0 .. 60 pwm
    lines = rows_of(render_plot([("left", speed, None, "mm/s"), ("profile", target, None, "pwm")],
                                80, 12, 10.0))
    legend, plot_rows = lines[0], lines[1:-1]
    assert "left (mm/s)" in legend and "profile (pwm, right)" in legend
    assert plot_rows[0].split("├")[1].strip() == "60" and plot_rows[-1].split("├")[1].strip() == "0"
    assert any(row.split("├")[1].strip() == "pwm" for row in plot_rows)
    assert any(row.split("┤")[0].strip() == "mm/s" for row in plot_rows)
    # the pwm ramp spans the whole height on its own scale (on the mm/s scale it would be a
    # line along the bottom): dots in the top and the bottom rows, right of the middle
    drawn = [row.split("┤")[1].split("├")[0] for row in plot_rows]
    assert drawn[0][-10:].strip() and drawn[-1][:10].strip()


def test_one_unit_keeps_one_axis_named_by_its_unit():
    lines = rows_of(render_plot([("PD error", [(0.0, -3.0), (1.0, 4.0)], None, "counts")],
                                60, 8, 10.0))
    assert "├" not in "".join(lines) and any(line.startswith("counts") for line in lines)


def test_the_calibration_chart_names_its_axes():
    lines = rows_of(render_plot([("mean raw", [(50.0, 700.0), (300.0, 100.0)], None)], 90, 10, 1.0,
                                x_range=(50.0, 300.0), x_unit="mm", y_unit="adc",
                                x_label="ruler distance"))
    assert "ruler distance" in lines[-1] and "50 mm" in lines[-1] and "300 mm" in lines[-1]
    assert any(line.split("┤")[0].strip() == "adc" for line in lines[1:-1])


def telemetry(t_ms: int, speed: int, profile: int):
    return protocol.Telemetry(time_ms=t_ms, state=3, phase=1, cell_x=0, cell_y=0, heading=0,
                              flags=0x20, pose_x_mm=90.0, pose_y_mm=90.0, pose_theta_rad=1.57,
                              encoder_left=0, encoder_right=0, speed_left_mm_s=speed,
                              speed_right_mm_s=speed, pwm_left=profile, pwm_right=profile,
                              profile_pwm=profile, pd_error=0, ir_raw=(100, 50, 50, 100),
                              battery_mv=7900, loop_time_us=400)


async def test_the_speed_plot_and_the_calibration_chart_label_their_axes():
    source = ScriptedSource()
    app = GroundStationApp(source, view_for_maze(load_maze("paper-4x4")))
    async with app.run_test(size=(160, 50)) as pilot:
        for step in range(40):
            source.deliver(telemetry(100 * step, 300 + 10 * step, step))
        await pilot.press("2")
        await pilot.pause(0.3)
        lines = rows_of(app.query_one("#plot-speed").render())
        assert "profile target (pwm, right)" in lines[0], lines[0]
        assert any(line.rstrip().endswith("pwm") for line in lines[1:-1])
        assert any(line.split("┤")[0].strip() == "mm/s" for line in lines[1:-1])

        await pilot.press("4")
        pane = app.query_one("#calibration-pane")
        session = pane.session
        for ruler_cm in session.distances_cm:     # a sensor that follows distance = 5000 / raw
            raw = round(5000.0 / (ruler_cm * 10.0))
            assert abs(raw_to_distance_mm(raw, 5000.0, 1.0, 0.0) - ruler_cm * 10.0) < 10.0
            session.record(ruler_cm, [(raw, raw, raw, raw)] * 3)
        session.fit()
        pane.show_fit()
        await pilot.pause(0.1)
        curve = app.query_one("#cal-curve").render()
        text = str(curve.renderable if hasattr(curve, "renderable") else curve)
        axis_line, plot_rows = text.splitlines()[-1], text.splitlines()[1:-1]
        assert "ruler distance" in axis_line and "mm" in axis_line, text
        assert any(row.split("┤")[0].strip() == "adc" for row in plot_rows), text
