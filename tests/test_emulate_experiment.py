"""`gs experiment paper`: the paper's Tables 2 and 3 re-run with full physics on paper-4x4."""
from __future__ import annotations

import argparse
import json

import pytest

from emulator.device.paper_experiment import TARGETS, format_tables, run_paper_experiment
from groundstation.commands.experiment import run_paper

pytestmark = pytest.mark.timeout(300)


def test_paper_experiment_json_rows_all_succeed(capsys):
    status = run_paper(argparse.Namespace(seed=0, json=True))
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(r["algorithm"], tuple(r["target"])) for r in rows] == \
        [(a, t) for a in ("floodfill", "dfs") for t in TARGETS]
    assert status == 0 and all(r["success"] and r["collisions"] == 0 for r in rows)
    assert all(r["time_to_target_s"] > 0 and r["time_back_s"] > 0 for r in rows)
    assert [r["paper_time_to_target_s"] for r in rows[:5]] == [20.10, 12.24, 21.23, 10.21, 14.38]
    assert [r["paper_time_back_s"] for r in rows[5:]] == [17, 10, 18.20, 7.22, 12.42]


def test_paper_experiment_is_deterministic_for_a_seed_and_prints_both_tables():
    first = run_paper_experiment(seed=4)
    assert run_paper_experiment(seed=4) == first
    text = format_tables(first)
    assert "Table 2. Flood fill" in text and "Table 3. DFS" in text
    assert "20.10" in text and "50.11" in text        # the paper's figures beside ours
