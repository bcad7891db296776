"""One widget per module; each renders from a `RobotView` (groundstation/tui/model.py)."""
