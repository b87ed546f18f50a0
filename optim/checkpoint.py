"""Checkpoints of a running solver, so that a killed run can be resumed exactly.

One file per run directory, ``checkpoint.pkl``: a dict of solver states written atomically
(temporary name, rename) whenever a solver saves, removed when the run completes. It is a pickle
of the run's own objects (pymoo's algorithm with its random state, the NLP's solved steps): load
only checkpoints this tool wrote.
"""

from __future__ import annotations

import os
import pickle
import signal
from pathlib import Path
from typing import Any

from optim.atomic import atomic_write_bytes

CHECKPOINT = "checkpoint.pkl"


class Checkpoint:
    """The solver states of one run directory (empty when there is none yet)."""

    def __init__(self, path: Path | None) -> None:
        self.path = Path(path) if path is not None else None
        self.data: dict[str, Any] = {}
        if self.path is not None and self.path.is_file():
            with self.path.open("rb") as handle:
                self.data = pickle.load(handle)  # noqa: S301 - the run's own file, see the module docstring

    @property
    def resumed(self) -> bool:
        return bool(self.data)

    def get(self, key: str, default: Any = None) -> Any:
        return self.data.get(key, default)

    def put(self, key: str, value: Any) -> None:
        """Store one solver's state and write the file atomically (a no-op without a path)."""
        self.data[key] = value
        if self.path is None:
            return
        atomic_write_bytes(self.path, pickle.dumps(self.data, protocol=pickle.HIGHEST_PROTOCOL))
        inject_fault("after_checkpoint")

    def remove(self) -> None:
        if self.path is not None:
            self.path.unlink(missing_ok=True)


def inject_fault(stage: str) -> None:
    """Test hook: ``OPTIM_KILL_AT=<stage>[:<count>]`` SIGKILLs this process at that stage (tests only).

    Lets the test suite kill a run at exact points (after a checkpoint, mid-generation, between the
    result files) instead of racing a timer.
    """
    target = os.environ.get("OPTIM_KILL_AT")
    if not target:
        return
    name, _, count = target.partition(":")
    if name != stage:
        return
    seen = int(os.environ.get("_OPTIM_KILL_SEEN", "0")) + 1
    os.environ["_OPTIM_KILL_SEEN"] = str(seen)
    if seen >= int(count or 1):
        os.kill(os.getpid(), signal.SIGKILL)
