"""Output files: atomic writes and tables with their units.

Every file is written to a temporary file in the same folder and renamed
into place (``os.replace`` is atomic on POSIX and Windows), so an
interruption never leaves a half-written file: the old file or the new one.
"""

from __future__ import annotations

import os
import stat
import tempfile
import tomllib
from pathlib import Path

from .errors import InputError

#: Largest user file read [bytes]: parameter, engine-map and scenario files are a few kB;
#: anything this large is not one of them, and reading it whole would only cost memory.
MAX_INPUT_BYTES = 4 * 2**20


def one_line(message: object) -> str:
    """A library's message (or exception) as one line: newlines and runs of spaces become one space."""
    return " ".join(str(message).split())


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def _unreadable(exc: OSError, what: str, path: Path) -> InputError:
    """The one-line error of a file that could not be looked at or opened."""
    if isinstance(exc, FileNotFoundError):
        return InputError(f"{what} '{path}' not found")
    if isinstance(exc, IsADirectoryError):
        return InputError(f"{what} '{path}' is a directory")
    if isinstance(exc, PermissionError):
        return InputError(f"{what} '{path}' cannot be read: permission denied")
    return InputError(f"{what} '{path}' cannot be read: {one_line(exc.strerror or exc)}")


def check_regular_file(path: str | Path, what: str) -> Path:
    """`path` if it names a regular file (through symlinks), else an InputError in one line.

    A FIFO, socket or device is refused without being opened: opening a FIFO blocks until a
    writer comes, reading a device may never end.
    """
    path = Path(path)
    try:
        st = os.stat(path)
    except OSError as exc:
        raise _unreadable(exc, what, path) from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{what} '{path}' is {_kind(st.st_mode)}; give a regular file")
    return path


def read_regular_file(path: str | Path, what: str, max_bytes: int | None = None) -> bytes:
    """The bytes of a regular file (at most `max_bytes`), refusing FIFOs, sockets and devices.

    The file is checked before it is opened and opened without blocking, then checked again
    on the open descriptor, so a FIFO put in its place in between cannot hang the read.

    Raises
    ------
    InputError
        Missing, a folder, not a regular file, unreadable.
    """
    path = check_regular_file(path, what)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise _unreadable(exc, what, path) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{what} '{path}' is {_kind(st.st_mode)}; give a regular file")
        with os.fdopen(fd, "rb", closefd=False) as fh:
            return fh.read() if max_bytes is None else fh.read(max_bytes)
    except OSError as exc:
        raise InputError(f"{what} '{path}' cannot be read: {one_line(exc.strerror or exc)}") from None
    finally:
        os.close(fd)


