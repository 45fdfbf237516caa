"""Which TCP sockets processes listen on, read from /proc (no extra packages)."""
from __future__ import annotations

import ipaddress
import os
from pathlib import Path


def _listening_by_inode() -> dict[int, str]:
    """socket inode -> the local address of every listening TCP socket (v4 and v6)."""
    out = {}
    for name in ("tcp", "tcp6"):
        for line in Path(f"/proc/net/{name}").read_text().splitlines()[1:]:
            cols = line.split()
            if cols[3] != "0A":                                   # LISTEN
                continue
            addr = bytes.fromhex(cols[1].split(":")[0])
            # /proc gives each 32-bit word in host (little-endian) order
            addr = b"".join(addr[i:i + 4][::-1] for i in range(0, len(addr), 4))
            ip = ipaddress.ip_address(addr)
            if isinstance(ip, ipaddress.IPv6Address) and ip.ipv4_mapped:
                ip = ip.ipv4_mapped
            out[int(cols[9])] = str(ip)
    return out


def listening_addresses(pids: set[int]) -> dict[int, set[str]]:
    """pid -> the addresses its listening TCP sockets are bound to (pids that listen only)."""
    sockets = _listening_by_inode()
    out: dict[int, set[str]] = {}
    for pid in pids:
        try:
            fds = os.listdir(f"/proc/{pid}/fd")
        except OSError:
            continue
        for fd in fds:
            try:
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if target.startswith("socket:["):
                inode = int(target[8:-1])
                if inode in sockets:
                    out.setdefault(pid, set()).add(sockets[inode])
    return out


def pids_matching(*words: str) -> set[int]:
    """Processes whose command line contains one of `words`."""
    found = set()
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                cmd = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            except OSError:
                continue
            if any(w in cmd for w in words):
                found.add(int(entry))
    return found
