"""Chapter 5's robustness analysis: sensitivities against finite differences of the fuzzy core's
own output, allowances against their guarantee and hand solutions, bounds against the system."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mrrsim.fuzzy import FuzzySystem, Gaussian, LinearConsequents, RuleBase, gaussian_uncertain_std
from mrrsim.robustness import (
    allowable_deviations,
    deviation,
    deviation_bound,
    epi,
    hessian,
    point_allowance,
    robustness_index,
    rpi,
    second_order_deviation,
    sensitivities,
)


def _system(seed: int, type1: bool = False) -> RuleBase:
    rng = np.random.default_rng(seed)
    terms = []
    for _ in range(2):
        means = np.sort(rng.uniform(-1.5, 1.5, 2))
        sig = rng.uniform(0.4, 0.8, 2)
        terms.append(
            [
                Gaussian(mu, s) if type1 else gaussian_uncertain_std(mu, s, s * rng.uniform(1.1, 1.6))
                for mu, s in zip(means, sig)
            ]
        )
    return RuleBase(terms, [[0, 0], [0, 1], [1, 0], [1, 1]], LinearConsequents(rng.normal(size=(4, 3))))


def _y(base, m, n, x):
    """Y(x) (5.4) by the fuzzy core's TSK5 engine (3.29), independent of the sensitivity code."""
    return FuzzySystem(base, "tsk5", m=m, n=n).evaluate(x)


@given(st.integers(0, 2**31), st.floats(0.1, 1.0), st.floats(0.1, 1.0))
def test_sensitivities_are_the_derivatives_of_the_m_n_output(seed, m, n):
    """Xˡ + Xᵘ (5.19)-(5.20) against central differences of the fuzzy core's TSK5 output (3.29)."""
    base = _system(seed)
    system = FuzzySystem(base, "tsk5", m=m, n=n)
    x = np.random.default_rng(seed + 1).uniform(-1.5, 1.5, (6, 2))
    X_l, X_u = sensitivities(base, m, n, x)
    h = 1e-6
    fd = np.stack([(system.evaluate(x + h * e) - system.evaluate(x - h * e)) / (2 * h) for e in np.eye(2)], axis=1)
    np.testing.assert_allclose(X_l + X_u, fd, rtol=1e-5, atol=1e-7)


def test_type1_is_the_special_case_with_m_plus_n_one():
    """Note 1: with T1 sets and m + n = 1 the sensitivity is that of the T1 TSK output."""
    base = _system(3, type1=True)
    x = np.random.default_rng(4).uniform(-1.5, 1.5, (5, 2))
    t1 = FuzzySystem(base, "t1")
    h = 1e-6
    fd = np.stack([(t1.evaluate(x + h * e) - t1.evaluate(x - h * e)) / (2 * h) for e in np.eye(2)], axis=1)
    X_l, X_u = sensitivities(base, 0.3, 0.7, x)
    np.testing.assert_allclose(X_l + X_u, fd, rtol=1e-5, atol=1e-7)


def test_first_order_deviation_is_accurate_to_second_order():
    base = _system(5)
    x = np.random.default_rng(6).uniform(-1, 1, (4, 2))
    for size in (1e-2, 1e-3):
        dx = np.full(2, size)
        actual = _y(base, 0.5, 0.5, x + dx) - _y(base, 0.5, 0.5, x)
        assert np.abs(deviation(base, 0.5, 0.5, x, dx) - actual).max() < 50 * size**2


