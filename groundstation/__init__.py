"""The ground station: serial link, board client, CLI, Textual TUI, recorder, HIL loop."""
__version__ = "0.1.0"
