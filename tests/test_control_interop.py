"""python-control both ways: its systems as plants, frsmc's designs and runs as its objects.
python-control is the oracle here (its forced_response integrates the sliding system)."""

from __future__ import annotations

import control
import frsmc
import frsmc.paper
import numpy as np
import pytest
from frsmc.errors import ConfigError, DesignError

# A stable strictly proper plant, G(s) = (2 s + 1) / (s^3 + 3 s^2 + 2 s + 0.5), and its
# controllable canonical form written by hand (x = (z, z', z''), b = e_3, c = numerator).
NUM, DEN = [2.0, 1.0], [1.0, 3.0, 2.0, 0.5]
A_CCF = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-0.5, -2.0, -3.0]])
B_CCF = np.array([0.0, 0.0, 1.0])
C_CCF = np.array([1.0, 2.0, 0.0])


def _scenario(plant, design, **kw):
    return frsmc.Scenario(
        plant=plant,
        design=design,
        reference=frsmc.StepReference(1.0, time=0.5),
        t_final=20.0,
        dt=1e-3,
        **kw,
    )


def test_transfer_function_is_realised_in_controllable_canonical_form() -> None:
    p = frsmc.Plant(control.tf(NUM, DEN))
    np.testing.assert_array_equal(p.A, A_CCF)
    np.testing.assert_array_equal(p.b, B_CCF)
    np.testing.assert_array_equal(p.c, C_CCF)
    # the same transfer function as python-control's own conversion
    g = control.ss2tf(control.ss(p.A, p.b.reshape(-1, 1), p.c.reshape(1, -1), 0))
    np.testing.assert_allclose(g.num[0][0][-2:], NUM, atol=1e-12)
    np.testing.assert_allclose(g.den[0][0], DEN, atol=1e-12)


def test_transfer_function_plant_runs_bit_for_bit_as_its_arrays() -> None:
    tf = control.tf(NUM, DEN)
    d_tf = frsmc.place_surface(tf, poles=[-1.0, -1.5, -2.0])
    d_ar = frsmc.place_surface(A_CCF, B_CCF, C_CCF, poles=[-1.0, -1.5, -2.0])
    np.testing.assert_array_equal(d_tf.g, d_ar.g)
    r_tf = frsmc.simulate(_scenario(tf, d_tf))  # Scenario(plant=TransferFunction)
    r_ar = frsmc.simulate(_scenario(frsmc.Plant(A_CCF, B_CCF, C_CCF), d_ar))
    for name in ("y", "u", "sigma", "k"):
        np.testing.assert_array_equal(getattr(r_tf, name), getattr(r_ar, name), err_msg=name)
    assert r_tf.metrics() == r_ar.metrics()


def test_state_space_plant_and_nominal_state_space() -> None:
    ss = control.ss(A_CCF, B_CCF.reshape(-1, 1), C_CCF.reshape(1, -1), 0)
    ss2 = control.ss(A_CCF * 1.1, B_CCF.reshape(-1, 1), C_CCF.reshape(1, -1), 0)
    p = frsmc.Plant(ss, A_nominal=ss2)
    np.testing.assert_array_equal(p.A_nominal, A_CCF * 1.1)
    other_b = control.ss(A_CCF, 2 * B_CCF.reshape(-1, 1), C_CCF.reshape(1, -1), 0)
    with pytest.raises(ConfigError, match=r"^A_nominal: its B .* differs") as exc:
        frsmc.Plant(ss, A_nominal=other_b)
    assert len(str(exc.value)) < 200


@pytest.mark.parametrize("dt", [0.1, True])
def test_discrete_time_systems_are_refused(dt) -> None:
    ss = control.ss(A_CCF, B_CCF.reshape(-1, 1), C_CCF.reshape(1, -1), 0, dt)
    with pytest.raises(ConfigError, match=r"^A\.dt: .*continuous-time"):
        frsmc.Plant(ss)
    with pytest.raises(ConfigError, match=r"^plant\.dt: "):
        frsmc.Scenario(plant=control.tf(NUM, DEN, dt), design=None, reference=None)
    with pytest.raises(DesignError, match=r"A\.dt"):
        frsmc.place_surface(control.tf(NUM, DEN, dt), poles=[-1.0, -1.5, -2.0])
    with pytest.raises(ConfigError, match=r"A_nominal\.dt"):
        frsmc.Plant(A_CCF, B_CCF, C_CCF, A_nominal=ss)


