"""A banner across the top for what must not be missed: the link is lost, or the emergency stop
is latched (issue 20, defect 8: "link LOST" in the telemetry panel alone was easy to miss)."""
from __future__ import annotations

from textual.widgets import Static


class AlertBanner(Static):
    DEFAULT_CSS = """
    AlertBanner { display: none; height: auto; padding: 0 1; text-style: bold;
                  background: $error; color: $text; }
    AlertBanner.shown { display: block; }
    """

    def show(self, text: str | None) -> None:
        """Show `text`, or hide the banner when it is None."""
        self.set_class(text is not None, "shown")
        self.update(text or "")
        self.shown_text = text


def alert_text(link_state: str, estop_latched: bool) -> str | None:
    """What the banner says for this link state and latch, None when all is well."""
    alerts = []
    if link_state == "LOST":
        alerts.append("LINK LOST: no frames from the board. Commands will not arrive; a board "
                      "in HIL mode stops its motors (failsafe). Check the cable.")
    elif link_state in ("DISCONNECTED", "OPENING"):
        alerts.append(f"LINK {link_state}: not connected to a board.")
    if estop_latched:
        alerts.append("EMERGENCY STOP latched: the motors are braked. Press s to clear it.")
    return "  ".join(alerts) if alerts else None
