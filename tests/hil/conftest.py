"""The HIL suite's board: `pytest tests/hil --board emu|sim|PORT` (default emu).

The option itself is registered in tests/conftest.py (pytest takes options only from the
conftest files it loads first); the fixtures are here. `board_pool` is the session's BoardPool
(tests/hil/boards.py); `board` is a connected board for paper-4x4 and `board_for(maze)` one for
any maze (a new emulator per maze; the same firmware board for every maze). With `--board sim`
the firmware is built (`make -C arduino`) and run in the simavr harness; when the tools are
missing the tests skip naming the Debian packages (in CI they fail).
"""
from __future__ import annotations

import pytest

from conftest import IN_CI, require_tools
from hil.boards import BoardPool, build_firmware
from hil.groups import runs_first
from hil.runners import pin_runner


def pytest_collection_modifyitems(config, items):
    """In each maze's xdist group the tests that run the maze first (tests/hil/groups.py)."""
    runs_first(items)


def _sim_firmware():
    from groundstation.sim import SimToolsMissing, ensure_harness

    require_tools("avr-gcc", "avr-objcopy", "make")
    try:
        ensure_harness()
    except SimToolsMissing as error:
        if IN_CI:
            pytest.fail(str(error))
        pytest.skip(str(error))
    return build_firmware()


@pytest.fixture(scope="session")
def board_kind(request) -> str:
    """'emu', 'sim' or 'port' (a real board on a serial port)."""
    selection = request.config.getoption("--board")
    return selection if selection in ("emu", "sim") else "port"


@pytest.fixture(scope="session")
def firmware_elf(board_kind):
    """The firmware ELF for the sim board (built once per session); None for other boards."""
    return _sim_firmware() if board_kind == "sim" else None


@pytest.fixture(scope="session")
def board_pool(request, firmware_elf):
    pool = BoardPool(request.config.getoption("--board"), firmware_elf)
    yield pool
    pool.close()


@pytest.fixture
def board_for(board_pool):
    """board_for(maze_name) -> a connected BoardUnderTest for that maze."""
    return board_pool.board_for


@pytest.fixture
def board(board_for):
    return board_for("paper-4x4")


@pytest.fixture
def client(board):
    return board.client


@pytest.fixture(scope="session")
def protocol_runs(board_pool):
    """protocol_runs(maze) -> the HilOutcome of a full protocol-HIL run on the session's board
    (floodfill to the maze's goal), run once per maze and shared by the tests that judge it."""
    from emulator.maze import load_maze
    from groundstation.hil import HilOptions, run_protocol

    outcomes = {}

    def run(name: str):
        if name not in outcomes:
            board = board_pool.board_for(name)
            outcomes[name] = run_protocol(board.client, load_maze(name), HilOptions(), say=print)
        return outcomes[name]
    return run


@pytest.fixture(scope="session")
def pin_runs(board_kind, firmware_elf, board_pool):
    """pin_runs(maze) -> the HilOutcome of a full pin-level co-simulation of the firmware (its
    own harness process, ended before this returns), once per maze; only with --board sim
    (tests/hil/runners.py)."""
    return pin_runner(board_kind, firmware_elf, board_pool)
