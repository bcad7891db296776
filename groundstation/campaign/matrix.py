"""The cells of a campaign: every (maze, seed, setting, mode, algorithm), as self-contained tasks.

A task is a plain dict (it travels to local worker processes and to Dask workers alike): the
maze goes as its text, the firmware as its bytes, so a worker needs the package and, for the
firmware boards, simavr, but none of the campaign's files. `cell_id` is a hash of everything
that decides the result (the maze's walls, not only its name; the firmware's bytes; the
parameters' values; the timeouts), so a resumed campaign reruns a cell whose inputs changed.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

from groundstation.campaign.spec import FIRMWARE_BOARDS, CampaignError, CampaignSpec


def firmware_bytes(spec: CampaignSpec) -> bytes | None:
    if spec.board not in FIRMWARE_BOARDS:
        return None
    from groundstation.sim import DEFAULT_FIRMWARE_ELF

    elf = Path(spec.firmware) if spec.firmware else Path(DEFAULT_FIRMWARE_ELF)
    try:
        return elf.read_bytes()
    except OSError as error:
        key = "firmware" if spec.firmware else "board"
        raise CampaignError(f"{spec.path}: key {key}: cannot read the firmware ELF {elf} "
                            f"({error.strerror}; build it with `make -C arduino`)") from None


def load_maze_texts(spec: CampaignSpec) -> dict[str, str]:
    """label -> the maze as text (format_text), each maze read once on the submitting side."""
    from emulator.maze import MazeError, load_maze
    from emulator.maze.text_format import format_text

    texts = {}
    for ref in spec.mazes:
        try:
            maze = load_maze(ref.source)
        except MazeError as error:
            raise CampaignError(f"{spec.path}: key mazes = {ref.label!r}: {error}") from None
        if maze.width > 16 or maze.height > 16:
            raise CampaignError(f"{spec.path}: key mazes = {ref.label!r}: {maze.width}x"
                                f"{maze.height}; the robot's firmware takes mazes up to 16x16")
        texts[ref.label] = format_text(maze)
    return texts


def cell_id(task: dict) -> str:
    decisive = {key: task[key] for key in ("maze", "maze_text", "seed", "params", "mode",
                                           "algorithm", "board", "step_ms", "timeouts")}
    decisive["firmware_sha256"] = task["firmware_sha256"]
    text = json.dumps(decisive, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def build_tasks(spec: CampaignSpec) -> list[dict]:
    """Every cell of the matrix, in a fixed order (maze, setting, mode, algorithm, seed)."""
    texts = load_maze_texts(spec)
    elf = firmware_bytes(spec)
    elf_sha = hashlib.sha256(elf).hexdigest() if elf is not None else ""
    tasks = []
    for ref in spec.mazes:
        for setting, params in spec.settings.items():
            for mode in spec.modes:
                for algorithm in spec.algorithms:
                    for seed in spec.seeds:
                        task = {"maze": ref.label, "maze_text": texts[ref.label], "seed": seed,
                                "setting": setting, "params": dict(sorted(params.items())),
                                "mode": mode, "algorithm": algorithm, "board": spec.board,
                                "step_ms": spec.step_ms, "timeouts": dict(spec.timeouts),
                                "firmware_sha256": elf_sha}
                        task["cell_id"] = cell_id(task)
                        task["firmware"] = elf
                        tasks.append(task)
    return tasks
