"""A campaign from its file to its results and report: the cells not yet in the results file
run on the executor, each row is appended as it arrives, then the report is written."""
from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from groundstation.campaign.matrix import build_tasks
from groundstation.campaign.progress import Progress
from groundstation.campaign.results import RESULTS_FILE, ResultsWriter, read_rows
from groundstation.campaign.spec import CampaignSpec


@dataclass
class CampaignRun:
    spec: CampaignSpec
    output: Path
    total: int
    skipped: int            # cells already in the results file
    ran: int
    rows: list[dict]        # the current cells' rows, in matrix order

    @property
    def results_path(self) -> Path:
        return self.output / RESULTS_FILE


def current_rows(tasks: list[dict], path: Path) -> list[dict]:
    """The rows of these cells in the results file, in matrix order (first row of a cell)."""
    by_id: dict[str, dict] = {}
    for row in read_rows(path):
        by_id.setdefault(row["cell_id"], row)
    return [by_id[task["cell_id"]] for task in tasks if task["cell_id"] in by_id]


def run_campaign(spec: CampaignSpec, executor, output: Path | None = None,
                 progress: bool = True, tasks: list[dict] | None = None) -> CampaignRun:
    output = Path(output) if output is not None else spec.output
    output.mkdir(parents=True, exist_ok=True)
    if spec.path.exists() and spec.path.resolve() != (output / "campaign.toml").resolve():
        shutil.copyfile(spec.path, output / "campaign.toml")
    tasks = build_tasks(spec) if tasks is None else tasks
    path = output / RESULTS_FILE
    done = {row["cell_id"] for row in current_rows(tasks, path)}
    todo = [task for task in tasks if task["cell_id"] not in done]
    if todo:
        executor.check(spec.board)
    bar = Progress(len(tasks), len(tasks) - len(todo), enabled=progress)
    with ResultsWriter(path) as writer:
        def on_row(row: dict) -> None:
            writer.append(row)
            bar.update(row)
        try:
            executor.run(todo, on_row)
        finally:
            bar.close()
    return CampaignRun(spec, output, len(tasks), len(tasks) - len(todo), len(todo),
                       current_rows(tasks, path))
