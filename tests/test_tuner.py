"""frsmc.FuzzyTuner against an independent pure-numpy implementation of the paper's tuner.

The oracle follows docs/paper.md ("The fuzzy tuner") from first principles: triangular sets
written out here (not read from the package), inputs saturated to their universes, the min AND of
eq. (14), then either the centre average (eq. 16 as intended) or the centroid of the
max-aggregated, product-scaled (eq. 15) output triangles, integrated numerically on a fine
grid. Table 2 is transcribed as printed (rows B..Z, columns FL..FA) and reordered here.
"""

from __future__ import annotations

import numpy as np
import pytest
from frsmc import ConfigError, FuzzyTuner

trapezoid = getattr(np, "trapezoid", None) or np.trapz  # noqa: NPY201 (numpy < 2)

# --- the paper's tuner, written out independently (docs/paper.md, "The fuzzy tuner") ------------

G_NAMES = ("Z", "S", "M", "B")
DG_NAMES = ("FA", "SA", "ZM", "SL", "FL")
DK_NAMES = ("NB", "NM", "NS", "ZE", "PS", "PM", "PB")
G_CENTRES = {"Z": 0.0, "S": 1 / 3, "M": 2 / 3, "B": 1.0}
DG_CENTRES = {"FA": -1.0, "SA": -0.5, "ZM": 0.0, "SL": 0.5, "FL": 1.0}
DK_CENTRES = {
    "NB": -1.0,
    "NM": -2 / 3,
    "NS": -1 / 3,
    "ZE": 0.0,
    "PS": 1 / 3,
    "PM": 2 / 3,
    "PB": 1.0,
}

# Table 2 exactly as printed: rows G, columns DG.
TABLE2_COLUMNS = ("FL", "SL", "ZM", "SA", "FA")
TABLE2 = {
    "B": ("PB", "PM", "PM", "PM", "PS"),
    "M": ("PB", "PM", "PM", "PS", "ZE"),
    "S": ("PM", "PS", "PS", "ZE", "NS"),
    "Z": ("PS", "PS", "ZE", "NS", "NM"),
}


def paper_oracle_config() -> dict:
    """The paper's tuner as triangles (left, centre, right) reaching the neighbouring centres."""
    return {
        "g": [(c - 1 / 3, c, c + 1 / 3) for c in G_CENTRES.values()],
        "g_universe": (0.0, 1.0),
        "dg": [(c - 0.5, c, c + 0.5) for c in DG_CENTRES.values()],
        "dg_universe": (-1.0, 1.0),
        "dk": [(c - 1 / 3, c, c + 1 / 3) for c in DK_CENTRES.values()],
        "dk_universe": (-1.0, 1.0),
        "rules": [
            [DK_NAMES.index(TABLE2[gn][TABLE2_COLUMNS.index(dn)]) for dn in DG_NAMES]
            for gn in G_NAMES
        ],
    }


def tri(x: np.ndarray, t: tuple[float, float, float]) -> np.ndarray:
    """Triangular membership with left < centre < right."""
    a, c, b = t
    return np.maximum(0.0, np.minimum((x - a) / (c - a), (b - x) / (b - c)))


def firing(cfg: dict, g: np.ndarray, dg: np.ndarray) -> np.ndarray:
    """w[p, i, j] = min(mu_G_i, mu_DG_j) (eq. 14) at saturated inputs."""
    g = np.clip(g, *cfg["g_universe"])
    dg = np.clip(dg, *cfg["dg_universe"])
    mu_g = np.stack([tri(g, t) for t in cfg["g"]], axis=-1)
    mu_dg = np.stack([tri(dg, t) for t in cfg["dg"]], axis=-1)
    return np.minimum(mu_g[:, :, None], mu_dg[:, None, :])


def oracle_center_average(cfg: dict, g: np.ndarray, dg: np.ndarray) -> np.ndarray:
    w = firing(cfg, np.ravel(g), np.ravel(dg))
    centres = np.array([t[1] for t in cfg["dk"]])
    c = centres[np.array(cfg["rules"])]  # consequent centre of rule (i, j)
    return (w * c).sum(axis=(1, 2)) / w.sum(axis=(1, 2))


