"""Torch's thread settings for small graphs, and seeded runs that repeat exactly.

Every torch loop of sgkit over object graphs (training, a trained model's scores, the
notebooks' layers) runs inside one of these context managers; each gives the caller back
the setting it found.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import torch


@contextmanager
def one_torch_thread() -> Iterator[None]:
    """Run torch on one thread, then give the caller back its setting.

    Object graphs are small (hundreds of rows), so each operation is too short to share:
    measured on this 2-core machine under load, a training step took 0.01 s on one thread
    and 0.3-0.5 s on two, which spent their time waiting for each other. So every torch
    loop over small graphs runs inside it: training and inference, and
    :func:`sgkit.learning.layers.train_node_classifier`.
    """
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)


@contextmanager
def reproducible(seed: int) -> Iterator[None]:
    """Seeded, deterministic and on one thread; the caller's settings come back after.

    The global random generator is forked, so training does not disturb the caller's.
    """
    deterministic = torch.are_deterministic_algorithms_enabled()
    torch.use_deterministic_algorithms(True)
    try:
        with one_torch_thread(), torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            yield
    finally:
        torch.use_deterministic_algorithms(deterministic)
