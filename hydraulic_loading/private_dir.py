"""The user's private run directory: domain locks and operator channels live there."""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from pathlib import Path


class PrivateDirectoryError(RuntimeError):
    """The run directory exists but is not this user's alone; the message says what to do."""


def private_directory() -> Path:
    """``/dev/shm/hydraulic_loading-UID`` (where Fast DDS keeps its own shared memory, so a run with another TMPDIR
    still sees the same locks), else in the temp directory: created 0700, owned by us, not a link."""
    base = Path("/dev/shm") if os.access("/dev/shm", os.W_OK) else Path(tempfile.gettempdir())
    path = base / f"hydraulic_loading-{os.getuid()}"
    with contextlib.suppress(FileExistsError):
        os.mkdir(path, 0o700)
    st = os.lstat(path)
    if not stat.S_ISDIR(st.st_mode) or st.st_uid != os.getuid() or st.st_mode & 0o077:
        raise PrivateDirectoryError(f"{path} is not a private directory of this user (a link, another owner, or open "
                                    "to others): remove it, or set TMPDIR to a directory of your own")
    return path
