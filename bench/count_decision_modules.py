"""How many mdrlbt modules one decision passes through, from ``Learn.tick`` to the world's
step and back.

    python bench/count_decision_modules.py [TREE] [--returns] [--ticked]
    # default trees/exp1_bt_ppo.yaml

The tree is prepared for training in one copy (so no other copy's tick interleaves) and run
for ``WARM_UP`` control steps, until its brains are past their first decisions; then one
more control step is taken under ``sys.setprofile`` (the next one whose decision is new,
not held). Counting starts when ``Learn.tick`` is
entered, or where a parked Learn's request is renewed (``ParkedSlots.wake``: its tree is not
ticked; ``--ticked`` clears the loop's wakers so that it is), and ends with the control
step. A module is *entered* when a function of it is
called; with ``--returns`` also when a call returns into it (the loop that called the brain,
the tree that ticked the node). "Crossings" count the calls (and returns) from one module
into another. Two counts:

- every module: the learner's own modules (networks, normalizers, sampling, buffers) too;
- the run path: the learner (its ``act``, ``record``, ``ready``) and the world (its
  ``observe``, ``set_actions``, ``step``) each counted as one stop, not what they call: the
  algorithm and the physics are the two ends of the path, the rest is the path.

The step must be a plain decision: no learner update (the buffer is far from full) and no
episode end. Runs with the code on ``PYTHONPATH`` (the layout before the run path was
untangled is handled too, so the same script counts both).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from types import FrameType
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import mdrlbt  # noqa: E402

PACKAGE = Path(mdrlbt.__file__).resolve().parent
ROOT = Path(__file__).resolve().parents[1]
WARM_UP = 60
STARTS = {
    ("mdrlbt.learning.action_node", "tick"),
    ("mdrlbt.learning.brains", "wake"),
    ("mdrlbt.learning.parking", "wake"),  # the layout before ParkedSlots joined the brains
}
"""Where a decision starts: a Learn node's tick, or the renewal of a parked Learn's request."""
WORLD = ("mdrlbt.sim.world",)
ACTION_REPEAT = 3
"""The tree's ``action_repeat``: one step in three decides anew, the others hold."""
LEARNERS = ("mdrlbt.rl.ppo", "mdrlbt.rl.sac", "mdrlbt.rl.sac_discrete")


def module_of(filename: str) -> str | None:
    try:
        relative = Path(filename).resolve().relative_to(PACKAGE)
    except ValueError:
        return None
    parts = list(relative.with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(["mdrlbt", *parts])


def control_step(tree: Path, ticked: bool) -> Callable[[], Any]:
    """One training control step of ``tree`` in one copy; with ``ticked``, its tree is
    ticked on every step (no parking)."""
    try:
        from mdrlbt.run.prepare import prepare

        loop = prepare(tree, 1, 3).loop
        if ticked:
            loop.wakers.clear()
        return loop.step
    except ImportError:  # the layout before the run path (training.setup)
        from mdrlbt.training.setup import prepare as old_prepare  # type: ignore[import-not-found]
        from mdrlbt.training.setup import start_session  # type: ignore[import-not-found]

        return start_session(old_prepare(tree, 1, 3), 3).runner.step


def count(
    step: Callable[[], Any], leaves: tuple[str, ...], returns: bool = False
) -> tuple[list[str], int, str]:
    """The modules of one decision in the order first met, how many times the decision
    crossed from one module into another (calls and returns), and where it started."""
    met: list[str] = []
    crossings = [0]
    state: dict[str, Any] = {"on": False, "leaf": None, "start": "nowhere"}

    def meet(module: str | None, other: str | None) -> None:
        if module is None:
            return
        if module != other:
            crossings[0] += 1
        if module not in met:
            met.append(module)

    def profile(frame: FrameType, event: str, arg: object) -> None:
        if event not in ("call", "return"):
            return
        if state["leaf"] is not None:  # inside a leaf: only its own return counts
            if event == "return" and frame is state["leaf"]:
                state["leaf"] = None
                if returns:
                    back = frame.f_back
                    here = module_of(frame.f_code.co_filename)
                    meet(module_of(back.f_code.co_filename) if back else None, here)
            return
        module = module_of(frame.f_code.co_filename)
        if not state["on"]:
            if event == "call" and (module, frame.f_code.co_name) in STARTS:
                state["on"] = True
                state["start"] = f"{module}:{frame.f_code.co_qualname}"
            if not state["on"]:
                return
        caller = frame.f_back
        caller_module = module_of(caller.f_code.co_filename) if caller else None
        if event == "call":
            meet(module, caller_module)
            if module in leaves:
                state["leaf"] = frame
        elif returns:
            meet(caller_module, module)

    sys.setprofile(profile)
    try:
        step()
    finally:
        sys.setprofile(None)
    return met, crossings[0], state["start"]


def main() -> None:
    flags = ("--returns", "--ticked")
    args = [arg for arg in sys.argv[1:] if arg not in flags]
    returns, ticked = (flag in sys.argv[1:] for flag in flags)
    tree = Path(args[0]) if args else ROOT / "trees" / "exp1_bt_ppo.yaml"
    step = control_step(tree, ticked)
    for _ in range(WARM_UP):
        if step() is not None:
            raise SystemExit("an episode ended during the warm-up; choose another WARM_UP")
    for label, leaves in (("every module", WORLD), ("the run path", WORLD + LEARNERS)):
        for _ in range(ACTION_REPEAT):  # the next step whose decision is new (not held)
            met, crossings, start = count(step, leaves, returns)
            if any(module in met for module in LEARNERS):
                break
        print(f"{label}: {len(met)} modules, {crossings} crossings between modules, from {start}")
        for module in met:
            print(f"    {module}")


if __name__ == "__main__":
    main()
