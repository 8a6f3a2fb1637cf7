"""Time-domain logs of a run (interim: the old satsim.outputs.logs, moved whole; split next)."""

from satsim.outputs.logs.mcap_writer import *  # noqa: F403
from satsim.outputs.logs.mcap_writer import _ns, _path, _require, _schema  # noqa: F401
