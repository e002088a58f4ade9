"""Numbers as the tables print them: no more digits than the computation knows.

Every generated table (README, docs, ``report.md``, the Monte Carlo table) formats its figures
here, so that one rule holds everywhere:

* a figure is printed with the digits its computation supports, chosen per quantity by the
  caller (:func:`fixed` decimals, :func:`sig` significant digits);
* a figure whose magnitude is below the accuracy of its computation (a ``floor``) is printed as
  ``< floor`` with that floor, never as the solver noise it is (``3e-13`` for an error whose exact
  value is 0);
* the non-finite values have one spelling each: :data:`NONE` for no value, :data:`NAN` for a
  figure that was never reached (a settling time of a response that never settles), ``∞``/``−∞``
  for infinities;
* in JSON (:func:`json_safe`, which every JSON file of the project goes through): NaN is ``null``
  and an infinity the string ``"inf"`` or ``"-inf"`` (JSON has neither; ``float()`` reads the
  strings back, and no finite stand-in such as 1e308 can be taken for a real figure).

Only the standard library is used, so a ROS node may import it.
"""
from __future__ import annotations

import math
import re
from typing import Any

__all__ = ['NONE', 'NAN', 'INF', 'fixed', 'sig', 'below', 'power', 'json_safe', 'parse_figures', 'printed_differences', 'NUMBER']

NONE = '–'
NAN = 'never'
INF = '∞'

#: a printed figure: optional sign (ASCII or the minus sign), digits, decimals, exponent
NUMBER = re.compile(r'[+\-−]?(?:\d+\.?\d*|\.\d+)(?:[eE][+\-]?\d+)?')


def _special(v: Any, nan: str) -> str | None:
    if v is None:
        return NONE
    if isinstance(v, float) and math.isnan(v):
        return nan
    if isinstance(v, float) and math.isinf(v):
        return INF if v > 0 else '−' + INF
    return None


def power(v: float) -> str:
    """A threshold as people write it: ``1e-9`` (``'{:g}'`` pads the exponent: ``1e-09``)."""
    mant, _, exp = f'{v:g}'.partition('e')
    return f'{mant}e{int(exp)}' if exp else mant


def below(floor: float) -> str:
    """The text of a figure under the accuracy ``floor`` of its computation: ``< 1e-9``."""
    return f'< {power(floor)}'


def _figure(v: Any, spec: str, floor: float | None, nan: str) -> str:
    s = _special(v, nan)
    if s is not None:
        return s
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)
    if floor is not None and abs(v) < floor:
        return below(floor)
    return format(v, spec)


def fixed(v: Any, decimals: int, *, floor: float | None = None, nan: str = NAN) -> str:
    r"""``v`` with ``decimals`` digits after the point (``'{:.Nf}'``), for a quantity whose
    absolute accuracy is known (a time sampled at 1 ms: 3 decimals).

    ``|v| < floor`` prints :func:`below`; None, NaN and infinities print their spellings (module
    notes). Integers print as integers.
    """
    return _figure(v, f'.{decimals}f', floor, nan)


def sig(v: Any, digits: int = 3, *, floor: float | None = None, nan: str = NAN) -> str:
    r"""``v`` with ``digits`` significant digits (``'{:.Ng}'``), for a quantity whose relative
    accuracy is known. ``floor`` and the special values as in :func:`fixed`."""
    return _figure(v, f'.{digits}g', floor, nan)


def json_safe(o: Any) -> Any:
    """``o`` with every non-finite float spelt for JSON (module notes), through dicts, lists and
    tuples (numpy floats included); everything else as it is."""
    if isinstance(o, dict):
        return {k: json_safe(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [json_safe(v) for v in o]
    if isinstance(o, float) and not math.isfinite(o):
        return None if math.isnan(o) else ('inf' if o > 0 else '-inf')
    return o


def parse_figures(text: str) -> tuple[str, list[tuple[float, float]]]:
    r"""Split printed text into its words and its figures.

    Returns ``(template, figures)``: ``template`` is ``text`` with every figure replaced by
    ``#``, and each figure is ``(value, unit)`` with ``unit`` one unit in its last printed digit
    (``0.285`` -> ``(0.285, 0.001)``, ``3e-13`` -> ``(3e-13, 1e-13)``). A figure without a point
    or an exponent is a count (an order, a number of plants) and has unit 0: ``12`` -> ``(12, 0)``.
    Two tables are then the same when their templates are equal and each pair of figures agrees
    within the units the printing allows.
    """
    figures: list[tuple[float, float]] = []

    def take(m: re.Match[str]) -> str:
        tok = m.group(0).replace('−', '-')
        mant, _, exp = tok.lower().partition('e')
        whole, point, frac = mant.partition('.')
        unit = 0.0 if not point and not exp else 10.0 ** (-len(frac) + (int(exp) if exp else 0))
        figures.append((float(tok), unit))
        return '#'

    return NUMBER.sub(take, text), figures


def printed_differences(quoted: str, produced: str, units: float = 1.0) -> list[str]:
    r"""Where two printed tables differ beyond what printing allows, one line each (empty: the same).

    Text must be equal, line by line, with every figure replaced by ``#`` (:func:`parse_figures`).
    Figures ``a`` (quoted) and ``b`` (produced) must agree within ``units`` units in the last digit
    printed (the coarser of the two): :math:`|a - b| \le u \max(\mathrm{ulp}_a, \mathrm{ulp}_b)`.
    One unit is what rounding allows when the two computations agree to far more digits than are
    printed: a value on another CPU differing in its 12th digit still rounds to a neighbouring
    figure when it lies next to a rounding boundary, and never further.
    """
    a_lines, b_lines = quoted.strip().splitlines(), produced.strip().splitlines()
    out = []
    if len(a_lines) != len(b_lines):
        out.append(f'{len(a_lines)} lines quoted, {len(b_lines)} produced')
    for n, (a, b) in enumerate(zip(a_lines, b_lines), 1):
        (ta, fa), (tb, fb) = parse_figures(a), parse_figures(b)
        if ta != tb or len(fa) != len(fb):
            out.append(f'line {n}: text differs:\n  quoted:   {a}\n  produced: {b}')
            continue
        for (va, ua), (vb, ub) in zip(fa, fb):
            tol = units * max(ua, ub) * (1 + 1e-9)
            if abs(va - vb) > tol:
                out.append(f'line {n}: {va:g} quoted, {vb:g} produced (allowed {tol:.3g}):\n  {b}')
    return out
