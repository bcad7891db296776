"""Experiments on the emulated robot with full physics (docs/EXPERIMENTS.md).

`moves.py` drives single moves (forward N cells, 90-degree turns) with the controller's own motion
code and measures them against the physics' true pose; `control.py` is `gs experiment control`,
the paper's control claims measured and printed beside the paper's figures.
"""
