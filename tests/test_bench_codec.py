"""`gs bench codec` runs both decoders on real frames and prints its figures (no speed asserted)."""
from __future__ import annotations

import json

from groundstation.cli import main


def test_bench_codec_json_prints_one_line_with_the_three_figures(capsys):
    assert main(["bench", "codec", "--json", "--frames", "300", "--repeat", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 1
    result = json.loads(lines[0])
    assert set(result) == {"ours_fps", "pymavlink_fps", "ratio"}
    assert result["ours_fps"] > 0 and result["pymavlink_fps"] > 0
    ratio = result["ours_fps"] / result["pymavlink_fps"]
    assert abs(result["ratio"] - ratio) <= 0.01 * ratio + 0.01


def test_bench_codec_text_output_names_both_and_the_ratio(capsys):
    assert main(["bench", "codec", "--frames", "200", "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    assert "ours" in out and "pymavlink" in out and "ratio" in out


def test_bench_codec_refuses_zero_frames(capsys):
    assert main(["bench", "codec", "--frames", "0"]) == 2
    assert "--frames and --repeat must be at least 1" in capsys.readouterr().err
