"""The YAML loader of every file smartrotor reads (rotor files, ``campaign.yaml``).

PyYAML's safe loader — plain data only, no ``!!python`` tags — with YAML 1.2's numbers instead
of YAML 1.1's, which PyYAML implements and which read text people write as other numbers:

- ``100:1`` (a divider, as people write it) is the *sexagesimal* integer 6001 in YAML 1.1, and
  ``3:1`` is 181; ``010`` is octal 8, ``0x10`` is 16, ``1_000`` is 1000;
- ``1e-3`` (an exponent without a decimal point) is the *string* '1e-3' in YAML 1.1.

Here an integer is decimal digits with an optional sign (``010`` is 10), a float has a decimal
point or an exponent (``1e-3``, ``.5``, ``2.``) or is ``.inf``/``.nan``; anything else — ``100:1``,
``0x10``, ``1_000`` — stays a string, which the schemas refuse naming the key ("is not of type
'number'").  Imports nothing heavy: the command line's start-up reads rotor files through it.
"""

from __future__ import annotations

import functools
import re

INT_TAG = "tag:yaml.org,2002:int"
FLOAT_TAG = "tag:yaml.org,2002:float"
#: YAML 1.2 core schema integers, decimal only
DECIMAL_INT = re.compile(r"^[-+]?[0-9]+$")
#: YAML 1.2 core schema floats (a decimal point or an exponent), and infinities and NaN
DECIMAL_FLOAT = re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+\.[0-9]*|[0-9]+(?:\.[0-9]*)?[eE][-+]?[0-9]+"
                           r"|\.[0-9]+[eE][-+]?[0-9]+)|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")


def _construct_int(loader, node) -> int:
    import yaml

    text = loader.construct_scalar(node)
    if not DECIMAL_INT.match(str(text)):
        raise yaml.constructor.ConstructorError(
            None, None, f"{text!r} is not a decimal integer", node.start_mark)
    return int(text)


def _construct_float(loader, node) -> float:
    import yaml

    text = str(loader.construct_scalar(node))
    if DECIMAL_INT.match(text):          # an explicit !!float 3
        return float(text)
    if not DECIMAL_FLOAT.match(text):
        raise yaml.constructor.ConstructorError(
            None, None, f"{text!r} is not a decimal number", node.start_mark)
    low = text.lower()
    if low.endswith("inf"):
        return float("-inf") if low.startswith("-") else float("inf")
    if low.endswith("nan"):
        return float("nan")
    return float(text)


@functools.lru_cache(maxsize=2)
def safe_loader(fast: bool = True) -> type:
    """PyYAML's safe loader class (libyaml's when ``fast`` and available), YAML 1.2 numbers.

    Parameters
    ----------
    fast : bool
        Use libyaml's parser (``CSafeLoader``, the same safe constructors, about 10x faster) if
        PyYAML was built with it; False for the pure-Python one (which :func:`yaml.compose`
        needs node by node).
    """
    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader) if fast else yaml.SafeLoader
    loader = type("SmartrotorSafeLoader", (base,), {})
    # the resolvers of every first character, without YAML 1.1's integers and floats
    loader.yaml_implicit_resolvers = {
        first: [(tag, rx) for tag, rx in items if tag not in (INT_TAG, FLOAT_TAG)]
        for first, items in base.yaml_implicit_resolvers.items()}
    loader.add_implicit_resolver(INT_TAG, DECIMAL_INT, list("-+0123456789"))
    loader.add_implicit_resolver(FLOAT_TAG, DECIMAL_FLOAT, list("-+0123456789."))
    loader.add_constructor(INT_TAG, _construct_int)
    loader.add_constructor(FLOAT_TAG, _construct_float)
    return loader
