"""Writing and reading checkpoints with torch, so that damage cannot pass unnoticed.

A checkpoint is a ``torch.save`` of plain data (a config, a vocabulary, the weights, the
loss history, ...), so it loads with ``weights_only=True`` and never runs code from a file.
It also stores a SHA-256 digest of its weights (:func:`write_checkpoint`): torch reads a
file whose tensor bytes were damaged without complaint, and a scorer with a few wrong
weights still plans, just badly, so a damaged checkpoint would otherwise go unnoticed.
``sgkit plan`` reads the same files without torch (:mod:`.inference`), with the same checks.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import torch

from .inference import check_checkpoint, weights_digest


def write_checkpoint(data: dict, path: str | Path) -> None:
    """``torch.save`` ``data`` (plain data with a ``"state_dict"``) and the digest of its
    weights, creating the folder. Every sgkit checkpoint is written here, so every one can
    be checked by :func:`read_checkpoint`; the same data gives the same bytes."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    plain = {key: value for key, value in data.items() if key != "digest"}
    torch.save({**plain, "digest": weights_digest(plain["state_dict"])}, path)


def read_checkpoint(path: str | Path, marker: str, kind: str) -> dict:
    """What a checkpoint file holds, or a one-line ValueError naming the file: missing, not
    a torch file, not an sgkit ``kind`` (its ``"format"`` entry is not ``marker``), or
    weights that do not match the digest :func:`write_checkpoint` stored."""
    return check_checkpoint(unpickle_checkpoint(path), path, marker, kind)


def unpickle_checkpoint(path: str | Path) -> object:
    """``torch.load`` with ``weights_only``: plain data only, never code (a pickle that
    would run code is refused). torch's warnings about foreign pickles are dropped: the
    one-line refusal says all there is to say."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return torch.load(path, map_location="cpu", weights_only=True)
    except FileNotFoundError:
        raise ValueError(f"{path}: no such checkpoint file") from None
    except Exception as error:     # any unpickling failure means: not a checkpoint
        raise ValueError(f"{path}: not an sgkit checkpoint "
                         f"(torch.load failed with {type(error).__name__})") from None
