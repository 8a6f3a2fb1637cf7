"""``satsim replay RUN_DIR``: open a run's recording.rrd in the Rerun viewer, or say how."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

from satsim.outputs.logs.common import RRD_FILE

#: Exit status when there is nothing to replay (as for an invalid scenario).
NO_RECORDING = 2


def has_display(env: Mapping[str, str], platform: str = sys.platform) -> bool:
    """True where a native window can open: macOS and Windows always, else X11 or Wayland."""
    if platform == "darwin" or platform.startswith("win"):
        return True
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


def viewer_command() -> list[str] | None:
    """The Rerun viewer: the binary shipped in rerun-sdk (package rerun_cli), else ``rerun``
    on PATH; None if neither exists."""
    try:
        import rerun_cli
    except ImportError:
        pass
    else:
        exe = Path(rerun_cli.__file__).parent / ("rerun.exe" if os.name == "nt" else "rerun")
        if exe.is_file():
            return [str(exe)]
    found = shutil.which("rerun")
    return [found] if found else None


def headless_help(path: Path) -> str:
    """What to do instead where no window can open."""
    return "\n".join([
        ("satsim replay: no display here (DISPLAY and WAYLAND_DISPLAY are unset); no viewer "
         "was started."),
        f"The recording is {path}. To watch it:",
        ("  - on a machine with a display: copy the file there, `pip install rerun-sdk` (the "
         "same version that wrote it is safest), then run `rerun recording.rrd`;"),
        (f"  - or in a browser: run `rerun --web-viewer {path}` here, forward the ports "
         "(`ssh -L 9090:localhost:9090 -L 9876:localhost:9876 HOST`) and open "
         "http://localhost:9090;"),
        ("  - the MCAP log next to it (log.mcap) opens in Foxglove (app.foxglove.dev, "
         "'Open local file')."),
    ])


def replay(run_dir: Path, *, env: Mapping[str, str] | None = None,
           launch: Callable[[list[str]], object] | None = None) -> int:
    """Open ``run_dir/recording.rrd`` in the Rerun viewer, without waiting for it.

    Args:
      run_dir: a run folder written by ``satsim run``, or a recording file itself (``.rrd``,
        e.g. from ``satsim modes FILE --rerun OUT.rrd``).
      env: environment to look for a display in (default ``os.environ``).
      launch: starts the viewer command (default: a detached subprocess).
    Returns:
      0 when a viewer was started or, without a display, instructions were printed;
      2 when there is no recording (or no viewer to open it with).
    """
    run_dir = Path(run_dir)
    path = run_dir / RRD_FILE
    if run_dir.is_file() and run_dir.suffix == ".rrd":
        path = run_dir
    elif not run_dir.is_dir():
        print(f"satsim replay: error: {run_dir} is not a folder; give a run folder written by "
              "`satsim run`", file=sys.stderr)
        return NO_RECORDING
    elif not path.is_file():
        print(f"satsim replay: error: {run_dir} has no {RRD_FILE}; write one with "
              f"`satsim run SCENARIO --out {run_dir}` (outputs.log.rerun: true, the default)",
              file=sys.stderr)
        return NO_RECORDING
    if not has_display(os.environ if env is None else env):
        print(headless_help(path))
        return 0
    command = viewer_command()
    if command is None:
        print("satsim replay: error: the Rerun viewer is not installed; "
              "`pip install rerun-sdk`, then run `rerun " + str(path) + "`", file=sys.stderr)
        return NO_RECORDING
    (launch or _detached)([*command, str(path)])
    print(f"satsim replay: opening {path} in the Rerun viewer")
    return 0


def _detached(command: list[str]) -> subprocess.Popen:
    return subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
