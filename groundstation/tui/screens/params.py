"""The parameter editor: every board parameter with value, range and unit, edited in place.

A value is checked against the parameter's range before it is sent, then read back from the
board; the board's answer (or the reason it refused) is shown. Buttons save to EEPROM, restore
the defaults, and save to or load from a JSON file.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from textual import work
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.widgets import Button, DataTable, Input, Label

from protocol.schema import PARAMS

PARAM_TYPES = ("U8", "U16", "I16", "F32")


def check_value(meta, text: str) -> float:
    """Parse and range-check a value typed for a parameter; ValueError says what is wrong."""
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{meta.name}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"{meta.name}: {text!r} is not a finite number")
    if not meta.min <= value <= meta.max:
        raise ValueError(f"{meta.name}: {value:g} is outside {meta.min:g}..{meta.max:g}"
                         f"{' ' + meta.unit if meta.unit else ''}")
    kind = PARAM_TYPES[meta.type] if isinstance(meta.type, int) else meta.type
    if kind != "F32" and value != round(value):
        raise ValueError(f"{meta.name}: {value:g} must be a whole number ({kind})")
    return value


def format_value(value: float, kind) -> str:
    kind = PARAM_TYPES[kind] if isinstance(kind, int) else kind
    return f"{value:.0f}" if kind != "F32" else f"{value:.6g}"


class ParamsPane(Vertical):
    DEFAULT_CSS = """
    ParamsPane DataTable { height: 1fr; }
    ParamsPane #param-edit { height: 3; }
    ParamsPane #param-edit Input { width: 1fr; }
    ParamsPane #param-buttons { height: 3; }
    ParamsPane #param-status { height: 1; }
    """

    def __init__(self, source, view, **kwargs) -> None:
        super().__init__(**kwargs)
        self.source = source
        self.view = view
        self.selected: str | None = None

    def compose(self) -> ComposeResult:
        table = DataTable(id="param-table", cursor_type="row", zebra_stripes=True)
        table.add_columns("name", "value", "min", "max", "unit", "default")
        yield table
        with Horizontal(id="param-edit"):
            yield Label("value ", id="param-name")
            yield Input(placeholder="select a row, type a value, Enter", id="param-input")
        with Horizontal(id="param-buttons"):
            yield Button("Read all", id="param-read")
            yield Button("Save to EEPROM", id="param-save")
            yield Button("Reset defaults", id="param-reset")
            yield Input(value="params.json", id="param-file")
            yield Button("Save file", id="param-save-file")
            yield Button("Load file", id="param-load-file")
        yield Label("", id="param-status")

    def on_mount(self) -> None:
        self.fill_table()

    def metadata(self) -> dict:
        """name -> PARAM_VALUE from the board, or the schema's Param before the first read."""
        if self.view.params:
            return {m.name: m for m in sorted(self.view.params.values(), key=lambda m: m.index)}
        return {p.name: p for p in PARAMS}

    def fill_table(self) -> None:
        table = self.query_one("#param-table", DataTable)
        table.clear()
        for name, meta in self.metadata().items():
            value = getattr(meta, "value", None)
            shown = format_value(value, meta.type) if value is not None else "?"
            table.add_row(name, shown, f"{meta.min:g}", f"{meta.max:g}", meta.unit,
                          f"{meta.default:g}", key=name)

    def set_status(self, text: str) -> None:
        self.query_one("#param-status", Label).update(text)

    def on_data_table_row_highlighted(self, event: DataTable.RowHighlighted) -> None:
        if event.row_key is not None:
            self.selected = event.row_key.value
            self.query_one("#param-name", Label).update(f"{self.selected} ")

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        self.selected = event.row_key.value
        self.query_one("#param-name", Label).update(f"{self.selected} ")
        self.query_one("#param-input", Input).focus()

    def on_input_submitted(self, event: Input.Submitted) -> None:
        if event.input.id != "param-input" or self.selected is None:
            return
        meta = self.metadata()[self.selected]
        try:
            value = check_value(meta, event.value)
        except ValueError as error:
            self.set_status(f"not sent: {error}")
            return
        self.set_status(f"{self.selected}: sending {value:g} ...")
        self.send_value(self.selected, value)

    @work(thread=True, group="params")
    def send_value(self, name: str, value: float) -> None:
        try:
            read_back = self.source.set_param(name, value)
            text = f"{name} = {read_back:g} (read back from the board)"
        except Exception as error:
            text = f"{name}: {error}"
        self.app.call_from_thread(self._after_change, text)

    def _after_change(self, text: str) -> None:
        self.set_status(text)
        self.fill_table()

    def on_button_pressed(self, event: Button.Pressed) -> None:
        handlers = {"param-read": self.read_all, "param-save": self.save_eeprom,
                    "param-reset": self.reset_defaults, "param-save-file": self.save_file,
                    "param-load-file": self.load_file}
        handler = handlers.get(event.button.id)
        if handler is not None:
            handler()

    @work(thread=True, group="params")
    def read_all(self) -> None:
        try:
            values = self.source.list_params()
            text = f"read {len(values)} parameters"
        except Exception as error:
            text = f"read: {error}"
        self.app.call_from_thread(self._after_change, text)

    @work(thread=True, group="params")
    def save_eeprom(self) -> None:
        try:
            self.source.save_params()
            text = "saved to EEPROM"
        except Exception as error:
            text = f"save: {error}"
        self.app.call_from_thread(self.set_status, text)

    @work(thread=True, group="params")
    def reset_defaults(self) -> None:
        try:
            self.source.reset_params()
            self.source.list_params()
            text = "defaults restored (not yet saved to EEPROM)"
        except Exception as error:
            text = f"reset: {error}"
        self.app.call_from_thread(self._after_change, text)

    def save_file(self) -> None:
        path = Path(self.query_one("#param-file", Input).value)
        values = {m.name: m.value for m in self.view.params.values()}
        if not values:
            self.set_status("nothing to save: read the parameters first")
            return
        try:
            path.write_text(json.dumps(values, indent=1) + "\n")
        except OSError as error:
            self.set_status(f"{path}: {error}")
            return
        self.set_status(f"saved {len(values)} parameters to {path}")

    def load_file(self) -> None:
        path = Path(self.query_one("#param-file", Input).value)
        try:
            values = json.loads(path.read_text())
            if not isinstance(values, dict):
                raise ValueError("expected an object of name: value")
        except (OSError, ValueError) as error:
            self.set_status(f"{path}: {error}")
            return
        metadata = self.metadata()
        problems, checked = [], {}
        for name, value in values.items():
            if name not in metadata:
                problems.append(f"unknown parameter {name!r}")
                continue
            try:
                checked[name] = check_value(metadata[name], str(value))
            except ValueError as error:
                problems.append(str(error))
        if problems:
            self.set_status(f"{path}: not loaded: " + "; ".join(problems[:3]))
            return
        self.set_status(f"{path}: sending {len(checked)} parameters ...")
        self.send_many(checked)

    @work(thread=True, group="params")
    def send_many(self, values: dict) -> None:
        failures = []
        for name, value in values.items():
            try:
                self.source.set_param(name, value)
            except Exception as error:
                failures.append(f"{name}: {error}")
        text = (f"loaded {len(values) - len(failures)} of {len(values)}"
                + (": " + "; ".join(failures[:3]) if failures else " (read back)"))
        self.app.call_from_thread(self._after_change, text)
