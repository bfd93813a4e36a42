"""Limits that hold: one wall-clock deadline and one memory bound around a whole command.

Every ``sgkit`` command runs inside :func:`bounded` (``sgkit.cli.main`` wraps it around the
command), so that reading, parsing, grounding, searching and training are all inside the
limits, not only the parts that check a clock. Two mechanisms, one for each resource:

* **Time:** a ``SIGALRM`` timer (``setitimer``) raises :class:`LimitReached` in the main
  thread at the deadline. Python runs signal handlers between bytecodes, so the timer stops
  any Python loop (the lexer on a 5 MB file, the end of a grounding that built 300,000
  operators) without each loop having to look at a clock. The cooperative deadlines of the
  library (``ground(timeout=...)``, the search's :class:`~sgkit.search.result.Budget`) stay
  for library callers, who get a result instead of an exception.
* **Memory:** the address space may *grow* by at most N MB (``RLIMIT_AS``), so an exploding
  grounding raises ``MemoryError`` instead of swapping the machine; :func:`bounded` turns
  it into :class:`LimitReached` too.

The reason names the phase the command was in ("timeout while parsing", "memory while
grounding"), read from the innermost sgkit frame of the stack at the moment the limit was
hit, so that no library module has to announce its phase. :class:`LimitReached` derives
from ``BaseException``, like ``KeyboardInterrupt``, so an ``except Exception`` in library
code cannot swallow it.

This module imports nothing of sgkit, so any layer may use it.
"""

from __future__ import annotations

import gc
import os
import resource
import signal
import time
from contextlib import contextmanager
from types import FrameType, TracebackType
from typing import Callable, Iterator, NoReturn

#: What a process does at its deadline instead of raising: report and exit at once.
Stop = Callable[["LimitReached"], NoReturn]

#: What a command may add to its address space unless ``--memory`` says otherwise.
DEFAULT_MEMORY_MB = 4096
#: The least bound that can be kept: importing numpy reserves about 85 MB of address space
#: (OpenBLAS's buffers), and below that OpenBLAS aborts the process with its own message.
MIN_MEMORY_MB = 128
#: Seconds the whole process may take beyond ``--timeout``: the wait for the interpreter to
#: reach a point where it can stop (a C call runs to its end), printing the reason, exiting.
EXIT_MARGIN = 1.0

#: The phases of the planning pipeline, by module prefix (the first match wins, so the more
#: specific ones come first). A later phase calls helpers of the earlier layers (the search
#: applies operators with the grounding's successor generator, the grounding builds formulas
#: with ``sgkit.pddl``), so the phase is that of the *outermost* pipeline frame on the stack.
PIPELINE = (("sgkit.domains.pddlgym", "parsing"), ("sgkit.pddl", "parsing"),
            ("sgkit.grounding", "grounding"), ("sgkit.heuristics", "searching"),
            ("sgkit.search", "searching"), ("sgkit.validate", "validating"))
#: Commands that wrap the pipeline; named only when no pipeline frame is on the stack (a
#: guided plan that runs out of time in its search reports "searching", not "learning").
WRAPPERS = (("sgkit.scenegraph", "pruning"), ("sgkit.learning", "learning"),
            ("sgkit.domains", "generating"), ("sgkit.bench", "benchmarking"))


class LimitReached(BaseException):
    """The command reached its wall-clock limit or memory bound; ``reason`` says which,
    and where ("timeout while parsing"), ``bound`` what the limit was ("5 s", "200 MB")."""

    def __init__(self, reason: str, bound: str = "") -> None:
        self.reason, self.bound = reason, bound
        super().__init__(reason)


def _phase_of(frame: FrameType, phases: tuple[tuple[str, str], ...]) -> str | None:
    module = frame.f_globals.get("__name__", "")
    for prefix, name in phases:
        if module == prefix or module.startswith(prefix + "."):
            return name
    return None