def test_point_allowance_by_hand_and_its_guarantee():
    np.testing.assert_allclose(point_allowance([2.0, 0.5], 0.1, 1, 1), [0.04, 0.04])  # 2.5 s = 0.1
    np.testing.assert_allclose(point_allowance([2.0, 0.5], 0.1, [0.01, 1], 1), [0.01, 0.16])  # bound, then slack
    np.testing.assert_allclose(
        point_allowance([0.0, 0.5], 0.1, [0.3, 1], 1), [0.3, 0.2]
    )  # insensitive input: its bound
    rng = np.random.default_rng(7)
    for _ in range(20):
        g = rng.normal(size=3)
        d = point_allowance(g, 0.05, rng.uniform(0.01, 0.2, 3), rng.uniform(0.01, 0.2, 3))
        assert np.abs(g) @ d <= 0.05 + 1e-12  # every deviation within ±d keeps |gᵀΔx| ≤ ΔY_des
        for dx in rng.uniform(-1, 1, (50, 3)) * d:
            assert abs(g @ dx) <= 0.05 + 1e-12


def test_allowances_aggregate_over_points_and_the_index():
    base = _system(8)
    x = np.random.default_rng(9).uniform(-1, 1, (10, 2))
    found = allowable_deviations(base, 0.5, 0.6, x, 0.01, [1.0, 1.0], [1.0, 1.0])
    assert found.per_point.shape == (10, 2)
    np.testing.assert_allclose(found.overall, found.per_point.min(axis=0))
    np.testing.assert_allclose(robustness_index(found, 0.01), found.overall / 0.01)
    # First-order check: at every point, deviating every input by its allowance changes Y by ≤ ~ΔY_des.
    X_l, X_u = sensitivities(base, 0.5, 0.6, x)
    worst = np.sign(X_l + X_u) * found.per_point
    actual = np.abs(_y(base, 0.5, 0.6, x + worst) - _y(base, 0.5, 0.6, x))
    assert actual.max() <= 0.01 * 1.05


def test_deviation_bound_holds_on_the_system():
    """|ΔY| ≤ (|m| + |n|)(y¹_max + y²_max) (5.39)-(5.42) at random points and deviations."""
    base = _system(10)
    rng = np.random.default_rng(11)
    x = rng.uniform(-1.5, 1.5, (200, 2))
    dx = rng.normal(scale=0.3, size=(200, 2))
    change = np.abs(_y(base, 0.4, 0.9, x + dx) - _y(base, 0.4, 0.9, x))
    bound = deviation_bound(0.4, 0.9, base.rule_outputs(x)[0], base.rule_outputs(x + dx)[0])
    assert (change <= bound + 1e-12).all()


def test_indices_by_hand():
    assert epi(0.02, 0.015) == pytest.approx(25.0)
    assert rpi(0.1, 0.13) == pytest.approx(30.0)


def test_bad_input_names_the_argument():
    base = _system(12)
    x = np.zeros((2, 2))
    with pytest.raises(ValueError, match="dy_des"):
        allowable_deviations(base, 0.5, 0.5, x, 0.0, 1, 1)
    with pytest.raises(ValueError, match="finite"):
        sensitivities(base, 0.5, 0.5, np.array([[np.nan, 0.0]]))
    with pytest.raises(ValueError, match="x must be"):
        sensitivities(base, 0.5, 0.5, np.zeros((2, 3)))
    with pytest.raises(ValueError, match="x is empty"):
        sensitivities(base, 0.5, 0.5, np.zeros((0, 2)))
    with pytest.raises(ValueError, match="alpha must be one number or one per input"):
        allowable_deviations(base, 0.5, 0.5, x, 0.1, [1, 1, 1], 1)
    with pytest.raises(ValueError, match="dy_des must be a finite number > 0, got nan"):
        allowable_deviations(base, 0.5, 0.5, x, float("nan"), 1, 1)
    with pytest.raises(ValueError, match="error_t1"):
        epi(0.0, 1.0)
    with pytest.raises(ValueError, match="allowance_t1"):
        rpi(0.0, 1.0)


