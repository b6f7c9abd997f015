"""Integration methods: every method by name (:mod:`.methods`) and the tableaux of the
fixed-step schemes (:mod:`.tableaux`).

A leaf of the package graph (it imports only :mod:`brainspec.errors`), so the schema can check
method names against it; the engine that runs them is :mod:`brainspec.engine`.
"""
