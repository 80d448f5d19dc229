"""Worker processes that end with the process that started them.

A pool's workers (spawned, as everywhere in tailwalker: Exudyn and MuJoCo hold native state that
must not be forked) each hold both ends of the pool's task queue, so a parent that is killed
(SIGTERM, SIGKILL, a session that ends) leaves them waiting on it forever, orphaned, each holding
its memory. Each worker here watches its parent's sentinel in a daemon thread and exits as soon as
the parent is gone; a trial it was running is lost with the parent that wanted it.
"""
from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import threading
from multiprocessing.connection import wait


def _exit_with_parent() -> None:
    parent = multiprocessing.parent_process()
    if parent is None:  # not a child process: nothing to watch
        return

    def watch() -> None:
        wait([parent.sentinel])
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def worker_pool(workers: int) -> cf.ProcessPoolExecutor:
    """A process pool of ``workers`` spawned processes, each of which exits when this process ends."""
    return cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=_exit_with_parent)
