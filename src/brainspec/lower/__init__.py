"""The lowering: from a validated, parsed model to what a backend runs.

- :mod:`~brainspec.lower.program`: a model as a backend-neutral :class:`Program` (assignments,
  derivatives, outputs, noise), its structure key, and the cache of lowered programs;
- :mod:`~brainspec.lower.network`: the coupling and stimuli of an experiment as programs;
- :mod:`~brainspec.lower.kernel`: the :class:`KernelSpec` of one kernel (program, method, noise,
  clamps, coupling, stimuli) and the kernel text every backend executes;
- :mod:`~brainspec.lower.plan`: a :class:`RunPlan` (the kernel with its arrays: initial states,
  parameters, network, noise, recording) and the pieces every backend's host loop shares.

The package imports only the layers below it (schema, symbolic, the method tableaux).
"""
