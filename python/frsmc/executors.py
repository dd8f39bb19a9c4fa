"""Where batches run: in-process threads, any ``concurrent.futures`` executor, or Dask.

:func:`frsmc.simulate_batch` and :func:`frsmc.monte_carlo` take ``executor=``:

- ``None``: the runs go to the Rust core in this process, across threads (the GIL released).
- any :class:`concurrent.futures.Executor`: a :class:`~concurrent.futures.ProcessPoolExecutor`,
  a Dask ``Client.get_executor()``, ... Work is shipped in chunks of many runs.
- a ``dask.distributed.Client``: used through its executor interface.

Dask (``pip install 'frsmc[dask]'``) is imported only when a Dask object is used or a cluster
is started here (:func:`local_cluster`, :func:`connect`); without it those raise
:class:`MissingDaskError`. See ``docs/distributed.md``.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from collections.abc import Iterator
from concurrent.futures import Executor
from typing import Any

from .errors import ConfigError

__all__ = ["MissingDaskError", "require_dask", "as_executor", "slots", "local_cluster", "connect"]

_EXTRA_HINT = "install it with: pip install 'frsmc[dask]'"


class MissingDaskError(ImportError):
    """Dask distributed is needed for this and is not installed (the ``dask`` extra).

    Parameters
    ----------
    what : str
        What needed it (``"--dask-local"``, ``"executor=Client"``).
    """

    def __init__(self, what: str) -> None:
        super().__init__(
            f"{what} needs dask.distributed, which is not installed; {_EXTRA_HINT}",
            name="distributed",
        )
        self.what = what

    def __reduce__(self) -> tuple[Any, ...]:
        # args holds the whole message; the constructor takes only what needed Dask
        return (type(self), (self.what,))


def require_dask(what: str) -> Any:
    """Import and return the ``distributed`` module.

    Parameters
    ----------
    what : str
        What needs it, for the message.

    Returns
    -------
    module
        ``distributed``.

    Raises
    ------
    MissingDaskError
        Dask distributed is not installed.
    """
    try:
        import distributed
    except ImportError as exc:
        raise MissingDaskError(what) from exc
    return distributed


def _is_dask_client(obj: Any) -> bool:
    # Checked without importing Dask: a Client can only exist if distributed is imported.
    mod = sys.modules.get("distributed")
    return mod is not None and isinstance(obj, mod.Client)


def as_executor(executor: Any) -> Executor | None:
    """The :class:`concurrent.futures.Executor` behind an ``executor=`` argument.

    Parameters
    ----------
    executor : None, Executor or dask.distributed.Client
        What the caller passed.

    Returns
    -------
    Executor or None
        None for in-process threads; a Dask client becomes ``client.get_executor(pure=False)``
        (each chunk is a distinct task; Dask reschedules the chunk of a lost worker).

    Raises
    ------
    ConfigError
        ``executor`` is none of those.
    """
    if executor is None or isinstance(executor, Executor):
        return executor
    if _is_dask_client(executor):
        return executor.get_executor(pure=False)  # type: ignore[no-any-return]
    raise ConfigError(
        "executor: expected None (threads in this process), a concurrent.futures.Executor "
        f"or a dask.distributed.Client, got {type(executor).__name__}",
        field="executor",
    )


def slots(executor: Executor | None, workers: int | None) -> int:
    """How many chunks the executor runs at once (its worker processes or Dask threads).

    Parameters
    ----------
    executor : Executor or None
        As returned by :func:`as_executor`.
    workers : int or None
        Threads per chunk (in-process: the thread count).

    Returns
    -------
    int
        At least 1.
    """
    if executor is None:
        return workers or os.cpu_count() or 1
    client = getattr(executor, "_client", None)
    if client is not None and _is_dask_client(client):
        try:
            return max(1, sum(client.nthreads().values()))
        except Exception:  # noqa: BLE001 - a scheduler that cannot say: assume one machine
            return os.cpu_count() or 1
    n = getattr(executor, "_max_workers", None)
    return int(n) if isinstance(n, int) and n > 0 else (os.cpu_count() or 1)


@contextlib.contextmanager
def local_cluster(
    n_workers: int, *, threads_per_worker: int = 1, log_level: int = logging.WARNING
) -> Iterator[Any]:
    """A Dask ``LocalCluster`` of ``n_workers`` processes and a client to it, closed on exit.

    Parameters
    ----------
    n_workers : int
        Worker processes.
    threads_per_worker : int
        Threads of each (1: one chunk per process at a time, one core each).
    log_level : int
        The level below which Dask's own log lines (scheduler, nannies, workers) are not
        shown (its ``silence_logs``); ``frsmc sweep`` passes ``logging.CRITICAL``, since it
        reports failed runs itself and a worker closed by Ctrl-C logs its cancelled tasks.

    Yields
    ------
    dask.distributed.Client

    Raises
    ------
    MissingDaskError
        Dask distributed is not installed.
    ConfigError
        ``n_workers`` or ``threads_per_worker`` is not a whole number >= 1.
    """
    for name, v in (("n_workers", n_workers), ("threads_per_worker", threads_per_worker)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ConfigError(f"{name}: expected a whole number >= 1, got {v!r}", field=name)
    distributed = require_dask("a local Dask cluster")
    # The scheduler's HTTP server (the dashboard, with bokeh) and its TCP port on free ports:
    # the defaults (8787, 8786) collide, with a warning, with any other cluster on the machine.
    with (
        distributed.LocalCluster(
            n_workers=n_workers,
            threads_per_worker=threads_per_worker,
            processes=True,
            dashboard_address=":0",
            scheduler_port=0,
            silence_logs=log_level,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        try:
            yield client
        except KeyboardInterrupt:
            # Closing a cluster whose work was just cancelled: Dask and tornado log the
            # cancelled callbacks as errors with tracebacks. The user asked to stop and is
            # told so once by the caller; nothing else is news.
            for name in ("distributed", "tornado", "asyncio"):
                logging.getLogger(name).setLevel(logging.CRITICAL)
            raise


@contextlib.contextmanager
def connect(address: str) -> Iterator[Any]:
    """A client to a running Dask scheduler, closed on exit (the cluster keeps running).

    Parameters
    ----------
    address : str
        The scheduler's address, e.g. ``"tcp://10.0.0.5:8786"``.

    Yields
    ------
    dask.distributed.Client

    Raises
    ------
    MissingDaskError
        Dask distributed is not installed.
    """
    distributed = require_dask("a Dask scheduler address")
    with distributed.Client(address) as client:
        yield client
