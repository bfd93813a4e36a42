"""The results store: an append-only JSON-lines file that survives being killed.

A benchmark of thousands of runs will be interrupted (a laptop lid, a cluster job's wall
time, a ``kill -9``), so the store is built so that an interruption loses nothing finished:

* one line per result, written with one ``write`` and then ``fsync``'d, so a result the
  runner has recorded is on disk before the next run is counted as done;
* only ever appended to, so earlier results cannot be damaged by a later crash;
* read back tolerantly: a process killed in the middle of a ``write`` leaves at most one
  half-written *last* line, which is ignored (``incomplete_line`` says where, so the
  commands can say so) and cut off before anything is appended. A bad line anywhere else
  means the file was edited or damaged, and is an error;
* written by one ``sgkit bench run`` at a time (:meth:`Store.locked`): two runs on one
  store would both do every missing run, and each would see the other's records appear.

Two kinds of line share the file: ``"kind": "result"`` (one planner on one task, keyed by
``(planner, task)``; rerunning skips the keys present) and ``"kind": "session"`` (one per
``sgkit bench run``: its command, machine, load and, when it ends normally, its duration),
which the report uses to say how the numbers were made.
"""

from __future__ import annotations

import fcntl
import json
import os
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

Record = dict[str, Any]


class StoreError(Exception):
    """The store file is damaged other than by an interrupted last write."""


class Store:
    """An append-only JSON-lines results file (created on first write)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self._tail_checked = False      # whether a killed write's partial line was cut
        self.incomplete_line: int | None = None     # its line number, when lines() saw one

    def lines(self) -> list[Record]:
        """Every complete line, in file order."""
        if not self.path.is_file():
            return []
        text = self.path.read_text(errors="replace")
        lines = text.split("\n")
        records = []
        for number, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError:
                if number == len(lines):      # the unterminated last line of a killed write
                    self.incomplete_line = number
                    continue
                raise StoreError(f"{self.path}:{number}: not a JSON line; the store is "
                                 "damaged (only its last line may be incomplete)") from None
        return records

    def results(self) -> list[Record]:
        """The result records; if a key occurs twice (two runs raced), the first counts."""
        seen: dict[tuple[str, str], Record] = {}
        for record in self.lines():
            if record.get("kind") == "result":
                seen.setdefault(key(record), record)
        return list(seen.values())

    def sessions(self) -> list[Record]:
        return [r for r in self.lines() if r.get("kind") in ("session", "session-end")]

    def done(self) -> set[tuple[str, str]]:
        """The ``(planner, task)`` pairs already recorded."""
        return {key(r) for r in self.results()}

    def append(self, record: Record) -> None:
        """Write one line and force it to disk before returning."""
        if not self._tail_checked:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._cut_partial_line()
            self._tail_checked = True
        line = json.dumps(record, sort_keys=True) + "\n"
        with open(self.path, "a") as stream:
            stream.write(line)
            stream.flush()
            os.fsync(stream.fileno())

    @contextmanager
    def locked(self) -> Iterator[None]:
        """Hold the store for this process, or a StoreError if another process holds it.

        An advisory ``flock`` on the file itself: the kernel drops it when the holder
        exits, however it exits, so a killed run never leaves a stale lock behind.
        """
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "a") as stream:
            try:
                fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise StoreError(f"{self.path}: another sgkit bench run is writing this store; "
                                 "wait for it (a rerun then resumes) or use another "
                                 "--out") from None
            yield

    def _cut_partial_line(self) -> None:
        """Drop an unterminated last line, left by a write that was killed halfway (once per
        store: after that, this process's own whole-line writes keep the file terminated)."""
        if not self.path.is_file() or self.path.stat().st_size == 0:
            return
        with open(self.path, "rb+") as stream:
            data = stream.read()
            if not data.endswith(b"\n"):
                stream.truncate(data.rfind(b"\n") + 1)


def key(record: Record) -> tuple[str, str]:
    return record["planner"], record["task"]
