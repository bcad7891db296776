"""The ground station's Textual app: one screen of tabs fed by a board source.

The source is a live board client (groundstation link) or a replay; it calls `on_message` from
its reader thread. Messages are queued there and folded into the `RobotView` by a timer at most
REFRESH_HZ times a second (coalesced), and only the widgets whose data changed are redrawn.
Every command runs in a worker thread, so a slow or lost link never freezes the keyboard.
"""
from __future__ import annotations

import threading
import time
from collections import deque

from textual import work
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.command import DiscoveryHit, Hit, Hits, Provider
from textual.containers import Horizontal, Vertical
from textual.widgets import Footer, Header, Log, TabbedContent, TabPane

from groundstation.tui.model import RobotView, event_text, log_text
from groundstation.tui.plan import plan_for
from groundstation.tui.refusals import estop_latched, refusal_text
from groundstation.tui.source import BoardSource
from groundstation.tui.widgets.alert_banner import AlertBanner, alert_text
from groundstation.tui.widgets.ir_bars import IrBars
from groundstation.tui.widgets.maze_view import MazeView
from groundstation.tui.widgets.plot import Plot
from groundstation.tui.widgets.run_status import RunStatus
from groundstation.tui.widgets.state_panel import StatePanel
from groundstation.tui.widgets.telemetry_panel import TelemetryPanel

REFRESH_HZ = 20
MAX_MESSAGES_PER_REFRESH = 20000

COMMANDS = (
    # (palette text, help, action)
    ("Explore with flood fill", "start exploration (flood fill) to the target", "explore(0)"),
    ("Explore with DFS backtracking", "start exploration (DFS) to the target", "explore(1)"),
    ("Stop", "stop the run and brake", "stop"),
    ("EMERGENCY STOP", "brake the motors at once (latched)", "estop"),
    ("Return to start", "drive back to the start cell", "return_to_start"),
    ("Speed run", "run the proven shortest path", "speed_run"),
    ("Reset maze memory", "forget every learned wall", "reset_maze"),
    ("Telemetry rate up", "double the telemetry rate", "telemetry_rate(2.0)"),
    ("Telemetry rate down", "halve the telemetry rate", "telemetry_rate(0.5)"),
    ("Toggle flood values", "show the flood distances in the maze", "toggle_flood"),
    ("Toggle true maze", "show the true maze beneath (emulator, HIL)", "toggle_truth"),
    ("Set target cell", "explore to one cell instead of the goal area", "ask_target"),
    ("Parameters", "open the parameter editor", "show_tab('params')"),
    ("Calibration", "open the IR calibration (Table 1)", "show_tab('calibration')"),
    ("Download map", "fetch walls, flood values and visited cells", "download_map"),
    ("Maze editor", "draw, check and save a maze; the learned map as a maze file", "open_maze_editor"),
    ("Replay: pause / resume", "pause or resume a replay", "replay('pause')"),
    ("Replay: step one frame", "deliver the next recorded frame", "replay('step')"),
    ("Replay: faster", "double the replay speed", "replay('faster')"),
    ("Replay: slower", "halve the replay speed", "replay('slower')"),
    ("Help: keys and commands", "every key and command of the ground station", "help"),
)


TALL_ROWS = 36                # from this terminal height on, the Run tab's panels are boxed whole
LINK_CHECK_EVERY = 5          # refreshes between two looks at the link state (4 a second)


class PaletteCommands(Provider):
    """The command palette (ctrl+p): the app's own commands first, then Textual's (theme, keys,
    screenshot, quit). One provider for both, so that the order is fixed (two providers' hits
    arrive in whatever order their tasks run)."""

    def _entries(self):
        app = self.app
        for text, help_text, action in COMMANDS:
            yield text, help_text, (lambda action=action: app.run_action(action))
        for command in sorted(App.get_system_commands(app, self.screen), key=lambda c: c.title):
            yield command.title, command.help, command.callback

    async def discover(self) -> Hits:
        for text, help_text, callback in self._entries():
            yield DiscoveryHit(text, callback, help=help_text)

    async def search(self, query: str) -> Hits:
        matcher = self.matcher(query)
        for text, help_text, callback in self._entries():
            score = matcher.match(text)
            if score > 0:
                yield Hit(score, matcher.highlight(text), callback, help=help_text)