def test_mf_second_derivatives_against_central_differences():
    from mrrsim.fuzzy import GaussianFarthestMean, GaussianPlateau, GeneralizedBell, SectorWeight, Trapezoidal

    x = np.linspace(-2, 2, 41) + 0.0123  # off the kinks
    for mf in (
        Gaussian(0.3, 0.7),
        GaussianPlateau(-0.2, 0.4, 0.6),
        GaussianFarthestMean(-0.2, 0.4, 0.6),
        GeneralizedBell(0.8, 2.5, 0.1),
        GeneralizedBell(0.8, 0.8, 0.1),
        Trapezoidal(-1, -0.5, 0.5, 1),
        SectorWeight(-2.0, 0.1, 0.5, -2.0, -0.23, 0.1),
        SectorWeight(-2.0, 0.1, 0.5, -2.0, -0.23, -0.1, complement=1),
    ):
        h = 1e-5
        fd = (mf.derivative(x + h) - mf.derivative(x - h)) / (2 * h)
        np.testing.assert_allclose(mf.second_derivative(x), fd, atol=1e-6, err_msg=type(mf).__name__)


@given(st.integers(0, 2**31))
def test_hessian_against_second_differences_of_the_output(seed):
    """H (Appendix C.2, derived again) against second central differences of the fuzzy core's TSK5
    output; the second-order deviation is accurate to third order."""
    base = _system(seed)
    system = FuzzySystem(base, "tsk5", m=0.4, n=0.7)
    x = np.random.default_rng(seed + 2).uniform(-1.2, 1.2, (3, 2))
    H = hessian(base, 0.4, 0.7, x)
    h, eye = 1e-4, np.eye(2)
    for j in range(2):
        for k in range(2):
            fd = (
                system.evaluate(x + h * eye[j] + h * eye[k])
                - system.evaluate(x + h * eye[j] - h * eye[k])
                - system.evaluate(x - h * eye[j] + h * eye[k])
                + system.evaluate(x - h * eye[j] - h * eye[k])
            ) / (4 * h * h)
            np.testing.assert_allclose(H[:, j, k], fd, rtol=1e-3, atol=1e-4)
    errors = []
    for size in (0.02, 0.01):  # halving Δx divides a third-order error by about 8
        dx = np.array([size, -size])
        actual = _y(base, 0.4, 0.7, x + dx) - _y(base, 0.4, 0.7, x)
        errors.append(np.abs(second_order_deviation(base, 0.4, 0.7, x, dx) - actual).max())
    assert errors[1] < 1e-9 or errors[0] / errors[1] > 5


def test_closed_form_allowances_equal_the_linear_programs():
    from mrrsim.robustness.allowable import greedy_allowances

    rng = np.random.default_rng(13)
    for _ in range(200):
        k = int(rng.integers(1, 5))
        g = rng.normal(size=k) * rng.choice([0.0, 1.0], size=k, p=[0.2, 0.8])
        alpha, beta = rng.uniform(0, 0.3, k), rng.uniform(0, 0.3, k)
        np.testing.assert_allclose(
            greedy_allowances(g, 0.05, alpha, beta)[0], point_allowance(g, 0.05, alpha, beta), atol=1e-12
        )


