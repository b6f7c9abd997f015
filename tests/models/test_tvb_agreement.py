"""Our database models against The Virtual Brain's own ``model.dfun`` (tvb-library).

For each TVB model we set TVB's parameters to our values, draw a few hundred random states in
our state variables' domains and compare the derivatives, with zero coupling and with random
coupling (each of our coupling inputs fed from TVB's ``coupling[k]`` or its ``local_coupling``).
TVB's array layout: state ``(n_sv, n_nodes, n_modes)``, coupling ``(n_cvar, n_nodes, n_modes)``.
"""

from __future__ import annotations

import warnings
import zlib

import numpy as np
import pytest

from brainspec import Dynamics

from ._evaluate import VectorField, random_states

tvb_models = pytest.importorskip("tvb.simulator.models", reason="tvb-library is not installed")

RTOL = 1e-10
# TVB's second-order Zerlaut model takes second derivatives of the transfer function by central
# differences with step 1e-7, which multiplies rounding differences by about 1e14: only agreement
# to that amplified rounding can be asked for.
MODEL_RTOL = {"ZerlautAdaptationSecondOrder": 1e-6}
N_POINTS = 300

#: our coupling inputs -> TVB's coupling row (an int) or its local_coupling ("local"); in models
#: with modes our inputs have one value per mode, like TVB's coupling rows.
TVB = {
    "Epileptor": {"inputs": {"c_pop1": 0, "c_pop2": 1, "local_coupling": "local"}},
    "Epileptor2D": {"inputs": {"c_pop": 0, "local_coupling": "local"}},
    "EpileptorRestingState": {
        "inputs": {"c_pop1": 0, "c_pop2": 1, "c_pop3": 2, "local_coupling": "local"}
    },
    "EpileptorCodim3": {"inputs": {"c_glob": 0}},
    "EpileptorCodim3SlowMod": {"inputs": {"c_glob": 0}},
    "Hopfield": {"inputs": {"c_glob": 0}},
    "JansenRit": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "ZetterbergJansen": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "LarterBreakspear": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "Linear": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "Generic2dOscillator": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "Kuramoto": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "SupHopf": {"inputs": {"c_x": 0, "c_y": 1, "local_coupling": "local"}},
    "ReducedSetFitzHughNagumo": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "ReducedSetHindmarshRose": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "WilsonCowan": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "ReducedWongWang": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "ReducedWongWangExcInh": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "DecoBalancedExcInh": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "ZerlautAdaptationFirstOrder": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "ZerlautAdaptationSecondOrder": {"inputs": {"c_glob": 0, "local_coupling": "local"}},
    "MontbrioPazoRoxin": {"inputs": {"c_r": 0, "c_V": 1}},
    "CoombesByrne": {"inputs": {"c_glob": 0}},
    "CoombesByrne2D": {"inputs": {"c_glob": 0}},
    "GastSchmidtKnosche_SD": {"inputs": {"c_r": 0, "c_V": 1}},
    "GastSchmidtKnosche_SF": {"inputs": {"c_r": 0, "c_V": 1}},
    "DumontGutkin": {"inputs": {"c_glob": 0}},
    "KIonEx": {"inputs": {"c_glob": 0}},
}

#: TVB parameters held in one array that we write as numbered scalars (name -> our prefix)
ARRAY_PARAMETERS = {"P_e": 10, "P_i": 10}


def _tvb_model(name: str, d: Dynamics):
    cls = getattr(tvb_models, name)
    model = cls()
    for pname, p in d.parameters.items():
        base = pname.rstrip("0123456789")
        if base in ARRAY_PARAMETERS and not hasattr(model, pname):
            continue
        if getattr(model, pname, None) is None:  # absent, or derived by TVB (e.g. Aik)
            continue
        current = np.asarray(getattr(model, pname))
        value = np.atleast_1d(np.asarray(p.value, dtype=float))
        setattr(model, pname, value.astype(current.dtype))
    for base, count in ARRAY_PARAMETERS.items():
        if f"{base}0" in d.parameters and hasattr(model, base):
            setattr(
                model,
                base,
                np.array([d.parameters[f"{base}{i}"].value for i in range(count)], dtype=float),
            )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model.configure()
    return model


