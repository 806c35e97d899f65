"""cybercue: the roll-tracking task, simulated pilot, Stewart platform kinematics,
Schroeder's criterion, describing functions, loop margins and the pilot-model
identifier, on numpy arrays (docs/python.md).

Units as the CLI writes them: t in s, angles and u in degrees, positions and
leg lengths in m. Config objects (Config, Platform, Washout, Pilot) are in SI
units. Bad input raises ValueError with the CLI's one-line message.

The functions live in the extension cybercue._cybercue; this file re-exports
them and, in an installed wheel, points the default files at the config/
folder the wheel carries (unless $CYBERCUE_CONFIG_DIR is set).
"""
import os as _os

from . import _cybercue
from ._cybercue import *  # noqa: F401,F403
from ._cybercue import RUN_COLUMNS, __version__  # noqa: F401

_bundled = _os.path.join(_os.path.dirname(__file__), "config")
if _os.path.isfile(_os.path.join(_bundled, "roll-tracking.yaml")):
    _cybercue._set_bundled_config_dir(_bundled)

__all__ = [n for n in dir(_cybercue) if not n.startswith("_")]
