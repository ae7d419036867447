"""The YAML loader of every file smartrotor reads (rotor files, ``campaign.yaml``).

PyYAML's safe loader — plain data only, no ``!!python`` tags — with one change: a number with an
exponent and no decimal point (``1e-3``, ``5E+2``) is a float, as in YAML 1.2 and in every
spreadsheet.  YAML 1.1's resolver, which PyYAML implements, reads it as the *string* '1e-3'
(``gain: 1e-3`` was refused with "'1e-3' is not of type 'number'").  Imports nothing heavy: the
command line's start-up reads rotor files through it.
"""

from __future__ import annotations

import functools
import re

#: an exponent without a decimal point (YAML 1.1 needs ``1.0e-3``)
EXPONENT_FLOAT = re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$")


@functools.lru_cache(maxsize=2)
def safe_loader(fast: bool = True) -> type:
    """PyYAML's safe loader class (libyaml's when ``fast`` and available), reading ``1e-3``.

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
    loader.add_implicit_resolver("tag:yaml.org,2002:float", EXPONENT_FLOAT,
                                 list("-+0123456789"))
    return loader
