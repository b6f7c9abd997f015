"""Result files: a whole :class:`~brainspec.results.ExperimentResult` in NetCDF or Zarr, and back.

:meth:`ExperimentResult.save <brainspec.results.ExperimentResult.save>` calls :func:`save` and
:func:`brainspec.load_result` calls :func:`load` (through the facade, :mod:`brainspec.api`). A
file holds groups (NetCDF groups, or the groups of a Zarr store for a ``.zarr`` path)::

    /                                        integration; attrs experiment_yaml, experiment_hash,
                                             brainspec_version [, observation_failures]
    /observations/<name>                     data; attr kind
    /explorations/<name>                     attrs name, failures, observation_failures
    /explorations/<name>/data                data (the exploration's kept data)
    /explorations/<name>/observations/<obs>  data
    /continuations/<name>                    attrs name, parameters, special_points
    /continuations/<name>/branches/<i>       the i-th branch (complex variables split in two)
    /continuations/<name>/curves/<i>         the i-th codimension-2 curve
    /optimizations/<name>                    the history; attrs name, best, loss,
                                             best_experiment (YAML)
    /optimizations/<name>/targets/<target>   the data the target was compared with

Only what the result holds is written (no observations: no ``/observations``), so the root
alone, as earlier versions wrote it, is still a result. The collections list their names in
order (attr ``names``); a ``/`` in a name is written ``%2F``. What NetCDF cannot hold is
encoded and restored: complex variables as ``<name>_real`` and ``<name>_imag``, attributes
that are not text or finite numbers (dicts, lists, booleans, None, NaN) as JSON, coordinates
of Python objects (tuples) as JSON text; the attr ``brainspec_archive`` of each variable and
group says how, and the dtypes and names to restore. The groups' coordinates differ from the
root's (an observation's ``time`` is subsampled), so open a part with
``xarray.open_datatree(path, group="observations")``, or all with ``xarray.open_groups``.

The saved ``experiment_yaml`` holds the noise seed the run drew when the experiment set none,
so that ``load_result(path).experiment.run()`` draws the same noise. An optimisation's
``best_result`` is not saved: its ``best_experiment`` (saved, with the fit's noise seed) runs
it again.

The package's modules: :mod:`~brainspec.archive.codec` (the values: :func:`encode`,
:func:`decode`, :func:`dumps`, :func:`loads`) and :mod:`~brainspec.archive.files` (the groups
of a whole result: :func:`save`, :func:`load`).

Examples
--------
>>> import tempfile, pathlib
>>> from brainspec import Dynamics, SimulationExperiment
>>> from brainspec.schema import Noise
>>> exp = SimulationExperiment(dynamics=Dynamics(state_variables={"x": {"equation": "-x"}}))
>>> exp.integration.step_size, exp.integration.duration = 0.5, 2.0
>>> exp.integration.noise = Noise(intensity=0.1)
>>> result = exp.run("numpy")
>>> back = load(save(result, pathlib.Path(tempfile.mkdtemp()) / "r.nc"))
>>> back.experiment.integration.noise.seed == result.integration.data.attrs["seed"]
True
>>> bool((back.experiment.run("numpy").integration.data == result.integration.data).all())
True
"""

from brainspec.archive.codec import CODEC, decode, dumps, encode, loads
from brainspec.archive.files import load, save

__all__ = ["CODEC", "decode", "dumps", "encode", "load", "loads", "save"]