def test_design_procedure_on_example_1_part_a_data():
    """Sec. 5.4 on f(x) = x + 1/x², 75 seeded points in [1, 3]: the T1 fit is accurate; the IT2
    design keeps the T1 means, brackets the T1 widths, and (5.46) picks IT2 exactly when its error
    does not exceed T1's."""
    from mrrsim.robustness.design import design_robust, fit_type1

    rng = np.random.default_rng(0)
    x = rng.uniform(1, 3, 75)
    y = x + 1 / x**2
    t1 = fit_type1(x, y, 4)
    assert t1.error < 1e-2
    design = design_robust(x, y, t1, [1.0], [1.0], seed=0, iterations=4, population=6)
    it2 = design.it2
    np.testing.assert_array_equal(it2.means, t1.means)
    assert (it2.sigma_lower <= t1.sigma_lower + 1e-12).all() and (it2.sigma_upper >= t1.sigma_upper - 1e-12).all()
    assert design.chosen == ("IT2" if it2.error <= t1.error else "T1")
    for ratio in (it2.sigma_lower / t1.sigma_lower, it2.sigma_upper / t1.sigma_upper):  # widths="shared"
        np.testing.assert_allclose(ratio, ratio.flat[0], rtol=1e-12)
    per_set = design_robust(x, y, t1, [1.0], [1.0], seed=0, iterations=2, population=4, widths="per_set").it2
    assert np.ptp(per_set.sigma_lower / t1.sigma_lower) > 1e-6
    with pytest.raises(ValueError, match="widths"):
        design_robust(x, y, t1, [1.0], [1.0], widths="each")
    assert design.r_t1.shape == design.r_it2.shape == (1,) and (design.r_t1 > 0).all()
    fitted = FuzzySystem(it2.base, "tsk5", m=it2.m, n=it2.n).evaluate(x[:, None])
    assert it2.error == pytest.approx(np.sqrt(np.sum((fitted - y) ** 2)), rel=1e-9)  # e (5.45) of the built system
    with pytest.raises(ValueError, match="empty"):
        fit_type1(np.zeros((0, 1)), np.zeros(0), 3)
    with pytest.raises(ValueError, match="finite"):
        fit_type1(np.array([1.0, np.nan]), np.array([1.0, 2.0]), 2)
    with pytest.raises(ValueError, match="x must be"):
        fit_type1(np.ones((3, 1)), np.ones(4), 2)