def oracle_centroid(cfg: dict, g: np.ndarray, dg: np.ndarray, nodes: int = 24_001) -> np.ndarray:
    """Centroid of mu(y) = max_m s_m tri_m(y), s_m = max of the w of the rules concluding m,
    by the trapezoidal rule on ``nodes`` points of the output universe. The triangles'
    vertices (multiples of 1/3 and 1/2) fall on the grid, so the only kinks between nodes are
    edge crossings: the error is O(h^2) there, far below the 1e-6 compared against."""
    w = firing(cfg, np.ravel(g), np.ravel(dg))
    rules = np.array(cfg["rules"])
    s = np.zeros((w.shape[0], len(cfg["dk"])))
    for m in range(len(cfg["dk"])):
        sel = rules == m
        if sel.any():
            s[:, m] = w[:, sel].max(axis=1)
    y = np.linspace(*cfg["dk_universe"], nodes)
    tris = [tri(y, t) for t in cfg["dk"]]
    out = np.empty(w.shape[0])
    for lo in range(0, w.shape[0], 64):
        blk = s[lo : lo + 64]
        mu = np.zeros((blk.shape[0], nodes))
        for m, tm in enumerate(tris):
            mu = np.maximum(mu, blk[:, m : m + 1] * tm[None, :])
        out[lo : lo + 64] = trapezoid(mu * y, y, axis=1) / trapezoid(mu, y, axis=1)
    return out


def grid() -> tuple[np.ndarray, np.ndarray]:
    """(G, DG) points: inside the universes, on every set boundary, and outside (saturated)."""
    g = np.unique(np.r_[np.linspace(-0.25, 1.3, 32), [0.0, 1 / 3, 2 / 3, 1.0, 0.1, 0.95]])
    dg = np.unique(np.r_[np.linspace(-1.45, 1.45, 30), [-1.0, -0.5, 0.0, 0.5, 1.0, 0.3]])
    G, DG = np.meshgrid(g, dg, indexing="ij")
    return G.ravel(), DG.ravel()


# --- comparisons with the oracle -----------------------------------------------------------------


def test_oracle_table_matches_the_defaults_rules():
    # Guard on the transcription: the core's default rules must equal Table 2 as printed.
    assert [list(r) for r in FuzzyTuner().rules] == paper_oracle_config()["rules"]


def test_center_average_matches_oracle_on_grid():
    G, DG = grid()
    got = FuzzyTuner().evaluate(G, DG)
    want = oracle_center_average(paper_oracle_config(), G, DG)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_centroid_matches_numerical_oracle_on_grid():
    G, DG = grid()
    got = FuzzyTuner(defuzzifier="centroid").evaluate(G, DG)
    want = oracle_centroid(paper_oracle_config(), G, DG)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-6)
    # The two defuzzifiers are different functions (notes: they differ by up to ~0.1).
    ca = FuzzyTuner().evaluate(G, DG)
    assert 0.03 < np.max(np.abs(got - ca)) < 0.2


@pytest.mark.parametrize("defuzzifier", ["center_average", "centroid"])
def test_inputs_outside_the_universes_saturate(defuzzifier):
    t = FuzzyTuner(defuzzifier=defuzzifier)
    assert t.evaluate(5.0, 9.0) == t.evaluate(1.0, 1.0)
    assert t.evaluate(-3.0, -9.0) == t.evaluate(0.0, -1.0)
    assert t.evaluate(0.4, -7.0) == t.evaluate(0.4, -1.0)
    assert t.evaluate(1.7, 0.2) == t.evaluate(1.0, 0.2)


def test_every_rule_gives_its_consequent_at_its_antecedents_centres():
    t = FuzzyTuner()
    seen = 0
    for gn, row in TABLE2.items():
        for dn, kn in zip(TABLE2_COLUMNS, row, strict=True):
            got = t.evaluate(G_CENTRES[gn], DG_CENTRES[dn])
            assert abs(got - DK_CENTRES[kn]) < 1e-12, f"rule ({gn}, {dn}) -> {kn}: got {got}"
            seen += 1
    assert seen == 20


def test_scalar_gives_float_and_arrays_broadcast():
    t = FuzzyTuner()
    v = t.evaluate(0.2, 0.1)
    assert type(v) is float
    g = np.array([[0.0], [0.3], [0.9]])
    dg = np.array([-0.8, -0.1, 0.4, 1.2])
    out = t.evaluate(g, dg)
    assert isinstance(out, np.ndarray) and out.shape == (3, 4)
    Gb, DGb = np.broadcast_arrays(g, dg)
    want = oracle_center_average(paper_oracle_config(), Gb, DGb).reshape(3, 4)
    np.testing.assert_allclose(out, want, rtol=0, atol=1e-12)
    assert out[1, 2] == t.evaluate(0.3, 0.4)
    # Lists and 0-d arrays are accepted too.
    assert t.evaluate(np.array(0.2), 0.1) == v
    assert t.evaluate([0.2, 0.2], 0.1).tolist() == [v, v]


