"""`gs bench codec` runs both decoders on real frames and prints its figures (no speed asserted).

The ratio recomputed from the printed figures only shows the arithmetic; the oracle is a decoder
made slower by a known amount: a sleep of SLOW_FEED_S in every feed sets an upper bound on the
frames per second that is true on any machine, so a bench that times the wrong thing (or
reports a constant) fails."""
from __future__ import annotations

import json
import time

import protocol
from groundstation.cli import main
from groundstation.commands import bench

SLOW_FEED_S = 0.002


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


def test_bench_codec_times_our_decoder_and_the_peer_each(capsys, monkeypatch):
    frames = 300
    chunks = len(bench._chunks(bench.telemetry_stream(frames)))
    peer_chunks = len(bench._chunks(bench.attitude_stream(frames)))

    class SlowDecoder(protocol.StreamDecoder):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            fast_feed = self.feed              # the splitter's own method, set per instance

            def feed(data):
                time.sleep(SLOW_FEED_S)
                return fast_feed(data)
            self.feed = feed

    monkeypatch.setattr(protocol, "StreamDecoder", SlowDecoder)
    assert main(["bench", "codec", "--json", "--frames", str(frames), "--repeat", "1"]) == 0
    result = json.loads(capsys.readouterr().out)
    ours_bound = frames / (chunks * SLOW_FEED_S)
    assert result["ours_fps"] <= ours_bound, (result, ours_bound)
    # the peer was not slowed: it must not be bounded by the sleep (pymavlink does > 10,000/s)
    assert result["pymavlink_fps"] > frames / (peer_chunks * SLOW_FEED_S), result
    assert result["ratio"] < 1.0, result
