"""Showing library code inside a notebook, as aima-python's notebooks do.

The notebooks teach from the code that actually runs: rather than pasting a copy of an
algorithm into a cell (which would drift from the library), they display its source.
"""

from __future__ import annotations

import inspect
import textwrap


def source_markdown(obj: object) -> str:
    """The source of a function, class or module as a fenced Markdown code block."""
    return "```python\n" + textwrap.dedent(inspect.getsource(obj)).rstrip() + "\n```"


def show_source(obj: object) -> None:
    """Display ``obj``'s source code in the notebook cell's output."""
    from IPython.display import Markdown, display

    display(Markdown(source_markdown(obj)))
