"""Blackboards: named entries shared by the nodes of one tree instance, scoped per subtree.

Nodes never look a key up while ticking: the compiler resolves every ``{key}`` port and every
name a script uses to an :class:`Entry` once per instance, and nodes keep the entry and read or
write ``entry.value`` directly.

Scoping follows BehaviorTree.CPP v4 (``blackboard.cpp``, ``xml_parsing.cpp``):

- each SubTree instance gets its own blackboard whose parent is the blackboard of the tree
  that includes it;
- a remapped port (``<SubTree ID="Go" target="{goal}"/>``) makes the subtree's entry
  ``target`` *the same entry* as the parent's ``goal``; ``{=}`` remaps to the same name;
- a SubTree attribute that is not a ``{key}`` sets the subtree entry to that string;
- with ``_autoremap="true"`` every key not found locally is looked up (or created) in the
  parent, except private keys starting with ``_``;
- a key starting with ``@`` (``{@battery}``) names an entry of the root blackboard.
"""

from __future__ import annotations

from typing import Any


class _Unset:
    __slots__ = ()

    def __repr__(self) -> str:
        return "UNSET"


UNSET: Any = _Unset()


class Entry:
    """One blackboard entry. ``value`` is ``UNSET`` until something writes it; ``version``
    counts the writes (BT.CPP's ``sequence_id``, read by WasEntryUpdated and
    SkipUnlessUpdated). Writers call :meth:`write` (or bump ``version`` themselves)."""

    __slots__ = ("key", "value", "version")

    def __init__(self, key: str, value: Any = UNSET) -> None:
        self.key = key
        self.value = value
        self.version = 0 if value is UNSET else 1

    def write(self, value: Any) -> None:
        self.value = value
        self.version += 1

    @property
    def is_set(self) -> bool:
        return self.value is not UNSET

    def __repr__(self) -> str:
        return f"Entry({self.key!r}, {self.value!r})"


class Blackboard:
    """Entries by key, with an optional parent for subtree scoping (see module docstring)."""

    __slots__ = ("_entries", "parent", "autoremap", "root")

    def __init__(self, parent: Blackboard | None = None, *, autoremap: bool = False) -> None:
        self._entries: dict[str, Entry] = {}
        self.parent = parent
        self.autoremap = autoremap
        self.root: Blackboard = self if parent is None else parent.root

    def entry(self, key: str) -> Entry:
        """The entry for ``key``, created (unset) where BT.CPP would create it."""
        found = self._entries.get(key)
        if found is not None:
            return found
        if key.startswith("@"):
            return self.root.entry(key[1:])
        if self.autoremap and self.parent is not None and not key.startswith("_"):
            found = self.parent.entry(key)
        else:
            found = Entry(key)
        self._entries[key] = found
        return found

    def find(self, key: str) -> Entry | None:
        """The entry for ``key`` if it exists here (or where autoremap/``@`` lead), else None."""
        found = self._entries.get(key)
        if found is not None:
            return found
        if key.startswith("@"):
            return self.root.find(key[1:])
        if self.autoremap and self.parent is not None and not key.startswith("_"):
            return self.parent.find(key)
        return None

    def remap(self, key: str, parent_entry: Entry) -> None:
        """Make ``key`` here the same entry as ``parent_entry`` (a SubTree port remapping)."""
        self._entries[key] = parent_entry

    def get(self, key: str, default: Any = None) -> Any:
        found = self.find(key)
        return default if found is None or found.value is UNSET else found.value

    def set(self, key: str, value: Any) -> None:
        self.entry(key).write(value)

    def unset(self, key: str) -> None:
        """Remove the value of ``key`` (BT.CPP's ``Blackboard::unset``); the entry stays, so
        nodes bound to it see it empty."""
        found = self.find(key)
        if found is not None:
            found.value = UNSET

    def __getitem__(self, key: str) -> Any:
        found = self.find(key)
        if found is None or found.value is UNSET:
            raise KeyError(key)
        return found.value

    def __setitem__(self, key: str, value: Any) -> None:
        self.entry(key).write(value)

    def __contains__(self, key: object) -> bool:
        if not isinstance(key, str):
            return False
        found = self.find(key)
        return found is not None and found.value is not UNSET

    def keys(self) -> list[str]:
        """Keys of entries that hold a value, local and remapped, in creation order."""
        return [k for k, e in self._entries.items() if e.value is not UNSET]

    def entries(self) -> list[tuple[str, Entry]]:
        """Every entry of this blackboard (set or not, remapped ones too) with its key, in
        creation order."""
        return list(self._entries.items())

    def as_dict(self) -> dict[str, Any]:
        return {k: e.value for k, e in self._entries.items() if e.value is not UNSET}

    def __repr__(self) -> str:
        return f"Blackboard({self.as_dict()!r})"
