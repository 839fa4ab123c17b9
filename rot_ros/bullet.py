"""PyBullet without the text it prints on stdout and stderr (it would corrupt --json).

PyBullet's C code prints a banner on import, ``argv[0]=`` on connect and a report of
merged links on ``loadURDF``. Import ``pybullet`` and ``BulletClient`` from here, and wrap
chatty calls in :func:`quiet`.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator

# C stdio buffers what PyBullet prints; it must be flushed while fd 1 is still redirected.
_LIBC = ctypes.CDLL(None)


@contextlib.contextmanager
def quiet() -> Iterator[None]:
    """Send what C code writes to stdout and stderr to /dev/null meanwhile."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = (os.dup(1), os.dup(2))
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            os.dup2(devnull.fileno(), 2)
            yield
    finally:
        _LIBC.fflush(None)
        for fd, copy in zip((1, 2), saved, strict=True):
            os.dup2(copy, fd)
            os.close(copy)


with quiet():
    import pybullet
    from pybullet_utils.bullet_client import BulletClient

__all__ = ["BulletClient", "pybullet", "quiet"]
