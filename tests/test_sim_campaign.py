"""`gs campaign` with the real firmware under simavr (protocol HIL, paper-4x4): the row carries
the board's cycle counts against the control period's budget. (test_sim_*: the firmware
marker; slow: about 20 s, the firmware runs at a few times real time.)"""
from __future__ import annotations

import subprocess

import pytest

from campaign_support import GS
from groundstation.campaign.results import read_rows
from hil.conftest import _sim_firmware

pytestmark = pytest.mark.slow


def test_firmware_campaign_row_has_cycles_and_budget(tmp_path):
    elf = _sim_firmware()
    campaign = tmp_path / "fw.toml"
    campaign.write_text(f'board = "firmware-protocol"\nfirmware = "{elf}"\n'
                        'mazes = ["paper-4x4"]\nseeds = [0]\n')
    done = subprocess.run(GS + ["campaign", str(campaign), "--quiet"], capture_output=True,
                          text=True, timeout=240)
    assert done.returncode == 0, done.stdout + done.stderr
    (row,) = read_rows(tmp_path / "fw.results" / "results.csv")
    assert row["success"] and row["board"] == "firmware-protocol", row
    assert (row["cells_search"], row["cells_speed_run"], row["shortest_cells"]) == (7, 3, 3)
    assert row["tick_budget_cycles"] == 16 * 16_000
    assert 0 < row["tick_cycles_max"] < row["tick_budget_cycles"]
    assert row["tick_budget_used"] == pytest.approx(row["tick_cycles_max"] / 256_000, abs=1e-4)
    assert row["flood_cycles"] > 0 and row["ticks_overrun"] == 0
    assert 20 < row["contest_s"] < 60 and row["time_search_s"] < row["exploration_s"]
