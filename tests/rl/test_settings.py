"""Brain settings are strict: unknown keys are pydantic errors naming the key."""

import pydantic
import pytest

from mdrlbt.rl.config import BrainSettings

UNKNOWN = [
    ({"algorithm": "ppo", "learning_rat": 0.1}, ("learning_rat",)),
    (
        {"algorithm": "ppo", "network_settings": {"hiden_units": 3}},
        ("network_settings", "hiden_units"),
    ),
    (
        {"algorithm": "ppo", "reward_signals": {"curiosity": {"strenght": 1.0}}},
        ("reward_signals", "curiosity", "strenght"),
    ),
]


@pytest.mark.parametrize(("raw", "location"), UNKNOWN)
def test_unknown_keys_are_errors(raw: dict, location: tuple[str, ...]) -> None:
    with pytest.raises(pydantic.ValidationError) as caught:
        BrainSettings.model_validate(raw)
    assert [(e["type"], e["loc"], e["msg"]) for e in caught.value.errors()] == [
        ("extra_forbidden", location, "Extra inputs are not permitted")
    ]


@pytest.mark.parametrize(
    ("algorithm", "key"), [("ppo", "tau"), ("sac", "lambd"), ("sac", "num_epoch")]
)
def test_hyperparameters_of_the_other_algorithm_are_errors(algorithm: str, key: str) -> None:
    settings = BrainSettings(algorithm=algorithm, hyperparameters={key: 1})
    with pytest.raises(pydantic.ValidationError) as caught:
        settings.typed_hyperparameters()
    assert [(e["type"], e["loc"]) for e in caught.value.errors()] == [("extra_forbidden", (key,))]
