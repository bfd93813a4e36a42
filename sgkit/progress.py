"""Progress bars that read well wherever they end up: a terminal, a notebook, or a log.

tqdm redraws its bar in place with ``\\r``. That is right on a terminal, but when stderr is
a file or a CI log the redraws pile up into one enormous line. :func:`progress` is the one
way sgkit makes a bar: a widget in a notebook, tqdm's bar on a terminal, and otherwise one
plain line every :data:`PERIOD` seconds (and a last one when the bar ends).
"""

from __future__ import annotations

import sys
from typing import IO, Any, Iterable

from tqdm import tqdm as text_bar
from tqdm.autonotebook import tqdm as auto_bar     # the widget's class in a notebook

#: Seconds between two progress lines when stderr is not a terminal.
PERIOD = 5.0


class _LineWriter:
    """A stream for tqdm that turns each in-place redraw into a line of its own."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream

    def write(self, text: str) -> None:
        line = text.replace("\r", "").rstrip()
        if line:
            self.stream.write(line + "\n")

    def flush(self) -> None:
        self.stream.flush()

    def __getattr__(self, name: str) -> Any:      # encoding, isatty, ... of the stream
        return getattr(self.stream, name)


def progress(iterable: Iterable | None = None, **options: Any) -> text_bar:
    """A tqdm bar on stderr (tqdm's options), shaped for where stderr goes."""
    if auto_bar is not text_bar:                   # in a notebook: the widget
        return auto_bar(iterable, **options)
    stream = options.pop("file", None) or sys.stderr
    if not (hasattr(stream, "isatty") and stream.isatty()):
        options.update(file=_LineWriter(stream), mininterval=PERIOD, ascii=True)
        return text_bar(iterable, **options)
    return text_bar(iterable, file=stream, **options)
