"""The typed form of an experiment table file (``experiments/table1.yaml``).

A table lists rows (one trained and evaluated model each: the paper's experiment, the model
name of its Table 1, the tree file, our training budget, its training seeds and the paper's
values), run-wide defaults, and the paper's claims to check against the results. Unknown keys
are errors.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

RowId = Annotated[str, Field(pattern=r"^[a-z][a-z0-9_]*$")]
Seed = Annotated[int, Field(ge=0)]
Seeds = Annotated[list[Seed], Field(min_length=1)]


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
    """The tree file, relative to the table file, or a built-in tree's name."""
    steps: Annotated[int, Field(ge=0)] = 0
    """Training budget in control steps summed over copies (times ``--budget-scale``);
    rows whose tree has no learning node are not trained."""
    seeds: Seeds | None = None
    """Training seeds (default: ``defaults.seeds``); a row that trains nothing is evaluated
    once and needs at most one."""
    paper: PaperValues = PaperValues()
    after: list[RowId] = Field(default_factory=list)
    """Rows that must be finished first."""
    init_from: dict[str, RowId] = Field(default_factory=dict)
    """Brain name -> row whose trained run the brain starts from (implies ``after``); seed
    ``S`` of this row starts from seed ``S`` of that row. A row whose every brain starts from
    another row may train nothing (``steps: 0``): it is evaluated as it starts."""

    def dependencies(self) -> list[str]:
        return list(dict.fromkeys([*self.after, *self.init_from.values()]))


class Defaults(Strict):
    episodes: Annotated[int, Field(gt=0)] = 1000
    """Evaluation episodes per row (the paper: 32000), split over its seeds: seed number
    ``k`` of ``S`` plays episodes ``k*N//S`` to ``(k+1)*N//S - 1``."""
    seeds: Seeds = Field(default_factory=lambda: [0, 1, 2])
    """Training seeds of every row that learns."""
    eval_seed: Seed = 1
    """Evaluation seed of every row: episode ``i`` has the same placement in every row, so
    rows are compared episode by episode."""
    n_envs: Annotated[int, Field(gt=0)] = 16
    """Copies of the scenario stepped together while training."""
    eval_envs: Annotated[int, Field(gt=0)] = 256
    """Copies stepped together while evaluating."""
    checkpoint_every: Annotated[int, Field(gt=0)] | None = None
    """Training steps between checkpoints (where an interrupted row resumes); default:
    ``mdrlbt train``'s."""


class Claim(Strict):
    """A claim of the paper, checked on the rows' mean scores or times, greedy and
    stochastic (``claims.check_claim``: it holds only beyond its 95 % interval).

    ``beats``: every row of ``rows`` scores above every row of ``others``;
    ``faster``: every row of ``rows`` takes less time than every row of ``others``, on the
    same placements;
    ``only_positive``: every row of ``rows`` scores above zero and no row of ``others`` does.
    """

    text: str
    kind: Literal["beats", "faster", "only_positive"]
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

    def seeds(self, row: Row) -> list[int]:
        """The seeds ``row`` runs: its own or the defaults, only the first for a row that
        trains nothing (its evaluation does not depend on a training seed) unless every
        brain starts from other rows (then one per seed of theirs)."""
        seeds = list(row.seeds or self.defaults.seeds)
        return seeds if row.steps or row.init_from else seeds[:1]
