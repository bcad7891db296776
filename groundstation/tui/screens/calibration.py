"""The calibration pane: the paper's Table 1, sampled from the board, then a fitted model.

Place the robot (or, on the emulator, its bench rig does it) at the ruler distance shown, press
Sample: the board streams N samples per sensor and the row fills in (P1..PN in cm by the board's
current model, average, error %). When every distance is sampled, Fit finds the model per sensor
and shows its residuals and curve; Save writes it to the board (parameters, then EEPROM) and to a
file; Export writes the table as CSV.
"""
from __future__ import annotations

from pathlib import Path

from textual import work
from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import Button, DataTable, Input, Label, Select, Static

from groundstation.tui.widgets.estop_input import EstopInput

from groundstation.calibration import (
    DEFAULT_SAMPLES, SENSOR_NAMES, CalibrationSession, parse_distances,
)
from groundstation.tui.widgets.plot import render_plot


class CalibrationPane(VerticalScroll):
    DEFAULT_CSS = """
    CalibrationPane #cal-settings, CalibrationPane #cal-buttons { height: 3; }
    CalibrationPane #cal-settings Input { width: 16; }
    CalibrationPane #cal-buttons Input { width: 24; }
    CalibrationPane Button { min-width: 10; }
    CalibrationPane #cal-settings Select { width: 24; }
    CalibrationPane DataTable { height: 13; }
    CalibrationPane #cal-fit { height: auto; }
    CalibrationPane #cal-curve { height: 10; }
    CalibrationPane #cal-status { height: 1; }
    """

    def __init__(self, source, view, **kwargs) -> None:
        super().__init__(**kwargs)
        self.source = source
        self.view = view
        self.session = CalibrationSession()
        self.sensor = 0

    def compose(self) -> ComposeResult:
        with Horizontal(id="cal-settings"):
            yield Label("distances cm ")
            yield EstopInput(value="1-10", id="cal-distances")
            yield Label(" samples ")
            yield EstopInput(value=str(DEFAULT_SAMPLES), id="cal-samples")
            yield Select([(name, i) for i, name in enumerate(SENSOR_NAMES)], value=0,
                         allow_blank=False, id="cal-sensor")
            yield Button("New session", id="cal-new")
        with Horizontal(id="cal-buttons"):
            yield Button("Sample", id="cal-sample", variant="primary")
            yield Button("Fit", id="cal-fit-button")
            yield Button("Save to board", id="cal-save-board")
            yield EstopInput(value="calibration.json", id="cal-file", classes="file")
            yield Button("Save file", id="cal-save-file")
            yield Button("Export CSV", id="cal-export")
        yield Label("", id="cal-prompt")
        yield DataTable(id="cal-table", zebra_stripes=True)
        yield Static("", id="cal-fit")
        yield Static("", id="cal-curve")
        yield Label("", id="cal-status")

    def on_mount(self) -> None:
        self.new_session()

    # -- session ----------------------------------------------------------------------------

    def set_status(self, text: str) -> None:
        self.query_one("#cal-status", Label).update(text)

    def board_model(self) -> list[tuple[float, float, float]]:
        """The board's current distance model per sensor (from its parameters, else defaults)."""
        by_name = {m.name: m.value for m in self.view.params.values()}
        from protocol.schema import PARAM_BY_NAME
        model = []
        for sensor in range(4):
            model.append(tuple(by_name.get(f"ir{sensor}_cal_{k}", PARAM_BY_NAME[f"ir{sensor}_cal_{k}"].default)
                               for k in "abc"))
        return model

    def new_session(self) -> None:
        try:
            distances = parse_distances(self.query_one("#cal-distances", Input).value)
            samples = int(self.query_one("#cal-samples", Input).value)
            if not 1 <= samples <= 255:
                raise ValueError(f"samples {samples}: must be 1..255")
        except ValueError as error:
            self.set_status(f"not started: {error}")
            return
        self.session = CalibrationSession(distances, samples, self.board_model())
        self.query_one("#cal-fit", Static).update("")
        self.query_one("#cal-curve", Static).update("")
        self.refresh_table()
        self.set_status(f"new session: {len(distances)} distances, {samples} samples each")

    def refresh_table(self) -> None:
        session = self.session
        table = self.query_one("#cal-table", DataTable)
        table.clear(columns=True)
        table.add_columns("Ruler", *[f"P{i + 1}" for i in range(session.samples_per_distance)],
                          "Average", "Error")
        rows = {row.ruler_cm: row for row in session.table(self.sensor)}
        for ruler_cm in session.distances_cm:
            row = rows.get(ruler_cm)
            if row is None:
                table.add_row(f"{ruler_cm:g} cm", *["" for _ in range(session.samples_per_distance)],
                              "", "")
            else:
                readings = [f"{r:.2f}" for r in row.readings_cm]
                readings += [""] * (session.samples_per_distance - len(readings))
                table.add_row(f"{ruler_cm:g} cm", *readings, f"{row.average_cm:.2f}",
                              f"{row.error_pct:.0f}%")
        following = session.next_distance()
        prompt = (f"Place the robot {following:g} cm from the wall for {SENSOR_NAMES[self.sensor]}"
                  " (every sensor is sampled), then press Sample" if following is not None
                  else "All distances sampled: press Fit")
        self.query_one("#cal-prompt", Label).update(prompt)

    def on_select_changed(self, event: Select.Changed) -> None:
        if event.select.id == "cal-sensor" and isinstance(event.value, int):
            self.sensor = event.value
            self.refresh_table()
            if self.session.fits:
                self.show_fit()

    def on_button_pressed(self, event: Button.Pressed) -> None:
        handlers = {"cal-new": self.new_session, "cal-sample": self.sample_next,
                    "cal-fit-button": self.fit, "cal-save-board": self.save_to_board,
                    "cal-save-file": self.save_file, "cal-export": self.export_csv}
        handler = handlers.get(event.button.id)
        if handler is not None:
            handler()

    # -- steps ------------------------------------------------------------------------------

    def sample_next(self) -> None:
        ruler_cm = self.session.next_distance()
        if ruler_cm is None:
            self.set_status("every distance is sampled: Fit, or start a new session")
            return
        self.set_status(f"sampling at {ruler_cm:g} cm ...")
        self._sample(ruler_cm, self.session.samples_per_distance)

    @work(thread=True, group="calibration")
    def _sample(self, ruler_cm: float, count: int) -> None:
        try:
            samples = self.source.calibrate(count, ruler_mm=round(ruler_cm * 10))
            text = None
        except Exception as error:
            samples, text = None, f"sampling at {ruler_cm:g} cm: {error}"
        self.app.call_from_thread(self._after_sample, ruler_cm, samples, text)

    def _after_sample(self, ruler_cm, samples, error_text) -> None:
        if error_text:
            self.set_status(error_text)
            return
        self.session.record(ruler_cm, [s.ir_raw for s in samples])
        self.refresh_table()
        self.set_status(f"{len(samples)} samples at {ruler_cm:g} cm")

    def fit(self) -> None:
        try:
            self.session.fit()
        except ValueError as error:
            self.set_status(f"fit: {error}")
            return
        self.show_fit()
        errors = ", ".join(f"{SENSOR_NAMES[i]} {f.mean_abs_error_pct:.1f}%"
                           for i, f in enumerate(self.session.fits))
        self.set_status(f"fitted; mean absolute error after calibration: {errors}")

    def show_fit(self) -> None:
        session = self.session
        fit = session.fits[self.sensor]
        a, b, c = fit.coefficients
        before = session.mean_abs_error_pct(self.sensor)
        lines = [f"{SENSOR_NAMES[self.sensor]}: distance_mm = {a:.1f} * raw^-{b:.3f} + {c:.2f}"
                 f"   mean abs error {before:.1f}% before, {fit.mean_abs_error_pct:.1f}% after",
                 "residuals (mm): " + "  ".join(f"{ruler:g}:{residual:+.1f}"
                                                for ruler, residual in fit.residuals_mm)]
        self.query_one("#cal-fit", Static).update("\n".join(lines))
        points = sorted((d * 10.0, sum(s[self.sensor] for s in samples) / len(samples))
                        for d, samples in session.raw.items())
        low_mm, high_mm = points[0][0], points[-1][0]
        curve = []
        for step in range(41):
            distance = low_mm + (high_mm - low_mm) * step / 40
            # invert the model: raw = ((distance - c) / a) ** (-1 / b)
            if distance - c > 1e-6 and a > 0 and b > 0:
                curve.append((distance, ((distance - c) / a) ** (-1.0 / b)))
        width = max(40, self.size.width - 2)
        plot = render_plot([("mean raw at each ruler distance", points, "bright_yellow"),
                            ("fitted model", curve, "bright_cyan")],
                           width, 12, 1.0, x_range=(low_mm, high_mm), x_unit="mm",
                           y_unit="adc", x_label="ruler distance")
        self.query_one("#cal-curve", Static).update(plot)

    @work(thread=True, group="calibration")
    def save_to_board(self) -> None:
        try:
            values = self.session.param_values()
            for name, value in values.items():
                self.source.set_param(name, value)
            self.source.save_params()
            text = f"calibration saved to the board: {len(values)} parameters, EEPROM written"
        except Exception as error:
            text = f"save to board: {error}"
        self.app.call_from_thread(self.set_status, text)

    def _file_path(self, suffix: str | None = None) -> Path:
        """The file box's path made absolute (a bare name lands in gs's current folder: the
        status line says which)."""
        path = Path(self.query_one("#cal-file", Input).value).expanduser()
        if suffix is not None:
            path = path.with_suffix(suffix)
        return path.absolute()

    def save_file(self) -> None:
        path = self._file_path()
        try:
            self.session.save(path)
        except (OSError, ValueError) as error:
            self.set_status(f"{path}: {error}")
            return
        self.set_status(f"calibration saved to {path}")

    def export_csv(self) -> None:
        path = self._file_path(".csv")
        try:
            self.session.export_csv(path)
        except OSError as error:
            self.set_status(f"{path}: {error}")
            return
        self.set_status(f"table exported to {path}")
