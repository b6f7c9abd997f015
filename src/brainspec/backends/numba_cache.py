"""numba's disk cache, checked: a damaged cache file is compiled again, never a crash.

numba keeps compiled functions (``cache=True``) in an index file and data files beside their
module. It trusts what it reads: a truncated or damaged file raises deep inside ``pickle`` on
every later first call, and damaged machine code can abort the interpreter. Here every data file
is sealed (:func:`brainspec.backends.diskcache.seal`: length and SHA-256) and checked before it is
unpickled; a file that fails to load for any reason is dropped with a warning and the function is
compiled again (and saved anew). Where numba finds nowhere to write (``$HOME`` read-only, a
read-only install), functions compile in memory instead.

:func:`checked_jit` decorates one function; :func:`check_module` switches the functions of a
generated module (whose ``njit(cache=True)`` already ran) to the checked cache before their first
call.

Examples
--------
>>> @checked_jit
... def twice(x):
...     return 2 * x
>>> twice(21)
42
"""

from __future__ import annotations

import contextlib
import logging
import pickle
import warnings

from numba import njit
from numba.core.caching import FunctionCache, IndexDataCacheFile
from numba.core.dispatcher import Dispatcher

from brainspec.backends.diskcache import DamagedCacheFile, seal, unseal

__all__ = ["CheckedCache", "check_module", "checked_jit"]

log = logging.getLogger(__name__)


class _SealedFiles(IndexDataCacheFile):
    """numba's index and data files, each data file sealed."""

    def _save_data(self, name, data) -> None:
        with self._open_for_write(self._data_path(name)) as f:
            f.write(seal(self._dump(data)))

    def _load_data(self, name):
        path = self._data_path(name)
        with open(path, "rb") as f:
            raw = f.read()
        return pickle.loads(unseal(raw, f"numba's cache file {path}"))


class CheckedCache(FunctionCache):
    """numba's per-function cache with sealed data files; any failure to load an entry drops
    the function's cache (with a warning) and compiles it again, a failure to save leaves it
    compiled in memory."""

    def __init__(self, py_func):
        super().__init__(py_func)
        self._cache_file = _SealedFiles(
            cache_path=self._cache_path,
            filename_base=self._impl.filename_base,
            source_stamp=self._impl.locator.get_source_stamp(),
        )

    def load_overload(self, sig, target_context):
        try:
            return super().load_overload(sig, target_context)
        except Exception as err:  # pickle, numba or the seal: whatever it is, compile again
            why = str(err) if isinstance(err, DamagedCacheFile) else f"{type(err).__name__}: {err}"
            warnings.warn(
                f"numba's disk cache of {self._py_func.__qualname__} (in {self._cache_path}) "
                f"could not be loaded ({why}); it is compiled again",
                RuntimeWarning,
                stacklevel=2,
            )
            with contextlib.suppress(Exception):
                self.flush()  # an empty index: the next save writes a fresh entry
            return None

    def save_overload(self, sig, data) -> None:
        try:
            super().save_overload(sig, data)
        except OSError as err:  # the folder became unwritable: keep the compiled code in memory
            log.info("numba's cache of %s not saved (%s)", self._py_func.__qualname__, err)


def _checked(dispatcher: Dispatcher) -> Dispatcher:
    """``dispatcher`` with :class:`CheckedCache` in place of numba's own (when it caches)."""
    if isinstance(getattr(dispatcher, "_cache", None), FunctionCache):
        dispatcher._cache = CheckedCache(dispatcher.py_func)
    return dispatcher


def checked_jit(function=None, **options):
    """``numba.njit(cache=True, **options)`` with :class:`CheckedCache`; where numba has no
    folder to write its cache to, the function compiles in memory (``cache=False``)."""

    def decorate(f):
        try:
            return _checked(njit(cache=True, **options)(f))
        except RuntimeError as err:  # numba: "cannot cache function ...: no locator available"
            log.info("%s compiles in memory: %s", f.__qualname__, err)
            return njit(**options)(f)

    return decorate if function is None else decorate(function)


def check_module(namespace: dict) -> None:
    """Switch every caching numba function of a module's ``namespace`` to :class:`CheckedCache`
    (before its first call: nothing was loaded from disk yet)."""
    for value in namespace.values():
        if isinstance(value, Dispatcher):
            _checked(value)
