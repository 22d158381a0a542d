"""Test doubles shared by the study tests: executors that lose or interrupt points."""

from cryothermal.studies.executor import Completed, SerialExecutor


class Losing(SerialExecutor):
    """Loses the item `lose` (as a dead worker or a vanished node would)."""

    def __init__(self, lose):
        self.lose = lose

    def imap_unordered(self, fn, items):
        for i, item in enumerate(items):
            lost = i == self.lose
            yield Completed(i, error=ConnectionError("node lost")) if lost else Completed(i, fn(item))


class Interrupting(SerialExecutor):
    """Delivers `k` items, then the user presses Ctrl-C."""

    def __init__(self, k):
        self.k = k

    def imap_unordered(self, fn, items):
        for i, item in enumerate(items):
            if i == self.k:
                raise KeyboardInterrupt
            yield Completed(i, fn(item))