@pytest.mark.slow
def test_robustness_command_runs_example_1a_and_rejects_bad_input(mrrsim_cli, tmp_path, capsys):
    from mrrsim.cli import main
    from mrrsim.resources import configs_dir

    config = str(configs_dir() / "robustness" / "example_1a.yaml")
    out = mrrsim_cli("robustness", config, "--set", "iterations=2", "--figures", str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "example_1a_allowances.png").read_bytes()[:4] == b"\x89PNG"
    assert "| thesis's sets, IT2 | 0.880 | 1.100 |" in out.stdout and "R_T1 = (0.5073)" in out.stdout
    # Quoted as printed (Sec. 5.5, Table 5.2), and the oracle over [1, 3]: |f′| = |1 − 2/x³| is 1 at x = 1.
    assert "RPI at the first: 16.60 %" in out.stdout and "EPI 74.00 %, 71.80 %, 73.74 %" in out.stdout
    assert "over the domain 1.0000." in out.stdout
    assert "| thesis μ | 0.8375 | 1.4490 | 2.1370 | 2.7950 |" in out.stdout  # Table 5.1, beside our sets
    assert "| ours, IT2 σ_u |" in out.stdout
    for setting, message in (  # the same entry point in-process
        ("dy_des=[0.0]", "dy_des must be > 0"),
        ("points=1", "points"),
        ("function=sin", "function"),
    ):
        assert main(["robustness", config, "--set", setting]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err


def test_example_2_data_and_the_thesis_sets_run_through_the_analysis():
    from mrrsim.config import read_yaml, validate
    from mrrsim.config.robustness import FunctionExample
    from mrrsim.resources import configs_dir
    from mrrsim.robustness.examples import _published, data

    example = validate(read_yaml(configs_dir() / "robustness" / "example_2.yaml"), FunctionExample, "example_2")
    x, y = data(example)
    assert x.shape == (100, 2) and (np.abs(x) <= 10).all()
    np.testing.assert_allclose(y, np.sin(x[:, 0]) / x[:, 0] * np.sin(x[:, 1]) / x[:, 1])
    base, m, n, error = _published(example, x, y, False)
    assert base.n_rules == 16 and (m, n) == (0.3, 0.1) and 0 < error < np.linalg.norm(y)
    found = allowable_deviations(base, m, n, x, 0.01, [1.0, 1.0], [1.0, 1.0])
    assert found.overall.shape == (2,) and (found.overall > 0).all()
    with pytest.raises(ValueError, match="takes 2 inputs"):
        data(example.model_copy(update={"domain": [(-10.0, 10.0)]}))


@pytest.mark.parametrize("name", ["0.3 y(k) + 0.6 y(k-1) + f(u(k))", "0.2 y(k) + f(u1(k)) + g(u2(k))"])
def test_plant_response_against_a_linear_filter(name):
    """The plants (5.53)/(5.57) are linear filters of Σⱼ fⱼ(uⱼ(k)): scipy's lfilter with the
    initial state from y(0) is an independent oracle."""
    from scipy.signal import lfilter, lfiltic

    from mrrsim.robustness.plants import PLANTS, respond

    plant = PLANTS[name]
    rng = np.random.default_rng(3)
    terms = [rng.normal(size=40) for _ in range(plant.functions)]
    y = respond(plant, terms, y0=0.7)
    # z(n) = Σ aᵢ z(n−1−i) + x(n−1) with x = s and x(−1) = y(0), earlier outputs zero.
    b, a = [0.0, 1.0], np.concatenate([[1.0], -np.array(plant.a)])
    zi = lfiltic(b, a, y=np.zeros(len(plant.a)), x=[0.7])
    expected, _ = lfilter(b, a, np.append(sum(terms), 0.0), zi=zi)
    np.testing.assert_allclose(y, expected, atol=1e-12)
    assert y[0] == 0.7 and y.shape == (41,)
    with pytest.raises(ValueError, match="static functions"):
        respond(plant, terms + [terms[0]])


def test_one_input_r_is_the_inverse_of_the_steepest_slope_as_the_thesis_prints():
    """Example 5's f = 1/(1 + u²) on [0, 2]: at first order the allowance at a point is
    ΔY_des/|ŷ′|, so the R of an accurate fit is 1/max|f′|; max|f′| = 3√3/8 at u = 1/√3, so
    R = 8/(3√3) = 1.5396, the thesis's R_IT2 (Sec. 5.5, Example 5)."""
    from mrrsim.robustness.design import fit_type1

    x = np.random.default_rng(0).uniform(0, 2, 100)
    t1 = fit_type1(x, 1 / (1 + x**2), 6)
    r = robustness_index(allowable_deviations(t1.base, 1.0, 0.0, x[:, None], 0.05, [1.0], [1.0]), 0.05)
    exact = 8 / (3 * np.sqrt(3))
    assert abs(r[0] - exact) < 2e-3 * exact and abs(r[0] - 1.5396) < 3e-3
    slopes = np.abs(-2 * x / (1 + x**2) ** 2)
    np.testing.assert_allclose(r[0], 1 / slopes.max(), rtol=1e-3)  # at the sampled points


@pytest.mark.slow
def test_identification_example_4b_simulates_the_plant_with_deviated_inputs(tmp_path, capsys):
    """Example 4 Part B: the true response is the plant's; an accurate fit's error at δ is the
    plant's own response to f(u(1 + δ)) − f(u) (the true function deviated, an oracle); the
    config's errors name their keys."""
    from mrrsim.config import read_yaml, validate
    from mrrsim.config.robustness import PlantExample
    from mrrsim.resources import configs_dir
    from mrrsim.robustness.examples import identify
    from mrrsim.robustness.examples import OURS_IT2, OURS_T1, THESIS_IT2, THESIS_T1
    from mrrsim.robustness.plants import PLANTS, respond, sinusoid

    config = configs_dir() / "robustness" / "example_4b.yaml"
    example = validate(read_yaml(config), PlantExample, "example_4b")
    f = example.functions[0].model_copy(update={"iterations": 1, "population": 4})
    example = example.model_copy(update={"functions": [f]})
    found = identify(example)
    errors, truth = found.errors, found.truth
    u = sinusoid(0.0, 1.0, 25, 101)
    plant = PLANTS["0.4 y(k) + f(u(k))"]
    np.testing.assert_allclose(truth, respond(plant, [u / (1 + u**2)], 0.01))
    assert errors[OURS_T1][0] < 1e-5 and errors[THESIS_T1][0] > errors[OURS_T1][0]
    for delta, e in zip(example.deviations, errors[OURS_T1][1:]):
        moved = u * (1 + delta)
        oracle = np.sqrt(np.mean(respond(plant, [moved / (1 + moved**2) - u / (1 + u**2)], 0.0)[1:] ** 2))
        assert abs(e - oracle) < 1e-3 * oracle
    assert set(errors) == {OURS_T1, OURS_IT2, THESIS_T1, THESIS_IT2}
    assert [str(k) for k in (OURS_T1, THESIS_IT2)] == ["ours, T1", "thesis's sets, IT2"]
    assert all(r.shape == (1 + len(example.deviations), 102) for r in found.responses.values())
    from mrrsim.robustness.figures import plant_figure

    assert plant_figure(example, found, tmp_path).read_bytes()[:4] == b"\x89PNG"
    from mrrsim.cli import main  # the same entry point in-process

    for setting, message in (
        ("deviations=[1.5]", "deviation must be in (0, 1)"),
        ("plant=y", "plant 'y' is not one of"),
        ("inputs=[]", "inputs"),
    ):
        assert main(["robustness", str(config), "--set", setting]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err


def test_every_robustness_config_validates_and_its_function_matches_its_inputs():
    from mrrsim.config import ConfigError, read_yaml, validate
    from mrrsim.config.robustness import FunctionExample, PlantExample, example_schema
    from mrrsim.resources import configs_dir
    from mrrsim.robustness.examples import data

    paths = sorted((configs_dir() / "robustness").glob("*.yaml"))
    assert {p.stem for p in paths} >= {f"example_{e}" for e in ("1a", "1b", "2", "3", "4a", "4b", "5")}
    for path in paths:
        raw = read_yaml(path)
        example = validate(raw, example_schema(raw), path.name)
        for f in example.functions if isinstance(example, PlantExample) else [example]:
            x, y = data(f)
            assert x.shape == (f.points, len(f.domain)) and np.isfinite(y).all()
    raw = read_yaml(configs_dir() / "robustness" / "example_1a.yaml")
    raw["thesis"]["e_t1"] = [0.1]
    with pytest.raises(ConfigError, match="e_t1 needs one value per dy_des"):
        validate(raw, FunctionExample, "example_1a")


def test_table_5_5_resampling_runs_the_thesis_sets_on_fresh_draws():
    """Example 1B's sets on 3 draws of 100 points: distinct draws; R_T1 near 1/max|f′| over each
    draw's points (f′ = 2x ln x + x, by hand), as an accurate fit's R must be; the report quotes
    Table 5.5 as printed."""
    from mrrsim.config.loading import read_yaml, validate
    from mrrsim.config.robustness import FunctionExample
    from mrrsim.resources import configs_dir
    from mrrsim.robustness.examples import data, resample_report, resampled

    raw = read_yaml(configs_dir() / "robustness" / "example_1b.yaml")
    example = validate({**raw, "resample": {"points": 100, "seeds": 3, "table": "5.5"}}, FunctionExample, "1b")
    found = resampled(example)
    assert len(set(found["e_T1"].round(12))) == 3
    for seed, r in enumerate(found["R_T1"]):
        x = data(example.model_copy(update={"points": 100, "seed": seed}))[0][:, 0]
        oracle = 1 / np.max(2 * x * np.log(x) + x)
        assert abs(r - oracle) < 0.07 * oracle, (seed, r, oracle)
    text = resample_report(example, found)
    assert "| e_IT2 |" in text and "0.0385, 0.0389, 0.0399, 0.0415, 0.0439" in text and "| 0.1093 |" in text