def _modes(model) -> int:
    return int(getattr(model, "number_of_modes", 1))


def _to_tvb(states: np.ndarray, n_sv: int, modes: int) -> np.ndarray:
    """Our scalar-form states (xi[0], xi[1], ..., eta[0], ...: mode fastest) as TVB's
    (sv, node, mode)."""
    n = states.shape[1]
    return states.reshape(n_sv, modes, n).transpose(0, 2, 1).copy()


def _from_tvb(deriv: np.ndarray) -> np.ndarray:
    n_sv, n, modes = deriv.shape
    return deriv.transpose(0, 2, 1).reshape(n_sv * modes, n)


def _check_names(d: Dynamics, model) -> None:
    tvb_names = list(model.state_variables)
    modes = _modes(model)
    assert list(d.state_variables) == tvb_names
    assert d.number_of_modes == modes
    for pname in d.parameters:
        if pname.rstrip("0123456789") in ARRAY_PARAMETERS:
            continue
        if getattr(type(model)(), pname, None) is None:
            continue
        default = np.asarray(getattr(type(model)(), pname), dtype=float).ravel()
        if default.size == 1:
            assert d.parameters[pname].value == pytest.approx(float(default[0]), rel=1e-12), pname


def _compare(name: str, coupled: bool, seed: int) -> float:
    d = Dynamics.from_db(name)
    model = _tvb_model(name, d)
    _check_names(d, model)
    modes = _modes(model)
    n_sv = len(model.state_variables)
    rng = np.random.default_rng(seed)
    X = random_states(d, N_POINTS, rng)
    n_cvar = len(model.cvar)
    coupling = np.zeros((n_cvar, N_POINTS, modes))
    local = 0.0
    inputs = {}
    if coupled:
        coupling = rng.normal(0.0, 0.3, (n_cvar, N_POINTS, modes))
        local = 0.37
        for ours, theirs in TVB[name]["inputs"].items():
            for m in range(modes):
                key = ours if modes == 1 else f"{ours}[{m}]"
                inputs[key] = local if theirs == "local" else coupling[theirs][:, m]
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        theirs = model.dfun(_to_tvb(X, n_sv, modes), coupling, local_coupling=local)
    theirs = _from_tvb(np.asarray(theirs, dtype=float))
    ours = VectorField(d)(X, inputs)
    assert ours.shape == theirs.shape
    worst = 0.0
    for i, sv in enumerate(VectorField(d).program.states):
        ok = np.isfinite(theirs[i])
        scale = float(np.max(np.abs(theirs[i][ok]), initial=0.0)) or 1.0
        assert np.array_equal(ok, np.isfinite(ours[i])), sv
        err = np.abs(ours[i][ok] - theirs[i][ok]) / (np.abs(theirs[i][ok]) + 1e-6 * scale)
        worst = max(worst, float(err.max(initial=0.0)))
        np.testing.assert_allclose(
            ours[i][ok],
            theirs[i][ok],
            rtol=MODEL_RTOL.get(name, RTOL),
            atol=1e-6 * MODEL_RTOL.get(name, RTOL) * scale,
            err_msg=f"{name}.{sv}",
        )
    return worst


@pytest.mark.parametrize("coupled", [False, True], ids=["uncoupled", "coupled"])
@pytest.mark.parametrize("name", sorted(TVB))
def test_derivatives_match_tvb(name, coupled):
    _compare(name, coupled, seed=zlib.crc32(f"{name}-{coupled}".encode()))


def test_every_tvb_model_is_compared():
    from tvb.simulator.models import ModelsEnum

    names = {m.value for m in ModelsEnum} - {"Model"}
    assert names <= set(TVB)
    assert set(TVB) <= set(Dynamics.list_db())