def test_improper_mimo_and_non_minimal_transfer_functions_are_refused() -> None:
    with pytest.raises(ConfigError, match="strictly proper"):
        frsmc.Plant(control.tf([1.0, 0.0, 1.0], [1.0, 2.0, 1.0]))
    with pytest.raises(ConfigError, match="share the root"):
        frsmc.Plant(control.tf([1.0, 1.0], [1.0, 3.0, 2.0]))  # (s+1) / ((s+1)(s+2))
    mimo = control.tf([[[1.0], [1.0]]], [[[1.0, 1.0], [1.0, 2.0]]])
    with pytest.raises(ConfigError, match="single-input single-output"):
        frsmc.Plant(mimo)


def test_sliding_system_matches_the_simulated_nominal_loop() -> None:
    """The closed loop on the surface (eq. 8, input y_d) integrated by python-control against
    the core running the nominal law alone (gain 0) on the nominal plant from x = 0."""
    sc = frsmc.paper.paper_steering(eta=2.0)
    design = sc.design
    sys = design.sliding_system()
    assert sys.isctime() and sys.ninputs == 1 and sys.noutputs == 1
    np.testing.assert_allclose(
        np.sort_complex(sys.poles()), np.sort_complex(design.poles), rtol=1e-9
    )
    assert np.isclose(control.dcgain(sys), 1.0)
    plant = frsmc.Plant(sc.plant.A_nominal, sc.plant.b, sc.plant.c)
    run = frsmc.simulate(sc.replace(plant=plant, disturbances=(), gain=0.0, t_final=30.0, x0=None))
    resp = control.forced_response(sys, T=run.t, U=run.y_ref)
    scale = np.max(np.abs(run.y))
    assert scale > 0.1
    np.testing.assert_allclose(run.y, resp.outputs, atol=1e-6 * scale)
    # not trivially equal: with the current and the fuzzy gain the run departs from it
    full = frsmc.simulate(sc.replace(t_final=30.0))
    assert np.max(np.abs(full.y - resp.outputs)) > 1e-4


def test_sliding_system_of_the_classic_surface_is_refused() -> None:
    sc = frsmc.paper.paper_steering()
    d = frsmc.classic_surface(sc.plant.A, sc.plant.b, poles=[-1.0, -2.0])
    with pytest.raises(DesignError, match="integral surface"):
        d.sliding_system()


def test_to_control_round_trip() -> None:
    run = frsmc.simulate(frsmc.paper.paper_steering(eta=3.0), t_final=5.0)
    resp = run.to_control()
    assert isinstance(resp, control.TimeResponseData)
    np.testing.assert_array_equal(resp.time, run.t)
    np.testing.assert_array_equal(resp.outputs, run.y)
    np.testing.assert_array_equal(resp.inputs, run.y_ref)
    np.testing.assert_array_equal(resp.states, run.x)
    assert resp.output_labels == ["psi"] and resp.state_labels == ["v", "r", "psi"]
    t, y = resp  # python-control's own unpacking
    np.testing.assert_array_equal(y, run.y)
    two = run.to_control(outputs=("y", "u"))
    np.testing.assert_array_equal(two.outputs[1], run.u)


def test_missing_control_names_the_extra(monkeypatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "control", None)
    run = frsmc.simulate(frsmc.paper.paper_steering(), t_final=1.0)
    with pytest.raises(ModuleNotFoundError, match=r"frsmc\[control\]"):
        run.to_control()
    with pytest.raises(ModuleNotFoundError, match=r"frsmc\[control\]"):
        run.scenario.design.sliding_system()
