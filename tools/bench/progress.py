"""Progress reporting for the long benchmark loops (stdlib only, writes to stderr).

    from progress import progress
    for i in progress(range(n), "gp3p pep14"):          # one unit per item
        ...
    for c0 in progress(range(0, n, 10), "timing", total=n, step=10):   # chunks of 10 calls
        ...

On a terminal: one line redrawn in place (at most 10 times a second) with done/total, percent, rate
and ETA, left on screen when the loop ends. Not on a terminal (CI logs, tools/bench/run_all.sh logs):
silent for loops shorter than 10 s; longer loops print plain lines after 30 s, 60 s, 120 s, ... (the
spacing doubles, at most 10 min) and a final line with the total time, so a log holds a handful of
lines per loop.

Environment:
  CPOSE_PROGRESS=0            no output at all
  CPOSE_PROGRESS=tty          redraw in place even when stderr is not a terminal
  CPOSE_PROGRESS_TTY=PATH     also draw the live bar on PATH (run_all.sh sets /dev/tty when run from a
                              terminal, so the bar is seen while stderr goes to the step's log); this bar
                              is erased when the loop ends
  CPOSE_PROGRESS_INTERVAL=S   seconds before the first plain line and least spacing (default 30)
The bookkeeping happens between items (outside any timed region of the loop body) and costs one
clock read per item.
"""
import os
import sys
import time

__all__ = ["Progress", "progress"]


def _fmt_time(s):
    if s != s or s == float("inf"):
        return "--:--"
    s = int(round(s))
    h, r = divmod(s, 3600)
    m, s = divmod(r, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"


def _fmt_rate(r):
    if r >= 1e4:
        return f"{r / 1e3:.0f}k/s"
    if r >= 10:
        return f"{r:.0f}/s"
    if r >= 0.1:
        return f"{r:.2f}/s"
    return f"{1 / r:.1f}s/it" if r > 0 else "?/s"


class Progress:
    """Counter with a live bar (terminal) or sparse plain lines (log). Use update(k) then close(),
    or as a context manager; see progress() for wrapping an iterable."""

    WIDTH = 24
    REDRAW = 0.1          # seconds between redraws of the live bar
    QUIET_BELOW = 10.0    # plain mode: loops shorter than this print nothing

    def __init__(self, total, desc="", stream=None):
        self.total = int(total) if total is not None else None
        self.desc = desc
        self.done = 0
        self.t0 = time.monotonic()
        self._next_draw = self.t0
        self._closed = False
        self._printed = False
        mode = os.environ.get("CPOSE_PROGRESS", "auto").lower()
        self.stream = stream if stream is not None else sys.stderr
        self.live = []        # streams that get the redrawn bar: (stream, erase_at_close)
        self.plain = None     # stream that gets the sparse lines
        try:
            self.interval = float(os.environ.get("CPOSE_PROGRESS_INTERVAL", "30"))
        except ValueError:
            self.interval = 30.0
        self._next_plain = self.t0 + max(self.QUIET_BELOW, self.interval)
        if mode in ("0", "off", "no", "false"):
            return
        tty = mode == "tty" or (hasattr(self.stream, "isatty") and self.stream.isatty())
        if tty:
            self.live.append((self.stream, False))
        else:
            self.plain = self.stream
        path = os.environ.get("CPOSE_PROGRESS_TTY")
        if path and not tty:
            try:
                self._own = open(path, "w")
                self.live.append((self._own, True))
            except OSError:
                pass

    # -- formatting --------------------------------------------------------------------------------
    def _stats(self, now):
        el = now - self.t0
        rate = self.done / el if el > 0 else 0.0
        eta = (self.total - self.done) / rate if (self.total and rate > 0) else float("nan")
        return el, rate, eta

    def _line(self, now):
        el, rate, eta = self._stats(now)
        head = f"{self.desc}: " if self.desc else ""
        if self.total:
            frac = min(1.0, self.done / self.total)
            fill = int(frac * self.WIDTH)
            bar = "#" * fill + "." * (self.WIDTH - fill)
            return (f"{head}[{bar}] {self.done}/{self.total} {100 * frac:5.1f}%  {_fmt_rate(rate)}  "
                    f"elapsed {_fmt_time(el)}  ETA {_fmt_time(eta)}")
        return f"{head}{self.done} done  {_fmt_rate(rate)}  elapsed {_fmt_time(el)}"

    # -- updates -----------------------------------------------------------------------------------
    def update(self, k=1):
        self.done += k
        if self.total is not None and self.done > self.total:
            self.done = self.total
        if not (self.live or self.plain):
            return
        now = time.monotonic()
        if self.live and now >= self._next_draw:
            self._next_draw = now + self.REDRAW
            text = self._line(now)
            for s, _ in self.live:
                self._write(s, "\r" + text + "\033[K")
        if self.plain is not None and now >= self._next_plain:
            # spacing doubles with the elapsed time (30, 60, 120, 240 s, ... at most 10 min apart), so a
            # long loop adds only a few lines to its log
            self._next_plain = now + min(600.0, max(self.interval, now - self.t0))
            self._write(self.plain, "[progress] " + self._line(now) + "\n")
            self._printed = True

    @staticmethod
    def _write(s, text):
        try:
            s.write(text)
            s.flush()
        except (OSError, ValueError):
            pass

    def close(self):
        if self._closed:
            return
        self._closed = True
        now = time.monotonic()
        el, rate, _ = self._stats(now)
        for s, erase in self.live:
            self._write(s, "\r\033[K" if erase else "\r" + self._line(now) + "\033[K\n")
            if erase:
                try:
                    s.close()
                except OSError:
                    pass
        if self.plain is not None and (self._printed or el >= self.QUIET_BELOW):
            head = f"{self.desc}: " if self.desc else ""
            self._write(self.plain, f"[progress] {head}{self.done}"
                        f"{'/' + str(self.total) if self.total is not None else ''} in {_fmt_time(el)} "
                        f"({_fmt_rate(rate)})\n")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def progress(iterable, desc="", total=None, step=1):
    """Yield the items of iterable while reporting progress; each item counts `step` units (for loops
    over chunks), total defaults to len(iterable) * step."""
    if total is None:
        try:
            total = len(iterable) * step
        except TypeError:
            total = None
    bar = Progress(total, desc)
    try:
        for item in iterable:
            yield item
            bar.update(step)
    finally:
        bar.close()
