"""Shape checks of transition batches name the field and the expected shape."""

import re

import numpy as np
import pytest

from mdrlbt.rl.errors import TransitionError
from mdrlbt.rl.transitions import ActionSpace, Transitions


def _batch(**changes) -> Transitions:
    fields = {
        "slots": np.arange(2),
        "obs": np.zeros((2, 3), dtype=np.float32),
        "actions": np.zeros(2, dtype=np.int64),
        "rewards": np.zeros(2, dtype=np.float32),
        "steps": np.ones(2, dtype=np.float32),
        "terminated": np.zeros(2, dtype=bool),
        "truncated": np.zeros(2, dtype=bool),
        "next_obs": np.zeros((2, 3), dtype=np.float32),
    }
    fields.update(changes)
    return Transitions(**fields)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (
            {"obs": np.zeros((2, 4))},
            "transitions.obs has shape (2, 4), expected (2, 3) (2 slots, 3 observations, "
            "5 actions)",
        ),
        (
            {"masks": np.ones((2, 4), dtype=bool)},
            "transitions.masks has shape (2, 4), expected (2, 5) (2 slots, 3 observations, "
            "5 actions)",
        ),
        ({"steps": np.zeros(2)}, "transitions.steps must be >= 1 (control steps spanned)"),
    ],
)
def test_bad_batches_are_reported(changes: dict, message: str) -> None:
    with pytest.raises(TransitionError, match=f"^{re.escape(message)}$"):
        _batch(**changes).check(3, ActionSpace(discrete=True, size=5))