# actions that start or change a run: never from the parameter editor (see check_action)
MOVING_ACTIONS = frozenset({"explore", "return_to_start", "speed_run", "reset_maze", "ask_target"})


class GroundStationApp(App):
    TITLE = "micromouse ground station"
    COMMANDS = {PaletteCommands}
    # On a short terminal (under TALL_ROWS rows: 100x30) the Run tab's right-hand panels keep
    # only their top border line (the title on it), so that the Events panel keeps a few lines.
    # 44 columns hold the telemetry's widest value line (pose) whole.
    VERTICAL_BREAKPOINTS = [(0, "-short"), (TALL_ROWS, "-tall")]
    CSS = """
    Screen { overflow: hidden; }
    TabbedContent { height: 1fr; }
    #run-right { width: 40%; min-width: 44; max-width: 60; }
    #events { height: 1fr; min-height: 4; border: round $primary; }
    Screen.-short #run-right > *, Screen.-short #timeline { border: none;
                                                        border-top: round $primary; }
    Screen.-short #timeline { height: 3; }
    #plots Plot { height: 1fr; }
    """
    BINDINGS = [
        Binding("space", "estop", "ESTOP", priority=True),
        Binding("e", "explore(0)", "Explore FF"),
        Binding("d", "explore(1)", "Explore DFS"),
        Binding("s", "stop", "Stop"),
        Binding("r", "return_to_start", "Return"),
        Binding("f", "speed_run", "Speed run"),
        Binding("m", "reset_maze", "Reset maze", show=False),
        Binding("t", "ask_target", "Target", show=False),
        Binding("plus", "telemetry_rate(2.0)", "Rate+", show=False),
        Binding("minus", "telemetry_rate(0.5)", "Rate-", show=False),
        Binding("w", "toggle_flood", "Flood"),
        Binding("g", "toggle_truth", "Truth", show=False),
        Binding("1", "show_tab('run')", "Run", show=False),
        Binding("2", "show_tab('plots')", "Plots", show=False),
        Binding("3", "show_tab('params')", "Params", show=False),
        Binding("4", "show_tab('calibration')", "Calib", show=False),
        Binding("p", "replay('pause')", "Pause", show=False),
        Binding("n", "replay('step')", "Step", show=False),
        Binding("right_square_bracket", "replay('faster')", "Faster", show=False),
        Binding("left_square_bracket", "replay('slower')", "Slower", show=False),
        Binding("question_mark", "help", "Help"),
        Binding("f1", "help", "Help", show=False),
        Binding("q", "quit", "Quit"),
        Binding("ctrl+e", "open_maze_editor", "Maze editor", show=False),
    ]

    def __init__(self, source: BoardSource, view: RobotView | None = None,
                 refresh_hz: float = REFRESH_HZ) -> None:
        super().__init__()
        self.source = source
        self.view = view or RobotView()
        self.refresh_hz = refresh_hz
        self.target: tuple[int, int] | None = None
        self.explore_target: tuple[int, int] | None = None   # the last exploration's target
        self.link_state = ""
        self._refreshes = 0
        self._inbox: deque = deque()
        self._seen_versions: dict[str, int] = {}
        self.messages_applied = 0
        self.last_status = ""
        self._events_shown = 0
        self._logs_shown = 0
        self.flood_toggled_at: float | None = None

    # -- layout --------------------------------------------------------------------------

    def compose(self) -> ComposeResult:
        from groundstation.tui.screens.calibration import CalibrationPane
        from groundstation.tui.screens.params import ParamsPane

        view = self.view
        yield Header(show_clock=False)
        yield AlertBanner(id="alert")
        yield RunStatus(view, id="run-status")
        with TabbedContent(initial="run"):
            with TabPane("Run", id="run"):
                with Horizontal():
                    yield MazeView(view, id="maze")
                    with Vertical(id="run-right"):
                        yield StatePanel(view, id="state")
                        yield TelemetryPanel(view, self.source.link_status, id="telemetry")
                        yield IrBars(view, self.source.ir_thresholds_adc, id="ir")
                        yield Log(id="events", max_lines=500)
            with TabPane("Plots", id="plots"):
                with Vertical():
                    yield Plot("wheel speed (mm/s, left axis), profile target (pwm, right)", lambda: [
                        (s.name, s.points, None, s.unit) for s in view.speed.values()],
                        id="plot-speed")
                    yield Plot("PD error (counts)", lambda: [
                        (view.pd_error.name, view.pd_error.points, None, view.pd_error.unit)],
                        id="plot-pd")
                    yield Plot("IR readings (adc)", lambda: [
                        (s.name, s.points, None, s.unit) for s in view.ir], y_range=(0, 1023),
                        id="plot-ir")
            with TabPane("Params", id="params"):
                yield ParamsPane(self.source, view, id="params-pane")
            with TabPane("Calibration", id="calibration"):
                yield CalibrationPane(self.source, view, id="calibration-pane")
        yield Footer()

    def on_mount(self) -> None:
        self._maze_view = self.query_one(MazeView)
        self._panels = [self.query_one(widget_id) for widget_id in ("#state", "#telemetry", "#ir")]
        self._plots = list(self.query(Plot))
        self._tabs = self.query_one(TabbedContent)
        self._events_log = self.query_one("#events", Log)
        self._events_log.border_title = "Events"
        self._run_status = self.query_one(RunStatus)
        self._alert = self.query_one(AlertBanner)
        self.source.start(self.on_message)
        self.set_interval(1.0 / self.refresh_hz, self.drain_inbox)

    def on_unmount(self) -> None:
        self.source.close()

    # -- data path -----------------------------------------------------------------------

    def on_message(self, message) -> None:
        """Called from the source's thread: queue only (deque.append is thread-safe)."""
        self._inbox.append(message)

    def drain_inbox(self) -> None:
        view = self.view
        inbox = self._inbox
        for _ in range(min(len(inbox), MAX_MESSAGES_PER_REFRESH)):
            view.apply(inbox.popleft())
            self.messages_applied += 1
        self._refresh_changed()

    @property
    def backlog(self) -> int:
        return len(self._inbox)

    def _changed(self, key: str, version: int) -> bool:
        if self._seen_versions.get(key) != version:
            self._seen_versions[key] = version
            return True
        return False

    def _refresh_changed(self) -> None:
        view = self.view
        telemetry_version = view.version_telemetry
        self._refreshes += 1
        if self._refreshes % LINK_CHECK_EVERY == 0:
            self._check_alerts()
        if self._changed("map", view.version_map) | self._changed("cell", self._robot_cell()) \
                | self._changed("phase", view.phase_name()):
            view.plan = plan_for(view, self.explore_target)
            view.path = view.plan.path
            self._maze_view.refresh()
        if self._changed("telemetry", telemetry_version):
            self._run_status.refresh()
            for panel in self._panels:
                panel.refresh()
            if self._tabs.active == "plots":
                for plot in self._plots:
                    plot.refresh()
        if self._changed("events", view.version_events):
            log = self._events_log
            events = list(view.events)[self._events_shown - len(view.events):] \
                if self._events_shown else list(view.events)
            for event in events[-50:]:
                log.write_line(event_text(event))
            self._run_status.refresh()
            self._events_shown = len(view.events)
            new_logs = list(view.logs)[self._logs_shown - len(view.logs):] \
                if self._logs_shown else list(view.logs)
            for line in new_logs[-50:]:
                log.write_line(log_text(line))
            self._logs_shown = len(view.logs)
        if self._changed("params", view.version_params):
            # the table shows what the board sent; its rows update in place (the cursor stays)
            self.query_one("#params-pane").fill_table()

    def _robot_cell(self) -> int:
        m = self.view.telemetry
        return hash((m.cell_x, m.cell_y, m.heading)) if m else 0

    # -- actions -------------------------------------------------------------------------

    def status(self, text: str) -> None:
        self.last_status = text
        self.sub_title = text
        self._run_status.set_reply(text)

    def _check_alerts(self) -> None:
        """The banner for a lost link or a latched emergency stop; a change of the link state
        is logged in the events too."""
        state, _ = self.source.link_status()
        if state != self.link_state:
            if self.link_state:
                self._events_log.write_line(f"{time.strftime('%H:%M:%S')} link {self.link_state}"
                                            f" -> {state}")
            self.link_state = state
        self._alert.show(alert_text(state, estop_latched(self.view)))

    @work(thread=True, exclusive=False, group="commands")
    def _run_command(self, label: str, function, *args) -> None:
        try:
            result = function(*args)
        except Exception as error:  # a failed command is reported, never fatal
            self.call_from_thread(self.status, refusal_text(label, error, self.view))
            return
        # the reply only: the run's own progress and end are on the status line (RunStatus)
        text = f"{label}: {result}" if result not in (None, True) else f"{label}: ok"
        self.call_from_thread(self.status, text)

    def action_estop(self) -> None:
        # the one key that must always work: sent from its own thread at once
        self.status("EMERGENCY STOP sent")
        threading.Thread(target=self._send_estop, daemon=True).start()

    def _send_estop(self) -> None:
        try:
            result = self.source.estop()
            self.call_from_thread(self.status, f"EMERGENCY STOP: {result or 'ok'}")
        except Exception as error:
            self.call_from_thread(self.status, f"EMERGENCY STOP: {error}")

    def action_explore(self, algorithm: int) -> None:
        name = "flood fill" if algorithm == 0 else "DFS"
        target = self.target
        label = f"explore ({name}" + (f", target {target})" if target else ")")
        self.explore_target = target
        self._run_command(label, self.source.explore, algorithm, target)

    def action_stop(self) -> None:
        self._run_command("stop", self.source.stop)

    def action_return_to_start(self) -> None:
        self._run_command("return to start", self.source.return_to_start)

    def action_speed_run(self) -> None:
        self._run_command("speed run", self.source.speed_run)

    def action_reset_maze(self) -> None:
        self.view.reset_map()
        self._run_command("reset maze", self.source.reset_maze)

    def action_telemetry_rate(self, factor: float) -> None:
        rate = max(1, min(1000, round(self.source.telemetry_rate_hz * factor)))
        self._run_command(f"telemetry {rate} Hz", self.source.set_telemetry_rate, rate)

    def action_download_map(self) -> None:
        self._run_command("download map", self.source.download_map)

    def action_replay(self, action: str) -> None:
        try:
            self.status(f"replay: {self.source.replay_control(action)}")
        except Exception as error:
            self.status(str(error))

    def action_toggle_flood(self) -> None:
        maze = self.query_one(MazeView)
        maze.show_flood = not maze.show_flood
        self.flood_toggled_at = time.monotonic()      # read by `gs bench tui`

    def action_toggle_truth(self) -> None:
        maze = self.query_one(MazeView)
        maze.show_truth = not maze.show_truth

    def check_action(self, action: str, parameters: tuple) -> bool | None:
        """The keys that move the robot are off on the Params tab, where letters and digits are
        edits (the footer greys them): a run starts from another tab (1: Run), deliberately.
        Stop and the emergency stop work everywhere."""
        if action in MOVING_ACTIONS and self.query_one(TabbedContent).active == "params":
            return False
        return True

    def action_open_maze_editor(self) -> None:
        from groundstation.tui.screens.maze_editor import open_maze_editor
        open_maze_editor(self)

    def action_help(self) -> None:
        from groundstation.tui.screens.help import HelpScreen
        if not isinstance(self.screen, HelpScreen):
            self.push_screen(HelpScreen(self.BINDINGS, COMMANDS))

    def action_show_tab(self, tab: str) -> None:
        self.query_one(TabbedContent).active = tab

    def action_ask_target(self) -> None:
        from groundstation.tui.screens.target import TargetDialog

        self.push_screen(TargetDialog(self.view.width, self.view.height), self.set_target)

    def set_target(self, target: tuple[int, int] | None) -> None:
        """The next exploration's target (`e`/`d` explore to it; None: the maze goal), marked T
        in the maze; from `t`'s dialog, the maze editor's `t` and a click on the maze. Setting
        it never starts a run."""
        self.target = tuple(target) if target is not None else None
        self._maze_view.chosen_target = self.target
        self.status(f"target ({target[0]}, {target[1]}): e or d explores to it"
                    if target is not None else "target: the maze goal")

    def on_maze_view_cell_clicked(self, message: MazeView.CellClicked) -> None:
        """A click on a cell of the live maze: that cell becomes the target, as `t` would set
        it; a click on the chosen target again goes back to the maze goal."""
        cell = (message.x, message.y)
        if not self.check_action("ask_target", ()):
            return
        self.set_target(None if cell == self.target else cell)
