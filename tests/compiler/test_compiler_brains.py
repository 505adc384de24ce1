"""Brains and learning nodes: settings validated with BrainSettings (errors at the key's
position), brain references, and action spaces agreeing across nodes sharing a brain."""

from __future__ import annotations

import re

import pytest

from mdrlbt.bt.errors import TickError
from mdrlbt.compiler import check, compile_tree
from mdrlbt.testing import document, node

NAV = {"algorithm": "ppo", "actions": "move4"}
PLAN = {"algorithm": "sac"}


def learn(name: str, brain: str = "nav"):  # noqa: ANN201
    return node("Learn", name=name, brain=brain, goal="reach")


def learning_sequence(brain: str, *children):  # noqa: ANN001, ANN201
    return node("LearningSequence", *children, brain=brain)


CASES = [
    (
        "a valid learning tree",
        learning_sequence("plan", learn("a"), learn("b")),
        {"nav": NAV, "plan": PLAN},
        [],
    ),
    (
        "unknown brain with a suggestion",
        learn("a", brain="navv"),
        {"nav": NAV},
        [
            "tree.xml:2:24: error: Learn: unknown brain 'navv' "
            "(did you mean 'nav'? brains in this file: 'nav')"
        ],
    ),
    (
        "brain given as a blackboard entry",
        learn("a", brain="{b}"),
        {"nav": NAV},
        [
            "tree.xml:2:24: error: Learn: port 'brain' must name a brain, not a blackboard "
            'entry (write the brain\'s name, e.g. brain="navigator")'
        ],
    ),
    (
        "learning mode must be step or order",
        node("LearningFallback", learn("a"), brain="plan", mode="random"),
        {"nav": NAV, "plan": PLAN},
        [
            "tree.xml:2:38: error: LearningFallback: port 'mode' expects one of "
            "'step', 'order', got 'random'"
        ],
    ),
    (
        "a Learn node needs a brain with actions",
        learn("a", brain="plan"),
        {"plan": PLAN},
        [
            "tree.xml:2:24: error: Learn: brain 'plan' declares no actions "
            "(add 'actions' (e.g. move4) to brain 'plan')"
        ],
    ),
    (
        "a composite's brain must not declare actions",
        learning_sequence("nav", learn("a")),
        {"nav": NAV},
        [
            "tree.xml:2:26: error: LearningSequence: brain 'nav' declares actions 'move4', "
            "but a learning composite's actions are its children "
            "(remove 'actions' from brain 'nav' or give this node its own brain)",
            "tree.xml:3:24: error: brain 'nav' is shared by LearningSequence (actions: its 1 "
            "child) at line 2 and Learn (actions: the brain's 'actions'): nodes sharing a "
            "brain must agree on their action space (give each of them its own brain)",
        ],
    ),
    (
        "composites sharing a brain must have as many children",
        node(
            "Sequence",
            learning_sequence("plan", learn("a"), learn("b")),
            learning_sequence("plan", learn("c")),
        ),
        {"nav": NAV, "plan": PLAN},
        [
            "tree.xml:6:26: error: brain 'plan' is shared by LearningSequence (actions: its 2 "
            "children) at line 3 and LearningSequence (actions: its 1 child): nodes sharing "
            "a brain must agree on their action space (give each of them its own brain)"
        ],
    ),
    (
        "a brain shared by a Learn node and a composite",
        node("Sequence", learn("a", brain="plan"), learning_sequence("plan", learn("b"))),
        {"nav": NAV, "plan": PLAN},
        [
            "tree.xml:3:24: error: Learn: brain 'plan' declares no actions "
            "(add 'actions' (e.g. move4) to brain 'plan')",
            "tree.xml:4:26: error: brain 'plan' is shared by Learn (actions: the brain's "
            "'actions') at line 3 and LearningSequence (actions: its 1 child): nodes "
            "sharing a brain must agree on their action space (give each of them its own brain)",
        ],
    ),
    (
        "brain settings errors at the key's position",
        learn("a"),
        {
            "nav": {
                "algorithm": "dqn",
                "actions": "move4",
                "time_horizon": 0,
                "colour": "red",
            }
        },
        [
            "tree.xml:4:3: error: brain 'nav': algorithm: Input should be 'ppo' or 'sac', "
            "got 'dqn'",
            "tree.xml:6:3: error: brain 'nav': time_horizon: Input should be greater than 0, got 0",
            "tree.xml:7:3: error: brain 'nav': unknown key 'colour' (valid keys: 'algorithm', "
            "'observations', 'actions', 'hyperparameters', 'network_settings', "
            "'reward_signals', 'rewards', 'time_horizon', 'overlap_updates', "
            "'action_repeat', 'max_steps', 'init_from', 'frozen', 'seed')",
        ],
    ),
    (
        "hyperparameters are checked against the brain's algorithm",
        learn("a"),
        {"nav": {**NAV, "hyperparameters": {"batch_size": -1, "tau": 0.1}}},
        [
            "tree.xml:7:5: error: brain 'nav': hyperparameters.batch_size: Input should be "
            "greater than 0, got -1",
            "tree.xml:8:5: error: brain 'nav': unknown key 'hyperparameters.tau' (valid keys: "
            "'batch_size', 'buffer_size', 'learning_rate', 'beta', "
            "'epsilon', 'lambd', 'num_epoch', 'learning_rate_schedule', 'beta_schedule', "
            "'epsilon_schedule', 'max_grad_norm', 'clip_value', 'normalize_advantage')",
        ],
    ),
    (
        "nested settings keys",
        learn("a"),
        {"nav": {**NAV, "network_settings": {"hidden_unit": 3}}},
        [
            "tree.xml:7:5: error: brain 'nav': unknown key 'network_settings.hidden_unit' "
            "(did you mean 'hidden_units'? valid keys: 'hidden_units', 'num_layers', "
            "'normalize', 'activation')"
        ],
    ),
]


@pytest.mark.parametrize(("title", "root", "brains", "expected"), CASES, ids=[c[0] for c in CASES])
def test_brain_diagnostics(title: str, root, brains, expected: list[str]) -> None:  # noqa: ANN001
    assert [str(d) for d in check(document(root, brains=brains))] == expected


def test_learning_trees_compile_but_refuse_to_tick_outside_training() -> None:
    doc = document(
        learning_sequence("plan", learn("a"), learn("b")), brains={"nav": NAV, "plan": PLAN}
    )
    blueprint = compile_tree(doc)
    assert sorted(blueprint.brains) == ["nav", "plan"]
    tree = blueprint.instantiate()
    message = (
        "LearningSequence is a learning node and needs a scenario to run: "
        "tick it through 'mdrlbt train' or 'mdrlbt eval', which attach its brain"
    )
    with pytest.raises(TickError, match=f"^{re.escape(message)}$"):
        tree.tick_once()
