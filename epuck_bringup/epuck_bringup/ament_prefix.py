"""`python -m epuck_bringup.ament_prefix`: make this Python environment an ament prefix, as a
ROS install or `colcon build` would: the ament index lists the workspace's packages,
`share/<pkg>` holds each package.xml (and epuck_bringup's launch and config files),
`lib/<pkg>/<exe>` each executable, and the environment's `activate` script sets
AMENT_PREFIX_PATH, ROS_DISTRO, ROS_VERSION and ROS_PYTHON_VERSION.  So `ros2 pkg list`,
`ros2 run avoid_node avoid_node` and `ros2 launch epuck_bringup epuck.launch.py` find the
packages in the project's venv (with the ros2 command line installed there).  `make` runs
it once the packages are installed; the links point into the workspace (editable)."""
from __future__ import annotations

import sys
from importlib import metadata
from pathlib import Path

from safeio import atomic

ACTIVATE = """
# ament prefix (epuck_bringup.ament_prefix): what sourcing a ROS install's setup.bash sets
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export ROS_DISTRO=jazzy ROS_VERSION=2 ROS_PYTHON_VERSION=3
"""
MARK = "# ament prefix (epuck_bringup.ament_prefix)"


def workspace_packages() -> dict[str, Path]:
    """{package: its folder in the workspace} for every package installed editable from a
    folder with a package.xml (what `make` installs)."""
    out = {}
    for dist in metadata.distributions():
        name = (dist.metadata["Name"] or "").replace("-", "_")
        folder = _editable_folder(dist, name)
        if folder is not None and (folder / "package.xml").is_file():
            out[name] = folder
    return out


def _editable_folder(dist, name: str) -> Path | None:
    """The workspace folder of an editable install (its .pth path entry), else None."""
    for f in dist.files or []:
        if str(f).endswith(".pth"):
            for line in Path(str(dist.locate_file(f))).read_text().splitlines():
                if line.strip() and Path(line.strip()).name == name:
                    return Path(line.strip())
    return None


def register(prefix: Path, packages: dict[str, Path]) -> list[str]:
    """The ament index, share/ and lib/ entries of `packages` under `prefix`; their names."""
    index = prefix / "share" / "ament_index" / "resource_index" / "packages"
    index.mkdir(parents=True, exist_ok=True)
    for name, folder in sorted(packages.items()):
        (index / name).touch()
        share = prefix / "share" / name
        share.mkdir(parents=True, exist_ok=True)
        _link(share / "package.xml", folder / "package.xml")
        for item in ["launch", "config"]:
            _link_files(share / item, folder / item)
        lib = prefix / "lib" / name
        lib.mkdir(parents=True, exist_ok=True)
        for ep in metadata.distribution(name).entry_points.select(group="console_scripts"):
            _link(lib / ep.name, prefix / "bin" / ep.name)
    return sorted(packages)


def _link(link: Path, target: Path) -> None:
    if target.exists() and not (link.is_symlink() and link.resolve() == target.resolve()):
        link.unlink(missing_ok=True)
        link.symlink_to(target)


def _link_files(folder: Path, target: Path) -> None:
    """`folder` a real folder of links to the files of `target`: `ros2 launch` finds a launch
    file by walking the package's share folder, and os.walk does not enter linked folders."""
    if not target.is_dir():
        return
    if folder.is_symlink():
        folder.unlink()
    folder.mkdir(parents=True, exist_ok=True)
    for path in target.rglob("*"):
        if path.is_file():
            (folder / path.relative_to(target)).parent.mkdir(parents=True, exist_ok=True)
            _link(folder / path.relative_to(target), path)


def extend_activate(prefix: Path) -> None:
    activate = prefix / "bin" / "activate"
    if activate.is_file() and MARK not in activate.read_text():
        atomic.write_text(activate, activate.read_text() + ACTIVATE)


def main(argv: list[str] | None = None) -> int:
    prefix = Path(sys.prefix)
    names = register(prefix, workspace_packages())
    extend_activate(prefix)
    print(f"{prefix}: an ament prefix of {len(names)} packages ({', '.join(names)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
