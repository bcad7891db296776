"""The calibration pane against the emulator: Table 1 sampled, fitted, saved to board and file."""
from __future__ import annotations

import csv
import json
import statistics

import pytest

from emulator.maze import load_maze
from emulator.physics.paper_table1 import TABLE1_READINGS_CM
from groundstation.link import BoardClient, Link
from groundstation.tui import view_for_maze
from groundstation.tui.app import GroundStationApp
from groundstation.tui.source import ClientSource
from protocol.schema import PARAM_BY_NAME
from tests.tui_sources import wait_for

pytestmark = pytest.mark.timeout(180)




async def test_calibration_session_reproduces_table1_then_calibrates(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    link = Link(f"emu://paper-4x4?seed=5&eeprom={tmp_path / 'eeprom.json'}")
    link.open(wait=True)
    client = BoardClient(link)
    try:
        maze = load_maze("paper-4x4")
        app = GroundStationApp(ClientSource(client, true_maze=maze), view_for_maze(maze))
        async with app.run_test(size=(160, 60)) as pilot:
            await wait_for(pilot, lambda: len(app.view.params) > 40, 20, "the parameter list")
            await pilot.press("4")
            pane = app.query_one("#calibration-pane")
            pane.new_session()
            session = pane.session
            for ruler_cm in session.distances_cm:
                await pilot.click("#cal-sample")
                await wait_for(pilot, lambda: ruler_cm in pane.session.raw, 20,
                               f"samples at {ruler_cm} cm")
            # the uncalibrated table of the emulated sensor (LEFT stands for the paper's sensor)
            rows = session.table(0)
            assert [r.ruler_cm for r in rows] == [float(d) for d in range(1, 11)]
            # within the spread of Table 1: each emulated average lies within the range of the
            # paper's ten readings at that distance, with a comparable scatter (ten samples per
            # row are noisy; tests/test_physics_ir.py checks the means on 100 readings)
            for row in rows:
                paper = TABLE1_READINGS_CM[int(row.ruler_cm)]
                assert len(row.readings_cm) == 10
                assert min(paper) <= row.average_cm <= max(paper), row
                spread = statistics.stdev(row.readings_cm)
                assert statistics.stdev(paper) / 4 <= spread <= statistics.stdev(paper) * 4, row
            assert session.mean_abs_error_pct(0) > 10     # the paper's sensor reads low
            await pilot.click("#cal-fit-button")
            assert session.fits is not None
            for sensor in range(4):
                assert session.fits[sensor].mean_abs_error_pct < 3.0
            await pilot.click("#cal-save-board")
            await wait_for(pilot, lambda: "EEPROM written" in str(
                app.query_one("#cal-status").render()), 30, "saving to the board")
            await pilot.click("#cal-save-file")
            await pilot.click("#cal-export")
            await pilot.pause(0.2)
        fitted = session.param_values()
        for name, value in fitted.items():  # the board holds whole steps (a, c 1/16 mm, b 1/4096)
            assert client.params.get(name) == pytest.approx(PARAM_BY_NAME[name].held(value), rel=1e-6)
        saved = json.loads((tmp_path / "calibration.json").read_text())
        assert saved["params"] == pytest.approx(fitted)
        with open(tmp_path / "calibration.csv") as handle:
            table = list(csv.reader(handle))
        assert table[0][:3] == ["sensor", "ruler_cm", "P1"] and len(table) == 1 + 4 * 10
    finally:
        client.close()
        link.close()
