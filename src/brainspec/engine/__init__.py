"""The engine: runs an experiment on a backend and labels what comes out.

- :mod:`~brainspec.engine.run`: from a :class:`~brainspec.SimulationExperiment` to its
  :class:`RunPlan` and a run on the chosen backend, with observations and explorations;
- :mod:`~brainspec.engine.adaptive`: adaptive-step integration (scipy, diffrax) of the same
  programs.
"""
