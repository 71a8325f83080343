"""The one registry type every extension point uses: name → entry, with a duplicate-name error, a
listing for error messages, and every registry of the house listed for the contract tests.

A controller type, inference engine, t-norm, recording sink, robot module and stability case are
each one entry of a :class:`Registry`, registered by one line in the module that defines it.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Generic, TypeVar

T = TypeVar("T")

REGISTRIES: dict[str, Registry] = {}
"""Every registry made, by what it holds: the contract tests check that each has its contract."""


class Registry(Mapping[str, T], Generic[T]):
    """Entries by name, in the order they were registered. ``what`` names an entry in errors
    ("inference engine")."""

    def __init__(self, what: str) -> None:
        if what in REGISTRIES:
            raise ValueError(f"a registry of {what}s exists already")
        self.what = what
        self._entries: dict[str, T] = {}
        REGISTRIES[what] = self

    def register(self, name: str, entry: T) -> T:
        """Add ``entry`` as ``name``; a name registered already is an error, unless with an equal
        entry (a module imported twice)."""
        known = self._entries.get(name)
        if known is not None and known != entry:
            raise ValueError(f"{self.what} {name!r} is registered already")
        self._entries[name] = entry
        return entry

    def resolve(self, name: str) -> T:
        """The entry ``name``, or a ValueError that lists the registered names."""
        try:
            return self._entries[name]
        except KeyError:
            raise ValueError(f"unknown {self.what} {name!r}; registered: {self.listing()}") from None

    def listing(self) -> str:
        """The registered names, sorted, for messages."""
        return ", ".join(sorted(self._entries))

    def __getitem__(self, name: str) -> T:
        return self._entries[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"Registry({self.what!r}: {self.listing()})"