def phase(frame: FrameType | None) -> str:
    """What the command was doing when ``frame`` ran: the phase of the outermost pipeline
    frame on the stack ("parsing", "grounding", ...), else that of the innermost wrapper."""
    outermost = wrapper = None
    while frame is not None:
        outermost = _phase_of(frame, PIPELINE) or outermost
        wrapper = wrapper or _phase_of(frame, WRAPPERS)
        frame = frame.f_back
    return outermost or wrapper or "running"


def process_age() -> float:
    """Seconds since this process started (Linux's ``/proc``): the deadline of a command
    counts the interpreter's start-up and imports too, as a user's stopwatch does."""
    with open("/proc/self/stat") as stat:          # field 22: start time, in clock ticks
        ticks = int(stat.read().rpartition(")")[2].split()[19])
    with open("/proc/uptime") as uptime:
        now = float(uptime.read().split()[0])
    return max(0.0, now - ticks / os.sysconf("SC_CLK_TCK"))


def _innermost_frame(traceback: TracebackType | None) -> FrameType | None:
    frame = None
    while traceback is not None:
        frame, traceback = traceback.tb_frame, traceback.tb_next
    return frame


@contextmanager
def memory_bound(megabytes: int) -> Iterator[None]:
    """Let this process's address space grow by at most ``megabytes``.

    The bound is on growth, not the total, because tests call ``sgkit.cli.main`` in a
    process that may already hold torch; the previous limit is restored afterwards.
    """
    with open("/proc/self/statm") as statm:           # first field: size in pages
        size = int(statm.read().split()[0]) * resource.getpagesize()
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    limit = size + megabytes * 2**20
    if hard != resource.RLIM_INFINITY:
        limit = min(limit, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


#: Seconds until a deadline that rang during a garbage collection rings again.
RING_AGAIN = 0.01
collecting = False


def _note_collection(phase: str, info: dict) -> None:
    """Keep :data:`collecting` true while the garbage collector runs, and with it the
    finalisers (``__del__``) of what it frees."""
    global collecting
    collecting = phase == "start"


gc.callbacks.append(_note_collection)


@contextmanager
def deadline(seconds: float | None, started: float | None = None,
             stop: Stop | None = None) -> Iterator[None]:
    """Raise :class:`LimitReached` in the main thread ``seconds`` after ``started`` (a
    ``time.perf_counter()`` value; default now). ``None``: no limit. A timer set by
    someone else (pytest-timeout) is put back afterwards, less the time that passed.

    A process that ends at its limit passes ``stop``, called with the :class:`LimitReached`
    instead of raising it: unwinding the stack would run ``finally`` blocks and free what
    the command built (re-enabling the garbage collector after a big grounding costs half
    a second of collecting), all after the deadline."""
    if seconds is None:
        yield
        return

    def expire(signum: int, frame: FrameType | None) -> None:
        if collecting:           # in a finaliser an exception is printed and dropped:
            signal.setitimer(signal.ITIMER_REAL, RING_AGAIN)     # ring again just after
            return
        limit = LimitReached(f"timeout while {phase(frame)}", f"{seconds:g} s")
        if stop is not None:
            stop(limit)
        raise limit

    begun = time.perf_counter()
    remaining = seconds - (begun - (begun if started is None else started))
    previous = signal.signal(signal.SIGALRM, expire)
    outer, _ = signal.setitimer(signal.ITIMER_REAL, max(remaining, 1e-6))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer:
            signal.setitimer(signal.ITIMER_REAL,
                             max(outer - (time.perf_counter() - begun), 1e-6))


@contextmanager
def bounded(seconds: float | None, megabytes: int | None, started: float | None = None,
            stop: Stop | None = None) -> Iterator[None]:
    """Both limits: :func:`deadline` and :func:`memory_bound` (``None``: that one is off).
    Running out of memory inside is re-raised as :class:`LimitReached` ("memory while
    grounding"); the ``MemoryError`` stays attached as its cause."""
    with deadline(seconds, started, stop):
        try:
            if megabytes is None:
                yield
            else:
                with memory_bound(megabytes):
                    yield
        except MemoryError as error:
            where = phase(_innermost_frame(error.__traceback__))
            bound = "" if megabytes is None else f"{megabytes} MB"
            raise LimitReached(f"memory while {where}", bound) from error
