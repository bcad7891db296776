"""`gs tune` end to end on small mazes with the full-physics emulator: trial 0 is the defaults,
the best feasible trial is the fastest, its parameter file loads onto a board with `gs params
PORT load` (read back), the validation runs the defaults beside it on other mazes; `gs params
dump` writes what `load` reads."""
from __future__ import annotations

import json

from groundstation.cli import main
from groundstation.params_file import read_params_file

# a 4x4 maze that is not paper-4x4 (the validation set must be other mazes)
OTHER_4X4 = """\
o---o---o---o---o
|       |       |
o   o   o   o   o
|   | G |   |   |
o   o---o   o   o
|           |   |
o   o---o---o   o
| S |           |
o---o---o---o---o
"""
TUNE = """
training = ["paper-4x4"]
validation = ["other-4x4.txt"]
seeds = [0]
trials = 3
sampler_seed = 7
[search]
profile_accel_pwm = {from = 0.5, to = 2.0}
profile_start_pwm = {from = 20, to = 60}
"""


def test_tune_finds_a_faster_feasible_setting_and_writes_a_loadable_file(tmp_path, capsys):
    (tmp_path / "other-4x4.txt").write_text(OTHER_4X4)
    (tmp_path / "t.toml").write_text(TUNE)
    out = tmp_path / "out"
    status = main(["tune", str(tmp_path / "t.toml"), "--jobs", "2", "--out", str(out),
                   "--quiet"])
    printed = capsys.readouterr().out
    assert status == 0, printed
    trials = [line for line in printed.splitlines() if line.startswith("trial ")]
    assert len(trials) == 3
    assert trials[0].startswith("trial 0: profile_accel_pwm=0.5, profile_start_pwm=30 ")
    means = [float(line.rsplit("mean contest ", 1)[1].split(" s")[0]) for line in trials]
    best = int(printed.split("best: trial ", 1)[1].split(",")[0])
    assert means[best] == min(means) and len(set(means)) > 1, printed

    tuned = read_params_file(out / "tuned-params.json")
    assert set(tuned) == {"profile_accel_pwm", "profile_start_pwm"}
    assert 0.5 <= tuned["profile_accel_pwm"] <= 2.0 and tuned["profile_start_pwm"] % 1 == 0
    for plot in ("tuning_history.png", "tuning_parameters.png"):
        assert (out / plot).read_bytes()[:4] == b"\x89PNG"
    page = (out / "validation" / "report.html").read_text()
    assert "<td>defaults</td><td>1</td>" in page and "<td>tuned</td><td>1</td>" in page
    assert "other-4x4.txt" in page

    # the file goes onto a board: an emulated one in this process, each value read back
    board = "emu://paper-4x4?name=tune-test"
    assert main(["params", board, "load", str(out / "tuned-params.json")]) == 0
    assert main(["params", board, "dump", str(tmp_path / "dump.json")]) == 0
    dumped = json.loads((tmp_path / "dump.json").read_text())
    assert dumped["profile_start_pwm"] == tuned["profile_start_pwm"]
    assert abs(dumped["profile_accel_pwm"] - tuned["profile_accel_pwm"]) < 1e-6
    assert len(dumped) > 30 and read_params_file(tmp_path / "dump.json") == \
        {k: float(v) for k, v in dumped.items()}


def test_bad_tune_and_parameter_files_name_file_key_and_value(tmp_path, capsys):
    (tmp_path / "t.toml").write_text('training = ["paper-4x4"]\nvalidation = ["paper-4x4"]\n'
                                     '[search]\nprofile_accel_pwm = {from = 0.5, to = 2.0}\n')
    assert main(["tune", str(tmp_path / "t.toml")]) == 2
    assert "key validation = ['paper-4x4']: shares paper-4x4 with training" in \
        capsys.readouterr().err
    (tmp_path / "u.toml").write_text('training = ["paper-4x4"]\nvalidation = ["corpus-01"]\n'
                                     '[search]\nkp_straight = {from = 0.5, to = 99}\n')
    assert main(["tune", str(tmp_path / "u.toml")]) == 2
    assert "key search.kp_straight = {'from': 0.5, 'to': 99}: the bounds must be numbers " \
           "inside kp_straight's range 0..50" in capsys.readouterr().err
    (tmp_path / "p.json").write_text('{"turn_max_pwm": 999}')
    assert main(["params", "emu://paper-4x4", "load", str(tmp_path / "p.json")]) == 2
    assert f"{tmp_path / 'p.json'}: key turn_max_pwm = 999: outside 1..255 pwm" in \
        capsys.readouterr().err
