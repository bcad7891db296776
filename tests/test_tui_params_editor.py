"""The parameter editor driven key by key through Textual's pilot, as a user drives it: the row the
user picked stays the one that is written, however many times Enter is pressed, and the table shows
the value the board read back (issue 20, defect 1: a set moved the editor's target to the first
row, and a second Enter wrote control_period_ms)."""
from __future__ import annotations

import pytest

import protocol
from groundstation.tui.app import GroundStationApp
from tests.test_tui_app import four_by_four_view, settle
from tests.tui_sources import ScriptedSource

pytestmark = pytest.mark.timeout(60)
NAMES = [param.name for param in protocol.PARAMS]


class LateParamValueSource(ScriptedSource):
    """A board whose PARAM_VALUE after a set is lost (the ACK carries the read-back value): the
    table must show what set_param answered, not wait for a frame that never comes."""

    def set_param(self, name, value):
        self._record("set_param", name, value)
        self.params[name] = value
        return value


def value_cell(app, name: str) -> str:
    table = app.query_one("#param-table")
    return str(table.get_row(name)[1])          # the columns: name, value, min, max, ...


@pytest.mark.parametrize("source_type", [ScriptedSource, LateParamValueSource])
async def test_enter_twice_writes_the_row_the_user_picked(source_type):
    source = source_type()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("3")
        pane = app.query_one("#params-pane")
        pane.read_all()
        await settle(pilot, app, lambda: len(app.view.params) == len(NAMES))
        await settle(pilot, app, lambda: value_cell(app, NAMES[0]) != "?")
        app.query_one("#param-table").focus()
        target = "kd_straight"
        for _ in range(NAMES.index(target)):
            await pilot.press("down")
        await pilot.press("enter")                       # pick the row: the value box takes focus
        assert pane.selected == target
        await pilot.press("5", "enter")
        await settle(pilot, app, lambda: ("set_param", target, 5.0) in source.calls)
        await settle(pilot, app, lambda: "read back" in str(app.query_one("#param-status").render()))
        await pilot.pause(0.2)
        assert pane.selected == target
        assert value_cell(app, target) == "5"
        await pilot.press("enter")                       # the same value again, the same row
        await settle(pilot, app, lambda: source.calls.count(("set_param", target, 5.0)) == 2)
        await pilot.pause(0.2)
        sets = [call for call in source.calls if call[0] == "set_param"]
        assert sets == [("set_param", target, 5.0)] * 2, sets
        assert app.query_one("#param-table").cursor_row == NAMES.index(target)


async def test_run_keys_do_nothing_on_the_params_tab_and_digits_edit_the_row():
    """Issue 20, defect 2: `e` on a selected parameter row started an exploration and `2`
    switched tabs. On the Params tab the run keys are off and a digit starts the edit; the
    emergency stop still works; Esc leaves the editor and the tab keys work again."""
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("3")
        pane = app.query_one("#params-pane")
        app.query_one("#param-table").focus()
        await pilot.press("down", "down")
        assert pane.selected == NAMES[2]
        await pilot.press("e", "d", "r", "f", "m")
        await pilot.pause(0.3)
        moving = {"explore", "return_to_start", "speed_run", "reset_maze"}
        assert not [call for call in source.calls if call[0] in moving], source.calls
        await pilot.press("2")
        assert app.query_one("TabbedContent").active == "params"
        field = app.query_one("#param-input")
        assert field.has_focus and field.value == "2"
        await pilot.press("space")
        await settle(pilot, app, lambda: ("estop",) in source.calls)   # space in the value box
        assert field.value == "2"
        await pilot.press("escape", "1")
        assert app.query_one("TabbedContent").active == "run"
        await pilot.press("e")
        await settle(pilot, app, lambda: ("explore", 0, None) in source.calls)


@pytest.mark.parametrize("tab, box", [("3", "param-input"), ("3", "param-file"),
                                      ("4", "cal-distances"), ("4", "cal-samples"),
                                      ("4", "cal-file")])
async def test_space_in_any_text_box_is_the_emergency_stop(tab, box):
    """A focused Input took the space bar as text: the emergency stop did nothing while the user
    typed a value (found while testing defect 2)."""
    source = ScriptedSource()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(160, 50)) as pilot:
        await pilot.press(tab)
        field = app.query_one(f"#{box}")
        field.focus()
        before = field.value
        await pilot.press("space")
        await settle(pilot, app, lambda: ("estop",) in source.calls)
        assert field.value == before


class LatchedBoard(ScriptedSource):
    """A board with its emergency stop latched: it refuses a return with BAD_STATE, as the
    firmware and the emulator do."""

    def return_to_start(self):
        from groundstation.link import BoardRefused
        self._record("return_to_start")
        ack = protocol.Ack(acked_type=0, acked_seq=1, result=5, progress_pct=0, detail=-1)
        raise BoardRefused("the board refused RETURN: BAD_STATE (not possible in the current "
                           "state (e.g. a speed run from the goal or with no explored path; a "
                           "return or speed run while the emergency stop is latched))", ack)


async def test_a_refusal_after_an_emergency_stop_says_what_to_press():
    """Issue 20, defect 6: `r` after space answered with the ACK's words, cut off, no key named."""
    source = LatchedBoard()
    app = GroundStationApp(source, four_by_four_view())
    async with app.run_test(size=(100, 30)) as pilot:
        source.deliver(protocol.Telemetry(time_ms=100, flags=8, phase=7))
        await pilot.press("space")
        await settle(pilot, app, lambda: app.view.telemetry is not None)
        await pilot.press("r")
        await settle(pilot, app, lambda: "refused" in app.last_status)
        assert app.last_status == ("return to start: refused, the emergency stop is latched: "
                                   "press s to clear it")
