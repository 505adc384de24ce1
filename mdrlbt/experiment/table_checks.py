"""Checks of a table's references, each a small function returning diagnostics at the place
in the table file that causes them."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from mdrlbt.dsl.diagnostics import Diagnostic
from mdrlbt.dsl.names import choices_hint

if TYPE_CHECKING:
    from mdrlbt.experiment.table_loader import LoadedTable


def check_references(loaded: LoadedTable) -> list[Diagnostic]:
    found = [*duplicate_ids(loaded), *unknown_rows(loaded), *seed_lists(loaded)]
    if not found:
        found += dependency_cycles(loaded)
        found += seed_pairs(loaded)
    found += tree_problems(loaded)
    return found


def duplicate_ids(loaded: LoadedTable) -> Iterator[Diagnostic]:
    seen: dict[str, int] = {}
    for index, row in enumerate(loaded.table.rows):
        if row.id in seen:
            first = loaded.pos(("rows", seen[row.id], "id"))
            yield Diagnostic(
                loaded.pos(("rows", index, "id")),
                f"rows: duplicate id {row.id!r}",
                f"its first use is at line {first.line}; give every row its own id",
                "table-duplicate-id",
            )
        seen.setdefault(row.id, index)


def _unknown(loaded: LoadedTable, loc: tuple, name: str, what: str) -> Diagnostic:
    ids = [row.id for row in loaded.table.rows]
    return Diagnostic(
        loaded.pos(loc),
        f"{what}: unknown row {name!r}",
        choices_hint(name, ids, sort=True),
        "table-row",
    )


def unknown_rows(loaded: LoadedTable) -> Iterator[Diagnostic]:
    ids = {row.id for row in loaded.table.rows}
    for index, row in enumerate(loaded.table.rows):
        for position, name in enumerate(row.after):
            if name not in ids:
                yield _unknown(loaded, ("rows", index, "after", position), name, "after")
        for brain, name in row.init_from.items():
            if name not in ids:
                loc = ("rows", index, "init_from", brain)
                yield _unknown(loaded, loc, name, f"init_from.{brain}")
    for index, claim in enumerate(loaded.table.claims):
        for field in ("rows", "others"):
            for position, name in enumerate(getattr(claim, field)):
                if name not in ids:
                    yield _unknown(loaded, ("claims", index, field, position), name, field)


def seed_lists(loaded: LoadedTable) -> Iterator[Diagnostic]:
    """Seeds are listed once each; a row that trains nothing needs one."""
    table = loaded.table
    lists = [(("defaults", "seeds"), table.defaults.seeds)]
    lists += [(("rows", i, "seeds"), row.seeds) for i, row in enumerate(table.rows) if row.seeds]
    for loc, seeds in lists:
        repeated = sorted({seed for seed in seeds if seeds.count(seed) > 1})
        if repeated:
            yield Diagnostic(
                loaded.pos(loc),
                f"seeds: {', '.join(map(str, repeated))} listed twice",
                "list every training seed once",
                "table-seeds",
            )
    for index, row in enumerate(table.rows):
        if row.seeds and len(row.seeds) > 1 and not row.steps and not row.init_from:
            yield Diagnostic(
                loaded.pos(("rows", index, "seeds")),
                f"row {row.id!r} trains nothing: it is evaluated once, with one seed",
                "give it one seed, or none",
                "table-seeds",
            )


def seed_pairs(loaded: LoadedTable) -> Iterator[Diagnostic]:
    """A row starting from another starts each seed from the same seed of it; the rows of a
    claim are paired seed by seed (or against a row with one seed)."""
    table = loaded.table
    rows = {row.id: row for row in table.rows}
    for index, row in enumerate(table.rows):
        for brain, source in row.init_from.items():
            if not rows[source].steps:
                continue  # "trains nothing" is said where the tree is checked
            theirs = table.seeds(rows[source])
            missing = [seed for seed in table.seeds(row) if seed not in theirs]
            if missing:
                yield Diagnostic(
                    loaded.pos(("rows", index, "init_from", brain)),
                    f"init_from.{brain}: row {source!r} has no seed {', '.join(map(str, missing))}",
                    f"each seed starts from the same seed of {source!r} "
                    f"(its seeds: {', '.join(map(str, theirs))})",
                    "table-seeds",
                )
    for index, claim in enumerate(table.claims):
        counts = {name: len(table.seeds(rows[name])) for name in [*claim.rows, *claim.others]}
        several = sorted({count for count in counts.values() if count > 1})
        if len(several) > 1:
            listed = ", ".join(f"{name} {count}" for name, count in counts.items())
            yield Diagnostic(
                loaded.pos(("claims", index, "rows")),
                f"claim {claim.text!r}: its rows have different numbers of seeds ({listed})",
                "rows compared seed by seed need as many seeds each (or one)",
                "table-seeds",
            )


def dependency_cycles(loaded: LoadedTable) -> Iterator[Diagnostic]:
    """A row that (through ``after`` or ``init_from``) depends on itself."""
    rows = {row.id: row for row in loaded.table.rows}
    index_of = {row.id: index for index, row in enumerate(loaded.table.rows)}
    for row in loaded.table.rows:
        path = _cycle_from(row.id, rows)
        if path is not None and path[0] == min(path):  # report each cycle once
            cycle = " -> ".join([*path, path[0]])
            yield Diagnostic(
                loaded.pos(("rows", index_of[row.id], "id")),
                f"rows: dependency cycle {cycle}",
                "a row can only start from rows that do not depend on it",
                "table-cycle",
            )


def _cycle_from(start: str, rows: dict) -> list[str] | None:
    stack: list[tuple[str, list[str]]] = [(start, [start])]
    while stack:
        current, path = stack.pop()
        for dependency in rows[current].dependencies():
            if dependency == start:
                return path
            if dependency not in path:
                stack.append((dependency, [*path, dependency]))
    return None


def tree_problems(loaded: LoadedTable) -> Iterator[Diagnostic]:
    """Each tree file exists and parses; its learning nodes have a budget; ``init_from``
    names one of its brains and a row that trains."""
    from mdrlbt.dsl.loader import has_errors, read_document
    from mdrlbt.node_kinds import default_registry

    registry = default_registry()
    rows = {row.id: row for row in loaded.table.rows}
    for index, row in enumerate(loaded.table.rows):
        path = loaded.tree_path(row)
        if not path.is_file():
            yield Diagnostic(
                loaded.pos(("rows", index, "tree")),
                f"tree: no such file {row.tree!r}",
                f"paths are relative to the table file's folder ({_folder(loaded.path)}), "
                "or name a built-in tree: mdrlbt scenarios lists them",
                "table-tree",
            )
            continue
        doc, diagnostics = read_document(str(path))
        if doc is None or has_errors(diagnostics):
            yield Diagnostic(
                loaded.pos(("rows", index, "tree")),
                f"tree: {row.tree!r} is not a valid tree",
                f"run 'mdrlbt validate {path}' to see its problems",
                "table-tree",
            )
            continue
        learns = any(_is_learning(node, registry) for node in doc.walk())
        started = bool(row.init_from) and set(doc.brains) <= set(row.init_from)
        if learns and row.steps == 0 and not started:
            yield Diagnostic(
                loaded.pos(("rows", index, "id")),
                f"row {row.id!r}: its tree has learning nodes but no training budget",
                "give the row 'steps: N' (control steps to train), or start every brain "
                "from a trained row with 'init_from:'",
                "table-steps",
            )
        if row.init_from and path.suffix not in (".yaml", ".yml"):
            yield Diagnostic(
                loaded.pos(("rows", index, "init_from")),
                "init_from: needs a YAML tree (its brains are pointed at the runs named)",
                f"convert it: mdrlbt convert {row.tree} --to yaml",
                "table-brain",
            )
        for brain, source in row.init_from.items():
            loc = ("rows", index, "init_from", brain)
            if brain not in doc.brains:
                yield Diagnostic(
                    loaded.pos(loc, key=True),
                    f"init_from: the tree has no brain {brain!r}",
                    choices_hint(brain, list(doc.brains), sort=True),
                    "table-brain",
                )
            if source in rows and rows[source].steps == 0:
                yield Diagnostic(
                    loaded.pos(loc),
                    f"init_from.{brain}: row {source!r} trains nothing",
                    "start from a row with 'steps:' (a trained run)",
                    "table-brain",
                )


def _folder(path: Path) -> str:
    return str(path.parent) or "."


def _is_learning(node, registry) -> bool:  # noqa: ANN001
    node_type = registry.get(node.kind)
    return node_type is not None and node_type.learning
