"""The campaign report: success rate and contest time per setting, the worst mazes, PNG plots
and an HTML page (report.html beside results.csv) that shows them."""
from __future__ import annotations

import html
import statistics
from dataclasses import dataclass
from pathlib import Path

WORST_MAZES = 10


@dataclass
class SettingSummary:
    setting: str
    runs: int
    successes: int
    median_contest_s: float | None     # over the successful runs
    mean_contest_s: float | None
    worst_contest_s: float | None
    median_speed_run_s: float | None

    @property
    def success_rate(self) -> float:
        return self.successes / self.runs if self.runs else 0.0


@dataclass
class MazeSummary:
    maze: str
    runs: int
    failures: int
    median_contest_s: float | None
    first_failure: str


def _median(values):
    return round(statistics.median(values), 2) if values else None


def by_setting(rows: list[dict]) -> list[SettingSummary]:
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(row["setting"], []).append(row)
    summaries = []
    for setting, group in groups.items():
        times = [r["contest_s"] for r in group if r["success"] and r["contest_s"] is not None]
        speed = [r["time_speed_run_s"] for r in group if r["success"]
                 and r["time_speed_run_s"] is not None]
        summaries.append(SettingSummary(
            setting, len(group), sum(r["success"] for r in group), _median(times),
            round(statistics.fmean(times), 2) if times else None,
            round(max(times), 2) if times else None, _median(speed)))
    return summaries


def worst_mazes(rows: list[dict], count: int = WORST_MAZES) -> list[MazeSummary]:
    """Most failures first, then the longest median contest time."""
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(row["maze"], []).append(row)
    summaries = []
    for maze, group in groups.items():
        failed = [r for r in group if not r["success"]]
        times = [r["contest_s"] for r in group if r["contest_s"] is not None]
        summaries.append(MazeSummary(maze, len(group), len(failed), _median(times),
                                     failed[0]["failures"] if failed else ""))
    summaries.sort(key=lambda m: (-m.failures, -(m.median_contest_s or 0.0), m.maze))
    return summaries[:count]


def summary_lines(rows: list[dict]) -> list[str]:
    lines = [f"{'setting':<32} {'runs':>5} {'success':>8} {'median contest s':>17} "
             f"{'median speed run s':>19}"]
    for s in by_setting(rows):
        lines.append(f"{s.setting:<32} {s.runs:>5} {s.success_rate:>7.0%} "
                     f"{_fmt(s.median_contest_s):>17} {_fmt(s.median_speed_run_s):>19}")
    lines.append("worst mazes (failures, median contest s): " + ", ".join(
        f"{m.maze} ({m.failures}/{m.runs}, {_fmt(m.median_contest_s)})"
        for m in worst_mazes(rows, 5)))
    return lines


def _fmt(value) -> str:
    return "-" if value is None else f"{value:.1f}"


def write_plots(rows: list[dict], folder: Path) -> list[Path]:
    """success_by_setting.png, contest_time_by_setting.png, contest_time_by_maze.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    summaries = by_setting(rows)
    names = [s.setting for s in summaries]
    written = []

    figure, axes = plt.subplots(figsize=(max(5, 0.6 * len(names) + 3), 3.5))
    axes.bar(range(len(names)), [100 * s.success_rate for s in summaries], color="#3a7")
    axes.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
    axes.set_ylabel("successful runs (%)")
    axes.set_ylim(0, 105)
    axes.set_title("success rate per setting")
    figure.tight_layout()
    written.append(_save(figure, folder / "success_by_setting.png", plt))

    figure, axes = plt.subplots(figsize=(max(5, 0.6 * len(names) + 3), 3.5))
    data = [[r["contest_s"] for r in rows if r["setting"] == name and r["success"]
             and r["contest_s"] is not None] for name in names]
    if any(data):
        axes.boxplot([d if d else [float("nan")] for d in data])
        axes.set_xticks(range(1, len(names) + 1), names, rotation=30, ha="right", fontsize=8)
    axes.set_ylabel("contest time (simulated s)")
    axes.set_title("whole contest time per setting (successful runs)")
    figure.tight_layout()
    written.append(_save(figure, folder / "contest_time_by_setting.png", plt))

    mazes = sorted({r["maze"] for r in rows})
    figure, axes = plt.subplots(figsize=(max(5, 0.35 * len(mazes) + 3), 3.5))
    plotted = False
    for name in names:
        points = [(mazes.index(r["maze"]), r["contest_s"]) for r in rows
                  if r["setting"] == name and r["contest_s"] is not None]
        if points:
            axes.plot([p[0] for p in points], [p[1] for p in points], "o", ms=4, label=name,
                      alpha=0.7)
            plotted = True
    failed = [(mazes.index(r["maze"]), 0) for r in rows if not r["success"]]
    if failed:
        axes.plot([p[0] for p in failed], [p[1] for p in failed], "rx", label="failed")
        plotted = True
    axes.set_xticks(range(len(mazes)), mazes, rotation=60, ha="right", fontsize=7)
    axes.set_ylabel("contest time (simulated s)")
    axes.set_title("contest time per maze")
    if plotted:
        axes.legend(fontsize=7)
    figure.tight_layout()
    written.append(_save(figure, folder / "contest_time_by_maze.png", plt))
    return written


def _save(figure, path: Path, plt) -> Path:
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


def write_html(rows: list[dict], folder: Path, title: str, plots: list[Path],
               note: str = "") -> Path:
    e = html.escape
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{e(title)}</title>",
             "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
             "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}"
             "td:first-child,th:first-child{text-align:left}.bad{color:#b00}</style></head><body>",
             f"<h1>{e(title)}</h1>", f"<p>{len(rows)} runs, "
             f"{sum(r['success'] for r in rows)} successful. {e(note)}</p>",
             "<h2>Per setting</h2><table><tr><th>setting</th><th>runs</th><th>success</th>"
             "<th>median contest s</th><th>mean contest s</th><th>worst contest s</th>"
             "<th>median speed run s</th></tr>"]
    for s in by_setting(rows):
        parts.append(f"<tr><td>{e(s.setting)}</td><td>{s.runs}</td><td>{s.success_rate:.0%}</td>"
                     f"<td>{_fmt(s.median_contest_s)}</td><td>{_fmt(s.mean_contest_s)}</td>"
                     f"<td>{_fmt(s.worst_contest_s)}</td><td>{_fmt(s.median_speed_run_s)}</td>"
                     "</tr>")
    parts.append("</table><h2>Worst mazes</h2><table><tr><th>maze</th><th>runs</th>"
                 "<th>failures</th><th>median contest s</th><th>first failure</th></tr>")
    for m in worst_mazes(rows):
        parts.append(f"<tr><td>{e(m.maze)}</td><td>{m.runs}</td>"
                     f"<td class='{'bad' if m.failures else ''}'>{m.failures}</td>"
                     f"<td>{_fmt(m.median_contest_s)}</td><td>{e(m.first_failure)}</td></tr>")
    parts.append("</table><h2>Plots</h2>")
    for plot in plots:
        parts.append(f"<p><img src='{e(plot.name)}' alt='{e(plot.stem)}'></p>")
    parts.append("<p>Every run: <a href='results.csv'>results.csv</a></p></body></html>")
    path = folder / "report.html"
    path.write_text("\n".join(parts))
    return path


def write_report(rows: list[dict], folder: Path, title: str) -> Path:
    try:
        plots = write_plots(rows, folder)
        note = ""
    except ImportError:
        plots, note = [], "(no plots: matplotlib is not installed; pip install -e '.[campaign]')"
    return write_html(rows, folder, title, plots, note)
