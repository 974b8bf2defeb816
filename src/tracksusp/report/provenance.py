"""Where a report comes from: the tracksusp commit and the design file's hash (the footer).

Nothing here may fail a report: a missing ``git``, a package installed outside a repository or
a design made in code give ``"unknown"`` / ``"none"`` instead of an error.
"""

from __future__ import annotations

import hashlib
import importlib.resources
import subprocess
from pathlib import Path

from tracksusp.design import Design
from tracksusp.errors import DesignError

__all__ = ["git_commit", "design_hash"]

#: Longest wait for ``git`` (s).
GIT_TIMEOUT_S = 5.0


def git_commit(folder: str | Path | None = None) -> str:
    """The commit of the git checkout holding ``folder`` (default: the tracksusp sources).

    Returns
    -------
    str
        The full commit hash, followed by ``" (with uncommitted changes)"`` when files under
        ``folder`` differ from it; ``"unknown"`` when ``folder`` is not in a git checkout or
        git is not available.
    """
    here = Path(folder) if folder is not None else Path(__file__).resolve().parents[1]
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=GIT_TIMEOUT_S,
            check=False,
        )
        if head.returncode != 0 or not head.stdout.strip():
            return "unknown"
        commit = head.stdout.strip()
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", "."],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=GIT_TIMEOUT_S,
            check=False,
        )
    except (OSError, subprocess.SubprocessError, ValueError):
        return "unknown"
    dirty = status.returncode == 0 and bool(status.stdout.strip())
    return commit + (" (with uncommitted changes)" if dirty else "")


def _shown_path(path: Path) -> str:
    """How the footer names a design file: ``bundled m113.toml`` for the package's own designs
    (the same text wherever tracksusp is installed), else relative to the working folder when
    inside it, else absolute."""
    path = path.resolve()
    bundled = Path(str(importlib.resources.files("tracksusp") / "designs")).resolve()
    if path.parent == bundled:
        return f"bundled {path.name}"
    try:
        return str(path.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def design_hash(design: Design) -> tuple[str, str]:
    """SHA-256 of the design: of its file's bytes when it was read from a file, else of its
    canonical TOML (:meth:`Design.to_toml`).

    Returns
    -------
    (str, str)
        The hex digest (``"none"`` for a design made in code, which has no TOML) and what was
        hashed (the file, :func:`_shown_path`; ``"canonical TOML"``; or ``"design made in
        code"``).
    """
    src = Path(design.source) if design.source and design.source != "<string>" else None
    if src is not None and src.is_file():
        try:
            return hashlib.sha256(src.read_bytes()).hexdigest(), _shown_path(src)
        except OSError:
            pass
    try:
        text = design.to_toml()
    except DesignError:
        return "none", "design made in code"
    return hashlib.sha256(text.encode("utf-8")).hexdigest(), "canonical TOML"
