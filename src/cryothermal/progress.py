"""The progress bar of the studies (points) and of a run (simulated time), drawn by tqdm on stderr.

:class:`ProgressBar` keeps the package's small interface (``update``, ``set``,
``close``, the ``auto``/``always``/``never`` modes); tqdm draws it, with its
rate smoothing and terminal handling.
"""

from __future__ import annotations

import sys

from tqdm import tqdm


class _Bar(tqdm):
    """tqdm with the package's count text (``12/40  2 failed`` or a caller's detail) in its line."""

    count_text = ""

    @property
    def format_dict(self):
        d = super().format_dict
        d["count"] = self.count_text
        return d


class ProgressBar:
    """``label [#####.....] 12/40  2 failed  00:03 elapsed, 00:05 left``, redrawn in place.

    Parameters
    ----------
    total : int or float
        Number of points (or simulated seconds, with :meth:`set`).
    label : str
        Text before the bar.
    enabled : bool, str or None
        ``True``/``"always"`` draws, ``False``/``"never"`` does not,
        ``None``/``"auto"`` draws only if `stream` is a terminal.
    stream : file, optional
        Where to draw (stderr by default).
    """

    width = 28

    def __init__(self, total: float, label: str = "", enabled: bool | str | None = None, stream=None):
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
        self._detail = ""
        self._bar = None
        if self.enabled:
            self._bar = _Bar(total=total, desc=label, file=self.stream, mininterval=0.1, leave=True,
                             ascii=" #", dynamic_ncols=False,
                             bar_format="{desc} [{bar:" + str(self.width) + "}] {count}  {elapsed} "
                                        "elapsed, {remaining} left")
            self._bar.count_text = self._count()
            self._bar.refresh()

    @staticmethod
    def check(enabled) -> None:
        """Raise an InputError unless `enabled` is a bool, None, "auto", "always" or "never"."""
        if not (enabled is None or isinstance(enabled, bool) or enabled in ("auto", "always", "never")):
            from .errors import StudyInputError
            raise StudyInputError("progress", f"progress must be 'auto', 'always' or 'never', "
                                              f"got {enabled!r}")

    def _count(self) -> str:
        fail = f"  {self.failed} failed" if self.failed else ""
        return (self._detail or f"{self.done}/{self.total}") + fail

    def update(self, failed: bool = False) -> None:
        """One more point finished (`failed` if it did not solve)."""
        self.done += 1
        self.failed += bool(failed)
        if self._bar is not None:
            self._bar.count_text = self._count()
            self._bar.update(1)

    def set(self, done: float, detail: str = "") -> None:
        """Move the bar to `done` (of `total`, any unit, e.g. simulated seconds); `detail`
        replaces the ``done/total`` count in the line."""
        step = done - self.done
        self.done = done
        self._detail = detail
        if self._bar is not None:
            self._bar.count_text = self._count()
            self._bar.update(step)

    def close(self) -> None:
        """End the line of the bar."""
        if self._bar is not None:
            self._bar.count_text = self._count()
            self._bar.close()
            self._bar = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


__all__ = ["ProgressBar"]
