"""Fast DDS shared-memory files left in /dev/shm by processes that exited without the middleware's teardown.

A node that is killed, or ends by ``os._exit`` after a signal (nodes/base.py), leaves its
shared-memory segment and its ports behind. Fast DDS reuses a port of the same number later
(the same ROS domain and participant index) and decides from those files whether its owner
lives; stale files are what its known start-up and delivery faults after a crash involve, and
they pile up, about 20 files per interrupted run. The rule is `fastdds shm clean`'s: a segment
or port is dead when no process holds a lock on its ``_el`` file. Files younger than
``MIN_AGE_S`` are left alone: a participant starting now creates its lock file a moment before
it locks it.
"""
from __future__ import annotations

import fcntl
import re
import time
from pathlib import Path

__all__ = ["SHM_DIR", "MIN_AGE_S", "remove_dead_files"]

SHM_DIR = Path("/dev/shm")

#: a lock file younger than this [s] may belong to a participant being created: not judged
MIN_AGE_S = 10.0

#: the lock file of a participant's segment (fastdds_<16 hex>_el) or of a port (fastdds_port<N>_el)
_LOCK = re.compile(r"^fastdds_(?:[0-9a-f]{16}|port\d{1,5})_el$")


def _held(lock: Path) -> bool:
    """Whether a living process holds a lock on ``lock`` (its owner keeps a shared lock while it lives)."""
    try:
        with open(lock, "ab") as fh:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return False
    except OSError:
        return True


def remove_dead_files(directory: Path = SHM_DIR, now: float | None = None) -> int:
    """Remove the segments and ports of ``directory`` whose owner has exited; returns how many."""
    now = time.time() if now is None else now
    try:
        names = [p for p in directory.iterdir() if _LOCK.match(p.name)]
    except OSError:             # no /dev/shm here: nothing to clean
        return 0
    removed = 0
    for lock in names:
        try:
            young = now - lock.stat().st_mtime < MIN_AGE_S
        except OSError:         # removed meanwhile
            continue
        if young or _held(lock):
            continue
        data = lock.with_name(lock.name[:-len("_el")])
        for path in (data, lock, directory / f"sem.{data.name}_mutex"):
            path.unlink(missing_ok=True)
        removed += 1
    return removed
