"""A sparse connectome in the specification: its edges as columns (sources, targets, weights and
optionally tract lengths), kept so in YAML rather than as dense matrices, so that memory and
time grow with the edges, not with the nodes squared (:attr:`brainspec.schema.Network.edges`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import model_validator

from brainspec.errors import SpecError
from brainspec.schema.base import SpecModel

__all__ = ["EdgeList"]


class EdgeList(SpecModel):
    """A sparse connectome: edge ``k`` runs from node ``sources[k]`` to node ``targets[k]``
    with weight ``weights[k]`` over a tract of ``lengths[k]`` (optional, in the network's
    ``distance_unit``); pairs not listed have weight 0. Each ``(target, source)`` pair is listed
    at most once; the order is kept (the engine sorts by target, then source).

    Examples
    --------
    >>> EdgeList(sources=[1, 0], targets=[0, 1], weights=[2.0, 1.0]).number_of_edges
    2
    >>> EdgeList(sources=[1, 1], targets=[0, 0], weights=[2.0, 1.0])
    Traceback (most recent call last):
    ...
    brainspec.errors.SpecError: EdgeList: edges 0 and 1 both run from node 1 to node 0
      hint: list each (target, source) pair once; add the weights of repeated edges
    """

    sources: list[int]
    targets: list[int]
    weights: list[float]
    lengths: list[float] | None = None

    @property
    def number_of_edges(self) -> int:
        """How many edges are listed."""
        return len(self.weights)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(sources, targets, weights, lengths)`` as numpy arrays, in the listed order
        (``lengths`` is empty without lengths).

        Examples
        --------
        >>> [a.tolist() for a in EdgeList(sources=[1], targets=[0], weights=[2]).arrays()]
        [[1], [0], [2.0], []]
        """
        lengths = self.lengths if self.lengths is not None else ()
        return (
            np.asarray(self.sources, dtype=np.int64),
            np.asarray(self.targets, dtype=np.int64),
            np.asarray(self.weights, dtype=float),
            np.asarray(lengths, dtype=float),
        )

    @model_validator(mode="after")
    def _check(self) -> EdgeList:
        sources, targets, weights, lengths = self.arrays()
        sizes = {"sources": sources.size, "targets": targets.size, "weights": weights.size}
        if self.lengths is not None:
            sizes["lengths"] = lengths.size
        if len(set(sizes.values())) > 1:
            raise SpecError(
                "the columns have different lengths ("
                + ", ".join(f"{k}: {v}" for k, v in sizes.items())
                + ")",
                hint="give one source, target, weight (and length) per edge",
            )
        for name, values in (("sources", sources), ("targets", targets)):
            if values.size and values.min() < 0:
                k = int(np.argmax(values < 0))
                raise SpecError(
                    f"{name}[{k}] is {values[k]}; node indices are >= 0",
                    hint="nodes are numbered 0 to number_of_nodes - 1",
                )
        for name, values in (("weights", weights), ("lengths", lengths)):
            if not np.isfinite(values).all():
                k = int(np.argmin(np.isfinite(values)))
                raise SpecError(
                    f"{name}[{k}] is {values[k]}; every entry must be finite",
                    hint="leave out an edge without a connection instead of a NaN",
                )
        if lengths.size and lengths.min() < 0:
            k = int(np.argmax(lengths < 0))
            raise SpecError(
                f"lengths[{k}] is negative ({lengths[k]}); tract lengths are >= 0",
                hint="lengths are distances along the tract, in the network's distance_unit",
            )
        order = np.lexsort((sources, targets))
        same = (np.diff(sources[order]) == 0) & (np.diff(targets[order]) == 0)
        if same.any():
            a, b = sorted(int(k) for k in order[np.argmax(same) : np.argmax(same) + 2])
            raise SpecError(
                f"edges {a} and {b} both run from node {sources[a]} to node {targets[a]}",
                hint="list each (target, source) pair once; add the weights of repeated edges",
            )
        return self

    def check_nodes(self, n: int) -> None:
        """Every node index is below ``n`` (the network's number of nodes)."""
        for name, values in (("sources", self.sources), ("targets", self.targets)):
            largest = max(values, default=-1)
            if largest >= n:
                k = values.index(largest)
                raise SpecError(
                    f"edges.{name}[{k}] is {largest} but the network has {n} nodes "
                    f"(indices 0 to {n - 1})",
                    hint="give number_of_nodes larger than the largest node index",
                )

    def to_data(self) -> dict[str, Any]:
        """The columns as plain lists (copied whole, not entry by entry).

        >>> EdgeList(sources=[1], targets=[0], weights=[2]).to_data()
        {'sources': [1], 'targets': [0], 'weights': [2.0]}
        """
        data = {"sources": list(self.sources), "targets": list(self.targets)}
        data["weights"] = list(self.weights)
        if self.lengths is not None:
            data["lengths"] = list(self.lengths)
        return data
