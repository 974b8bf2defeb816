"""Safe output: atomic writes, output folders that are never someone else's, umask-true modes.

An interrupted run never leaves a half-written file or report folder behind; the previous good
output stays in place until the new one is complete. A folder is only replaced when it is a
previous tracksusp output (it holds :data:`MARKER`) or the caller forces it; files and folders
get the modes the user's umask gives (``tempfile`` alone would leave them 0600/0700).
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from tracksusp.errors import DesignError

__all__ = [
    "MARKER",
    "atomic_write_text",
    "atomic_write_bytes",
    "atomic_path",
    "atomic_directory",
    "check_output_folder",
    "safe_folder_name",
]

#: File written into every output folder tracksusp builds; a folder holding it may be replaced.
MARKER = ".tracksusp-output"

_SAFE = re.compile(r"[^A-Za-z0-9_+-]+")


def safe_folder_name(name: str) -> str:
    """A single, harmless path component made from ``name`` (a design or vehicle name).

    Every run of characters other than letters, digits, ``_``, ``+`` and ``-`` becomes ``_``,
    so ``/`` and ``..`` can never take an output out of its parent folder.

    Examples
    --------
    >>> safe_folder_name("../../etc")
    '_etc'
    >>> safe_folder_name("M113 A2")
    'M113_A2'
    """
    cleaned = _SAFE.sub("_", str(name)).strip("_")
    return cleaned[:80] or "unnamed"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _chmod_file(path: Path) -> None:
    os.chmod(path, 0o666 & ~_umask())


def _chmod_tree(root: Path) -> None:
    mask = _umask()
    os.chmod(root, 0o777 & ~mask)
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            os.chmod(Path(dirpath) / d, 0o777 & ~mask)
        for f in filenames:
            os.chmod(Path(dirpath) / f, 0o666 & ~mask)


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_stale(parent: Path, name: str) -> None:
    """Delete ``.NAME.tmp.PID.*`` / ``.NAME.old.PID`` left by runs that were killed."""
    pattern = re.compile(rf"^\.{re.escape(name)}\.(?:tmp|old)\.(\d+)(?:\..*)?$")
    if not parent.is_dir():
        return
    for entry in parent.iterdir():
        m = pattern.match(entry.name)
        if m and not _pid_alive(int(m.group(1))):
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry, ignore_errors=True)
            else:
                entry.unlink(missing_ok=True)


def _is_tracksusp_output(folder: Path) -> bool:
    """``folder`` holds :data:`MARKER`, or is a report written before the marker existed."""
    if (folder / MARKER).is_file():
        return True
    metrics = folder / "metrics.json"
    if not ((folder / "index.html").is_file() and metrics.is_file()):
        return False
    try:
        head = metrics.read_text(encoding="utf-8", errors="replace")[-4000:]
    except OSError:
        return False
    return '"tracksusp_version"' in head


def check_output_folder(target: str | os.PathLike, *, force: bool = False, field="output") -> Path:
    """Refuse, before any work is done, an output folder that cannot or must not be replaced.

    Parameters
    ----------
    target : path
        The folder a run will (re)create.
    force : bool
        Replace an existing non-empty folder even when it is not a tracksusp output.
    field : str
        Name of the option in error messages (``"--output"`` in the CLI).

    Returns
    -------
    pathlib.Path
        ``target`` as a path.

    Raises
    ------
    DesignError
        ``target`` is a file (or other non-folder); a non-empty folder without :data:`MARKER`
        (unless ``force``); or its parent cannot be written.
    """
    target = Path(target)
    if target.is_symlink() or (target.exists() and not target.is_dir()):
        raise DesignError(field, str(target), "a folder (this path is a file; nothing was written)")
    if target.is_dir():
        if target.resolve() in (Path.home().resolve(), Path("/"), Path.cwd().resolve()):
            raise DesignError(
                field, str(target), "a report folder, not the home/root/current folder"
            )
        empty = not any(target.iterdir())
        if not empty and not _is_tracksusp_output(target) and not force:
            raise DesignError(
                field,
                str(target),
                "an empty folder or a previous tracksusp output (this folder has other files; "
                "pass --force to replace it)",
            )
    parent = target.parent
    probe = parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK) or not _can_create_in(probe):
        raise DesignError(field, str(target), f"a folder in a writable place ({probe} is not)")
    return target


def _can_create_in(folder: Path) -> bool:
    """Whether a folder can really be made in ``folder`` (``os.access`` says yes to root for
    special file systems such as /proc and for read-only mounts): make one and remove it."""
    try:
        probe = tempfile.mkdtemp(prefix=".tracksusp-probe.", dir=folder)
    except OSError:
        return False
    with contextlib.suppress(OSError):
        os.rmdir(probe)
    return True


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it onto ``target`` on success.

    Use it for writers that need a file name (``fig.savefig(tmp)``, ``df.to_csv(tmp)``).
    The temporary keeps the target's suffix so format detection by extension still works;
    the final file gets the umask's mode.
    """
    target = Path(target)
    if target.is_dir():
        raise DesignError("output", str(target), "a file name (this path is a folder)")
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        _chmod_file(tmp_path)
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def atomic_write_text(target: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``target`` atomically and return the path."""
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(target)


def atomic_write_bytes(target: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``target`` atomically and return the path."""
    with atomic_path(target) as tmp:
        tmp.write_bytes(data)
    return Path(target)


@contextlib.contextmanager
def atomic_directory(target: str | os.PathLike, *, force: bool = False) -> Iterator[Path]:
    """Yield a fresh temporary directory beside ``target``; swap it into place on success.

    The old ``target`` (if any) is removed only after the new one is complete, so an
    interrupted build leaves the last good directory intact. The new folder carries
    :data:`MARKER`; stale temporaries of killed runs beside it are removed first. An existing
    ``target`` must pass :func:`check_output_folder` (``force`` as there).
    """
    target = check_output_folder(target, force=force)
    target.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale(target.parent, target.name)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp.{os.getpid()}.", dir=target.parent))
    try:
        yield tmp
        (tmp / MARKER).write_text("written by tracksusp; this folder may be replaced\n")
        _chmod_tree(tmp)
        old = None
        if target.exists():
            old = target.parent / f".{target.name}.old.{os.getpid()}"
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
