"""``init_from``: start brains of a new run from brains trained before, matched by name.

Sources, each a run directory (its latest checkpoint) or a checkpoint file:

- ``--init-from RUN`` (run-wide): every brain of the tree whose name RUN has starts from
  RUN's brain of that name; the others start fresh;
- ``--init-from RUN:SOURCE=BRAIN`` (repeatable, several pairs separated by commas): the
  tree's BRAIN starts from RUN's brain SOURCE, whatever their names;
- a brain's own ``init_from: PATH`` (relative to the tree file) takes PATH's brain of its
  name, ``init_from: PATH:SOURCE`` the brain SOURCE. It wins over a run-wide ``RUN``.

Every checkpoint is read before the run directory is touched (``--force`` may replace the
very run a brain starts from). ``initialise`` returns one line per brain saying where it
started from, or that it starts fresh.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mdrlbt.learning.brains import Brain
from mdrlbt.learning.checkpoints import latest_checkpoint, load_weights, read_checkpoint
from mdrlbt.rl.errors import CheckpointError
from mdrlbt.training.run_dir import RunDirError


@dataclass(frozen=True)
class InitSource:
    """One ``--init-from`` value: a run or checkpoint, and its explicit brain pairs
    (source brain, brain of this tree); no pairs: brains are matched by name."""

    path: Path
    pairs: tuple[tuple[str, str], ...] = ()
    text: str = ""


def parse_init_from(text: str | Path) -> InitSource:
    """``RUN`` or ``RUN:SOURCE=BRAIN[,SOURCE=BRAIN...]``; ``RunDirError`` if malformed."""
    if isinstance(text, Path) or Path(text).exists() or ":" not in text:
        return InitSource(Path(text), (), str(text))
    head, _, tail = text.rpartition(":")
    pairs = []
    for pair in tail.split(","):
        source, sep, target = pair.partition("=")
        if not sep or not source or not target or not head:
            raise RunDirError(
                f"--init-from {text}: give RUN, or RUN:SOURCE=BRAIN to start this tree's "
                "brain BRAIN from RUN's brain SOURCE"
            )
        pairs.append((source.strip(), target.strip()))
    return InitSource(Path(head), tuple(pairs), text)


def _own_source(value: str, tree_path: Path) -> tuple[Path, str | None]:
    """A brain's ``init_from`` setting: the path (as given, else relative to the tree file)
    and the source brain's name when one follows a colon."""
    name: str | None = None
    path = Path(value)
    if not path.exists() and ":" in value:
        head, _, tail = value.rpartition(":")
        if head and tail and "/" not in tail:
            path, name = Path(head), tail
    if not path.is_absolute() and not path.exists():
        path = tree_path.parent / path
    return path, name


class _Checkpoints:
    """Checkpoints read once each, by source path."""

    def __init__(self) -> None:
        self.read: dict[Path, tuple[Path, dict[str, Any]]] = {}

    def brains(self, source: Path) -> tuple[Path, dict[str, Any]]:
        if source not in self.read:
            path = latest_checkpoint(source) if source.is_dir() else source
            if path is None:
                raise CheckpointError(source, "holds no checkpoint (checkpoints/*.pt)")
            self.read[source] = (path, read_checkpoint(path)["brains"])
        return self.read[source]


def _missing(path: Path, saved: dict[str, Any], name: str, hint: str) -> CheckpointError:
    valid = ", ".join(sorted(saved)) or "none"
    return CheckpointError(path, f"has no brain {name!r} (it has: {valid}){hint}")


def initialise(brains: dict[str, Brain], tree_path: Path, sources: list[InitSource]) -> list[str]:
    """Load every brain that has a source; one report line per brain when any source was
    given (none otherwise). Raises ``CheckpointError`` or ``RunDirError``."""
    store = _Checkpoints()
    chosen: dict[str, tuple[Path, str, str]] = {}  # brain -> (source path, source brain, by)
    for brain in brains.values():
        if brain.settings.init_from is not None:
            path, name = _own_source(brain.settings.init_from, tree_path)
            chosen[brain.name] = (path, name or brain.name, "its init_from")
    for source in sources:
        for from_name, to_name in source.pairs:
            if to_name not in brains:
                raise RunDirError(
                    f"--init-from {source.text}: this tree has no brain {to_name!r} "
                    f"(its brains: {', '.join(brains)})"
                )
            if to_name in chosen:
                raise RunDirError(
                    f"--init-from {source.text}: brain {to_name!r} already starts from "
                    f"{chosen[to_name][0]} ({chosen[to_name][2]}); give one source per brain"
                )
            chosen[to_name] = (source.path, from_name, "--init-from")
    fresh: dict[str, str] = {}
    for source in sources:
        if source.pairs:
            continue
        path, saved = store.brains(source.path)
        matched = [name for name in brains if name in saved and name not in chosen]
        for name in brains:
            if name not in saved and name not in chosen:
                fresh[name] = (
                    f"{source.path} has no brain {name!r}; map one with --init-from "
                    f"{source.path}:SOURCE={name}"
                )
        if not matched and not any(name in saved for name in brains):
            mapping = f"; map one with --init-from {source.path}:SOURCE=BRAIN"
            raise CheckpointError(
                path,
                f"has none of this tree's brains ({', '.join(brains)}; it has: "
                f"{', '.join(sorted(saved)) or 'none'}){mapping}",
            )
        for name in matched:
            chosen[name] = (source.path, name, "--init-from")
    lines = []
    for name, brain in brains.items():
        if name in chosen:
            source_path, from_name, by = chosen[name]
            path, saved = store.brains(source_path)
            if from_name not in saved:
                hint = f"; name one: init_from: {source_path}:SOURCE" if by != "--init-from" else ""
                raise _missing(path, saved, from_name, hint)
            load_weights(brain, saved[from_name], path, from_name)
            lines.append(f"init: brain {name!r} starts from {path} brain {from_name!r} ({by})")
        elif sources or chosen:
            why = fresh.get(name, "no init_from names it")
            lines.append(f"init: brain {name!r} starts fresh ({why})")
    return lines if (sources or chosen) else []
