"""Fixtures shared by the whole suite: the bundled rotor configurations.

A Rotor is immutable (read-only mappings) and ``load_rotor`` is memoised on the file text, so one
object per session is safe to share between tests.
"""

import pytest

from smartrotor.config import load_rotor


@pytest.fixture(scope="session")
def froude():
    return load_rotor("froude")


@pytest.fixture(scope="session")
def mach():
    return load_rotor("mach")
