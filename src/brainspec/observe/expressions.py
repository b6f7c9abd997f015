"""Expressions of the states, evaluated on a trace: the drive of a BOLD signal, for example.

Examples
--------
>>> import numpy as np
>>> trace = np.arange(6.0).reshape(3, 2, 1)
>>> evaluate_expression("y1 + y2", trace, ["y1", "y2"])[:, 0].tolist()
[1.0, 5.0, 9.0]
"""

from __future__ import annotations

import numpy as np

from brainspec.errors import SpecError

__all__ = ["evaluate_expression", "expression_function"]


def evaluate_expression(
    text: str, trace: np.ndarray, states, *, where: str = "", dynamics=None
) -> np.ndarray:
    """Evaluate ``text`` (an expression of the states) on ``trace`` ``(time, state, ...)``.

    Returns an array ``(time, ...)``. Unknown names raise :class:`SpecError`. For a model with
    modes (``dynamics`` given, ``states`` its scalar form), ``text`` is written in the model's
    names and must give one value per node, e.g. ``mode_sum(xi)``.

    Examples
    --------
    >>> tr = np.arange(6.0).reshape(3, 2, 1)
    >>> evaluate_expression("y1 - 2*y2", tr, ["y1", "y2"])[:, 0].tolist()
    [-2.0, -4.0, -6.0]
    """
    return expression_function(text, states, where=where, dynamics=dynamics)(trace)


def expression_function(text: str, states, *, where: str = "", dynamics=None):
    """``text`` parsed, checked and compiled once: a function of a trace ``(time, state, ...)``
    that returns ``(time, ...)`` (see :func:`evaluate_expression`).

    Examples
    --------
    >>> drive = expression_function("2*x", ["x"])
    >>> drive(np.ones((2, 1, 3)))[:, 0].tolist()
    [2.0, 2.0]
    """
    import sympy

    from brainspec.backends.numpy import namespace
    from brainspec.lower.kernel import KernelPrinter
    from brainspec.symbolic.parse import parse_expression

    states = list(states)
    if dynamics is not None and dynamics.number_of_modes > 1:
        expr = _mode_free(text, dynamics, where)
    else:
        expr = parse_expression(text, known=set(states), where=where)
    printer = KernelPrinter()
    names = [printer.doprint(sympy.Symbol(name)) for name in states]
    code = compile(printer.doprint(expr), f"<{where or 'expression'}>", "eval")
    base = namespace()

    def evaluate(trace: np.ndarray) -> np.ndarray:
        scope = dict(base)
        scope.update({name: trace[:, i] for i, name in enumerate(names)})
        value = eval(code, scope)  # code printed from a parsed, checked expression
        return np.broadcast_to(np.asarray(value, dtype=float), trace[:, 0].shape).copy()

    return evaluate


def _mode_free(text: str, dynamics, where: str):
    """``text`` in a model's names, expanded to its scalar form; it must not vary by mode."""
    from brainspec.symbolic.modes import MODE_FUNCTIONS, mode_expressions
    from brainspec.symbolic.parse import parse_expression

    known = set(dynamics.state_variables)
    expr = parse_expression(text, known=known, functions=MODE_FUNCTIONS, where=where)
    per_mode = mode_expressions(dynamics, expr, where)
    if any(e != per_mode[0] for e in per_mode):
        first = next(iter(dynamics.state_variables))
        raise SpecError(
            f"{where}: '{text}' has one value per mode, but the signal needs one per node",
            hint=f"sum or weight the modes, e.g. mode_sum({first})",
        )
    return per_mode[0]
