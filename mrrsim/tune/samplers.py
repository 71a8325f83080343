"""The samplers a tuning study asks its candidates of: one registry, :data:`SAMPLERS`, which a
plugin extends with :func:`register_sampler`.

Every generation gets a fresh sampler (:func:`mrrsim.tune.study.sampler`), seeded by (seed,
generation, salt), so that a resumed study equals an uninterrupted one; a sampler that continues
one sequence over the whole study (QMC) is seeded by (seed, salt) alone and keeps its place in the
study's system attributes.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable

import optuna

from mrrsim.registry import Registry


@dataclasses.dataclass(frozen=True)
class SamplerKind:
    """A registered sampler.

    Parameters
    ----------
    build
        ``build(seed, population, discrete)``: the Optuna sampler for one generation (``discrete``:
        the space has whole numbers or listed values' indices).
    title
        Its name in messages (``"CMA-ES"``).
    per_generation
        Seeded afresh per generation (False: one sequence over the whole study, seeded by the
        study's seed and salt only).
    min_population
        The fewest candidates per generation it works with.
    """

    build: Callable[[int, int, bool], optuna.samplers.BaseSampler]
    title: str
    per_generation: bool = True
    min_population: int = 2


SAMPLERS: Registry[SamplerKind] = Registry("sampler")
"""Every sampler by its ``sampler.kind`` name."""


def register_sampler(name: str, kind: SamplerKind) -> SamplerKind:
    """Register a sampler as ``name`` (the tuning config's ``sampler.kind``).

    Parameters
    ----------
    name
        The name a config gives.
    kind
        The sampler.
    """
    return SAMPLERS.register(name, kind)


def _experimental(make: Callable[[], optuna.samplers.BaseSampler]) -> optuna.samplers.BaseSampler:
    with warnings.catch_warnings():  # QMC and CMA-ES's margin are "experimental" in Optuna
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        return make()


def _cmaes(seed: int, population: int, discrete: bool) -> optuna.samplers.BaseSampler:
    """CMA-ES from the centre of the (log-)bounds (Optuna's default; its ``x0`` is deprecated), with
    a margin (CMA-ES with margin) on a discrete space, so that a whole number keeps moving."""
    return _experimental(
        lambda: optuna.samplers.CmaEsSampler(
            popsize=population, seed=seed, n_startup_trials=1, warn_independent_sampling=False, with_margin=discrete
        )
    )


def _qmc(seed: int, population: int, discrete: bool) -> optuna.samplers.BaseSampler:
    """One scrambled Sobol sequence over the whole box; its place in the sequence is kept in the
    study, the scramble is the seed's."""
    return _experimental(
        lambda: optuna.samplers.QMCSampler(
            qmc_type="sobol", scramble=True, seed=seed, warn_independent_sampling=False, warn_asynchronous_seeding=False
        )
    )


register_sampler("cmaes", SamplerKind(_cmaes, "CMA-ES", min_population=4))  # fewer: its rank-μ update divides by 0
register_sampler("tpe", SamplerKind(lambda seed, p, d: optuna.samplers.TPESampler(seed=seed, constant_liar=True), "TPE"))
register_sampler("random", SamplerKind(lambda seed, p, d: optuna.samplers.RandomSampler(seed=seed), "random sampling"))
register_sampler("qmc", SamplerKind(_qmc, "QMC", per_generation=False))
