"""Where things are: the repository, the build (the two executables), the measured data, and
the commit a page is made at."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def build() -> Path:
    """The build folder: $WAVEBROKER_BUILD, else ROOT/build."""
    return Path(os.environ.get("WAVEBROKER_BUILD", ROOT / "build"))


def broker_exe() -> Path:
    return build() / "server" / "wavebroker"


def client_exe() -> Path:
    return build() / "sph_client" / "sph_client"


def data() -> Path:
    """The measured data: $WAVEBROKER_DATA, else ../shared/data beside the repository."""
    return Path(os.environ.get("WAVEBROKER_DATA", ROOT.parent / "shared" / "data"))


def commit() -> str:
    """`git rev-parse --short HEAD`, plus " + uncommitted changes" when the tree is dirty;
    "unknown commit" outside a git checkout."""
    def git(*args):
        return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True,
                              check=True).stdout.strip()
    try:
        head = git("rev-parse", "--short", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.CalledProcessError):
        return "unknown commit"
    return head + (" + uncommitted changes" if dirty else "")
