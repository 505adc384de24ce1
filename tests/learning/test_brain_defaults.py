"""Defaults a tree's brain gets for what it leaves out, by role and copies; its own keys win."""

from __future__ import annotations

from mdrlbt.learning.brain_specs import BrainKind
from mdrlbt.learning.defaults import with_defaults
from mdrlbt.rl.config import BrainSettings


def brain(**keys: object) -> BrainSettings:
    return BrainSettings.model_validate({"observations": ["rays"], **keys})


def test_a_ppo_navigator_gets_buffers_per_copy_and_normalization() -> None:
    settings = with_defaults(brain(algorithm="ppo", actions="move4"), BrainKind.ACTION, 32)
    hp = settings.ppo()
    assert (hp.buffer_size, hp.batch_size, hp.num_epoch, hp.beta) == (4096, 256, 3, 1.0e-2)
    assert settings.network_settings.normalize is True
    assert (settings.action_repeat, settings.time_horizon) == (1, 64)


def test_a_sac_navigator_gets_n_step_returns_and_an_action_repeat() -> None:
    settings = with_defaults(brain(algorithm="sac", actions="move4"), BrainKind.ACTION, 32)
    hp = settings.sac()
    assert (hp.n_step_return, hp.steps_per_update, hp.learning_rate) == (5, 6.0, 1.0e-3)
    assert (hp.init_entcoef, hp.target_entropy_scale, hp.buffer_init_steps) == (0.01, 0.2, 1000)
    assert settings.action_repeat == 3


def test_planners_count_in_decisions() -> None:
    ppo = with_defaults(brain(algorithm="ppo"), BrainKind.OPTION, 32).ppo()
    assert (ppo.buffer_size, ppo.batch_size, ppo.beta) == (128, 32, 5.0e-3)
    sac = with_defaults(brain(algorithm="sac"), BrainKind.OPTION, 32)
    assert (sac.sac().steps_per_update, sac.sac().buffer_init_steps) == (0.25, 64)
    assert sac.action_repeat == 1


def test_what_the_tree_sets_wins() -> None:
    given = brain(
        algorithm="sac",
        actions="move4",
        action_repeat=1,
        hyperparameters={"n_step_return": 1, "learning_rate": 3.0e-4},
        network_settings={"normalize": False},
    )
    settings = with_defaults(given, BrainKind.ACTION, 32)
    assert (settings.sac().n_step_return, settings.sac().learning_rate) == (1, 3.0e-4)
    assert (settings.action_repeat, settings.network_settings.normalize) == (1, False)
    ppo = with_defaults(
        brain(algorithm="ppo", actions="move4", hyperparameters={"buffer_size": 1000}),
        BrainKind.ACTION,
        32,
    )
    assert (ppo.ppo().buffer_size, ppo.ppo().batch_size) == (1000, 62)
