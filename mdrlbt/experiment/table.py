"""The typed form of an experiment table file (``experiments/table1.yaml``).

A table lists rows (one trained and evaluated model each: the paper's experiment, the model
name of its Table 1, the tree file, our training budget and the paper's values), run-wide
defaults, and the paper's claims to check against the results. Unknown keys are errors.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

RowId = Annotated[str, Field(pattern=r"^[a-z][a-z0-9_]*$")]


def _number_as_text(value: object) -> object:
    return str(value) if isinstance(value, int) and not isinstance(value, bool) else value


ExperimentName = Annotated[str, BeforeValidator(_number_as_text)]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PaperValues(Strict):
    """The paper's Table 1 entry; ``None`` where it reports none ("-")."""

    score: float | None = None
    time: float | None = None
    steps: float | None = None


class Row(Strict):
    id: RowId
    """Names the row on the command line (``--only``) and its files under ``--out``."""
    experiment: ExperimentName
    """The paper's experiment (``"1"``, ``"2"``, ``"3"``, ``"coins_2d"``); rows of one
    experiment share a figure."""
    model: str
    """The model's name in the paper's Table 1 (``BT_ppo``, ``Option_sac``...)."""
    tree: str
    """The tree file, relative to the table file."""
    steps: Annotated[int, Field(ge=0)] = 0
    """Training budget in control steps summed over copies (times ``--budget-scale``);
    rows whose tree has no learning node are not trained."""
    paper: PaperValues = PaperValues()
    after: list[RowId] = Field(default_factory=list)
    """Rows that must be finished first."""
    init_from: dict[str, RowId] = Field(default_factory=dict)
    """Brain name -> row whose trained run the brain starts from (implies ``after``)."""

    def dependencies(self) -> list[str]:
        return list(dict.fromkeys([*self.after, *self.init_from.values()]))


class Defaults(Strict):
    episodes: Annotated[int, Field(gt=0)] = 1000
    """Evaluation episodes per row (the paper: 32000)."""
    seed: int = 0
    """Training seed of every row."""
    eval_seed: int = 1
    """Evaluation seed (placements differ from training's)."""
    n_envs: Annotated[int, Field(gt=0)] = 16
    """Copies of the scenario stepped together while training."""
    eval_envs: Annotated[int, Field(gt=0)] = 256
    """Copies stepped together while evaluating."""


class Claim(Strict):
    """A claim of the paper, checked on mean scores.

    ``beats``: every row of ``rows`` scores above every row of ``others``;
    ``only_positive``: every row of ``rows`` scores above zero and no row of ``others`` does.
    """

    text: str
    kind: Literal["beats", "only_positive"]
    rows: Annotated[list[RowId], Field(min_length=1)]
    others: list[RowId] = Field(default_factory=list)


class ExperimentTable(Strict):
    mdrlbt_experiment: Literal[1]
    name: str
    defaults: Defaults = Defaults()
    rows: Annotated[list[Row], Field(min_length=1)]
    claims: list[Claim] = Field(default_factory=list)

    def row(self, row_id: str) -> Row:
        return next(row for row in self.rows if row.id == row_id)
