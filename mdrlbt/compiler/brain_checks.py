"""Checks on brains and the learning nodes that use them: settings valid for
``BrainSettings`` (and its algorithm's hyperparameters) and none that would have no effect
(``inactive_settings``), every ``brain`` port names a brain,
and every node sharing a brain agrees on its action space.

Action spaces: a ``Learn`` node acts in its brain's ``actions`` space (which the brain must
declare); a learning composite chooses among its children (its brain must not declare
``actions``, and every composite sharing it must have as many children)."""

from __future__ import annotations

from dataclasses import dataclass

from pydantic import BaseModel, ValidationError

from mdrlbt.bt.ports import blackboard_key
from mdrlbt.bt.registry import Category
from mdrlbt.compiler.context import CheckContext
from mdrlbt.dsl.diagnostics import SourcePos
from mdrlbt.dsl.model import BrainDoc, NodeDoc
from mdrlbt.dsl.names import choices_hint
from mdrlbt.rl.config import (
    BrainSettings,
    PPOHyperparameters,
    SACHyperparameters,
    inactive_settings,
)


def _key_pos(brain: BrainDoc, dotted: str) -> SourcePos:
    """Where ``dotted`` (or its nearest enclosing key) is written; else the brain's name."""
    parts = dotted.split(".")
    while parts:
        found = brain.key_pos.get(".".join(parts))
        if found is not None:
            return found
        parts.pop()
    return brain.pos


def _model_at(model: type[BaseModel], path: tuple[str, ...]) -> type[BaseModel] | None:
    for part in path:
        field = model.model_fields.get(part)
        annotation = getattr(field, "annotation", None)
        candidates = getattr(annotation, "__args__", (annotation,))
        nested = [c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)]
        if not nested:
            return None
        model = nested[0]
    return model


def _report(
    ctx: CheckContext, brain: BrainDoc, error: ValidationError, model: type[BaseModel], prefix: str
) -> None:
    for item in error.errors():
        path = tuple(str(part) for part in item["loc"])
        dotted = ".".join((prefix, *path) if prefix else path)
        pos = _key_pos(brain, dotted)
        if item["type"] == "extra_forbidden":
            parent = _model_at(model, path[:-1])
            valid = list(parent.model_fields) if parent is not None else []
            ctx.error(
                pos,
                f"brain '{brain.name}': unknown key '{dotted}'",
                choices_hint(path[-1], valid, "valid keys", quoted=True),
                "brain.unknown_key",
            )
        elif item["type"] == "missing":
            ctx.error(
                pos, f"brain '{brain.name}': missing required key '{dotted}'", code="brain.missing"
            )
        else:
            ctx.error(
                pos,
                f"brain '{brain.name}': {dotted}: {item['msg']}, got {item['input']!r}",
                code="brain.value",
            )


def _check_hyperparameters(ctx: CheckContext, brain: BrainDoc, settings: BrainSettings) -> bool:
    model: type[BaseModel] = (
        PPOHyperparameters if settings.algorithm == "ppo" else SACHyperparameters
    )
    try:
        model.model_validate(settings.hyperparameters)
    except ValidationError as error:
        _report(ctx, brain, error, model, "hyperparameters")
        return False
    return True


@dataclass(frozen=True)
class _Use:
    """How one learning node uses its brain: the space of its actions."""

    node: NodeDoc
    composite: bool
    children: int

    def describe(self) -> str:
        if self.composite:
            noun = "child" if self.children == 1 else "children"
            return f"{self.node.kind} (actions: its {self.children} {noun})"
        return f"{self.node.kind} (actions: the brain's 'actions')"


def check_learning_constants(ctx: CheckContext) -> None:
    """Learning nodes read their settings once, when the tree is built: every port but
    ``name`` must hold a value, not a blackboard entry."""
    for node in ctx.doc.walk():
        node_type = ctx.node_type(node.kind)
        if node_type is None or not node_type.learning:
            continue
        for name, attribute in node.attrs.items():
            if name not in ("name", "brain") and blackboard_key(attribute.value) is not None:
                ctx.error(
                    attribute.pos,
                    f"{node.kind}: port '{name}' must be a value, not a blackboard entry",
                    "learning nodes read their settings once, when the tree is built",
                    "learning.constant",
                )


def check_brains(ctx: CheckContext) -> None:
    settings_by_name: dict[str, BrainSettings] = {}
    for name, brain in ctx.doc.brains.items():
        try:
            settings = BrainSettings.model_validate(brain.settings)
        except ValidationError as error:
            _report(ctx, brain, error, BrainSettings, "")
            continue
        if _check_hyperparameters(ctx, brain, settings):
            settings_by_name[name] = settings
            for key, problem, fix in inactive_settings(settings):
                ctx.error(_key_pos(brain, key), f"brain '{name}': {problem}", fix, "brain.inactive")

    first_use: dict[str, _Use] = {}
    for node in ctx.doc.walk():
        node_type = ctx.node_type(node.kind)
        if node_type is None or not node_type.learning or "brain" not in node.attrs:
            continue
        attribute = node.attrs["brain"]
        brain_name = attribute.value
        if blackboard_key(brain_name) is not None:
            ctx.error(
                attribute.pos,
                f"{node.kind}: port 'brain' must name a brain, not a blackboard entry",
                'write the brain\'s name, e.g. brain="navigator"',
                "brain.reference",
            )
            continue
        if brain_name not in ctx.doc.brains:
            ctx.error(
                attribute.pos,
                f"{node.kind}: unknown brain '{brain_name}'",
                choices_hint(brain_name, list(ctx.doc.brains), "brains in this file", quoted=True),
                "brain.unknown",
            )
            continue
        composite = node_type.category is Category.CONTROL
        use = _Use(node, composite, len(node.children))
        settings = settings_by_name.get(brain_name)
        if settings is not None:
            _check_declared_actions(ctx, use, brain_name, settings)
        reference = first_use.setdefault(brain_name, use)
        if reference is not use:
            _check_agreement(ctx, brain_name, reference, use)


def _check_declared_actions(
    ctx: CheckContext, use: _Use, brain_name: str, settings: BrainSettings
) -> None:
    pos = use.node.attrs["brain"].pos
    if use.composite and settings.actions is not None:
        ctx.error(
            pos,
            f"{use.node.kind}: brain '{brain_name}' declares actions '{settings.actions}', "
            "but a learning composite's actions are its children",
            f"remove 'actions' from brain '{brain_name}' or give this node its own brain",
            "brain.space",
        )
    elif not use.composite and settings.actions is None:
        ctx.error(
            pos,
            f"{use.node.kind}: brain '{brain_name}' declares no actions",
            f"add 'actions' (e.g. move4) to brain '{brain_name}'",
            "brain.space",
        )


def _check_agreement(ctx: CheckContext, brain_name: str, reference: _Use, use: _Use) -> None:
    if reference.composite == use.composite and (
        not use.composite or reference.children == use.children
    ):
        return
    at = reference.node.pos
    ctx.error(
        use.node.attrs["brain"].pos,
        f"brain '{brain_name}' is shared by {reference.describe()} at line {at.line} and "
        f"{use.describe()}: nodes sharing a brain must agree on their action space",
        "give each of them its own brain",
        "brain.space",
    )