def _decode_text(data: bytes, what: str, path: Path) -> str:
    """The text of a user file, or an InputError saying what the bytes are instead."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise InputError(f"{what} '{path}' is UTF-16 text; save it as UTF-8")
    if b"\x00" in data:
        raise InputError(f"{what} '{path}' is a binary file, not TOML text")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise InputError(f"{what} '{path}' is not UTF-8 text (byte 0x{data[exc.start]:02x} on line "
                         f"{line}); save it as UTF-8") from None
    return text.removeprefix("\ufeff")


def read_toml(path: str | Path, what: str) -> dict:
    """Read a user's TOML file: the one reader of every parameter, engine-map and scenario file.

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What the file is, for the messages (``"parameter file"``, ``"scenario file"``).

    Raises
    ------
    InputError
        One sentence naming the file and what is wrong with it: missing, a folder,
        unreadable, too large, binary, not UTF-8, not TOML, nested too deeply.
    """
    path = Path(path)
    data = read_regular_file(path, what, MAX_INPUT_BYTES + 1)
    if len(data) > MAX_INPUT_BYTES:
        raise InputError(f"{what} '{path}' is larger than {MAX_INPUT_BYTES // 2**20} MiB; "
                         f"such a file holds a few kB of TOML")
    text = _decode_text(data, what, path)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{what} '{path}' is not valid TOML: {one_line(exc)}") from None
    except ValueError as exc:
        # e.g. an integer of thousands of digits (Python's limit on int conversion)
        # (Python's advice on lifting its limit is for programmers, not for the file's author)
        reason = one_line(exc).split("; use sys.set_int_max_str_digits")[0]
        raise InputError(f"{what} '{path}' holds a value TOML cannot read: {reason}") from None
    except RecursionError:
        raise InputError(f"{what} '{path}' nests arrays or tables too deeply to be a "
                         f"{what}") from None


def _file_mode(path: Path) -> int:
    """Permissions for a new version of `path`: those of the old file, else the usual 0o666 - umask."""
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write `data` to `path` atomically; returns the path.

    The file gets the permissions of the file it replaces, or those of a newly
    created file (not the private ones of a temporary file).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, _file_mode(path))
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError) and exc.filename is None:
            # name the file being written (a failed write() names none)
            raise OSError(exc.errno, exc.strerror, str(path)) from None
        raise
    return path


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write `text` (UTF-8) to `path` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def write_table_csv(path: str | Path, df, *, index: bool = False, index_label: str | None = None,
                    float_format: str | None = "%.10g") -> Path:
    """Write a DataFrame as CSV (atomically): one header row of symbols, then numbers only.

    The one writer of every table of the package (studies, time series).  The
    units are not in the file but in ``units.csv`` beside it, so that a plain
    ``pandas.read_csv(path)`` reads every numeric column as numbers.
    `float_format` (``"%.10g"`` by default: ten significant digits) formats
    the numbers; None writes them in full precision.
    """
    text = df.to_csv(index=index, index_label=index_label, lineterminator="\n", float_format=float_format)
    return atomic_write_text(path, text)


def write_table_with_units(path: str | Path, df, units: list[str], fmt: str = "csv") -> Path:
    """A table whose columns' units are not those of the nomenclature (matrices, margins): the
    CSV as :func:`write_table_csv` writes it and ``<name>.units.csv`` beside it (column, unit).

    With `fmt` ``parquet`` or ``netcdf`` the table is written in that format instead
    (:func:`cryothermal.table_formats.write_table`), the units inside it; returns the file.
    """
    import pandas as pd

    path = Path(path)
    if len(units) != len(df.columns):
        raise ValueError(f"{len(units)} units for {len(df.columns)} columns")
    if fmt != "csv":
        from .table_formats import write_table
        return write_table(df, path, fmt, units=dict(zip(df.columns, units)))
    write_table_csv(path.with_name(f"{path.stem}.units.csv"),
                    pd.DataFrame({"column": list(df.columns), "unit": list(units)}))
    return write_table_csv(path, df)


#: the units file of an output folder, shared by the tables written there
UNITS_FILE = "units.csv"


def write_units_table(path: str | Path, rows) -> Path:
    """Write the units file `path` (a DataFrame of ``symbol, unit, ...``), merged with the one there.

    Several tables may share an output folder (a map, then a mission): each adds its columns'
    rows, and the rows of the other tables are kept, never overwritten.  A symbol's unit is that
    of the nomenclature, so a row written again is the same row (the new one is kept).  A file
    there that is not a units table (no ``symbol`` column) is replaced.
    """
    import pandas as pd

    path = Path(path)
    new = rows.astype(str).drop_duplicates("symbol", keep="last")
    try:
        old = pd.read_csv(path, dtype=str, keep_default_na=False)
    except (OSError, ValueError, pd.errors.ParserError):
        old = None
    if old is not None and "symbol" in old.columns:
        old = old.drop_duplicates("symbol", keep="last")
        mine = set(new["symbol"])
        kept = old[~old["symbol"].isin(mine)]
        merged = pd.concat([kept, new], ignore_index=True).fillna("")
        # the new rows in their places among the old ones where they were there already
        order = list(dict.fromkeys(list(old["symbol"]) + list(new["symbol"])))
        new = merged.set_index("symbol").loc[order].reset_index()
    return atomic_write_text(path, new.to_csv(index=False, lineterminator="\n"))


#: zlib level of the PNG files: 3 encodes a figure in two thirds of the time of zlib's default
#: (6), and a figure without transparency is written as RGB, so the files are no larger
PNG_COMPRESS_LEVEL = 3


def figure_png(fig, dpi: int = 100) -> bytes:
    """A matplotlib figure rendered to PNG bytes (to be written atomically).

    The figure is drawn once by Agg at `dpi`, as ``savefig`` does, and encoded
    by Pillow: the same pixels as ``fig.savefig(format="png", dpi=dpi)``, with
    matplotlib's ``Software`` and resolution chunks, but an opaque figure is
    stored as RGB (no alpha channel) and compressed at :data:`PNG_COMPRESS_LEVEL`.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (on an Agg canvas or none).
    dpi : int
        Resolution [dots per inch].

    Returns
    -------
    bytes
        The PNG file.
    """
    import io as _io

    import matplotlib
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image, PngImagePlugin

    if fig.canvas is None or not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    canvas = fig.canvas
    old = fig.dpi
    fig.dpi = dpi  # as savefig does, for the time of the drawing
    try:
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        opaque = bool((rgba[..., 3] == 255).all())
        img = Image.fromarray(np.ascontiguousarray(rgba[..., :3]) if opaque else rgba.copy())
    finally:
        fig.dpi = old
    info = PngImagePlugin.PngInfo()
    info.add_text("Software", f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/")
    buf = _io.BytesIO()
    img.save(buf, format="png", pnginfo=info, dpi=(dpi, dpi), compress_level=PNG_COMPRESS_LEVEL)
    return buf.getvalue()


#: the file in an output folder that says which run writes there
LOCK_NAME = ".cryothermal.lock"


class FolderLock:
    """An exclusive lock on an output folder, held until :meth:`release` (or the process ends).

    Two runs writing into one folder would checkpoint every point twice and
    overwrite each other's tables; the second one is refused instead, naming the
    process of the first.  The lock is an advisory ``flock`` on
    ``DIR/.cryothermal.lock`` (removed when the run ends), released by the system
    when its process dies, so a killed run never leaves a stale lock.

    Raises
    ------
    InputError
        The folder is locked by another run.
    """

    def __init__(self, folder: str | Path):
        self.path = Path(folder) / LOCK_NAME
        self._fd: int | None = None
        for _ in range(10):
            fd = self._try(folder)
            # the holder before us may have removed the file after we opened it: then our
            # lock is on a file nobody else sees, and we take the lock again on the new one
            try:
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                self._fd = fd
                break
            os.close(fd)
        else:
            raise InputError(f"the output folder '{folder}' is in use by other cryothermal runs "
                             f"starting at the same time; run again")
        os.ftruncate(self._fd, 0)
        os.pwrite(self._fd, f"{os.getpid()}\n".encode("ascii"), 0)

    def _try(self, folder) -> int:
        import fcntl

        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            other = os.pread(fd, 64, 0).decode("ascii", "replace").strip() or "unknown"
            os.close(fd)
            raise InputError(f"the output folder '{folder}' is in use by another cryothermal run "
                             f"(process {other}); wait for it to end or choose another folder") from None
        return fd

    def release(self) -> None:
        """Let other runs write into the folder (the lock file is removed)."""
        if self._fd is not None:
            try:
                os.unlink(self.path)
            except OSError:
                pass
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> FolderLock:
        return self

    def __exit__(self, *exc) -> bool:
        self.release()
        return False


def os_error_message(exc: OSError) -> str:
    """One sentence for a failure of the file system (a full disk, a read-only folder).

    What was already written stays: every output is written atomically, so
    the old version of the file that failed is untouched.
    """
    import errno

    where = exc.filename if exc.filename is not None else "the output"
    folder = Path(where).parent if exc.filename is not None else Path(".")
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        text = f"no space left on {folder} (writing '{where}')"
    elif exc.errno == errno.EROFS:
        text = f"{folder} is on a read-only file system (writing '{where}')"
    elif exc.errno in (errno.EACCES, errno.EPERM):
        text = f"permission denied writing '{where}'"
    else:
        text = f"cannot write '{where}': {exc.strerror or exc}"
    return text + "; the files written before are kept"
