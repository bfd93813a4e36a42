"""Object scores without torch: how ``sgkit plan --guidance gnn|gat`` starts in well under 1 s.

Issue 14 asks for a whole ``sgkit plan`` process, guided by a trained scorer, in under a
second on Taskography problems; scoring ~250 objects and planning on the kept ones takes
~0.2 s, but ``import torch`` alone costs several seconds of CPU. Scoring is one forward pass
of a small network, a few matrix products, so this module does it with numpy:

* :func:`load_scorer` reads an sgkit checkpoint without torch. A ``torch.save`` file is a
  zip archive whose ``data.pkl`` pickles the checkpoint's plain data; every tensor in it is
  rebuilt by ``torch._utils._rebuild_tensor_v2`` from a raw storage, the archive's file
  ``data/<key>``. :class:`_WeightsUnpickler` plays torch's part: its ``find_class`` allows
  only the handful of globals such a file needs (:data:`_ALLOWED`) and refuses anything
  else in one line, as ``torch.load(weights_only=True)`` does, so a checkpoint never runs
  code. The weights must match the digest :func:`weights_digest` that
  :func:`~.checkpoints.write_checkpoint` stored (both readers use this one function).
* :func:`ploi_logits` and :func:`gat_logits` are :class:`~.models.PLOIGNN`'s and
  :class:`~.models.GAT`'s forward passes (thesis 3.2.2) written again as array code, layer
  by layer, on the arrays of :func:`~.graphs.graph_arrays` (the one graph encoder, which
  training turns into tensors). ``tests/test_learning_inference.py`` checks the scores
  against torch's on problems of several domains.

Training, notebooks and the GAT's relation scores keep torch (:mod:`.training`).
"""

from __future__ import annotations

import hashlib
import pickle
import zipfile
from collections import OrderedDict
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..pddl import Domain, Problem
from ..pddl.model import is_variable
from .graphs import ObjectGraph, Vocabulary, graph_arrays

CHECKPOINT_FORMAT = "sgkit-object-scorer-1"
Weights = Mapping[str, np.ndarray]

#: torch's storage classes and the numpy dtype of their bytes.
_STORAGES = {"FloatStorage": np.float32, "DoubleStorage": np.float64,
             "HalfStorage": np.float16, "LongStorage": np.int64, "IntStorage": np.int32,
             "ShortStorage": np.int16, "CharStorage": np.int8, "ByteStorage": np.uint8,
             "BoolStorage": np.bool_}
#: Every global an sgkit checkpoint's pickle may name.
_ALLOWED = {("torch._utils", "_rebuild_tensor_v2"), ("collections", "OrderedDict")}
_ALLOWED |= {("torch", name) for name in _STORAGES}


# --- Reading a checkpoint --------------------------------------------------------------------

@dataclass(frozen=True)
class _Storage:
    """A storage class named by the pickle (``torch.FloatStorage``): only its dtype."""

    dtype: type


def _rebuild_tensor(storage: np.ndarray, offset: int, size: tuple[int, ...],
                    stride: tuple[int, ...], *_: object) -> np.ndarray:
    """``torch._utils._rebuild_tensor_v2`` for numpy: the strided view, copied. A view
    reaching outside its storage is refused (``as_strided`` would read foreign memory)."""
    if offset < 0 or any(s < 0 for s in stride) or len(size) != len(stride) or (
            0 not in size and offset + sum((n - 1) * s for n, s in zip(size, stride))
            >= len(storage)):
        raise pickle.UnpicklingError("a tensor reaches outside its storage")
    item = storage.itemsize
    view = np.lib.stride_tricks.as_strided(storage[offset:], shape=size,
                                           strides=[s * item for s in stride])
    return np.array(view)


class _WeightsUnpickler(pickle.Unpickler):
    """Unpickles ``data.pkl`` of a torch zip archive into plain data and numpy arrays."""

    def __init__(self, archive: zipfile.ZipFile, root: str) -> None:
        super().__init__(archive.open(f"{root}/data.pkl"))
        self.archive, self.root = archive, root
        order = archive.read(f"{root}/byteorder").decode() if (
            f"{root}/byteorder" in archive.namelist()) else "little"
        self.byteorder = "<" if order == "little" else ">"

    def find_class(self, module: str, name: str) -> object:
        if (module, name) not in _ALLOWED:
            raise pickle.UnpicklingError(f"global '{module}.{name}' is not allowed")
        if module == "torch":
            return _Storage(_STORAGES[name])
        return OrderedDict if name == "OrderedDict" else _rebuild_tensor

    def persistent_load(self, saved_id: object) -> np.ndarray:
        """A storage: ``('storage', class, key, location, numel)`` -> the bytes as an array."""
        if not (isinstance(saved_id, tuple) and len(saved_id) == 5 and saved_id[0] == "storage"
                and isinstance(saved_id[1], _Storage)):
            raise pickle.UnpicklingError(f"unknown persistent id {saved_id!r:.60}")
        dtype = np.dtype(saved_id[1].dtype).newbyteorder(self.byteorder)
        raw = self.archive.read(f"{self.root}/data/{saved_id[2]}")
        stored = np.frombuffer(raw, dtype=dtype, count=int(saved_id[4]))
        return stored.astype(dtype.newbyteorder("="))          # native order, writable


