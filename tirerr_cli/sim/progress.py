"""Progress of a long run: distance rolled, steps per second, ETA (rich, on stderr)."""

from __future__ import annotations

import logging
import time

from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn


class RunProgress:
    def __init__(self, total: float, unit: str = "m", label: str = "rolling", enabled: bool = True):
        self.total = total
        self.unit = unit
        self.enabled = enabled
        self._t0 = time.perf_counter()
        self._steps0 = None
        self._bar = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            TextColumn("{task.completed:.2f}/{task.total:.2f} " + unit),
            TextColumn("{task.fields[rate]}"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            transient=False,
            disable=not enabled,
        )
        self._task = self._bar.add_task(label, total=total, rate="")
        # In a log file or a batch job there is no live bar: write a line every 30 s instead.
        self._plain = enabled and not self._bar.console.is_terminal
        self._last_line = 0.0

    def __enter__(self):
        self._bar.__enter__()
        return self

    def __exit__(self, *exc):
        return self._bar.__exit__(*exc)

    def update(self, done: float, steps: int, label: str | None = None) -> None:
        if self._steps0 is None:
            self._steps0 = steps
            self._t0 = time.perf_counter()
        dt = max(time.perf_counter() - self._t0, 1e-9)
        rate = f"{(steps - self._steps0) / dt:,.0f} steps/s"
        kw = {"description": label} if label else {}
        self._bar.update(self._task, completed=min(done, self.total), rate=rate, **kw)
        now = time.perf_counter()
        moved = steps > self._steps0  # the first call only starts the clock
        if self._plain and moved and (now - self._last_line > 30.0 or done >= self.total):
            self._last_line = now
            frac = max(done / self.total, 1e-9) if self.total else 1.0
            eta = (now - self._t0) * (1.0 - frac) / frac
            logging.getLogger("tirerr").info(
                "%s %.2f/%.2f %s, %s, ETA %.0f s", label or "rolling", done, self.total, self.unit, rate, eta
            )
