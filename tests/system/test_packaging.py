"""The workspace as ROS 2 users get it: every package a valid ament_python package whose
package.xml declares what its code imports, a dependency graph without circles, and a
`colcon build` that installs the ament index, the executables `ros2 run` starts and the
launch and parameter files `ros2 launch` reads."""
from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest
from catkin_pkg.package import parse_package

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = sorted(p.parent.name for p in ROOT.glob("*/package.xml"))
# What the nodes are: package -> executables `ros2 run` must find.
NODES = {"epuck_sim_node": ["epuck_sim_node"], "avoid_node": ["avoid_node"], "seek_node": ["seek_node"],
         "wander_node": ["wander_node"], "arbiter_node": ["arbiter_node"]}
# Packages whose code must not need ROS (thin nodes over plain logic).
NO_ROS = {"ann_core", "safeio", "epuck_control", "epuck_eval", "epuck_gym"}


def imports_of(package: str) -> dict[str, list[str]]:
    """Top-level names each of `package`'s modules imports: {module file: [names]}."""
    out = {}
    for f in sorted((ROOT / package / package).rglob("*.py")):
        names = []
        for node in ast.walk(ast.parse(f.read_text(), str(f))):
            if isinstance(node, ast.Import):
                names += [a.name.split(".")[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.append(node.module.split(".")[0])
        out[str(f.relative_to(ROOT))] = names
    return out


def workspace_deps(package: str) -> set[str]:
    return {n for names in imports_of(package).values() for n in names if n in PACKAGES and n != package}


def test_every_package_is_an_ament_python_package():
    assert len(PACKAGES) >= 14
    for name in PACKAGES:
        pkg = parse_package(str(ROOT / name / "package.xml"))
        assert pkg.name == name and pkg.package_format == 3
        assert [e.content for e in pkg.exports if e.tagname == "build_type"] == ["ament_python"], name
        assert (ROOT / name / "resource" / name).is_file(), name
        assert (ROOT / name / name / "__init__.py").is_file(), name
        setup = (ROOT / name / "setup.py").read_text()
        assert f"resource/{name}" in setup and "package.xml" in setup, name
        assert f"$base/lib/{name}" in (ROOT / name / "setup.cfg").read_text(), name


def test_package_xml_declares_what_the_code_imports():
    for name in PACKAGES:
        declared = {d.name for d in parse_package(str(ROOT / name / "package.xml")).exec_depends}
        missing = workspace_deps(name) - declared
        assert not missing, f"{name}/package.xml lacks <exec_depend> on {sorted(missing)}"
        uses_rclpy = any("rclpy" in names for names in imports_of(name).values())
        assert uses_rclpy == ("rclpy" in declared), name


def test_the_package_graph_has_no_circles():
    graph = {name: workspace_deps(name) for name in PACKAGES}
    done: set[str] = set()

    def visit(name: str, path: tuple[str, ...]) -> None:
        assert name not in path, " -> ".join(path + (name,))
        if name not in done:
            for dep in sorted(graph[name]):
                visit(dep, path + (name,))
            done.add(name)

    for name in PACKAGES:
        visit(name, ())


def test_the_plain_logic_imports_no_ros():
    """Every module of the plain packages imported in one fresh process loads no rclpy
    (nor launch): the simulator's world, the controller's layers, the evaluation and
    ann_core run and are tested without ROS."""
    modules = [".".join(Path(m).with_suffix("").parts[1:]) for name in sorted(NO_ROS) for m in imports_of(name)]
    modules = [m.removesuffix(".__init__") for m in modules if not m.endswith("__main__")]
    probe = ("import importlib, sys\n"
             f"for m in {modules!r}: importlib.import_module(m)\n"
             "print(' '.join(sorted(m for m in sys.modules if m.split('.')[0] in ('rclpy', 'launch', 'launch_ros'))))")
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == []


# Imported inside a function only where the import is heavy and the function is not always
# called (a picture, a ROS context, an optimiser, a deserializer's type store); a module of
# the workspace only with a `# heavy:` comment saying what it would load.
LAZY = {"rclpy", "matplotlib", "rosbags", "tqdm", "scipy", "ray", "cma", "std_srvs", "geometry_msgs",
        "rosgraph_msgs", "google", "foxglove", "gymnasium", "torch"}


def functions():
    for name in PACKAGES:
        for f in sorted((ROOT / name / name).rglob("*.py")):
            lines = f.read_text().splitlines()
            for node in ast.walk(ast.parse("\n".join(lines))):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    yield f, lines, node


def test_no_function_is_over_60_lines_without_a_reason_next_to_it():
    for f, lines, fn in functions():
        if fn.end_lineno - fn.lineno + 1 > 60:
            i, comment = fn.lineno - 2 - len(fn.decorator_list), []
            while i >= 0 and lines[i].strip().startswith("#"):          # the comment block just above
                comment.insert(0, lines[i].strip())
                i -= 1
            assert comment and comment[0].startswith("# Long on purpose:"), \
                f"{f.relative_to(ROOT)}:{fn.lineno} {fn.name} is {fn.end_lineno - fn.lineno + 1} lines"


def test_functions_import_only_what_is_heavy_or_must_come_late():
    for f, lines, fn in functions():
        for st in ast.walk(fn):
            if isinstance(st, (ast.Import, ast.ImportFrom)):
                top = ((st.module if isinstance(st, ast.ImportFrom) else st.names[0].name) or "").split(".")[0]
                on_purpose = "on purpose" in lines[st.lineno - 1] or "# heavy:" in lines[st.lineno - 1]
                assert top in LAZY or on_purpose, f"{f.relative_to(ROOT)}:{st.lineno} imports {top} in {fn.name}"


def test_launch_files_define_a_launch_description():
    launch = sorted((ROOT / "epuck_bringup" / "launch").glob("*.launch.py"))
    assert [f.name for f in launch] == ["controller.launch.py", "epuck.launch.py"]
    for f in launch:
        tree = ast.parse(f.read_text())
        assert "generate_launch_description" in {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
        assert ast.get_docstring(tree), f


@pytest.fixture(scope="module")
def colcon_install(tmp_path_factory):
    """`colcon build` of the whole workspace into a scratch folder (colcon from EPUCK_COLCON,
    a fresh venv's in CI, else this environment's)."""
    tmp = tmp_path_factory.mktemp("colcon")
    colcon = os.environ.get("EPUCK_COLCON") or str(Path(sys.executable).with_name("colcon"))
    listed = subprocess.run([colcon, "--log-base", str(tmp / "log"), "list", "--base-paths", str(ROOT)],
                            capture_output=True, text=True, timeout=120)
    assert listed.returncode == 0, listed.stderr
    kinds = dict(line.split("\t")[0::2] for line in listed.stdout.splitlines())
    assert kinds == {name: "(ros.ament_python)" for name in PACKAGES}
    r = subprocess.run([colcon, "--log-base", str(tmp / "log"), "build", "--base-paths", str(ROOT),
                        "--build-base", str(tmp / "build"), "--install-base", str(tmp / "install")],
                       capture_output=True, text=True, timeout=600, cwd=tmp)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return tmp / "install"


def test_colcon_build_installs_the_ament_index(colcon_install):
    probe = ("from ament_index_python.packages import get_packages_with_prefixes as g; "
             "print(' '.join(sorted(g())))")
    env = {**os.environ, "AMENT_PREFIX_PATH": os.pathsep.join(str(colcon_install / p) for p in PACKAGES)}
    listed = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=60)
    assert set(listed.stdout.split()) == set(PACKAGES), listed.stderr
    for name in PACKAGES:
        share = colcon_install / name / "share"
        assert (share / "ament_index" / "resource_index" / "packages" / name).is_file()
        assert (share / name / "package.xml").is_file()
    for f in ("launch/epuck.launch.py", "launch/controller.launch.py", "config/full_controller.yaml",
              "config/report_rule.yaml"):
        assert (colcon_install / "epuck_bringup" / "share" / "epuck_bringup" / f).is_file(), f
    assert (colcon_install / "epuck_sim_node" / "lib").glob("python3*/site-packages/epuck_sim_node/worlds/default.yml")


def test_ros2_run_finds_every_node(colcon_install):
    """Each node's executable lies where `ros2 run PKG EXE` looks (lib/PKG/EXE) and starts
    the installed package: refusing a bad parameter with one line and exit 2."""
    site = sorted(colcon_install.glob("*/lib/python3*/site-packages"))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(map(str, site))}
    for package, executables in NODES.items():
        for exe in executables:
            path = colcon_install / package / "lib" / package / exe
            assert path.is_file(), path
            r = subprocess.run([sys.executable, str(path), "--ros-args", "-p", "use_sim_time:=maybe"], env=env, capture_output=True, text=True,
                               timeout=60, cwd=colcon_install)
            assert r.returncode == 2, (exe, r.stdout, r.stderr)
            assert len(r.stderr.strip().splitlines()) == 1 and "use_sim_time" in r.stderr, r.stderr


def test_the_projects_environment_is_an_ament_prefix():
    """What `make` sets up is found as a ROS install is: the ament index under the venv lists
    every package, each node's executable is in lib/<pkg>/, epuck_bringup's launch and
    config files in share/, and `activate` sets AMENT_PREFIX_PATH and ROS_DISTRO."""
    prefix = Path(sys.prefix)
    probe = ("from ament_index_python.packages import get_packages_with_prefixes as g; "
             "print(' '.join(sorted(g())))")
    env = {**os.environ, "AMENT_PREFIX_PATH": str(prefix)}
    listed = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, timeout=60)
    assert set(PACKAGES) <= set(listed.stdout.split()), "run make: its set-up registers the packages"
    for package, executables in NODES.items():
        for exe in executables:
            assert (prefix / "lib" / package / exe).is_file(), (package, exe)
    for f in ("launch/epuck.launch.py", "config/full_controller.yaml", "package.xml"):
        assert (prefix / "share" / "epuck_bringup" / f).is_file(), f
    # as `ros2 launch PKG FILE` finds the file (launch_ros' get_share_file_path_from_package):
    # os.walk of the share folder, which does not enter linked folders
    walked = {name for _, _, files in os.walk(prefix / "share" / "epuck_bringup") for name in files}
    assert {"epuck.launch.py", "controller.launch.py", "full_controller.yaml", "report_rule.yaml"} <= walked
    shell = subprocess.run(["bash", "-c", f". {prefix}/bin/activate && echo $AMENT_PREFIX_PATH $ROS_DISTRO"],
                           capture_output=True, text=True, timeout=30, env={"PATH": os.environ["PATH"]})
    assert shell.stdout.split() == [str(prefix), "jazzy"], shell.stdout + shell.stderr
