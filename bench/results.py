"""Where every benchmark writes its figures: out/bench/NAME.json, with the date and machine."""
from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path


def write(name: str, figures: dict) -> Path:
    out = Path("out/bench") / f"{name}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    doc = {"date": time.strftime("%Y-%m-%d"), "machine": f"{platform.machine()}, {os.cpu_count()} cores, "
           f"Python {platform.python_version()}", **figures}
    out.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"wrote {out}")
    return out
