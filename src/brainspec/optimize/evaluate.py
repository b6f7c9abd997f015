"""Held-out evaluation of a fit to empirical FC: how well the fitted model's FC matches subjects
it was not fitted to, beside how well the data itself can.

A model fitted to a group's FC can match a new subject's FC only as well as the group's FC
matches it: subjects differ, and a finite scan estimates FC with noise. :func:`held_out`
reports, for every held-out subject, the correlation of the fitted FC with the subject's FC
(``model``) and the correlation of the training group's empirical FC with it (``ceiling``,
the test-retest-like ceiling that no group-level model can pass, since the group FC is the
best group-level predictor the data itself gives), both Pearson's r of the upper triangles.

Examples
--------
>>> a = np.array([[1.0, 0.2, 0.4], [0.2, 1.0, 0.6], [0.4, 0.6, 1.0]])
>>> upper_r(a, a), upper_r(a, 1.0 - a)
(1.0, -1.0)
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from brainspec.errors import SpecError, did_you_mean
from brainspec.optimize.fit import dataset_subject, loss

__all__ = ["held_out", "upper_r"]


def upper_r(a, b) -> float:
    """Pearson's r of the upper triangles (without the diagonal) of two square matrices."""
    return round(1.0 - loss("correlation", a, b), 15)


def _fitted_fc(fit, observation: str | None) -> tuple[str, np.ndarray]:
    """The name of the FC observation compared and the fitted model's FC."""
    targets = fit.history["observation"].values.tolist() if "observation" in fit.history else []
    name = observation or next(iter(targets), None)
    if name is None:
        raise SpecError("the fit has no target to evaluate", hint="name the observation=")
    result = fit.best_result
    if result is None:
        result = fit.best_experiment.run()
    observed = result.observations.get(name)
    if observed is None:
        raise SpecError(
            f"the fit's best result has no observation '{name}'",
            hint="name the FC observation with observation=",
        )
    values = np.asarray(getattr(observed, "data", observed).values, dtype=float)
    values = np.squeeze(values)
    if values.ndim != 2 or values.shape[0] != values.shape[1]:
        raise SpecError(
            f"observation '{name}' is not an FC matrix (shape {values.shape})",
            hint="evaluate a functional_connectivity observation",
        )
    return name, values


def held_out(fit, dataset: str, test, *, train=None, observation: str | None = None) -> xr.Dataset:
    """The fitted FC against each held-out subject's FC, beside the training group's ceiling.

    Parameters
    ----------
    fit
        An :class:`~brainspec.results.OptimizationResult` (its ``best_result`` is used, or its
        ``best_experiment`` run when it has none).
    dataset, test
        The dataset's name and the held-out subjects (names or indices).
    train
        The subjects the group FC of the ceiling is made of (default: every other subject).
    observation
        The FC observation compared (default: the fit's first target's).

    Returns
    -------
    xarray.Dataset
        Over ``subject``: ``model`` (r of the fitted FC with the subject's FC) and
        ``ceiling`` (r of the training group's FC with it); ``attrs`` their means and the
        training subjects.
    """
    from brainspec.datasets import group_fc, load, subjects

    names = subjects(dataset)
    everyone = load(dataset).fcs

    def named(given) -> list[str]:
        chosen = dataset_subject(dataset, [str(s) for s in given])
        out = [names[s] if isinstance(s, int) and s < len(names) else s for s in chosen]
        for s in out:
            if s not in names:
                raise SpecError(
                    f"dataset '{dataset}' has no subject {s!r}{did_you_mean(str(s), names)}",
                    hint=f"its subjects are {', '.join(names)} (or their indices 0 ... "
                    f"{len(names) - 1})",
                )
        return out

    test_names = named(test)
    train_names = [s for s in names if s not in test_names] if train is None else named(train)
    overlap = sorted(set(train_names) & set(test_names))
    if overlap:
        raise SpecError(
            f"subjects {overlap} are both held out and in the training group",
            hint="hold out subjects the fit did not use",
        )
    if not train_names:
        raise SpecError("no subject is left for the training group", hint="hold out fewer")
    name, fitted = _fitted_fc(fit, observation)
    if fitted.shape != everyone.shape[1:]:
        raise SpecError(
            f"the fitted FC is {fitted.shape[0]} x {fitted.shape[1]}, the dataset's "
            f"{everyone.shape[1]} x {everyone.shape[2]}",
            hint="evaluate on the dataset the network was taken from",
        )
    group = group_fc(everyone.sel(subject=train_names)).values
    model = [upper_r(fitted, everyone.sel(subject=s).values) for s in test_names]
    ceiling = [upper_r(group, everyone.sel(subject=s).values) for s in test_names]
    return xr.Dataset(
        {"model": ("subject", model), "ceiling": ("subject", ceiling)},
        coords={"subject": test_names},
        attrs={
            "observation": name, "dataset": dataset, "train": list(train_names),
            "model_mean": float(np.mean(model)), "ceiling_mean": float(np.mean(ceiling)),
        },
    )  # fmt: skip
