"""Write a run folder atomically: everything goes to a temporary sibling, renamed at the end."""

from __future__ import annotations

import contextlib
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def atomic_directory(target: Path) -> Iterator[Path]:
    """Yield a scratch folder; on success it replaces ``target``, on error it is removed."""
    target = Path(target).absolute()
    created = [p for p in [target.parent, *target.parent.parents] if not p.exists()]
    target.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        yield scratch
    except BaseException:
        shutil.rmtree(scratch, ignore_errors=True)
        for p in created:  # innermost first: leave no empty folders we made
            with contextlib.suppress(OSError):
                p.rmdir()
        raise
    if target.exists():
        shutil.rmtree(target)
    scratch.rename(target)
