"""The one rule for the files the command line writes (``frsmc run``, ``frsmc sweep``,
``frsmc reproduce``): every output path is checked before anything is computed or written,
an existing file is replaced only with ``force``, and a file is always created new, never
written through a link planted at its path."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO, Any

from .errors import ConfigError

__all__ = [
    "refuse_existing",
    "new_file",
    "write_bytes",
    "write_text",
    "figure_bytes",
    "write_files",
]


def refuse_existing(paths: Sequence[Path], force: bool) -> None:
    """Refuse, before any work, to replace files that exist (or links) unless ``force``.

    Parameters
    ----------
    paths : sequence of Path
        Every file the command is about to write.
    force : bool
        Replace them (``--force``).

    Raises
    ------
    ConfigError
        One of them exists (field ``out``).
    """
    if force:
        return
    there = [p for p in paths if p.exists() or p.is_symlink()]
    if there:
        raise ConfigError(
            f"out: {there[0]} already exists ({len(there)} of the output files do); "
            "give --force to replace them",
            field="out",
        )


@contextlib.contextmanager
def new_file(path: Path, *, binary: bool = False, force: bool = False) -> Iterator[IO[Any]]:
    """Create ``path`` as a new file and yield it open for writing.

    A link in the way (or, with ``force``, any file) is removed first, and the file is opened
    with ``O_EXCL | O_NOFOLLOW``, so the write cannot land anywhere else: a link planted
    between the check and the write makes the open fail rather than follow it.

    Parameters
    ----------
    path : Path
        The file.
    binary : bool
        Open it for bytes (text, UTF-8, otherwise).
    force : bool
        Replace a file that exists.

    Yields
    ------
    file object
    """
    path = Path(path)
    if path.is_symlink() or (force and path.is_file()):
        if not force:
            refuse_existing([path], force)
        path.unlink()
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
    flags |= getattr(os, "O_BINARY", 0)
    fd = os.open(path, flags, 0o666)
    fh: IO[Any] = (
        os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8", newline="")
    )
    with fh:
        yield fh


def write_bytes(path: Path, data: bytes, force: bool) -> Path:
    """``data`` into a new file (:func:`new_file`).

    Parameters
    ----------
    path : Path
        The file.
    data : bytes
        Its contents.
    force : bool
        Replace a file that exists.

    Returns
    -------
    Path
    """
    with new_file(path, binary=True, force=force) as fh:
        fh.write(data)
    return path


def write_text(path: Path, text: str, force: bool) -> Path:
    """``text`` into a new UTF-8 file (:func:`new_file`).

    Parameters
    ----------
    path : Path
        The file.
    text : str
        Its contents.
    force : bool
        Replace a file that exists.

    Returns
    -------
    Path
    """
    return write_bytes(path, text.encode("utf-8"), force)


def figure_bytes(fig: Any, fmt: str, dpi: int) -> bytes:
    """``fig`` drawn into memory: drawing is where a bad label fails (mathtext), so a
    command draws every figure before it writes its first file.

    Parameters
    ----------
    fig : matplotlib Figure
        The figure.
    fmt : str
        ``"png"`` or ``"pdf"``.
    dpi : int
        Resolution.

    Returns
    -------
    bytes
        The file's contents.
    """
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi)
    return buf.getvalue()


def write_files(contents: Sequence[tuple[Path, bytes | str]], force: bool) -> list[Path]:
    """Write files whose contents are all known: nothing is written unless every one of
    them could be produced, so a failure leaves no half-written output folder.

    Parameters
    ----------
    contents : sequence of (Path, bytes or str)
        Each file and what goes in it (text as UTF-8).
    force : bool
        Replace files that exist.

    Returns
    -------
    list of Path
        The files written, in order.
    """
    paths = [Path(p) for p, _ in contents]
    refuse_existing(paths, force)
    for path in {p.parent for p in paths}:
        path.mkdir(parents=True, exist_ok=True)
    for path, data in contents:
        write_bytes(path, data.encode("utf-8") if isinstance(data, str) else data, force)
    return paths
