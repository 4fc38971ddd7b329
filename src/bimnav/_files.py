"""Writing output files so that a failure never leaves a half-written file looking complete."""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .errors import OutputError


def ensure_dir(path: str | Path) -> Path:
    """Create an output folder (and parents), or raise :class:`OutputError` if it cannot be written."""
    p = Path(path)
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create output folder {p}: {exc.strerror or exc}", "choose another --out") from None
    if not os.access(p, os.W_OK | os.X_OK):
        raise OutputError(f"output folder {p} is not writable", "choose another --out")
    return p


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it over ``path`` only if the block succeeds."""
    target = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    except OSError as exc:
        raise OutputError(f"cannot write {target}: {exc.strerror or exc}", "choose another --out") from None
    os.close(fd)
    try:
        try:
            yield Path(tmp)
        except OSError as exc:  # a full disk (or ulimit -f), a vanished folder: one line, not a traceback
            raise OutputError(f"cannot write {target.name}: {exc.strerror or exc}",
                              "free some space or choose another --out") from None
        try:
            os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; give the file the usual mode
            os.replace(tmp, target)
        except OSError as exc:
            raise OutputError(f"cannot write {target}: {exc.strerror or exc}",
                              "remove what is in the way or choose another --out") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path: str | Path, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_json(path: str | Path, data: Any) -> Path:
    """Deterministic JSON (sorted keys off: order is meaningful; no NaN)."""
    return write_text(path, json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False) + "\n")


# --- staged output folders ------------------------------------------------------------------

#: The hidden file listing a complete output set: ``{"files": {name: sha256}}``. A folder that
#: holds it holds exactly that set (the rest of the folder is the user's).
MANIFEST = ".bimnav-files.json"
#: Staging folders are named ``.{out}.bimnav-staging.{pid}.{random}`` beside ``--out``.
STAGING_MARK = ".bimnav-staging."

_STAGING_SIGNALS = ("SIGINT", "SIGTERM")


def _sha256(path: Path) -> str:
    import hashlib

    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def read_manifest(out_dir: str | Path) -> dict[str, str]:
    """``{name: sha256}`` of the output set in ``out_dir`` (empty when it holds none).

    Examples
    --------
    >>> import tempfile
    >>> read_manifest(tempfile.mkdtemp())
    {}
    """
    try:
        doc = json.loads((Path(out_dir) / MANIFEST).read_text(encoding="utf-8"))
        files = doc["files"]
    except (OSError, ValueError, KeyError, TypeError):
        return {}
    if not isinstance(files, dict):
        return {}
    return {str(k): str(v) for k, v in files.items() if isinstance(k, str) and "/" not in k and k not in ("", ".", "..")}


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale(out: Path) -> list[Path]:
    """Remove staging folders of runs that died (beside and inside ``out``) and stray ``.part`` files in ``out``.

    A staging folder whose process is still running (a concurrent run) is left alone. Returns
    what was removed.
    """
    import shutil

    removed: list[Path] = []
    places = [(out.parent, f".{out.name}{STAGING_MARK}"), (out, STAGING_MARK)]
    for folder, prefix in places:
        try:
            entries = list(folder.iterdir()) if folder.is_dir() else []
        except OSError:
            continue
        for entry in entries:
            if not entry.name.startswith(prefix) or not entry.is_dir() or entry.is_symlink():
                continue
            pid = entry.name[len(prefix):].split(".", 1)[0]
            if pid.isdigit() and int(pid) != os.getpid() and _pid_alive(int(pid)):
                continue
            shutil.rmtree(entry, ignore_errors=True)
            removed.append(entry)
    if out.is_dir():
        try:
            parts = [p for p in out.iterdir() if p.name.startswith(".") and p.name.endswith(".part") and p.is_file()]
        except OSError:
            parts = []
        for p in parts:
            p.unlink(missing_ok=True)
            removed.append(p)
    return removed


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two folders (Linux ``renameat2(RENAME_EXCHANGE)``); False where unsupported."""
    import ctypes
    import sys

    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    rc = renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    return rc == 0


@contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT/SIGTERM while the set is moved into place; they are delivered right after."""
    import signal

    sigs = {getattr(signal, s) for s in _STAGING_SIGNALS if hasattr(signal, s)}
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _out_error(path: Path, why: str) -> OutputError:
    return OutputError(f"cannot write {path}: {why}", "remove what is in the way or choose another --out")


def _commit(stage: Path, out: Path, last: tuple[str, ...], swap: bool) -> None:
    """Move the complete set in ``stage`` into ``out``: one folder swap, or file by file with ``last`` last."""
    import shutil

    new = sorted(p.name for p in stage.iterdir() if p.name != MANIFEST)
    manifest = {name: _sha256(stage / name) for name in new if (stage / name).is_file()}
    write_json(stage / MANIFEST, {"files": manifest})
    if not out.exists():
        try:
            os.rename(stage, out)
        except OSError as exc:
            raise _out_error(out, exc.strerror or str(exc)) from None
        return
    old = read_manifest(out)
    try:
        present = {p.name: p for p in out.iterdir()}
    except OSError as exc:
        raise _out_error(out, exc.strerror or str(exc)) from None
    for name in new:
        there = present.get(name)
        if there is not None and there.is_dir() and not there.is_symlink():
            raise _out_error(there, "a folder is in the way")
    foreign = {n: p for n, p in present.items() if n not in old and n != MANIFEST and n not in new
               and not n.startswith(f"{STAGING_MARK}")}
    if swap and all(p.is_file() and not p.is_symlink() for p in foreign.values()):
        try:
            for name, p in foreign.items():  # the user's own files stay: linked, not moved
                os.link(p, stage / name)
            os.chmod(stage, os.stat(out).st_mode & 0o7777)
            swapped = _exchange(stage, out)
        except OSError:
            swapped = False
        if swapped:
            shutil.rmtree(stage, ignore_errors=True)  # now the previous set
            return
        for name in foreign:
            (stage / name).unlink(missing_ok=True)
    # File by file: the old set loses its report first, the new one gains its report last.
    order = [n for n in new if n not in last] + [MANIFEST] + [n for n in last if n in new]
    try:
        for name in (*last, MANIFEST):
            if name in old or name == MANIFEST:
                target = out / name
                if target.is_file() or target.is_symlink():
                    target.unlink()
        for name in order:
            os.replace(stage / name, out / name)
        for name in old:
            if name not in new and (out / name).is_file():
                (out / name).unlink()
    except OSError as exc:
        name = Path(exc.filename).name if exc.filename else ""
        raise _out_error(out / name, exc.strerror or str(exc)) from None
    shutil.rmtree(stage, ignore_errors=True)


@contextmanager
def staged_output(out_dir: str | Path, last: tuple[str, ...] = ("report.json",)) -> Iterator[Path]:
    """Yield a staging folder beside ``out_dir``; move its files into ``out_dir`` only if the block succeeds.

    The set arrives whole: where the folder holds nothing but a previous bimnav set (and the
    user's plain files, which are kept), the staging folder is swapped with it atomically, so
    even SIGKILL leaves the previous complete set or the new one. Otherwise files are moved one
    by one, the names in ``last`` last (a report is the mark of a complete set), with SIGINT and
    SIGTERM held. A failure or an interruption before that leaves ``out_dir`` as it was; staging
    folders and ``.part`` files of killed runs are removed by the next run. The folder gets
    :data:`MANIFEST`, the names and SHA-256 of the set.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "run"
    >>> with staged_output(out) as stage:
    ...     _ = write_text(stage / "report.json", "{}")
    >>> sorted(p.name for p in out.iterdir())
    ['.bimnav-files.json', 'report.json']
    """
    import shutil

    out = Path(os.path.realpath(out_dir))  # a symlinked --out: the set goes where it points
    if out.exists() and not out.is_dir():
        raise OutputError(f"output folder {out} is not a folder", "choose another --out")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create output folder {out}: {exc.strerror or exc}", "choose another --out") from None
    if out.exists() and not os.access(out, os.W_OK | os.X_OK):
        raise OutputError(f"output folder {out} is not writable", "choose another --out")
    clean_stale(out)
    beside = os.access(out.parent, os.W_OK | os.X_OK)
    cwd = os.path.abspath(os.getcwd())
    swap = beside and not (cwd == str(out) or cwd.startswith(str(out) + os.sep))
    try:
        if beside:
            stage = Path(tempfile.mkdtemp(prefix=f".{out.name}{STAGING_MARK}{os.getpid()}.", dir=out.parent))
        else:
            ensure_dir(out)
            stage = Path(tempfile.mkdtemp(prefix=f"{STAGING_MARK}{os.getpid()}.", dir=out))
    except OSError as exc:
        raise OutputError(f"cannot create output folder {out}: {exc.strerror or exc}", "choose another --out") from None
    try:
        yield stage
        with _signals_held():
            _commit(stage, out, last, swap)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


def moved(files: dict[str, Path], stage: Path, out_dir: str | Path) -> dict[str, Path]:
    """The paths ``files`` (written in ``stage``) have in ``out_dir`` once the set is in place."""
    out = Path(out_dir)
    return {k: out / Path(p).relative_to(stage) for k, p in files.items()}
