"""A click on a cell of the live maze view (Run tab) makes it the exploration's target (issue 20,
"click a cell to set the target"): at a scale above 1 (4x4 at 120x40) and in the window that
follows the robot (16x16 at 100x30), a click on the first or the last inner column and row of
a cell marks that very cell T; a click on a wall line sets nothing; the click never starts a
run; a second click on the target goes back to the maze goal; `e` then explores to it.
Pilot tests; the T is looked for in the drawn text, under the clicked point."""
from __future__ import annotations

import pytest

import protocol
from groundstation.tui.app import GroundStationApp
from tests.test_tui_app import settle
from tests.test_tui_live import deliver_learned_map, learned_view
from tests.tui_sources import ScriptedSource

pytestmark = pytest.mark.timeout(60)


def drawn_lines(maze_view) -> list[str]:
    return maze_view.render().plain.splitlines()


def box_of(column: int, row: int, scale: int) -> tuple[int, int]:
    """Which drawn cell box (counted from the drawing's top left) holds (column, row)."""
    return column // (4 * scale), row // (2 * scale)


def marks_at(lines, box, scale) -> str:
    """The 3 characters at the middle of drawn box `box` (where G, T, the robot are drawn)."""
    column, row = box[0] * 4 * scale + 2 * scale, box[1] * 2 * scale + scale
    line = lines[row] if row < len(lines) else ""
    return line[column - 1:column + 2]


def t_boxes(lines, scale) -> set:
    return {box_of(column, row, scale) for row, line in enumerate(lines)
            for column, char in enumerate(line) if char == "T"}


async def click_content(pilot, maze_view, column: int, row: int) -> None:
    """A click at (column, row) of the maze view's content (inside its border and padding)."""
    origin = maze_view.content_region.offset - maze_view.region.offset
    await pilot.click("#maze", offset=(origin.x + column, origin.y + row))
    await pilot.pause(0.1)


@pytest.mark.parametrize("size, maze_name, robot", [
    ((120, 40), "paper-4x4", (0, 0)),
    ((100, 30), "generated-16x16-1", (14, 13)),
], ids=["4x4-at-120x40", "16x16-following-at-100x30"])
async def test_a_click_on_a_cell_makes_it_the_target(size, maze_name, robot):
    maze, view = learned_view(maze_name)
    source = ScriptedSource()
    app = GroundStationApp(source, view)
    async with app.run_test(size=size) as pilot:
        deliver_learned_map(source, maze)
        source.deliver(protocol.Telemetry(time_ms=100, cell_x=robot[0], cell_y=robot[1],
                                          heading=0))
        await settle(pilot, app, lambda: app.view.telemetry is not None and app.view.plan)
        await pilot.pause(0.2)
        maze_view = app.query_one("#maze")
        scale = maze_view.drawn[0]
        if size == (120, 40):
            assert scale > 1, maze_view.drawn
        else:
            assert maze_view.drawn[1][0] > 0, maze_view.drawn     # the window follows
        lines = drawn_lines(maze_view)
        boxes = [(bx, by) for by in range(3) for bx in range(3)
                 if marks_at(lines, (bx, by), scale).strip() == ""]      # no robot, G or path
        assert len(boxes) >= 2, lines
        corners = ((1, 1), (4 * scale - 1, 2 * scale - 1))    # first and last inner column/row
        for box, (dx, dy) in zip(boxes[:2], corners):
            column, row = box[0] * 4 * scale + dx, box[1] * 2 * scale + dy
            await click_content(pilot, maze_view, column, row)
            lines = drawn_lines(maze_view)
            assert t_boxes(lines, scale) == {box_of(column, row, scale)}, (box, lines)
            assert app.target is not None and "e or d explores to it" in app.last_status
        # a click on a wall line (the top border) sets nothing; nothing started a run
        chosen = app.target
        await click_content(pilot, maze_view, 4 * scale + 1, 0)
        assert app.target == chosen
        assert not [call for call in source.calls if call[0] == "explore"], source.calls
        # a second click on the target: back to the maze goal, the T gone
        await click_content(pilot, maze_view, column, row)
        assert app.target is None and app.last_status == "target: the maze goal"
        assert t_boxes(drawn_lines(maze_view), scale) == set()
        # clicked again, it is the one `e` explores to
        await click_content(pilot, maze_view, column, row)
        assert app.target == chosen
        assert not [call for call in source.calls if call[0] == "explore"], source.calls
        await pilot.press("e")
        await settle(pilot, app, lambda: any(call[0] == "explore" for call in source.calls))
        assert source.calls[-1] == ("explore", 0, chosen)