def unpickle_weights(path: str | Path) -> object:
    """What a ``torch.save`` file holds, tensors as numpy arrays; torch is not imported.

    A one-line ValueError for a missing file, a file that is not a torch archive, and a
    pickle naming any global besides :data:`_ALLOWED` (it could run code)."""
    try:
        with zipfile.ZipFile(path) as archive:
            pickles = [name for name in archive.namelist() if name.endswith("/data.pkl")]
            if len(pickles) != 1:
                raise pickle.UnpicklingError("not a torch archive: no data.pkl")
            return _WeightsUnpickler(archive, pickles[0].rsplit("/", 1)[0]).load()
    except FileNotFoundError:
        raise ValueError(f"{path}: no such checkpoint file") from None
    except pickle.UnpicklingError as error:       # what this module refuses, and why
        raise ValueError(f"{path}: not an sgkit checkpoint ({error})") from None
    except Exception as error:     # any other unpickling failure means: not a checkpoint
        raise ValueError(f"{path}: not an sgkit checkpoint "
                         f"(unpickling failed with {type(error).__name__})") from None


def weights_digest(weights: Mapping[str, object]) -> str:
    """SHA-256 over every weight's name, dtype (torch's name for it), shape and bytes, in
    order. The weights are numpy arrays or CPU tensors, read as arrays, so that the torch
    and the numpy reader compute the very same digest."""
    digest = hashlib.sha256()
    for name, value in weights.items():
        array = np.asarray(value)
        digest.update(f"{name}:torch.{array.dtype}:{tuple(array.shape)}:".encode())
        digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()


def check_checkpoint(data: object, path: str | Path, marker: str, kind: str) -> dict:
    """``data`` if it is an sgkit ``kind`` (its ``"format"`` entry is ``marker``) whose
    weights match their stored digest; else a one-line ValueError naming the file. (The
    checks of both readers, :func:`load_scorer` and :func:`~.checkpoints.read_checkpoint`.)"""
    found = data.get("format") if isinstance(data, dict) else None
    if found != marker:
        raise ValueError(f"{path}: not an sgkit {kind} (no '{marker}' marker"
                         + (f"; it is a '{found}' checkpoint)" if found else ")"))
    if "digest" not in data:
        raise ValueError(f"{path}: sgkit {kind} without a weights digest (written before "
                         "sgkit stored one: python scripts/resave_checkpoints.py FILE adds it)")
    with damaged_checkpoint(path):
        if weights_digest(data["state_dict"]) != data["digest"]:
            raise ValueError("its weights do not match their digest")
    return data


@contextmanager
def damaged_checkpoint(path: str | Path) -> Iterator[None]:
    """Missing entries or mismatched weights inside the block become one line naming the
    file: a checkpoint with the right marker but the wrong contents."""
    try:
        yield
    except (KeyError, TypeError, ValueError, RuntimeError) as error:
        first_line = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ValueError(f"{path}: damaged sgkit checkpoint ({first_line})") from None


# --- The forward passes --------------------------------------------------------------------------

def relu(x: np.ndarray) -> np.ndarray:
    return np.maximum(x, 0.0)


def mlp(weights: Weights, name: str, x: np.ndarray, last_relu: bool = True) -> np.ndarray:
    """:func:`~.models.mlp`: Linear (``name.0``), ReLU, Linear (``name.2``)[, ReLU]."""
    hidden = relu(x @ weights[f"{name}.0.weight"].T + weights[f"{name}.0.bias"])
    out = hidden @ weights[f"{name}.2.weight"].T + weights[f"{name}.2.bias"]
    return relu(out) if last_relu else out


