"""Run reports: a recording or an experiment as PNG figures and a short text summary.

`trace_from_recording(path)` (from_recording.py) and `trace_from_move(result)` (from_experiment.py)
give a `RunTrace` (trace.py); `write_run_figures` (figures.py) draws it and `summarize_trace`
(summary.py) describes it. `gs report` and `gs experiment control --plot` use them.
"""
