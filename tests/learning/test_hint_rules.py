"""The hint rules on synthetic diagnostic series: each rule, ``has_moved`` and ``HintWatch``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mdrlbt.training.hints import (
    BrainColumns,
    Diagnosis,
    HintWatch,
    critic_explains_nothing,
    entropy_near_uniform,
    episodes_time_out,
    has_moved,
    hints_for,
    policy_moves_too_far,
)

NAN = math.nan
PPO = ("entropy", "entropy_fraction", "approx_kl", "explained_variance")
ENTROPY_PPO = (
    "its policy entropy is 0.97 of uniform: it still acts almost at random; lower beta "
    "(the entropy bonus), or train more steps"
)
ENTROPY_SAC = (
    "its policy entropy is 0.93 of uniform: it still acts almost at random; lower "
    "target_entropy_scale, or train more steps"
)
CRITIC = (
    "its explained variance is 0.05: the critic predicts the returns no better than their "
    "mean; set network_settings.normalize: true, raise num_epoch, or change learning_rate"
)
CRITIC_NORMALIZED = (
    "its explained variance is -0.30: the critic predicts the returns no better than their "
    "mean; raise num_epoch, or change learning_rate"
)
KL = (
    "its approx-KL is 0.084 per update, far above 0.02: each update moves the policy too "
    "far; lower learning_rate"
)
TIMEOUTS = (
    "100% of the episodes ended at the time limit: nothing in the reward makes finishing "
    "worth it; raise success_reward, or set a step_penalty so that time costs"
)


@pytest.mark.parametrize(
    ("rule", "diagnosis", "message"),
    [
        (entropy_near_uniform, Diagnosis("ppo", {"entropy_fraction": 0.97}), ENTROPY_PPO),
        (entropy_near_uniform, Diagnosis("sac", {"entropy_fraction": 0.93}), ENTROPY_SAC),
        (critic_explains_nothing, Diagnosis("ppo", {"explained_variance": 0.05}), CRITIC),
        (
            critic_explains_nothing,
            Diagnosis("ppo", {"explained_variance": -0.3}, normalize=True),
            CRITIC_NORMALIZED,
        ),
        (policy_moves_too_far, Diagnosis("ppo", {"approx_kl": 0.084}), KL),
        (episodes_time_out, Diagnosis("ppo", {}, timeout_rate=1.0), TIMEOUTS),
    ],
)
def test_each_rule_fires_with_its_message(rule, diagnosis: Diagnosis, message: str) -> None:
    assert rule(diagnosis) == message


@pytest.mark.parametrize(
    ("rule", "values", "timeout_rate"),
    [
        (entropy_near_uniform, {"entropy_fraction": 0.6}, NAN),
        (entropy_near_uniform, {"entropy": 1.3}, NAN),  # continuous: no fraction, no verdict
        (entropy_near_uniform, {"entropy_fraction": NAN}, NAN),
        (critic_explains_nothing, {"explained_variance": 0.7}, NAN),
        (critic_explains_nothing, {}, NAN),  # SAC has no explained variance
        (policy_moves_too_far, {"approx_kl": 0.015}, NAN),
        (episodes_time_out, {}, 0.6),
        (episodes_time_out, {}, NAN),  # no episode ended
    ],
)
def test_rules_stay_quiet_on_healthy_or_missing_values(rule, values, timeout_rate) -> None:
    assert rule(Diagnosis("ppo", values, timeout_rate)) is None


def test_every_rule_that_fires_gives_one_line_in_rule_order() -> None:
    diagnosis = Diagnosis(
        "ppo", {"entropy_fraction": 0.97, "explained_variance": 0.05, "approx_kl": 0.084}, 1.0
    )
    assert hints_for(diagnosis) == [ENTROPY_PPO, CRITIC, KL, TIMEOUTS]


def test_a_rising_series_moved_and_a_flat_or_falling_one_did_not() -> None:
    rng = np.random.default_rng(0)
    noise = rng.normal(0.0, 1.0, 12)
    assert has_moved(list(np.linspace(0.0, 60.0, 12) + noise)) is True
    assert has_moved(list(2.0 + noise)) is False
    assert has_moved(list(np.linspace(2.2, 1.7, 12))) is False
    assert has_moved([0.0] * 8) is False
    # a rise within the noise is no move: values jumping between -3 and +3
    assert has_moved([-3.0, 3.0, -3.0, 3.0, -3.0, 3.0, -1.0, 3.0, 1.0]) is False
    # 10 % of the size at least: -5.0 to -4.9 is not learning
    assert has_moved([-5.0, -5.0, -5.0, -4.9, -4.9, -4.9]) is False


def test_too_few_values_give_no_verdict() -> None:
    assert has_moved([]) is None
    assert has_moved([NAN, 1.0, NAN, 5.0, 9.0]) is None
    assert has_moved([NAN, 1.0, 3.0, 5.0, 9.0]) is True


def _row(steps: int, score: float, reward: float, **diagnostics: float) -> dict[str, float]:
    row = {"steps": steps, "score_mean": score, "timeout_rate": 1.0}
    row |= {"reward_nav": reward, "updates_nav": steps // 100}
    row |= {f"{name}_nav": diagnostics.get(name, NAN) for name in PPO}
    return row


NAV = BrainColumns("nav", "ppo", PPO, normalize=True)
STUCK = {"entropy_fraction": 0.99, "explained_variance": 0.5, "approx_kl": 0.01}


def test_a_stuck_brain_gets_hints_at_a_quarter_and_at_half_of_the_budget() -> None:
    watch = HintWatch([NAV], budget=4000)
    given = []
    for steps in range(200, 4001, 200):
        given.append((steps, watch.observe(_row(steps, 0.0, -0.2, **STUCK))))
    hinted = {steps: hints for steps, hints in given if hints}
    assert list(hinted) == [1000, 2000]
    assert hinted[1000] == [
        "hint: brain 'nav' has not improved after 25% of the budget (1000 steps): "
        + ENTROPY_PPO.replace("0.97", "0.99"),
        "hint: brain 'nav' has not improved after 25% of the budget (1000 steps): " + TIMEOUTS,
    ]
    assert hinted[2000][0].startswith("hint: brain 'nav' has not improved after 50% ")


def test_a_learning_brain_gets_no_hint_even_with_odd_diagnostics() -> None:
    watch = HintWatch([NAV], budget=4000)
    hints = [
        watch.observe(_row(steps, steps / 40, -0.2, **STUCK)) for steps in range(200, 4001, 200)
    ]
    assert not any(hints)


def test_a_rising_reward_alone_counts_as_improving() -> None:
    watch = HintWatch([NAV], budget=4000)
    hints = [
        watch.observe(_row(steps, 0.0, steps / 1000, **STUCK)) for steps in range(200, 4001, 200)
    ]
    assert not any(hints)


def test_a_brain_that_never_updated_gets_no_hint() -> None:
    watch = HintWatch([NAV], budget=4000)
    rows = [_row(steps, 0.0, -0.2, **STUCK) | {"updates_nav": 0} for steps in range(200, 4001, 200)]
    assert not any(watch.observe(row) for row in rows)


def test_a_resumed_run_does_not_repeat_the_shares_it_passed() -> None:
    watch = HintWatch([NAV], budget=4000, start_steps=1200)
    given = [watch.observe(_row(s, 0.0, -0.2, **STUCK)) for s in range(1400, 4001, 200)]
    assert [bool(hints) for hints in given].count(True) == 1
    assert all("after 50% of the budget (2000 steps)" in hint for hint in given[3])


def test_a_resumed_run_is_judged_with_its_earlier_rows() -> None:
    earlier = [_row(steps, 0.0, -0.2, **STUCK) for steps in range(200, 1801, 200)]
    alone = HintWatch([NAV], budget=4000, start_steps=1800)
    assert alone.observe(_row(2000, 0.0, -0.2, **STUCK)) == []  # one row: no verdict
    resumed = HintWatch([NAV], budget=4000, start_steps=1800, history=earlier)
    hints = resumed.observe(_row(2000, 0.0, -0.2, **STUCK))
    assert hints[0] == (
        "hint: brain 'nav' has not improved after 50% of the budget (2000 steps): "
        + ENTROPY_PPO.replace("0.97", "0.99")
    )
