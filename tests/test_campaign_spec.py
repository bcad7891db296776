"""The campaign file: the matrix it names, and clear errors (file, key, value) for bad ones."""
from __future__ import annotations

from pathlib import Path

import pytest

from groundstation.campaign import CampaignError, load_campaign
from groundstation.campaign.matrix import build_tasks


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "c.toml"
    path.write_text(text)
    return path


def test_matrix_expands_globs_ranges_and_lists(tmp_path):
    (tmp_path / "mazes").mkdir()
    (tmp_path / "mazes" / "mine.txt").write_text(
        Path("emulator/maze/builtin/paper-4x4.txt").read_text())
    spec = load_campaign(_write(tmp_path, """
mazes = ["paper-4x4", "corpus-0[1-2]", "mazes/*.txt"]
seeds = {from = 3, count = 2}
algorithms = ["floodfill", "dfs"]
[settings.default]
[settings.sweep]
kp_straight = {from = 0.25, to = 1.0, steps = 4}
kd_straight = [0.02, 0.05]
"""))
    assert [m.label for m in spec.mazes] == ["paper-4x4", "corpus-01", "corpus-02",
                                              "mazes/mine.txt"]
    assert spec.seeds == [3, 4]
    assert len(spec.settings) == 1 + 4 * 2
    assert spec.settings["sweep[kp_straight=0.75,kd_straight=0.05]"] == \
        {"kp_straight": 0.75, "kd_straight": 0.05}
    tasks = build_tasks(spec)
    assert len(tasks) == 4 * 2 * 2 * 9
    assert len({task["cell_id"] for task in tasks}) == len(tasks)
    # the cell id follows what decides the result: the same cell twice has the same id
    assert [t["cell_id"] for t in build_tasks(spec)] == [t["cell_id"] for t in tasks]


def test_corpus_keyword_names_the_whole_corpus(tmp_path):
    from emulator.maze.corpus import corpus_names
    spec = load_campaign(_write(tmp_path, 'mazes = ["corpus"]\nboard = "cells"\n'))
    assert [m.label for m in spec.mazes] == corpus_names()


@pytest.mark.parametrize("text, expected", [
    ('mazes = ["paper-4x4"]\nmodes = ["contest"]\n',
     "key modes = 'contest': the contest mode does not exist yet: issue 18"),
    ('mazes = ["paper-4x4"]\n[settings.x]\nkp_straigth = 1.0\n',
     "key settings.x.kp_straigth = 1.0: kp_straigth is no parameter of the schema; did you "
     "mean kp_straight"),
    ('mazes = ["paper-4x4"]\n[settings.x]\nprofile_max_pwm = 300\n',
     "key settings.x.profile_max_pwm = 300: outside profile_max_pwm's range 1..255 pwm"),
    ('mazes = ["paper-4x4"]\n[settings.x]\nmaze_width = 4\n',
     "key settings.x.maze_width = 4: maze_width is set by the campaign itself"),
    ('mazes = ["no-such-maze"]\n', "key mazes = 'no-such-maze': no built-in or corpus maze"),
    ('mazes = ["corpus-9*"]\n', "key mazes = 'corpus-9*': matches no built-in or corpus maze"),
    ('mazes = ["paper-4x4"]\nboard = "fpga"\n', "key board = 'fpga': choose one of emulator"),
    ('mazes = ["paper-4x4"]\nseeds = [1, 1]\n', "key seeds = [1, 1]: lists a seed twice"),
    ('mazes = ["paper-4x4"]\n[timeouts]\nsim_s = -1\n', "key timeouts.sim_s = -1: must be a"),
    ('mazes = ["paper-4x4"]\nspeed = 3\n', "key speed = 3: unknown key"),
    ('seeds = [0]\n', "key mazes is missing"),
    ('mazes = [\n', "not valid TOML"),
])
def test_bad_campaign_files_name_file_key_and_value(tmp_path, text, expected):
    path = _write(tmp_path, text)
    with pytest.raises(CampaignError) as error:
        load_campaign(path)
    assert str(error.value).startswith(f"{path}: ")
    assert expected in str(error.value)


def test_bad_campaign_file_exits_2_with_the_message(tmp_path, capsys):
    from groundstation.cli import main
    path = _write(tmp_path, 'mazes = ["paper-4x4"]\nmodes = ["paper", "contest"]\n')
    assert main(["campaign", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"gs campaign: {path}: key modes = 'contest'" in err and "issue 18" in err


def test_progress_line_counts_rate_and_eta():
    import io

    from groundstation.campaign.progress import Progress

    stream = io.StringIO()
    progress = Progress(total=5, already_done=1, stream=stream)
    progress.start -= 120.0                      # two minutes into this session's runs
    progress.update({"success": True})
    progress.update({"success": False})
    line = progress.line()
    assert line.startswith("[##################............] 3/5 runs, 1 failed, ")
    assert line.endswith(" 1.0 runs/min, ETA 2m00s")
    # not a tty: a plain line at the first run, then one every PLAIN_EVERY_S (10 s)
    assert stream.getvalue().splitlines() == [
        "[############..................] 2/5 runs, 0 failed, 0.5 runs/min, ETA 6m00s"]
