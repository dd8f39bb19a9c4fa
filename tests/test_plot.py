"""Tests for frsmc.plot: plot functions take ax=, return what they drew, need no display."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import frsmc  # noqa: E402
import frsmc.paper  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from frsmc import plot  # noqa: E402
from frsmc.errors import ConfigError  # noqa: E402
from frsmc.signals import (  # noqa: E402
    ConstantProfile,
    ProfileDisturbance,
    Pulse,
    Sine,
    StepProfile,
    SumOfSines,
    TableProfile,
)
from matplotlib.figure import Figure  # noqa: E402


@pytest.fixture(scope="module")
def steer() -> frsmc.SimulationResult:
    return frsmc.simulate(frsmc.paper.paper_steering(t_final=5.0))


@pytest.fixture(scope="module")
def steer_etas() -> list[frsmc.SimulationResult]:
    return [frsmc.simulate(frsmc.paper.paper_steering(eta=e, t_final=5.0)) for e in (1, 2, 3)]


def _ax():
    return Figure().subplots()


# ---------------------------------------------------------------- signals and labels


def test_signal_values(steer) -> None:
    np.testing.assert_array_equal(plot.signal_values(steer, "psi"), steer.x[2])
    np.testing.assert_array_equal(plot.signal_values(steer, "x1"), steer.x[0])
    np.testing.assert_array_equal(plot.signal_values(steer, "error"), steer.y - steer.y_ref)
    np.testing.assert_array_equal(plot.signal_values(steer, "k"), steer.k)
    with pytest.raises(ConfigError) as info:
        plot.signal_values(steer, "yaw")
    assert info.value.field == "signal" and "'yaw'" in str(info.value)


def test_signal_labels_carry_units(steer) -> None:
    sc = steer.scenario
    assert plot.signal_label(sc, "psi") == "psi (rad)"
    assert plot.signal_label(sc, "v") == "v (m/s)"
    assert plot.signal_label(sc, "u") == "delta_r (rad)"
    assert plot.signal_label(sc, "error") == "psi - psi_d (rad)"
    # k in [u] and sigma in [u]*s: every frsmc design has g^T b = 1 (eqs. 5, 13, 18)
    assert plot.signal_label(sc, "k") == "switching gain k (rad)"
    assert plot.signal_label(sc, "sigma") == "sliding function sigma (rad*s)"


# ---------------------------------------------------------------- time series


def test_plot_response_keeps_its_signature(steer) -> None:
    ax = _ax()
    lines = plot.plot_response(steer, ax, label="heading")
    assert len(lines) == 2
    np.testing.assert_array_equal(lines[0].get_ydata(), steer.y)  # every sample by default
    thin = plot.plot_response(steer, _ax(), max_points=1000)
    assert len(thin[0].get_ydata()) <= 1001
    assert ax.get_xlabel() == "time t (s)" and ax.get_ylabel() == "psi (rad)"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["heading", "psi_d"]
    assert len(plot.plot_response(steer, _ax(), reference=False)) == 1


def test_result_plot_uses_plot_response(steer) -> None:
    import matplotlib.pyplot as plt

    ax = plt.figure().subplots()
    try:
        lines = steer.plot(ax=ax)
        assert len(lines) == 2
    finally:
        plt.close("all")


def test_plot_family(steer_etas) -> None:
    ax = _ax()
    lines = plot.plot_family(
        steer_etas, "r", ax, labels=["eta = 1", "eta = 2", "eta = 3"], title="Fig. 8"
    )
    assert len(lines) == 3
    assert ax.get_title() == "Fig. 8"
    assert ax.get_ylabel() == "r (rad/s)"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["eta = 1", "eta = 2", "eta = 3"]
    with_ref = plot.plot_family(steer_etas, "psi", _ax(), reference=True)
    assert len(with_ref) == 4 and with_ref[-1].get_label() == "psi_d"
    with pytest.raises(ConfigError):
        plot.plot_family(steer_etas, "r", _ax(), labels=["one"])
    with pytest.raises(ConfigError):
        plot.plot_family([], "r", _ax())


def test_plot_signal_thins_long_series_keeping_extremes() -> None:
    r = frsmc.simulate(frsmc.paper.paper_steering(t_final=20.0))
    (line,) = plot.plot_signal(r, "u", _ax(), max_points=500)
    y = line.get_ydata()
    assert len(y) <= 501
    assert y.max() == r.u.max() and y.min() == r.u.min()
    (full,) = plot.plot_signal(r, "u", _ax(), max_points=None)
    assert len(full.get_ydata()) == len(r)


def test_decimate() -> None:
    t = np.linspace(0.0, 1.0, 10001)
    y = np.sin(40 * t) + (np.arange(t.size) % 2)  # a chattering band
    td, yd = plot.decimate(t, y, 400)
    assert td.size <= 401
    assert np.all(np.diff(td) >= 0)
    assert (td[0], td[-1]) == (t[0], t[-1])
    assert yd.max() == y.max() and yd.min() == y.min()
    # the band survives: within each bucket both the low and the high side are kept
    assert np.ptp(yd[:20]) > 0.9
    t2, y2 = plot.decimate(t[:100], y[:100], 400)
    np.testing.assert_array_equal(y2, y[:100])


# ---------------------------------------------------------------- profiles


def test_profile_values_semantics() -> None:
    t = np.array([0.0, 1.0, 1.5, 2.0, 2.5, 3.0])
    np.testing.assert_array_equal(plot.profile_values(Pulse(1.0, 2.0, 3.0), t), [0, 3, 3, 3, 0, 0])
    np.testing.assert_array_equal(plot.profile_values(StepProfile(1.5, 2.0), t), [0, 0, 2, 2, 2, 2])
    np.testing.assert_array_equal(plot.profile_values(ConstantProfile(0.5), t), [0.5] * 6)
    np.testing.assert_allclose(
        plot.profile_values(TableProfile([1.0, 2.0], [0.0, 4.0]), t), [0, 0, 2, 4, 4, 4]
    )
    np.testing.assert_allclose(
        plot.profile_values(SumOfSines([1.0, 2.0], [1.0, 3.0], [0.0, 0.5]), t),
        np.sin(t) + 2 * np.sin(3 * t + 0.5),
    )


@pytest.mark.parametrize(
    "profile", [Sine(0.7, 2.3, 0.4), Pulse(0.2505, 0.6005, 2.0), TableProfile([0, 1], [1, -1])]
)
def test_profile_values_mirror_the_core(profile) -> None:
    """x' = d(t) on a one-state plant: the core's integral of d equals ours."""
    A = np.zeros((1, 1))
    b = c = np.array([1.0])
    surface = frsmc.explicit_surface(A, b, c, g=np.array([1.0]), lam=0.0)
    sc = frsmc.Scenario(
        plant=frsmc.Plant(A, b, c),
        design=surface,
        reference=frsmc.ConstantReference(0.0),
        disturbances=(ProfileDisturbance([1.0], profile),),
        gain=0.0,
        tuner=None,
        t_final=1.0,
    )
    r = frsmc.simulate(sc)
    fine = np.linspace(0.0, 1.0, 100001)
    d = plot.profile_values(profile, fine)
    ours = float(np.sum(0.5 * (d[1:] + d[:-1]) * np.diff(fine)))
    tol = 1e-6 if isinstance(profile, (Sine, TableProfile)) else 3 * 2.0 * 1e-3
    assert r.x[0][-1] == pytest.approx(ours, abs=tol)


def test_plot_profile() -> None:
    ax = _ax()
    t = np.linspace(0, 160, 1601)
    (line,) = plot.plot_profile(Pulse(100.0, 120.0), t, ax)
    assert line.get_ydata().max() == 1.0 and ax.get_ylabel() == "d(t)"


# ---------------------------------------------------------------- root locus


@pytest.fixture(scope="module", params=["steering", "diving"])
def design(request):
    factory = getattr(frsmc.paper, f"paper_{request.param}")
    return factory().design


def test_root_locus_at_the_design_gain_gives_the_sliding_poles(design) -> None:
    rl = plot.root_locus(design)
    assert rl.design_gain > 0 and design.k_hat < 0  # K = k_hat * lead(z) > 0
    z = np.asarray(design.z_poly)
    cl = np.roots(np.polyadd(design.p_hat, rl.design_gain * z / z[0]))
    np.testing.assert_allclose(np.sort_complex(cl), np.sort_complex(design.poles), atol=1e-8)
    np.testing.assert_allclose(
        np.sort_complex(rl.roots[0]), np.sort_complex(rl.open_loop_poles), atol=1e-9
    )
    assert rl.gains[0] == 0.0 and rl.gains[-1] == pytest.approx(4.0 * rl.design_gain)
    assert np.all(np.diff(rl.gains) >= 0)


def test_root_locus_branches_are_continuous(design) -> None:
    rl = plot.root_locus(design)
    jumps = np.abs(np.diff(rl.roots, axis=0))
    scale = np.max(np.abs(rl.roots))
    assert jumps.max() < 0.05 * scale


def test_steering_locus_keeps_the_cancelled_pole() -> None:
    d = frsmc.paper.paper_steering().design
    rl = plot.root_locus(d)
    at_zero = np.min(np.abs(rl.roots + 0.62), axis=1)
    assert at_zero.max() < 1e-9  # Step 1: a root sits on the zero at every gain


def test_plot_root_locus_marks_the_steps() -> None:
    dv = frsmc.paper.paper_diving().design
    ax = _ax()
    art = plot.plot_root_locus(dv, ax, title="diving")
    assert {"branches", "open_loop_poles", "far", "p1", "dominant", "closed_loop_poles"} <= set(art)
    assert "cancelling" not in art and "zeros" not in art  # no zeros in diving
    assert len(art["branches"]) == 3
    np.testing.assert_allclose(
        np.sort(art["far"].get_offsets()[:, 0]), [-4.5], atol=1e-12
    )  # Step 2's far pole
    assert ax.get_title() == "diving"
    assert "real part" in ax.get_xlabel() and "imaginary part" in ax.get_ylabel()
    st = frsmc.paper.paper_steering().design
    art = plot.plot_root_locus(st, _ax())
    assert {"cancelling", "zeros"} <= set(art)
    assert art["cancelling"].get_offsets()[0, 0] == pytest.approx(-0.62)


def test_root_locus_refuses_surfaces_without_g_of_s() -> None:
    sc = frsmc.paper.paper_steering()
    classic = frsmc.classic_surface(sc.plant.A_nominal, sc.plant.b, poles=[-2.0, -3.0])
    with pytest.raises(ConfigError) as info:
        plot.root_locus(classic)
    assert info.value.field == "design"
    with pytest.raises(ConfigError):
        plot.root_locus(sc.design, gain_factor=-1.0)


def test_plot_bars() -> None:
    ax = _ax()
    bars = plot.plot_bars({"a": 1.0, "b": 100.0}, ax, ylabel="TV (rad)")
    assert [b.get_height() for b in bars] == [1.0, 100.0]
    assert ax.get_yscale() == "log" and ax.get_ylabel() == "TV (rad)"


def test_no_pyplot_figure_is_left_open(steer) -> None:
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    plot.plot_family([steer], "psi", _ax())
    plot.plot_root_locus(steer.scenario.design, _ax())
    assert plt.get_fignums() == before


def _draw(ax) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(ax.figure).draw()  # a bare Figure's canvas does not lay out tick labels


def test_control_plot_shows_the_applied_input_and_the_limits() -> None:
    """Under saturation the applied u (clipped at +-0.4) has its own axis scaled to the
    limits, the law's parts another; sigma and k have units; no offset label anywhere."""
    # anti_windup="none": the wound-up case, where the law's parts leave the actuator's range
    run = frsmc.simulate(
        frsmc.paper.paper_steering(t_final=20.0), max_abs_u=0.4, anti_windup="none"
    )
    assert run.metrics()["saturation_time"] > 1.0
    assert np.max(np.abs(run.u_switch)) > 10 * 0.4  # the parts leave the actuator's range
    axes = Figure().subplots(4, 1)
    plot.plot_control(run, axes)
    a_u, a_parts, a_sigma, a_k = axes
    applied = a_u.get_lines()[0]
    np.testing.assert_array_equal(applied.get_ydata(), plot.decimate(run.t, run.u)[1])
    limits = sorted(ln.get_ydata()[0] for ln in a_u.get_lines()[1:])
    assert limits == [-0.4, 0.4]
    assert a_u.get_ylim() == pytest.approx((-0.46, 0.46))
    assert [ln.get_label() for ln in a_parts.get_lines()] == [
        "delta_r nominal part u_o",
        "delta_r switching part u_s",
    ]
    assert a_sigma.get_ylabel() == "sliding function sigma (rad*s)"
    assert a_k.get_ylabel() == "switching gain k (rad)"
    for ax in axes:
        _draw(ax)
        assert ax.yaxis.get_offset_text().get_text() == ""
        assert ax.get_ylabel()
    with pytest.raises(ConfigError, match="axes: expected 4"):
        plot.plot_control(run, axes[:3])


def test_tiny_variation_has_no_offset_label() -> None:
    run = frsmc.simulate(frsmc.paper.paper_steering(t_final=1.0))
    ax = _ax()
    ax.plot([0.0, 1.0], [0.0191333, 0.0191338])
    _draw(ax)
    assert ax.yaxis.get_offset_text().get_text() != ""  # matplotlib's default: an offset
    plot.no_offset(ax)
    _draw(ax)
    assert ax.yaxis.get_offset_text().get_text() == ""
    ax2 = _ax()
    plot.plot_signal(run, "psi", ax2)
    ax2.set_ylim(1.0, 1.0 + 1e-6)
    _draw(ax2)
    assert ax2.yaxis.get_offset_text().get_text() == ""


def test_every_reproduction_figure_has_a_caption() -> None:
    from frsmc.paper.figures import CAPTIONS, FIGURES

    assert set(CAPTIONS) == set(FIGURES)
    assert "k is still 0" in CAPTIONS["fig12_diving_pitch_rate"]
    assert "coincide" in CAPTIONS["fig08_steering_yaw_rate"]
