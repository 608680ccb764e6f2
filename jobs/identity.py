"""Worker identity: host, pid and process start time, so a restarted worker can tell that the owner of
a lease on this host is dead (and recover its jobs at once instead of waiting for the lease to expire)."""
from __future__ import annotations

import os
import secrets
import socket

import psutil


def _started(pid: int) -> int:
    return int(psutil.Process(pid).create_time() * 1000)


def new_owner() -> str:
    """A unique owner name for a supervisor in this process: host/pid/start-ms/random."""
    pid = os.getpid()
    return f"{socket.gethostname()}/{pid}/{_started(pid)}/{secrets.token_hex(3)}"


def is_dead_here(owner: str) -> bool:
    """True when `owner` names a process on this host that no longer exists (pid gone or reused)."""
    parts = owner.split("/")
    if len(parts) != 4 or parts[0] != socket.gethostname() or not parts[1].isdigit():
        return False
    try:
        return str(_started(int(parts[1]))) != parts[2]
    except psutil.NoSuchProcess:
        return True
    except psutil.Error:  # e.g. access denied: it exists
        return False
