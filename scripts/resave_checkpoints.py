"""Re-save sgkit checkpoints with the digest of their weights (sgkit.learning.checkpoints).

    python scripts/resave_checkpoints.py                   # every data/models/*.pt
    python scripts/resave_checkpoints.py data/models/x.pt  # just these

A checkpoint written before sgkit stored digests is refused by ``TrainedModel.load`` and
``ActionModel.load``; this adds the digest and changes nothing else. It then proves that
the ordinary save path (the one training uses) writes the very same bytes: the model is
loaded and saved again under the same file name (torch names the archive after the file)
and compared byte for byte, so retraining with the same seed still reproduces the file.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from sgkit.learning.actions import ACTION_FORMAT, ActionModel
from sgkit.learning.checkpoints import unpickle_checkpoint, write_checkpoint
from sgkit.learning.inference import CHECKPOINT_FORMAT
from sgkit.learning.training import TrainedModel
from sgkit.paths import models_dir

READERS = {CHECKPOINT_FORMAT: TrainedModel, ACTION_FORMAT: ActionModel}


def resave(path: Path) -> str:
    """Add the digest to ``path`` in place; what was done, in words."""
    data = unpickle_checkpoint(path)
    if not isinstance(data, dict) or "state_dict" not in data:
        raise ValueError(f"{path}: not an sgkit checkpoint")
    write_checkpoint(data, path)
    reader = READERS.get(data.get("format"))
    if reader is None:
        return f"{path}: digest added (format '{data.get('format')}' not reloaded)"
    with tempfile.TemporaryDirectory() as folder:
        again = Path(folder) / path.name
        reader.load(path).save(again)
        if again.read_bytes() != path.read_bytes():
            raise ValueError(f"{path}: saving the loaded model gives different bytes")
    return f"{path}: digest added; load and save give the same bytes"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="*", type=Path,
                        help=f"checkpoints (default: every {models_dir()}/*.pt)")
    args = parser.parse_args(argv)
    for path in args.paths or sorted(models_dir().glob("*.pt")):
        try:
            print(resave(path))
        except ValueError as error:
            print(error, file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