def arcs(graph: ObjectGraph) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`~.models.arcs`: every edge forwards then backwards, with a direction flag."""
    senders, receivers = graph.edge_index
    count = len(graph.edge_features)
    forward = np.hstack([graph.edge_features, np.zeros((count, 1), np.float32)])
    backward = np.hstack([graph.edge_features, np.ones((count, 1), np.float32)])
    return (np.concatenate([senders, receivers]), np.concatenate([receivers, senders]),
            np.vstack([forward, backward]))


def sum_incoming(values: np.ndarray, receivers: np.ndarray, nodes: int) -> np.ndarray:
    """Row ``i``: the sum of ``values`` over the arcs whose receiver is node ``i``."""
    total = np.zeros((nodes, values.shape[1]), values.dtype)
    np.add.at(total, receivers, values)
    return total


def mean_incoming(values: np.ndarray, receivers: np.ndarray, nodes: int) -> np.ndarray:
    """PLOI's aggregator: the mean over incoming arcs (0 for a node without any)."""
    count = np.maximum(np.bincount(receivers, minlength=nodes), 1).astype(values.dtype)
    return sum_incoming(values, receivers, nodes) / count[:, None]


def softmax_incoming(scores: np.ndarray, receivers: np.ndarray, nodes: int) -> np.ndarray:
    """``exp(score)`` normalised over each receiver's incoming arcs, per head."""
    largest = np.full((nodes, scores.shape[1]), -np.inf, scores.dtype)
    np.maximum.at(largest, receivers, scores)
    weights = np.exp(scores - largest[receivers])
    return weights / sum_incoming(weights, receivers, nodes)[receivers]


def ploi_logits(weights: Weights, graph: ObjectGraph, steps: int) -> np.ndarray:
    """:class:`~.models.PLOIGNN`: encode, ``steps`` rounds of edge then node updates, decode."""
    senders, receivers, features = arcs(graph)
    nodes = graph.num_nodes
    v, e = mlp(weights, "encode_node", graph.node_features), mlp(weights, "encode_edge", features)
    for _ in range(steps):
        e = mlp(weights, "update_edge", np.hstack([e, v[receivers], v[senders]]))
        v = mlp(weights, "update_node", np.hstack([v, mean_incoming(e, receivers, nodes)]))
    return mlp(weights, "decode", v, last_relu=False)[:, 0]


def gat_logits(weights: Weights, graph: ObjectGraph, steps: int, heads: int) -> np.ndarray:
    """:class:`~.models.GAT`'s object logits: attention-weighted messages, ``steps`` times."""
    senders, receivers, features = arcs(graph)
    nodes = graph.num_nodes
    v, e = mlp(weights, "encode_node", graph.node_features), mlp(weights, "encode_edge", features)
    for _ in range(steps):
        scores = mlp(weights, "attention", np.hstack([v[receivers], v[senders]]), False)
        alpha = softmax_incoming(scores, receivers, nodes)
        b = mlp(weights, "message", np.hstack([v[senders], e]))
        weighted = np.repeat(alpha, b.shape[1] // heads, axis=1) * b
        v = mlp(weights, "update_node", np.hstack([v, sum_incoming(weighted, receivers, nodes)]))
        e = b
    return mlp(weights, "decode_node", v, last_relu=False)[:, 0]


# --- The scorer ----------------------------------------------------------------------------

@dataclass(frozen=True)
class NumpyScorer:
    """A checkpoint's object scorer on numpy: the scores :meth:`~.training.TrainedModel.scores`
    gives, from the same graph and weights."""

    model: str                        # "gnn" or "gat"
    spatial: bool
    steps: int
    heads: int
    vocabulary: Vocabulary
    weights: dict[str, np.ndarray]

    def logits(self, graph: ObjectGraph) -> np.ndarray:
        if self.model == "gat":
            return gat_logits(self.weights, graph, self.steps, self.heads)
        return ploi_logits(self.weights, graph, self.steps)

    def scores(self, domain: Domain, problem: Problem) -> dict[str, float]:
        """Each object's predicted importance, a probability (the vocabulary is checked)."""
        graph = graph_arrays(domain, problem, self.spatial, self.vocabulary)
        probabilities = 1.0 / (1.0 + np.exp(-self.logits(graph).astype(np.float64)))
        return {name: float(p) for name, p in zip(graph.objects, probabilities)
                if not is_variable(name)}


def load_scorer(path: str | Path) -> NumpyScorer:
    """The object scorer of a checkpoint, without torch; one-line errors as
    :meth:`~.scorer.ScorerModel.load` gives them."""
    data = check_checkpoint(unpickle_weights(path), path, CHECKPOINT_FORMAT, "checkpoint")
    with damaged_checkpoint(path):
        config = data["config"]
        if config["model"] not in ("gnn", "gat"):
            raise ValueError(f"unknown model '{config['model']}'")
        return NumpyScorer(config["model"], bool(config["spatial"]), int(config["steps"]),
                           int(config["heads"]), Vocabulary.from_dict(data["vocabulary"]),
                           dict(data["state_dict"]))
