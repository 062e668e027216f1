"""A Dask cluster of separate processes, started the way a user starts one (``dask scheduler``,
``dask worker``, each its own process, in a directory of its own), with workers that can be
killed and started while a sweep runs (``tcipc-sweep-cluster-demo``, ``tests/test_cluster.py``).
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from distributed import Client
    from typing_extensions import Self


def dask_command() -> list[str]:
    """``dask`` of this interpreter's environment."""
    return [sys.executable, "-m", "dask"]


class ProcessCluster:
    """A scheduler and workers as child processes, logs in ``directory``; :meth:`close` (or the
    end of a ``with`` block) ends every process it started, whatever happened."""

    def __init__(self, directory: Path, dask: Sequence[str] | None = None, env: dict[str, str] | None = None) -> None:
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.dask = list(dask or dask_command())
        self.env = env
        self.procs: dict[str, subprocess.Popen[bytes]] = {}
        self.address: str | None = None

    def popen(self, name: str, cmd: Sequence[str], **kwargs: Any) -> subprocess.Popen[bytes]:
        """Starts ``cmd`` in the cluster's directory (output to ``name.log``), ended by :meth:`close`."""
        kwargs.setdefault("env", self.env)
        with open(self.dir / f"{name}.log", "wb") as log:
            proc = subprocess.Popen(list(cmd), cwd=self.dir, stdout=log, stderr=subprocess.STDOUT, **kwargs)
        self.procs[name] = proc
        return proc

    def start_scheduler(self, timeout: float = 60.0) -> str:
        """Starts ``dask scheduler`` on a free local port; returns its address."""
        file = self.dir / "scheduler.json"
        proc = self.popen("scheduler", [*self.dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                        "--no-dashboard", "--scheduler-file", str(file)])
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if proc.poll() is not None:
                raise RuntimeError(f"dask scheduler exited with {proc.returncode}: {self.log('scheduler')}")
            try:
                self.address = json.loads(file.read_text())["address"]
                return self.address
            except (OSError, ValueError, KeyError):
                time.sleep(0.1)
        raise TimeoutError(f"dask scheduler did not start in {timeout} s: {self.log('scheduler')}")

    def start_worker(self, name: str) -> subprocess.Popen[bytes]:
        """Starts ``dask worker`` (one thread: the step loop holds the GIL; no nanny, so that
        killing the process loses the worker, as a lost machine does)."""
        assert self.address is not None, "start_scheduler() first"
        return self.popen(name, [*self.dask, "worker", self.address, "--name", name, "--nthreads", "1",
                                 "--no-nanny", "--local-directory", str(self.dir / f"{name}-space")])

    def kill(self, name: str) -> None:
        """SIGKILL: no goodbye to the scheduler, its tasks and data lost."""
        proc = self.procs[name]
        proc.send_signal(signal.SIGKILL)
        proc.wait()

    def log(self, name: str) -> str:
        path = self.dir / f"{name}.log"
        return path.read_text(errors="replace")[-2000:] if path.exists() else ""

    def close(self) -> None:
        for proc in self.procs.values():
            if proc.poll() is None:
                proc.terminate()
        for proc in self.procs.values():
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def workers_by_name(client: Client) -> dict[str, str]:
    """Worker name -> address, as the scheduler knows them."""
    info = client.scheduler_info(n_workers=-1)["workers"]
    return {w["name"]: addr for addr, w in info.items()}
