"""The objective and annealer bindings: the callable objective, proposals, determinism, cancellation."""

import numpy as np
import pytest

from conftest import shared_clip_path


@pytest.fixture(scope="module")
def objective():
    from walktune.cli.common import load_clip
    from walktune.native import _native

    fit = _native.prepare_clip_fit(load_clip(shared_clip_path("cmu_02_01_walk.bvh")))
    return _native.make_cycle_objective(fit, _native.default_cycle(fit))


def test_objective_is_a_callable_on_a_numpy_vector(objective):
    x = objective.state.copy()
    assert x.shape == (194,) and objective.dimension == 194
    f = objective(x)
    assert f == objective.value > 0
    assert objective.reset(x) == f
    assert np.all(objective.lower <= x) and np.all(x <= objective.upper)
    assert objective.target_positions.shape == (60, objective.joint_count, 3)
    assert objective.procedure_positions().shape == (60, objective.joint_count, 3)


def test_proposals_agree_with_full_evaluations(objective):
    x = objective.state.copy()
    f0 = objective(x)
    i = objective.parameter_names.index("arm_swing")
    v = 0.5 * (x[i] + objective.upper[i])
    fp = objective.propose([i], [v])
    assert objective.value == f0  # Not accepted yet.
    y = x.copy()
    y[i] = v
    objective.accept()
    assert objective.value == pytest.approx(fp, rel=1e-12)
    assert objective(y) == pytest.approx(fp, rel=1e-12)
    objective(x)


def test_bad_input_is_refused_with_the_parameter_named(objective):
    from walktune.native import _native

    x = objective.state.copy()
    with pytest.raises(ValueError, match="194"):
        objective(x[:10])
    y = x.copy()
    y[objective.parameter_names.index("step_height")] = 1e6
    with pytest.raises(_native.Error, match="step_height"):
        objective(y)
    with pytest.raises(ValueError, match="bounds"):
        objective.propose([1], [1e6])
    objective(x)


def test_anneal_is_deterministic_and_improves(objective):
    from walktune.native import _native

    x0 = objective.state.copy()
    f0 = objective(x0)
    a = _native.anneal(objective, x0, seed=3, threads=1, max_evaluations=1500)
    b = _native.anneal(objective, x0, seed=3, threads=2, max_evaluations=1500)
    assert np.array_equal(a["best_x"], b["best_x"]) and a["best_f"] == b["best_f"]
    assert a["best_f"] < f0 and a["stop"] == "budget" and a["evaluations"] == 1500
    with pytest.raises(ValueError, match="unknown option"):
        _native.anneal(objective, x0, options={"no_such_option": 1})


def test_cancel_flag_returns_the_best_so_far(objective):
    from walktune.native import _native

    x0 = objective.state.copy()
    f0 = objective(x0)
    flag = _native.CancelFlag()
    seen = []

    def progress(p):
        seen.append(p)
        if p["evaluations"] >= 2000:
            flag.set()

    r = _native.anneal(objective, x0, threads=2, max_evaluations=10_000_000, progress=progress,
                       progress_hz=1000.0, cancel=flag, options={"exchange_interval": 250})
    assert r["stop"] == "cancelled" and not r["interrupted"]
    assert r["evaluations"] < 10_000_000
    assert r["best_f"] < f0
    assert objective(r["best_x"]) == pytest.approx(r["best_f"], rel=1e-12)
    assert seen and all(np.isfinite(p["best_mpjpe_m"]) for p in seen)


def test_a_failing_progress_callback_stops_the_run_and_raises(objective):
    from walktune.native import _native

    def progress(p):
        raise RuntimeError("callback failed")

    with pytest.raises(RuntimeError, match="callback failed"):
        _native.anneal(objective, objective.state.copy(), max_evaluations=100000, progress=progress,
                       progress_hz=1000.0, options={"exchange_interval": 100})


def test_hold_keeps_a_parameter_through_an_anneal_and_names_bad_input():
    from walktune.cli.common import load_clip
    from walktune.native import _native

    fit = _native.prepare_clip_fit(load_clip(shared_clip_path("cmu_02_01_walk.bvh")))
    objective = _native.make_cycle_objective(fit, _native.default_cycle(fit))
    names = objective.parameter_names
    i = names.index("pelvis_lead")
    objective.hold("pelvis_lead", 0.05)
    assert objective.lower[i] == objective.upper[i] == objective.state[i] == 0.05
    result = _native.anneal(objective, objective.state.copy(), seed=3, threads=1, max_evaluations=3000)
    assert result["best_x"][i] == 0.05
    assert result["best_f"] < objective(np.asarray(_native.default_params()))
    with pytest.raises(ValueError, match="no parameter named 'pelvis_leed'"):
        objective.hold("pelvis_leed", 0.0)
    with pytest.raises(_native.Error, match="pelvis_lead"):
        objective.hold("pelvis_lead", 1.0)
