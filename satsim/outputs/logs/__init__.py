"""Time-domain logs of a run: ``log.mcap`` (JSON channels) and ``recording.rrd`` (Rerun).

Both are built from the decimated dwell traces (``CaseResult.traces``). The dwells, which
each restart at t = 0 in simulation, are laid end to end on one time line (in the order
case, input, frequency); every message also carries its dwell's own ``t_s``, ``freq_hz``,
``input`` and ``case``. A run-up (``runup``) is one trace on its own time line, with a
frequency per frame and its own channels added through a ``LogExtension``. ``mcap`` and
``rerun`` are imported only in ``mcap_writer`` and ``rerun_writer``, and only when a log is
written, so the physics stays importable without them. Channels, entities and units:
docs/logging.md.

Modules: ``model`` (what the logs draw of a compiled model), ``kinematics`` (poses of the
frames), ``timeline`` (the traces on one time line), ``common`` (file names, the MCAP channel
registry, the extension interface, shared helpers), ``mcap_writer``, ``rerun_shapes`` and
``rerun_writer`` (the two files), ``write`` (``write_logs``, which drives them) and ``runup``
(a run-up's channels and ``write_runup_logs``; imported from there, so the FRF logs do not
load the run-up model).
"""

from satsim.outputs.logs.common import MCAP_FILE, RRD_FILE, LogExtension
from satsim.outputs.logs.mcap_writer import read_flex_points
from satsim.outputs.logs.write import LogSummary, write_logs

__all__ = ["MCAP_FILE", "RRD_FILE", "LogExtension", "LogSummary", "read_flex_points", "write_logs"]
