"""Compile CasADi functions to a shared library once, and cache it on disk.

:func:`compile_functions` generates C code for a set of CasADi functions
(:class:`casadi.CodeGenerator`), compiles it with the system C compiler (``cc -O2 -shared
-fPIC``) and loads it back with :func:`casadi.external`. The library is stored under a name
derived from the SHA-256 of the generated code, the CasADi version and the compiler flags, so
the same structure is compiled once per machine (a few seconds) and loaded in milliseconds
afterwards; concurrent processes write to temporary names and rename (atomic).

When no compiler is available, compilation fails, or ``TRACKSUSP_JIT=0`` is set, the
functions are returned unchanged and run in CasADi's virtual machine (correct, several times
slower). The cache folder is ``$TRACKSUSP_CACHE`` or ``~/.cache/tracksusp``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

__all__ = ["CompiledSet", "compile_functions", "cache_dir", "jit_enabled", "CFLAGS"]

#: Compiler flags (part of the cache key). No -ffast-math: NaN/inf detection must work.
CFLAGS = ("-O2", "-shared", "-fPIC")

_LOCK = threading.Lock()
_MEMO: dict[str, CompiledSet] = {}


@dataclass(frozen=True)
class CompiledSet:
    """Functions loaded from one compiled library (or the originals on fallback).

    Attributes
    ----------
    functions : dict of str to casadi.Function
    compiled : bool
        True when the functions run compiled C code.
    compile_time : float
        Seconds spent generating and compiling in this process (0 when loaded from cache).
    library : str or None
        Path of the shared library.
    reason : str
        Why the fallback was taken (empty when compiled).
    """

    functions: dict
    compiled: bool
    compile_time: float
    library: str | None
    reason: str = ""

    def __getitem__(self, name: str) -> ca.Function:
        return self.functions[name]


def jit_enabled() -> bool:
    """False when ``TRACKSUSP_JIT`` is ``0``/``false``/``no`` (use the CasADi VM)."""
    return os.environ.get("TRACKSUSP_JIT", "1").strip().lower() not in ("0", "false", "no", "off")


def cache_dir() -> Path:
    """Folder of compiled libraries: ``$TRACKSUSP_CACHE`` or ``~/.cache/tracksusp``."""
    env = os.environ.get("TRACKSUSP_CACHE")
    base = Path(env) if env else Path.home() / ".cache" / "tracksusp"
    return base / f"casadi-{ca.__version__}"


def _compiler() -> str | None:
    for cc in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


def compile_functions(
    functions, name: str = "tracksusp", key: str | None = None, names=None
) -> CompiledSet:
    """Compile ``functions`` into one shared library (cached) and load them.

    Parameters
    ----------
    functions : list of casadi.Function, or a callable returning one
        Functions with distinct names. A callable is only called when the functions are
        needed (no cached library for ``key``, or the VM fallback).
    name : str
        Prefix of the library file name.
    key : str, optional
        A caller's key that determines the generated code (e.g. a hash of the model structure
        and of the sources that build it). With a key, a library already in the cache is
        loaded without generating code at all (milliseconds instead of ~0.1 s); without one,
        the key is the SHA-256 of the generated code.
    names : sequence of str, optional
        The function names (required with ``key`` to load without building).

    Returns
    -------
    CompiledSet
        Compiled functions by name, or the originals (``compiled=False``) if compilation is
        disabled or fails.
    """
    build = functions if callable(functions) else (lambda: functions)
    if not jit_enabled():
        return _fallback(build, "TRACKSUSP_JIT=0")
    cc = _compiler()
    if cc is None:
        return _fallback(build, "no C compiler found")
    t0 = time.perf_counter()
    if key is not None and names:
        full = hashlib.sha256(
            "\n".join([ca.__version__, cc, " ".join(CFLAGS), key]).encode()
        ).hexdigest()[:20]
        lib = cache_dir() / f"{name}_k{full}.so"
        with _LOCK:
            if full in _MEMO:
                return _MEMO[full]
            if lib.exists():
                try:
                    loaded = {n: ca.external(n, str(lib)) for n in names}
                    result = CompiledSet(loaded, True, 0.0, str(lib))
                    _MEMO[full] = result
                    return result
                except RuntimeError:
                    pass  # unreadable library: rebuild it below
    functions = build()
    originals = {f.name(): f for f in functions}
    gen = ca.CodeGenerator(f"{name}.c", {"with_header": False, "casadi_real": "double"})
    for f in functions:
        gen.add(f)
    code = gen.dump()
    if key is not None and names:
        memo_key = full
    else:
        memo_key = hashlib.sha256(
            "\n".join([ca.__version__, cc, " ".join(CFLAGS), code]).encode()
        ).hexdigest()[:20]
        lib = cache_dir() / f"{name}_{memo_key}.so"
    with _LOCK:
        if memo_key in _MEMO:
            return _MEMO[memo_key]
        folder = cache_dir()
        built_here = False
        try:
            if not lib.exists():
                folder.mkdir(parents=True, exist_ok=True)
                with tempfile.TemporaryDirectory(dir=folder, prefix=".build-") as tmp:
                    src = Path(tmp) / f"{name}.c"
                    src.write_text(code)
                    out = Path(tmp) / "lib.so"
                    proc = subprocess.run(
                        [cc, *CFLAGS, str(src), "-o", str(out), "-lm"],
                        capture_output=True,
                        text=True,
                        timeout=600,
                    )
                    if proc.returncode != 0:
                        msg = proc.stderr.strip().splitlines()[-1:] or ["compiler failed"]
                        return CompiledSet(originals, False, 0.0, None, msg[0])
                    os.replace(out, lib)
                built_here = True
            loaded = {n: ca.external(n, str(lib)) for n in originals}
        except (OSError, RuntimeError, subprocess.SubprocessError) as exc:
            return CompiledSet(originals, False, 0.0, None, f"{type(exc).__name__}: {exc}")
        elapsed = time.perf_counter() - t0 if built_here else 0.0
        result = CompiledSet(loaded, True, elapsed, str(lib))
        _MEMO[memo_key] = result
        return result


def _fallback(build, reason: str) -> CompiledSet:
    functions = build()
    return CompiledSet({f.name(): f for f in functions}, False, 0.0, None, reason)
