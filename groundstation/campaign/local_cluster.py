"""A Dask cluster of real processes on 127.0.0.1 (`dask scheduler` and N `dask worker`s on a
free port), for `gs bench campaign` and the tests: `with LocalDaskCluster(2) as cluster:
cluster.address`. Workers are single-threaded and run without a nanny, so a killed worker
stays dead; every process is ended on exit, also when starting failed."""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

START_TIMEOUT_S = 60


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _end(process: subprocess.Popen) -> None:
    if process.poll() is not None:
        return
    try:
        os.killpg(process.pid, signal.SIGTERM)
        process.wait(10)
    except ProcessLookupError:
        return
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(10)


class LocalDaskCluster:
    def __init__(self, workers: int | dict[str, dict], log_dir: str | Path | None = None) -> None:
        self.worker_envs = workers if isinstance(workers, dict) else \
            {f"w{i + 1}": dict(os.environ) for i in range(workers)}
        self.log_dir = Path(log_dir) if log_dir else None
        self.address = ""
        self.processes: dict[str, subprocess.Popen] = {}
        self._temp = None

    def _start(self, name: str, args: list[str], env=None) -> None:
        with open(self.log_dir / f"{name}.log", "w") as log:
            self.processes[name] = subprocess.Popen(
                [str(Path(sys.executable).with_name("dask")), *args], stdout=log,
                stderr=subprocess.STDOUT, env=env, start_new_session=True)

    def __enter__(self) -> "LocalDaskCluster":
        from distributed import Client

        if self.log_dir is None:
            self._temp = tempfile.TemporaryDirectory(prefix="gs-dask-")
            self.log_dir = Path(self._temp.name)
        port = free_port()
        self.address = f"tcp://127.0.0.1:{port}"
        try:
            self._start("scheduler", ["scheduler", "--host", "127.0.0.1", "--port", str(port),
                                      "--no-dashboard"])
            for name, env in self.worker_envs.items():
                self._start(name, ["worker", self.address, "--host", "127.0.0.1", "--nthreads",
                                   "1", "--no-nanny", "--no-dashboard", "--name", name,
                                   "--death-timeout", "60"], env)
            with Client(self.address, timeout=START_TIMEOUT_S) as client:
                client.wait_for_workers(len(self.worker_envs), timeout=START_TIMEOUT_S)
        except BaseException:
            self.__exit__()
            raise
        return self

    def log(self, name: str) -> str:
        return (self.log_dir / f"{name}.log").read_text()

    def __exit__(self, *exc_info) -> None:
        for process in self.processes.values():
            _end(process)
        if self._temp is not None:
            self._temp.cleanup()
            self._temp = None
