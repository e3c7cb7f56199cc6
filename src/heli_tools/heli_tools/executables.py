"""Where a built package's executables are, as ``ros2 run`` finds them (AMENT_PREFIX_PATH)."""
from __future__ import annotations

import os
from pathlib import Path


def find_executable(package: str, name: str) -> Path | None:
    """``<prefix>/lib/<package>/<name>`` of the first prefix that has it, executable; else None."""
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        path = Path(prefix) / 'lib' / package / name
        if prefix and path.is_file() and os.access(path, os.X_OK):
            return path
    return None
