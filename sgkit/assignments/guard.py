"""Refusing a submission that hands the graded work back to sgkit.

An assignment asks for h_add, a search or a loss; sgkit already has each of them, so the
shortest "answer" is a call to sgkit's own. Reading the student's source for such calls is
hopeless (an alias, a helper, ``sgkit.planner.solve`` that reaches the search indirectly),
so the checkers watch at *run time*: while the student's function runs, every function of
the forbidden modules (and every method of their classes) has its code object swapped for a
tripwire, and a call to any of them, however it was reached, raises :class:`ForbiddenCall`
and is remembered. Swapping ``__code__`` rather than a module attribute also catches the
names a student imported before grading began. Nothing is slowed down: no tracing, and the
original code objects are back the moment the student's function returns.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import sys
from contextlib import contextmanager
from functools import lru_cache
from types import CodeType, FunctionType, ModuleType
from typing import Iterable, Iterator


class ForbiddenCall(BaseException):
    """A student's code called sgkit's implementation of what it was asked to write.

    A BaseException, so that a student's ``except Exception`` cannot swallow it; and the
    guard remembers every trip, so that even a bare ``except:`` does not hide one.
    """


_TRIPPED: list[str] = []
_NAMES: dict[CodeType, str] = {}        # a tripwire's code object -> the function it replaced


def _tripped() -> None:
    """Called by every tripwire: note which function it replaced, then refuse."""
    name = _NAMES.get(sys._getframe(1).f_code, "an sgkit function")
    _TRIPPED.append(name)
    raise ForbiddenCall(f"calls {name}, sgkit's own implementation: write it yourself")


def _tripwire(*args, **kwargs):      # runs with the replaced function's globals: builtins only
    __import__("sgkit.assignments.guard", fromlist=["_tripped"])._tripped()


def _functions(owner: object, module: str) -> Iterator[FunctionType]:
    """The plain functions of a module or class that were defined in ``module``."""
    for value in vars(owner).values():
        value = getattr(value, "__func__", value)               # static and class methods
        value = getattr(value, "__wrapped__", value)            # functools.cache and kin
        value = getattr(value, "fget", None) or getattr(value, "func", None) or value
        if isinstance(value, FunctionType) and value.__module__ == module:
            yield value
        elif inspect.isclass(value) and value.__module__ == module and owner is not value:
            yield from _functions(value, module)


def _modules(names: Iterable[str]) -> Iterator[ModuleType]:
    """The named modules, and every submodule of a named package."""
    for name in names:
        module = importlib.import_module(name)
        yield module
        for info in pkgutil.walk_packages(getattr(module, "__path__", []), name + "."):
            yield importlib.import_module(info.name)


@lru_cache(maxsize=None)
def forbidden_functions(*modules: str, allow: tuple[str, ...] = ()) -> tuple[FunctionType, ...]:
    """Every function in ``modules`` (packages include their submodules) except those whose
    ``__qualname__`` is in ``allow`` (``extract_plan``: a helper the notebook offers)."""
    allowed, seen, found = set(allow), set(), []
    for module in _modules(modules):
        for function in _functions(module, module.__name__):
            if function.__qualname__ not in allowed and function.__closure__ is None \
                    and id(function) not in seen:
                seen.add(id(function))
                found.append(function)
    return tuple(found)


@contextmanager
def forbid(functions: Iterable[FunctionType]) -> Iterator[list[str]]:
    """While the block runs, calling any of ``functions`` raises :class:`ForbiddenCall`;
    the yielded list collects the names of those that were called."""
    functions = list(functions)
    originals = [function.__code__ for function in functions]
    start = len(_TRIPPED)
    for function, code in zip(functions, originals):
        function.__code__ = _tripwire.__code__.replace(
            co_name=code.co_name, co_qualname=code.co_qualname, co_filename=code.co_filename)
        _NAMES[function.__code__] = f"{function.__module__}.{function.__qualname__}"
    trips: list[str] = []
    try:
        yield trips
    finally:
        for function, code in zip(functions, originals):
            function.__code__ = code
        trips.extend(dict.fromkeys(_TRIPPED[start:]))
        del _TRIPPED[start:]
