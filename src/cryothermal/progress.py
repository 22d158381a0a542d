"""A small text progress bar (sweep points, simulated time), drawn on stderr when it is a terminal."""

from __future__ import annotations

import sys
import time


def _fmt_time(s: float) -> str:
    s = max(0, int(round(s)))
    return f"{s // 60:d}:{s % 60:02d}"


class ProgressBar:
    """``label [#####.....] 12/40  2 failed  0:03 left``, redrawn in place.

    Parameters
    ----------
    total : int
        Number of points.
    label : str
        Text before the bar.
    enabled : bool, str or None
        ``True``/``"always"`` draws, ``False``/``"never"`` does not,
        ``None``/``"auto"`` draws only if `stream` is a terminal.
    stream : file, optional
        Where to draw (stderr by default).
    """

    width = 28

    def __init__(self, total: int, label: str = "", enabled: bool | str | None = None, stream=None):
        self.total, self.label = total, label
        self.stream = sys.stderr if stream is None else stream
        self.check(enabled)
        if enabled in (None, "auto"):
            isatty = getattr(self.stream, "isatty", None)
            enabled = bool(isatty and isatty())
        elif enabled in ("always", "never"):
            enabled = enabled == "always"
        self.enabled = bool(enabled)
        self.done = self.failed = 0
        self.t0 = time.monotonic()
        self._last = 0.0
        self._drawn = False

    @staticmethod
    def check(enabled) -> None:
        """Raise an InputError unless `enabled` is a bool, None, "auto", "always" or "never"."""
        if not (enabled is None or isinstance(enabled, bool) or enabled in ("auto", "always", "never")):
            from .errors import StudyInputError
            raise StudyInputError("progress", f"progress must be 'auto', 'always' or 'never', "
                                              f"got {enabled!r}")

    def update(self, failed: bool = False) -> None:
        """One more point finished (`failed` if it did not solve)."""
        self.done += 1
        self.failed += bool(failed)
        now = time.monotonic()
        if self.enabled and (now - self._last > 0.1 or self.done >= self.total):
            self._last = now
            self._draw(now)

    def set(self, done: float, detail: str = "") -> None:
        """Move the bar to `done` (of `total`, any unit, e.g. simulated seconds); `detail`
        replaces the ``done/total`` count in the line."""
        self.done = done
        self._detail = detail
        now = time.monotonic()
        if self.enabled and (now - self._last > 0.1 or done >= self.total):
            self._last = now
            self._draw(now)

    def _draw(self, now: float) -> None:
        frac = min(max(self.done / self.total, 0.0), 1.0) if self.total else 1.0
        k = int(round(frac * self.width))
        el = now - self.t0
        left = el / frac * (1.0 - frac) if frac > 0 else 0.0
        fail = f"  {self.failed} failed" if self.failed else ""
        count = getattr(self, "_detail", "") or f"{self.done}/{self.total}"
        line = (f"{self.label} [{'#' * k}{'.' * (self.width - k)}] {count}"
                f"{fail}  {_fmt_time(el)} elapsed, {_fmt_time(left)} left")
        self.stream.write("\r" + line + "\x1b[K")
        self.stream.flush()
        self._drawn = True

    def close(self) -> None:
        """End the line of the bar."""
        if self.enabled and self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


__all__ = ["ProgressBar"]