def test_delta_k_applies_the_scaling_gains():
    t = FuzzyTuner(sigma_scale=2.0, dsigma_scale=0.1, dk_scale=3.0)
    # eq. (17)'s increment: dk_scale * DK(|sigma| / sigma_scale, delta|sigma| / dsigma_scale)
    assert t.delta_k(0.8, -0.03) == pytest.approx(3.0 * t.evaluate(0.4, -0.3), abs=1e-15)
    assert t.delta_k(0.8, -0.03) != pytest.approx(FuzzyTuner().delta_k(0.8, -0.03))


CUSTOM = {
    "g": [(-1.0, 0.0, 1.0), (0.0, 1.0, 2.0)],
    "g_universe": (0.0, 1.0),
    "dg": [(-2.0, -1.0, 0.0), (-1.0, 0.0, 1.0), (0.0, 1.0, 2.0)],
    "dg_universe": (-1.0, 1.0),
    "dk": [
        (-1.5, -1.0, -0.5),
        (-1.0, -0.5, 0.0),
        (-0.5, 0.0, 0.5),
        (0.0, 0.5, 1.0),
        (0.5, 1.0, 1.5),
    ],
    "dk_universe": (-1.0, 1.0),
    "rules": [[0, 2, 3], [2, 3, 4]],
}


@pytest.mark.parametrize("defuzzifier", ["center_average", "centroid"])
def test_custom_tuner_with_fewer_sets(defuzzifier):
    t = FuzzyTuner(
        defuzzifier=defuzzifier,
        g_sets=CUSTOM["g"],
        dg_sets=CUSTOM["dg"],
        dk_sets=CUSTOM["dk"],
        rules=CUSTOM["rules"],
    )
    assert len(t.g_sets) == 2 and len(t.dg_sets) == 3
    G, DG = grid()
    got = t.evaluate(G, DG)
    if defuzzifier == "center_average":
        np.testing.assert_allclose(got, oracle_center_average(CUSTOM, G, DG), rtol=0, atol=1e-12)
    else:
        np.testing.assert_allclose(got, oracle_centroid(CUSTOM, G, DG), rtol=0, atol=1e-6)
    # And it is not the paper's tuner.
    assert np.max(np.abs(got - FuzzyTuner(defuzzifier=defuzzifier).evaluate(G, DG))) > 0.05


# --- bad configurations ---------------------------------------------------------------------------


def _rules_with(i: int, j: int, value):
    rules = [list(r) for r in FuzzyTuner().rules]
    rules[i][j] = value
    return rules


def _g_sets_with(i: int, triangle):
    sets = [list(s) for s in FuzzyTuner().g_sets]
    sets[i] = triangle
    return sets


@pytest.mark.parametrize(
    ("kwargs", "field", "shown"),
    [
        ({"rules": _rules_with(1, 2, 7)}, "tuner.rules[1][2]", "7"),
        ({"rules": _rules_with(0, 3, -1)}, "tuner.rules[0][3]", "-1"),
        ({"rules": _rules_with(2, 0, 1.5)}, "tuner.rules[2][0]", "1.5"),
        ({"rules": [list(r) for r in FuzzyTuner().rules][:3]}, "tuner.rules", "3 rows"),
        ({"rules": [list(r)[:4] for r in FuzzyTuner().rules]}, "tuner.rules[0]", "4 entries"),
        ({"g_sets": _g_sets_with(0, [0.5, 0.2, 0.9])}, "tuner.g_sets[0]", "0.5"),
        ({"dk_sets": [[0.0, 1.0]]}, "tuner.dk_sets", "(1, 2)"),
        ({"dsigma_scale": -1.0}, "tuner.dsigma_scale", "-1"),
        ({"sigma_scale": 0.0}, "tuner.sigma_scale", "0"),
        ({"dk_scale": float("nan")}, "tuner.dk_scale", "NaN"),
        ({"dg_universe": (1.0, -1.0)}, "tuner.dg_universe", "1"),
        ({"defuzzifier": "mean"}, "tuner.defuzzifier", "mean"),
    ],
)
def test_bad_config_is_a_config_error_naming_the_field(kwargs, field, shown):
    with pytest.raises(ConfigError) as info:
        FuzzyTuner(**kwargs)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.field == field
    msg = str(err)
    assert msg.startswith(field + ":"), msg
    assert shown in msg, msg
