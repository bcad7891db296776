"""Where the cells run: local worker processes (`--jobs N`) or an existing Dask distributed
cluster (`--scheduler tcp://HOST:PORT`). Both take the same tasks and call the same function
(contest.run_cell), and hand each row back as it arrives, in completion order."""
from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Callable, Iterable

from groundstation.campaign.contest import run_cell, simavr_problem
from groundstation.campaign.spec import FIRMWARE_BOARDS, CampaignError

OnRow = Callable[[dict], None]
CONNECT_TIMEOUT_S = 20


def _warm_worker() -> int:
    import time

    import emulator.device.simulated_robot  # noqa: F401  (what every run imports first)
    time.sleep(0.5)                         # hold this worker so the next task starts another
    return multiprocessing.current_process().pid


class LocalExecutor:
    """N worker processes on this machine (spawned: a fresh interpreter each, like a Dask
    worker, so nothing of the submitting process leaks into a result)."""

    def __init__(self, jobs: int, own_sessions: bool = False) -> None:
        if jobs < 1:
            raise CampaignError(f"--jobs {jobs}: at least 1")
        self.jobs = jobs
        # own_sessions: each worker calls setsid(), as a `dask worker` started as a service is
        # its own session; with the kernel's autogroup scheduling a session's processes share
        # one group's CPU share when the machine is busy (gs bench campaign compares alike)
        self.own_sessions = own_sessions
        self._pool = None
        self.description = f"{jobs} local worker process{'es' if jobs > 1 else ''}"

    def check(self, board: str) -> None:
        if board in FIRMWARE_BOARDS:
            problem = simavr_problem()
            if problem:
                raise CampaignError(problem)

    def _the_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:        # kept for the next run (gs tune: one campaign per trial)
            self._pool = ProcessPoolExecutor(
                max_workers=self.jobs, mp_context=multiprocessing.get_context("spawn"),
                initializer=os.setsid if self.own_sessions else None)
        return self._pool

    def start_workers(self) -> None:
        """Start every worker process now (the bench times the runs, not the interpreters'
        start-up), each with the emulator imported."""
        pool = self._the_pool()
        for future in [pool.submit(_warm_worker) for _ in range(self.jobs)]:
            future.result()

    def run(self, tasks: Iterable[dict], on_row: OnRow) -> None:
        tasks = list(tasks)
        if not tasks:
            return
        pool = self._the_pool()
        # at most 2 tasks per worker in flight: a kill loses little and rows come in order
        pending = set()
        queue = iter(tasks)
        try:
            for task in queue:
                pending.add(pool.submit(run_cell, task))
                if len(pending) >= 2 * self.jobs:
                    break
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    on_row(future.result())
                    task = next(queue, None)
                    if task is not None:
                        pending.add(pool.submit(run_cell, task))
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class DaskExecutor:
    """Tasks submitted to the Dask scheduler at `address`; a worker that dies mid-task has its
    tasks run again on another (the scheduler's own recovery), so no row is lost."""

    def __init__(self, address: str) -> None:
        try:
            from distributed import Client
        except ImportError:
            raise CampaignError("--scheduler needs dask.distributed: pip install -e "
                                "'.[campaign]'") from None
        self.address = address
        try:
            self.client = Client(address, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as error:
            raise CampaignError(f"--scheduler {address}: cannot connect to a Dask scheduler "
                                f"there ({error})") from None
        workers = self.client.scheduler_info()["workers"]
        self.description = f"Dask scheduler {address} with {len(workers)} workers"

    def check(self, board: str) -> None:
        """The firmware boards need simavr on every worker: refuse, naming those without it."""
        if not self.client.scheduler_info()["workers"]:
            raise CampaignError(f"--scheduler {self.address}: the scheduler has no workers")
        if board not in FIRMWARE_BOARDS:
            return
        problems = self.client.run(simavr_problem)
        lacking = {worker: problem for worker, problem in problems.items() if problem}
        if lacking:
            lines = "; ".join(f"worker {worker}: {problem}" for worker, problem in lacking.items())
            raise CampaignError(f"board {board} runs the firmware under simavr on the workers, "
                                f"and {len(lacking)} of {len(problems)} lack it: {lines}")

    def run(self, tasks: Iterable[dict], on_row: OnRow) -> None:
        from distributed import as_completed

        futures = [self.client.submit(run_cell, task, key=f"campaign-cell-{task['cell_id']}",
                                      pure=False) for task in tasks]
        try:
            for future in as_completed(futures):
                on_row(future.result())
                future.release()
        finally:
            for future in futures:
                if not future.done():
                    future.cancel()

    def close(self) -> None:
        self.client.close()
