"""The Python modules of gendyn_add_python_module against known physics (ctest -R python)."""
import numpy as np
import pytest

import consumer_arm  # a URDF, no symbolic parameters
import report_rrr  # symbolic parameter M3, every kernel

MODELS = [report_rrr, consumer_arm]
rng = np.random.default_rng(7)


def states(model, count=20):
    for _ in range(count):
        yield (rng.uniform(-2, 2, model.dof), rng.uniform(-1, 1, model.dof), rng.uniform(-3, 3, model.dof))


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_mass_matrix_is_symmetric_positive_definite(model):
    for q, _, _ in states(model):
        M = model.mass_matrix(q)
        assert M.shape == (model.dof, model.dof)
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12)
        assert np.linalg.eigvalsh(M).min() > 0


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_at_rest_tau_is_gravity(model):
    zero = np.zeros(model.dof)
    for q, _, _ in states(model):
        np.testing.assert_allclose(model.inverse_dynamics(q, zero, zero), model.gravity(q), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_forward_dynamics_inverts_inverse_dynamics(model):
    for q, qd, qdd in states(model):
        tau = model.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(model.forward_dynamics(q, qd, tau), qdd, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_dynamics_sums_to_inverse_dynamics(model):
    for q, qd, qdd in states(model, 5):
        M, V, G, F = model.dynamics(q, qd)
        np.testing.assert_allclose(M @ qdd + V + G + F, model.inverse_dynamics(q, qd, qdd), rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.__name__)
def test_jacobian_is_the_derivative_of_the_tool_position(model):
    q = rng.uniform(-1, 1, model.dof)
    T = model.transforms(q)
    assert T.shape == (len(model.frame_names), 4, 4)
    np.testing.assert_array_equal(T[:, 3, :], np.tile([0.0, 0.0, 0.0, 1.0], (T.shape[0], 1)))
    h = 1e-6
    numeric = np.column_stack([(model.transforms(q + h * e)[model.tool_frame, :3, 3] -
                                model.transforms(q - h * e)[model.tool_frame, :3, 3]) / (2 * h) for e in np.eye(model.dof)])
    np.testing.assert_allclose(model.jacobian(q)[:3], numeric, rtol=0, atol=1e-8)


def test_wrong_length_is_a_value_error():
    with pytest.raises(ValueError, match=r"mass_matrix: q must have shape \(3,\), got \(4,\)"):
        report_rrr.mass_matrix(np.zeros(4))
    with pytest.raises(ValueError, match=r"qd must have shape"):
        consumer_arm.inverse_dynamics([0, 0, 0], [0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"target must have shape \(4, 4\)"):
        report_rrr.inverse_kinematics(np.eye(3))


def test_params_are_attributes():
    p = report_rrr.Params()
    q = np.array([0.3, 0.4, -0.6])
    G0 = report_rrr.gravity(q, p)
    np.testing.assert_array_equal(G0, report_rrr.gravity(q))  # the default: the model's values
    p.M3 += 1.0  # more mass on the last link, more gravity torque at the shoulder
    assert abs(report_rrr.gravity(q, params=p)[1]) > abs(G0[1])
    assert report_rrr.Params(M3=p.M3).M3 == p.M3
    assert "M3=" in repr(p)
    with pytest.raises(TypeError, match="unknown parameter 'M4'"):
        report_rrr.Params(M4=1.0)
    assert report_rrr.has_params and not consumer_arm.has_params and not hasattr(consumer_arm, "Params")


def test_every_kernel_is_bound_by_name_with_keywords_and_zero_defaults():
    # The bindings come from the model's kernel table (gendyn's registry): every kernel, inputs by
    # position or name, the base acceleration and tool wrench optional (zeros).
    for name in ["transforms", "dynamics", "inverse_dynamics", "mass_matrix", "gravity", "jacobian", "jacobian_tool",
                 "frame_jacobians", "frame_jacobians_local", "jacobian_dot", "frame_jacobians_dot", "coriolis", "forward_dynamics",
                 "inverse_dynamics_derivatives", "forward_dynamics_derivatives", "regressor", "regressor_passivity"]:
        assert callable(getattr(report_rrr, name)), name
        assert getattr(report_rrr, name).__doc__.count(name + "(") >= 1
    rng = np.random.default_rng(3)
    q, qd = rng.normal(size=3), rng.normal(size=3)
    M, V, G, F = report_rrr.dynamics(q, qd)
    M2, V2, G2, F2 = report_rrr.dynamics(qd=qd, q=q, base_acc=np.zeros(3), f_ext=None, m_ext=[0, 0, 0])
    np.testing.assert_array_equal(F, F2)
    # A tool force adds J^T f to F (the tool frame's force: rotate it into base axes first).
    f = np.array([1.0, -2.0, 0.5])
    _, _, _, Ff = report_rrr.dynamics(q, qd, f_ext=f)
    R = report_rrr.transforms(q)[report_rrr.tool_frame, :3, :3]
    np.testing.assert_allclose(Ff - F, report_rrr.jacobian(q)[:3].T @ (R @ f), rtol=1e-10, atol=1e-10)
    with pytest.raises(TypeError, match="unexpected keyword"):
        report_rrr.gravity(q, qdd=q)
    with pytest.raises(TypeError, match="missing argument qd"):
        report_rrr.inverse_dynamics(q)
    with pytest.raises(TypeError, match="too many arguments"):
        consumer_arm.gravity(np.zeros(consumer_arm.dof), None)
