"""Declarations of the learning nodes (names and ports only; no torch, no mujoco).

``Learn`` is a learning action node: an option whose episode starts when it is first ticked
and ends when its goal holds (SUCCESS), fails, or runs out of ``max_steps`` (paper §4.2,
Algorithm 2). ``LearningSequence`` and ``LearningFallback`` are learning composite nodes: a
policy picks which child to tick next (``mode="step"``, each time one finishes) or a whole
order at the start (``mode="order"``, the literal Algorithm 1), with the reward of §4.4.

Until training attaches a brain, they compile to stand-ins that refuse to tick
(:mod:`mdrlbt.bt.unavailable`); the trainer registers the real classes over these.
"""

from __future__ import annotations

from mdrlbt.bt.registry import Category, NodeType, PortSpec
from mdrlbt.bt.unavailable import UnavailableLearningAction, UnavailableLearningComposite

LEARNING_MODES = ("step", "order")
REWARD_MODES = ("sum", "discounted")

_BRAIN = PortSpec("brain", str, description="Name of the brain (policy) this node uses.")
_BRAIN_FILE = PortSpec(
    "brain_file",
    str,
    default="",
    description="The brain's ONNX file, relative to the tree file, for a program that runs "
    "the exported tree (mdrlbt export writes it); mdrlbt runs the brain named by 'brain'.",
)

REWARD_PORTS = (
    ("success_reward", "Reward on success", 1.0),
    ("failure_reward", "Reward on failure", -1.0),
    ("step_penalty", "Reward added every step", 0.0),
    ("wall_penalty", "Reward on a wall contact", 0.0),
    ("violation_penalty", "Reward on a broken rule", 0.0),
    ("task_reward", "Reward per task completed while the node runs", 0.0),
    ("item_reward", "Reward per item picked up while the node runs", 0.0),
    ("progress_reward", "Reward per metre moved toward the node's target", 0.0),
)
"""A ``Learn`` node's reward constants: port name, description, default. A port left out
takes the brain's ``rewards:`` value, else the scenario's (its task file's ``reward:`` block,
see ``mdrlbt.run.scenario.ScenarioRewards``), else this default."""

LEARN = NodeType(
    "Learn",
    Category.ACTION,
    (
        _BRAIN,
        _BRAIN_FILE,
        PortSpec(
            "goal",
            str,
            default="",
            description='reach | task | hold | complete | "": reach an object, finish a task '
            "by name, pick up and hold an item, finish every task of the episode, or none "
            "(run until halted).",
        ),
        PortSpec(
            "target",
            str,
            default="",
            description="Object of 'reach' (e.g. 'victim'), task of 'task' or item of 'hold' "
            "(e.g. 'extinguisher'); unused otherwise.",
        ),
        PortSpec("max_steps", int, default=0, description="Step limit; 0: none."),
        *(
            PortSpec(
                name,
                float,
                default=None,
                description=f"{text} (default: the brain's "
                f"'rewards: {{{name}: ...}}', else the scenario's, else {default})",
            )
            for name, text, default in REWARD_PORTS
        ),
    ),
    0,
    0,
    UnavailableLearningAction,
    "Learning action node: a policy acts until the goal holds (Algorithm 2).",
    learning=True,
    drives=True,
)


def _composite(name: str, description: str) -> NodeType:
    return NodeType(
        name,
        Category.CONTROL,
        (
            _BRAIN,
            _BRAIN_FILE,
            PortSpec(
                "mode",
                str,
                default="step",
                choices=LEARNING_MODES,
                description="'step': choose each next child; 'order': choose a whole order.",
            ),
            PortSpec("time_reward", float, default=0.0, description="Reward per second."),
            PortSpec(
                "success_value",
                float,
                default=1.0,
                description="f2 of equation (11): reward of a normal child that succeeded.",
            ),
            PortSpec(
                "failure_value",
                float,
                default=-1.0,
                description="f2 of equation (11): reward of a normal child that failed.",
            ),
            PortSpec(
                "reward_scale",
                float,
                default=1.0,
                description="Factor on every child's reward (equation 12's normalization).",
            ),
            PortSpec(
                "reward_mode",
                str,
                default="sum",
                choices=REWARD_MODES,
                description="'sum': equation (12)'s sum of a child's rewards; 'discounted': "
                "each step's reward discounted within the child's run (sum of gamma^j r_j).",
            ),
        ),
        1,
        None,
        UnavailableLearningComposite,
        description,
        learning=True,
    )


LEARNING_SEQUENCE = _composite(
    "LearningSequence", "Learning composite node: learns the order of its children."
)
LEARNING_FALLBACK = _composite(
    "LearningFallback", "Learning composite node: learns which child to try first."
)
LEARNING_TYPES = (LEARN, LEARNING_SEQUENCE, LEARNING_FALLBACK)
