"""Output files written whole or not at all.

Every file hexadyn writes (CSV tables, figures, reports) is first written to a temporary
file in the target's folder and then renamed over the target (:func:`os.replace`, atomic on
one file system). A failure part-way (a full disk, an interrupted run, an exception while
drawing) leaves the previous file, or none, never a truncated one, and two processes writing
the same path leave one whole file (the last to finish), never interleaved rows.

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> with atomic_open(folder / "a.csv") as fh:
...     _ = fh.write("t,x\\n0,1\\n")
>>> (folder / "a.csv").read_text()
't,x\\n0,1\\n'
>>> sorted(p.name for p in folder.iterdir())   # no temporary file left behind
['a.csv']
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from hexadyn.errors import ConfigError


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _unlink(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; renamed onto ``path`` on success.

    The temporary name keeps the target's suffix (``.name.XXXX.part.png``), so writers
    that pick the format from the suffix (matplotlib's ``savefig``) work unchanged. On an
    exception the temporary file is removed and the target is left as it was.

    Parameters
    ----------
    path : str or Path
        The file to produce; its folder must exist.

    Yields
    ------
    Path
        The temporary file to write (it exists, empty).

    Raises
    ------
    ConfigError
        The temporary file cannot be created or renamed (the message names ``path``).
    """
    target = Path(path)
    folder = target.parent
    try:
        fd, tmp = tempfile.mkstemp(
            dir=folder, prefix=f".{target.name}.", suffix=f".part{target.suffix}"
        )
    except OSError as exc:
        raise ConfigError(f"cannot write {str(target)!r}: {exc.strerror or exc}") from exc
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, target)
    except OSError as exc:
        _unlink(tmp)
        raise ConfigError(f"cannot write {str(target)!r}: {exc.strerror or exc}") from exc
    except BaseException:
        _unlink(tmp)
        raise


@contextmanager
def atomic_open(path: str | Path, mode: str = "w", **kwargs: Any) -> Iterator[IO]:
    """``open(path, mode)`` through :func:`atomic_path`: the file appears when the block
    ends without an exception. Text modes default to UTF-8 and ``newline=""`` (CSV)."""
    if "b" not in mode:
        kwargs.setdefault("encoding", "utf-8")
        kwargs.setdefault("newline", "")
    with atomic_path(path) as tmp:
        try:
            with open(tmp, mode, **kwargs) as fh:
                yield fh
        except OSError as exc:
            raise ConfigError(f"cannot write {str(path)!r}: {exc.strerror or exc}") from exc


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns ``Path(path)``."""
    with atomic_open(path, newline=None) as fh:
        fh.write(text)
    return Path(path)


__all__ = ["atomic_open", "atomic_path", "write_text"]
