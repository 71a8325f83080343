"""TSK rule bases: antecedent sets per input, rules, consequents and firing intervals.

Rule i reads "If x₁ is F̃ⁱ₁ and … and xₙ is F̃ⁱₙ then yⁱ = aⁱ₀ + aⁱ₁x₁ + … + aⁱₙxₙ"
((2.1), (2.17), (3.42), (4.1)). Its lower and upper firing strengths are the t-norm of the
lower and upper memberships, (2.18)–(2.19); a type-1 set contributes the same membership to
both, so a rule base of T1 sets gives f̲ = f̄, the T1 firing strength (2.4).

For speed, the constructor flattens every lower and upper membership function of every
input into *atoms* and groups them by class into banks; :meth:`RuleBase.memberships` then
costs one vectorised call per class, however many sets and inputs there are. This keeps a
two-joint controller call in the tens of microseconds.
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.interval_sets import IntervalSet
from mrrsim.fuzzy.membership import FloatArray, MembershipFunction
from mrrsim.fuzzy.tnorm import resolve_tnorm

FuzzySet = MembershipFunction | IntervalSet


@dataclasses.dataclass(frozen=True, eq=False)
class LinearConsequents:
    """First-order TSK consequents yⁱ = aⁱ₀ + Σⱼ aⁱⱼxⱼ, (2.1) and (3.42).

    Parameters
    ----------
    coefficients
        Shape (M, n + 1): column 0 holds aⁱ₀, columns 1..n the aⁱⱼ; a zero-order base has shape
        (M, 1). A leading row axis, (B, M, n + 1), gives row b of inputs of shape (B, J, n) its own
        consequents (a row-stacked rule base, :meth:`RuleBase.stack_rows`).
    spreads
        Of the same shape and ≥ 0, they make the coefficients intervals [a − s, a + s] (an A2-C1
        system), so that rule i's output is the interval yⁱ ∓ (sⁱ₀ + Σⱼ sⁱⱼ|xⱼ|); only the KM family
        and the Wu–Mendel bounds accept those. None: crisp consequents.
    """

    coefficients: ArrayLike
    spreads: ArrayLike | None = None

    def __post_init__(self) -> None:
        a = np.array(self.coefficients, dtype=float)
        if a.ndim not in (2, 3) or a.shape[-1] < 1 or not np.all(np.isfinite(a)):
            raise ValueError(f"consequent coefficients must be a finite (M, n + 1) array, got shape {a.shape}")
        object.__setattr__(self, "coefficients", a)
        if self.spreads is not None:
            s = np.array(self.spreads, dtype=float)
            if s.shape != a.shape or not np.all(np.isfinite(s)) or np.any(s < 0):
                raise ValueError(f"consequent spreads must be finite, >= 0 and of shape {a.shape}")
            object.__setattr__(self, "spreads", s)
        # Offsets and transposed slopes, sliced once here rather than on every call; with rows,
        # offsets (B, 1, M) and slopes (B, n, M) against inputs (B, J, n).
        offsets = a[..., 0] if a.ndim == 2 else a[:, None, :, 0]
        object.__setattr__(self, "_offsets", offsets.copy())
        object.__setattr__(self, "_slopes_t", None if a.shape[-1] == 1 else np.swapaxes(a[..., 1:], -1, -2).copy())

    @classmethod
    def zero_order(cls, values: ArrayLike, spreads: ArrayLike | None = None) -> LinearConsequents:
        """Constant rule outputs yⁱ = ``values[i]``.

        Parameters
        ----------
        values
            yⁱ per rule, (M,) (or (B, M) for row-stacked bases).
        spreads
            Their half-widths ≥ 0 for interval outputs; None: crisp.
        """
        return cls(np.asarray(values, dtype=float)[:, None], None if spreads is None else np.asarray(spreads)[:, None])

    @property
    def n_rules(self) -> int:
        """M, the rules."""
        return int(self.coefficients.shape[-2])

    @property
    def n_inputs(self) -> int | None:
        """Number of inputs the slopes expect; ``None`` for a zero-order base (any)."""
        return None if self.order == 0 else int(self.coefficients.shape[-1] - 1)

    @property
    def order(self) -> int:
        """0 for constant outputs, 1 for first-order ones."""
        return 0 if self.coefficients.shape[-1] == 1 else 1

    @property
    def is_interval(self) -> bool:
        """Whether the coefficients are intervals (``spreads`` given)."""
        return self.spreads is not None

    def outputs(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Rule outputs (y_left, y_right), each of shape (..., M); the same array if crisp.

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        y = self._offsets if self._slopes_t is None else self._offsets + x @ self._slopes_t
        if self.spreads is None:
            return y, y
        s = self.spreads
        rows = s.ndim == 3
        spread = s[..., 0][:, None, :] if rows else s[..., 0]
        if self.order == 1:
            spread = spread + np.abs(x) @ np.swapaxes(s[..., 1:], -1, -2)
        return y - spread, y + spread


class RuleBase:
    """A TSK rule base over ``n_inputs`` inputs.

    Parameters
    ----------
    terms
        For each input, its linguistic terms: T1 membership functions or :class:`IntervalSet`.
    antecedents
        (M, n_inputs) integers; ``antecedents[i, j]`` is the term of input j in rule i.
    consequents
        The rules' :class:`LinearConsequents`.
    tnorm
        ``"product"`` (the thesis's) or ``"minimum"``.
    term_names
        Optional labels per input (``("NB", "ZE", "PB")``), used in printed tables.
    """

    def __init__(
        self,
        terms: Sequence[Sequence[FuzzySet]],
        antecedents: ArrayLike,
        consequents: LinearConsequents,
        tnorm: str = "product",
        term_names: Sequence[Sequence[str]] | None = None,
    ) -> None:
        self.terms = tuple(tuple(t) for t in terms)
        self.antecedents = np.array(antecedents, dtype=np.intp)
        self.consequents = consequents
        self.tnorm = tnorm
        self._tnorm = resolve_tnorm(tnorm)
        self.term_names = None if term_names is None else tuple(tuple(n) for n in term_names)
        self._validate()
        self._build_banks()

    def _validate(self) -> None:
        n, a = len(self.terms), self.antecedents
        if n == 0 or any(len(t) == 0 for t in self.terms):
            raise ValueError("a rule base needs at least one input, each with at least one term")
        for j, ts in enumerate(self.terms):
            for k, t in enumerate(ts):
                if not isinstance(t, (MembershipFunction, IntervalSet)):
                    raise TypeError(f"terms[{j}][{k}] must be a membership function or IntervalSet, got {t!r}")
                size = t.size if isinstance(t, MembershipFunction) else max(t.lower.size, t.upper.size)
                if size != 1:
                    raise ValueError(f"terms[{j}][{k}] must be a single set, not a bank of {size}")
        if a.ndim != 2 or a.shape[1] != n or a.shape[0] == 0:
            raise ValueError(f"antecedents must have shape (M, {n}) with M >= 1, got {a.shape}")
        for j, ts in enumerate(self.terms):
            bad = (a[:, j] < 0) | (a[:, j] >= len(ts))
            if np.any(bad):
                i = int(np.argmax(bad))
                raise ValueError(f"rule {i + 1} names term {a[i, j]} of input {j}, which has {len(ts)} terms")
        c = self.consequents
        if c.coefficients.ndim != 2:
            raise ValueError("consequents with a row axis belong to a row-stacked base (RuleBase.stack_rows)")
        if c.n_rules != a.shape[0]:
            raise ValueError(f"{c.n_rules} consequents for {a.shape[0]} rules")
        if c.n_inputs is not None and c.n_inputs != n:
            raise ValueError(f"consequents have {c.n_inputs} slopes per rule, the rule base has {n} inputs")
        if self.term_names is not None and [len(t) for t in self.term_names] != [len(t) for t in self.terms]:
            raise ValueError("term_names must name every term of every input")

    def _build_banks(self) -> None:
        # Atoms: (membership function, input index); a T1 term is one atom, an IT2 term two.
        atoms: list[tuple[MembershipFunction, int]] = []
        term_atoms: list[list[tuple[int, int]]] = []
        for j, ts in enumerate(self.terms):
            row = []
            for t in ts:
                if isinstance(t, IntervalSet):
                    atoms += [(t.lower, j), (t.upper, j)]
                    row.append((len(atoms) - 2, len(atoms) - 1))
                else:
                    atoms.append((t, j))
                    row.append((len(atoms) - 1, len(atoms) - 1))
            term_atoms.append(row)
        classes = list(dict.fromkeys(type(mf) for mf, _ in atoms))
        order = [i for cls in classes for i, (mf, _) in enumerate(atoms) if type(mf) is cls]
        position = np.empty(len(atoms), dtype=np.intp)
        position[order] = np.arange(len(atoms))
        self.banks: list[tuple[MembershipFunction, np.ndarray]] = [
            (
                cls.stack([mf for mf, _ in atoms if type(mf) is cls]),
                np.array([j for mf, j in atoms if type(mf) is cls], dtype=np.intp),
            )
            for cls in classes
        ]
        # Per input j, (2, M): the atom holding rule i's lower (0) or upper (1) membership.
        index = np.empty((len(self.terms), 2, self.antecedents.shape[0]), dtype=np.intp)
        for i, rule in enumerate(self.antecedents):
            for j, k in enumerate(rule):
                index[j, :, i] = position[list(term_atoms[j][k])]
        self.input_atoms = list(index)
        """Per input, (2, M): the atom (of :attr:`banks`, in order) of rule i's lower and upper membership."""
        self.is_type1 = all(isinstance(t, MembershipFunction) for ts in self.terms for t in ts)
        self.rows: int | None = None
        """None for an ordinary base; B for one made by :meth:`stack_rows`."""

    @classmethod
    def stack_rows(cls, bases: Sequence[RuleBase]) -> RuleBase:
        """One rule base whose row b evaluates with ``bases[b]``'s membership functions and consequents.

        The bases must share antecedents and t-norm, the shape and kind (crisp or interval) of
        their consequents, and their terms the same MF classes; a T1 term counts as an IT2 term
        with lower = upper, so T1 and IT2 versions of one base stack. The result evaluates inputs
        of shape (B, J, n_inputs), B = len(bases), in one vectorised call (several controllers of
        one kind in a closed loop).

        Parameters
        ----------
        bases
            One rule base per row, all with the same structure (rules, terms, t-norm).
        """
        if not bases:
            raise ValueError("stack_rows needs at least one rule base")
        as_interval = [
            RuleBase(
                [[t if isinstance(t, IntervalSet) else IntervalSet(t, t) for t in ts] for ts in b.terms],
                b.antecedents,
                b.consequents,
                b.tnorm,
                b.term_names,
            )
            for b in bases
        ]
        first = as_interval[0]
        for b in as_interval[1:]:
            same = (
                np.array_equal(b.antecedents, first.antecedents)
                and b.tnorm == first.tnorm
                and b.consequents.coefficients.shape == first.consequents.coefficients.shape
                and b.consequents.is_interval == first.consequents.is_interval
                and [type(bank) for bank, _ in b.banks] == [type(bank) for bank, _ in first.banks]
                and all(np.array_equal(i, j) for (_, i), (_, j) in zip(b.banks, first.banks))
            )
            if not same:
                raise ValueError("stack_rows needs rule bases that differ only in their MF and consequent parameters")
        spreads = [b.consequents.spreads for b in as_interval]
        first.consequents = LinearConsequents(
            np.stack([b.consequents.coefficients for b in as_interval]),
            None if spreads[0] is None else np.stack(spreads),
        )
        first.banks = [
            (
                type(bank)(
                    **{f: np.stack([getattr(b.banks[g][0], f) for b in as_interval])[:, None, :] for f in bank._fields}
                ),
                inputs,
            )
            for g, (bank, inputs) in enumerate(first.banks)
        ]
        first.rows = len(bases)
        return first

    @property
    def n_inputs(self) -> int:
        """The inputs."""
        return len(self.terms)

    @property
    def n_rules(self) -> int:
        """M, the rules."""
        return int(self.antecedents.shape[0])

    def kernel_atoms(self) -> tuple[FloatArray, np.ndarray]:
        """Every atom for the compiled firing: (..., atoms, 1 + KERNEL_WIDTH) floats, each its class's
        ``kernel_code`` then its :meth:`~mrrsim.fuzzy.membership.MembershipFunction.kernel_parameters`
        (a row-stacked base has a leading row axis), and each atom's input (atoms,)."""
        packed = []
        for bank, _ in self.banks:
            p = bank.kernel_parameters()
            p = p.reshape((p.shape[0], -1, p.shape[-1]) if self.rows is not None else (-1, p.shape[-1]))
            packed.append(np.concatenate([np.full(p.shape[:-1] + (1,), float(bank.kernel_code)), p], axis=-1))
        return np.concatenate(packed, axis=-2), np.concatenate([inputs for _, inputs in self.banks])

    def memberships(self, x: ArrayLike) -> FloatArray:
        """Every lower and upper membership of every term, shape (..., n_atoms).

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        x = np.asarray(x, dtype=float)
        parts = [bank(x[..., inputs]) for bank, inputs in self.banks]
        return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=-1)

    def firing_interval(self, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(f̲, f̄) of every rule, each of shape (..., M), for x of shape (..., n_inputs); (2.18)–(2.19).

        A row-stacked base (:meth:`stack_rows`) takes x of shape (B, J, n_inputs).

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        f = self.firing(x)
        return f[..., 0, :], f[..., 1, :]

    def firing(self, x: ArrayLike) -> FloatArray:
        """f̲ and f̄ stacked, shape (..., 2, M): [..., 0, :] lower, [..., 1, :] upper.

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        mu = self.memberships(x)
        f = mu[..., self.input_atoms[0]]
        for atoms in self.input_atoms[1:]:  # T(T(μ₁, μ₂), μ₃) …: one ufunc call per input
            self._tnorm(f, mu[..., atoms], out=f)
        return f

    def rule_outputs(self, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(y_left, y_right) of every rule, shape (..., M); the same array for crisp consequents.

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        return self.consequents.outputs(np.asarray(x, dtype=float))
