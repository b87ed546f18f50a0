"""A population algorithm's checkpointed state: the whole pymoo algorithm, and its generations in the journal.

What a save writes does not grow with the run (:mod:`optim.checkpoint`): the algorithm
(population, random state, counters) is pickled without the problem it points at and replaces the
previous save, and the history row and front of each generation since the last save are appended
to the checkpoint's journal. A run restored from it continues with the same random state and the
same population, so that it ends with the front of the uninterrupted run, byte for byte.

The pickle names the classes and functions it holds by module path (pymoo's, and this package's
:class:`~optim.solvers.moead.ConstrainedMOEAD`, :class:`~optim.solvers.nsga2_arrays.ArrayNSGA2` — whose
population is pickled as its arrays —, :class:`~optim.solvers.survival.RankAndCrowdingOnArrays`,
:func:`~optim.solvers.moea.nsga3_tournament`…): moving one of them is a new checkpoint format
(:data:`optim.checkpoint.FORMAT`), so that a checkpoint of the old layout is refused in one line
rather than failing to unpickle.
"""

from __future__ import annotations

import base64
import importlib
import io
import pickle
import sys
import types
from dataclasses import dataclass

import numpy as np
from pymoo.core.algorithm import Algorithm

from optim.checkpoint import Checkpoint
from optim.errors import InputError
from optim.pymoo_problem import PymooAdapter

#: the checkpoint entry (state and journal records) of the population algorithm, the hybrid's start included
CHECKPOINT_KEY = "population"


@dataclass
class RestoredRun:
    """A population run as its checkpoint left it: the algorithm ready to continue, and what it recorded."""

    algorithm: Algorithm
    #: one history row per generation run so far (without hypervolume: that is filled in at the end)
    history: list[dict[str, float]]
    #: each generation's feasible front, pymoo's minimisation form, (front size, n_obj)
    fronts: list[np.ndarray]
    #: the generations the checkpoint accounts for (run.json's ``resumed_from_generation``)
    generations: int


def _module_attribute(module: str, name: str):
    return getattr(importlib.import_module(module), name)


class StatePickler(pickle.Pickler):
    """Pickles pymoo's ``@default_random_state`` functions by name (the decorator returns a closure,
    which pickle cannot find by itself; NSGA-III's and SMS-EMOA's tournaments are such functions)."""

    def reducer_override(self, obj):
        if isinstance(obj, types.FunctionType) and obj.__closure__ and "<locals>" in obj.__qualname__:
            cells = dict(zip(obj.__code__.co_freevars, obj.__closure__, strict=True))
            wrapped = cells["func"].cell_contents if "func" in cells else None
            if isinstance(wrapped, types.FunctionType):
                module = sys.modules.get(wrapped.__module__)
                if module is not None and getattr(module, wrapped.__name__, None) is obj:
                    return _module_attribute, (wrapped.__module__, wrapped.__name__)
        return NotImplemented


def save_state(checkpoint: Checkpoint, algorithm: Algorithm, adapter: PymooAdapter, history: list[dict[str, float]],
               fronts: list[np.ndarray], saved: int) -> None:
    """Save the whole algorithm, and journal the generations after the first ``saved`` (history row and front).

    Nothing is pickled for a run without a checkpoint file. The adapter's counters (evaluations,
    evaluation time in s, infeasible evaluations by constraint) are saved beside the algorithm.
    """
    if checkpoint.path is None:
        return
    algorithm.problem = None
    buffer = io.BytesIO()
    try:
        StatePickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(algorithm)
    finally:
        algorithm.problem = adapter
    records = [{"row": row, "front": front_text(front)}
               for row, front in zip(history[saved:], fronts[saved:], strict=True)]
    checkpoint.put(CHECKPOINT_KEY, {
        "algorithm": buffer.getvalue(), "generations": len(history),
        "n_evaluated": adapter.n_evaluated, "evaluation_seconds": adapter.evaluation_seconds,
        "infeasible": dict(adapter.infeasible),
    }, records)


def restore_state(checkpoint: Checkpoint, adapter: PymooAdapter, n_obj: int) -> RestoredRun | None:
    """The run the checkpoint holds, its algorithm pointed at ``adapter`` and the adapter's counters restored;
    None when the checkpoint holds no population state (a new run)."""
    state = checkpoint.get(CHECKPOINT_KEY)
    if state is None:
        return None
    algorithm = pickle.loads(state["algorithm"])  # noqa: S301 - the run's own checkpoint, hash-checked
    algorithm.problem = adapter
    adapter.n_evaluated, adapter.evaluation_seconds = state["n_evaluated"], state["evaluation_seconds"]
    adapter.infeasible.update(state["infeasible"])
    history, fronts = saved_generations(checkpoint, state["generations"], n_obj)
    return RestoredRun(algorithm, history, fronts, state["generations"])


def saved_generations(checkpoint: Checkpoint, generations: int, n_obj: int) -> tuple[list[dict], list[np.ndarray]]:
    """The history rows and fronts of the first ``generations`` generations, from the checkpoint's journal."""
    records = checkpoint.records(CHECKPOINT_KEY)[:generations]
    if len(records) < generations:  # the journal is hash-checked: only a hand-made header gets here
        raise InputError(f"{checkpoint.path}: refused: its journal holds {len(records)} of the "
                         f"{generations} generations it saved; start the run again")
    return [record["row"] for record in records], [front_array(record["front"], n_obj) for record in records]


def front_text(front: np.ndarray) -> str:
    """A front's float64 values, exactly, as base64 text for the journal (10× faster than JSON's decimal floats)."""
    return base64.b64encode(np.ascontiguousarray(front, dtype="<f8").tobytes()).decode("ascii")


def front_array(text: str, n_obj: int) -> np.ndarray:
    """The front :func:`front_text` wrote, (front size, ``n_obj``)."""
    return np.frombuffer(base64.b64decode(text), dtype="<f8").astype(float).reshape(-1, n_obj)
