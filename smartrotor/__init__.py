"""smartrotor: correlation pipeline for smart rotors with piezo-bender-actuated trailing-edge flaps.

The physics follows Koratkar & Chopra (2000), "Analysis and Testing of Mach-Scaled Rotor with
Trailing-Edge Flaps", AIAA Journal 38(7).  SI units are used throughout the package; quantities
with other units are converted at the edges (configuration files, raw records, the command line).
"""

from smartrotor.errors import ConfigError, InputError, RecordError, SmartrotorError

__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "InputError",
    "RecordError",
    "SmartrotorError",
    "__version__",
    "load_rotor",
    "predict",
    "predict_sweep",
]


def load_rotor(name_or_path):
    """Load a rotor configuration by bundled name (``froude``, ``mach``) or YAML path.

    See :func:`smartrotor.config.load_rotor`.
    """
    from smartrotor.config import load_rotor as _load

    return _load(name_or_path)


def predict(rotor, **kwargs):
    """Predict the coupled response at one test point; see :func:`smartrotor.model.predict`."""
    from smartrotor.model import predict as _predict

    return _predict(rotor, **kwargs)


def predict_sweep(rotor, points, **common):
    """Predict many test points; see :func:`smartrotor.model.predict_sweep`."""
    from smartrotor.model import predict_sweep as _sweep

    return _sweep(rotor, points, **common)
