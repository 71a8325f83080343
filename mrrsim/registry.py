"""The one registry type every extension point uses: name → entry, with a duplicate-name error, a
listing for error messages, and every registry of the house listed for the contract tests.

Every extension point is a :class:`Registry`, and :data:`REGISTRIES` holds each one made, by what
it holds: an inference engine and a t-norm (:mod:`mrrsim.fuzzy`), a controller type and a rate
estimator (:mod:`mrrsim.control`), a robot module (:mod:`mrrsim.robot`), a config kind
(:mod:`mrrsim.config.kinds`), a stability case and a certificate family (:mod:`mrrsim.stability`),
a recording sink (:mod:`mrrsim.record`) and a tuning sampler (:mod:`mrrsim.tune.samplers`). Each
entry is registered by one line in the module that defines it: mrrsim's own, or a plugin's
(:mod:`mrrsim.plugins`), through the same call. The contract tests hold this list to
:data:`REGISTRIES`.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import Generic, TypeVar

T = TypeVar("T")

REGISTRIES: dict[str, Registry] = {}
"""Every registry made, by what it holds: the contract tests check that each has its contract."""

PLUGINS: list[str] = []
"""Every plugin loaded in this process, as it was named (:mod:`mrrsim.plugins` appends)."""

PLUGIN_HOWTO = (
    "a plugin adds one: `plugins: [my_module or my_file.py]` in the config, --plugin MODULE, or an entry point in "
    "the mrrsim.plugins group (docs/writing-a-controller.md)"
)


def did_you_mean(word: str, options: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the option closest to ``word`` (difflib's ratio ≥ 0.6), or else
    one that ``word`` begins (``gear`` → ``gear_ratio``); else ``""``."""
    options = sorted(o for o in options if o != word)  # never the word itself, from a list that was not its own
    close = difflib.get_close_matches(word, options, n=1) or [o for o in options if word and o.startswith(word)][:1]
    return f" (did you mean {close[0]!r}?)" if close else ""


def plugins_loaded() -> str:
    """Which plugins this process loaded, and how to add one: the tail of an "unknown name" error."""
    return f"plugins loaded: {', '.join(PLUGINS) if PLUGINS else 'none'}; {PLUGIN_HOWTO}"


class Registry(Mapping[str, T], Generic[T]):
    """Entries by name, in the order they were registered. ``what`` names an entry in errors
    ("inference engine").

    Parameters
    ----------
    what
        What an entry is, in errors (``"inference engine"``).
    check
        Called as ``check(name, entry)`` before an entry is added; raises to refuse it.
    """

    def __init__(self, what: str, check: Callable[[str, T], None] | None = None) -> None:
        if what in REGISTRIES:
            raise ValueError(f"a registry of {what}s exists already")
        self.what = what
        self.check = check
        """Called as ``check(name, entry)`` before an entry is added; raises ValueError to refuse it."""
        self._entries: dict[str, T] = {}
        REGISTRIES[what] = self

    def register(self, name: str, entry: T) -> T:
        """Add ``entry`` as ``name``; a name registered already is an error, unless with an equal
        entry (a module imported twice), and so is an entry that ``check`` refuses.

        Parameters
        ----------
        name
            The entry's name.
        entry
            The entry.
        """
        known = self._entries.get(name)
        if known is not None and known != entry:
            raise ValueError(f"{self.what} {name!r} is registered already")
        if self.check is not None:
            self.check(name, entry)
        self._entries[name] = entry
        return entry

    def resolve(self, name: str) -> T:
        """The entry ``name``, or a ValueError that suggests the closest name, lists the registered
        ones and the plugins loaded, and says how to add one.

        Parameters
        ----------
        name
            A name.
        """
        try:
            return self._entries[name]
        except (KeyError, TypeError):  # TypeError: a list or mapping where a name belongs
            raise ValueError(
                f"unknown {self.what} {name!r}{did_you_mean(str(name), self._entries)}; registered: {self.listing()}; "
                f"{plugins_loaded()}"
            ) from None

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


__all__ = ["REGISTRIES", "Registry"]
