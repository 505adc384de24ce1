"""A run's budget and its brains' ``max_steps``: a brain whose tree does not set
``max_steps`` follows the run's budget (``--steps``); one that sets it keeps it, and a
budget that disagrees is worth a warning, since the brain's schedules decay to their floors
at its ``max_steps`` (ML-Agents' linear schedules)."""

from __future__ import annotations

from dataclasses import replace

from mdrlbt.learning.brain_specs import BrainSpec
from mdrlbt.rl.config import BrainSettings

DEFAULT_BUDGET = BrainSettings.model_fields["max_steps"].default
SCHEDULED = (
    ("learning_rate_schedule", "learning rate"),
    ("epsilon_schedule", "clip range"),
    ("beta_schedule", "entropy bonus"),
)
"""Hyperparameters with a linear schedule, as the warning names them."""


def sets_max_steps(settings: BrainSettings) -> bool:
    return "max_steps" in settings.model_fields_set


def run_budget(specs: list[BrainSpec], steps: int | None) -> int:
    """``steps`` if given, else the largest ``max_steps`` a brain sets (as ML-Agents trains),
    else the default ``max_steps``."""
    if steps is not None:
        return steps
    chosen = [spec.settings.max_steps for spec in specs if sets_max_steps(spec.settings)]
    return max(chosen, default=DEFAULT_BUDGET)


def follow_budget(specs: list[BrainSpec], budget: int) -> list[BrainSpec]:
    """The specs with ``max_steps`` set to ``budget`` where the tree leaves it unset."""
    return [
        spec
        if sets_max_steps(spec.settings)
        else replace(spec, settings=spec.settings.model_copy(update={"max_steps": budget}))
        for spec in specs
    ]


def _decaying(settings: BrainSettings) -> list[str]:
    hyper = settings.typed_hyperparameters()
    return [label for key, label in SCHEDULED if getattr(hyper, key, "constant") == "linear"]


def _listed(names: list[str]) -> str:
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def budget_warnings(specs: list[BrainSpec], steps: int) -> list[str]:
    """One line per brain whose own ``max_steps`` disagrees with ``--steps`` (and whose
    schedules depend on it)."""
    lines = []
    for spec in specs:
        settings = spec.settings
        decaying = _decaying(settings)
        if not sets_max_steps(settings) or settings.max_steps == steps or not decaying:
            continue
        limit = settings.max_steps
        what = f"brain {spec.name!r} sets max_steps {limit} but --steps is {steps}: its"
        change = f"remove max_steps from the brain to follow --steps, or set it to {steps}"
        if limit < steps:
            stop = (
                "; with the learning rate at its floor (1e-10) it learns nothing then"
                if "learning rate" in decaying
                else ""
            )
            lines.append(
                f"warning: {what} {_listed(decaying)} decay linearly to their floors at step "
                f"{limit} and stay there for the last {steps - limit} steps{stop} ({change})"
            )
        else:
            share = round(100 * steps / limit)
            lines.append(
                f"warning: {what} {_listed(decaying)} decay linearly until step {limit}, so "
                f"training ends {share}% of the way down ({change})"
            )
    return lines
