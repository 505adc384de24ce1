"""Helpers shared by the benchmarks: timing, a side-by-side table with ratios, CLI flags."""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from rich.console import Console
from rich.table import Table


@dataclass(frozen=True)
class Measured:
    """One implementation's results over seeds: final return per seed and env-steps/s."""

    name: str
    returns: Sequence[float]
    steps_per_second: Sequence[float]

    @property
    def mean_return(self) -> float:
        return statistics.fmean(self.returns)

    @property
    def return_std(self) -> float:
        return statistics.pstdev(self.returns) if len(self.returns) > 1 else 0.0

    @property
    def speed(self) -> float:
        return statistics.median(self.steps_per_second)


def timed(run: Callable[[], object]) -> tuple[object, float]:
    start = time.perf_counter()
    result = run()
    return result, time.perf_counter() - start


def side_by_side(title: str, rows: Sequence[Measured], baseline: str) -> Table:
    """Rows with mean ± std return and median steps/s, ratios against the ``baseline`` row."""
    base = next(row for row in rows if row.name == baseline)
    table = Table(title=title)
    for column in ("implementation", "return (mean ± std)", "per seed", "steps/s", "speed ratio"):
        table.add_column(column, justify="left" if column == "implementation" else "right")
    for row in rows:
        table.add_row(
            row.name,
            f"{row.mean_return:.1f} ± {row.return_std:.1f}",
            " ".join(f"{value:.0f}" for value in row.returns),
            f"{row.speed:,.0f}",
            f"{row.speed / base.speed:.2f}x",
        )
    return table


def parse_flags(sections: Sequence[str], description: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--quick", action="store_true", help="small budgets, one seed")
    parser.add_argument("--only", default=",".join(sections), help=f"subset of {sections}")
    parser.add_argument("--seeds", type=int, default=None, help="seeds per row (default 3)")
    parser.add_argument("--scale", type=float, default=None, help="multiply step budgets")
    flags = parser.parse_args()
    unknown = sorted(set(flags.only.split(",")) - set(sections))
    if unknown:
        parser.error(f"unknown section(s) {unknown}; choose from {list(sections)}")
    flags.seeds = flags.seeds or (1 if flags.quick else 3)
    flags.scale = flags.scale or (0.2 if flags.quick else 1.0)
    return flags


console = Console(width=120)
