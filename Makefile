# Two entry points: `make demo` (the project's main job) and `make test` (the whole suite).
# Both create the virtual environment in .venv when it is missing.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# DDS traffic must stay on this machine (see README); a private domain keeps runs apart.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export ROS_DOMAIN_ID ?= 42
# Test processes side by side (pytest-xdist); each draws its ROS domains from a range of its own.
JOBS ?= 2

.PHONY: help viewer demo networks evaluate evolve learn test test-fast colcon-check bench docs multihost clean

help:
	@echo "make demo      run the robot in the default world until it reaches the green block (out/demo/)"
	@echo "make test      run the whole test suite (the quick tier first)"
	@echo "make test-fast the quick tier: tests without ROS or other processes (tests/unit, seconds)"
	@echo "make colcon-check  colcon build of the workspace in a fresh venv, and its ament index"
	@echo "make networks  train and test the shipped networks from the report's cases (out/networks/)"
	@echo "make evaluate  the controller, its ablations and the Braitenberg baseline on 9 world families (out/evaluate/)"
	@echo "make evolve    evolve the avoidance and seek networks in the simulator, compare them with the report's (out/evolve/)"
	@echo "make learn     learn the controller from the world: DAgger on a map-reading expert, ann_core's backprop (out/learn/)"
	@echo "make bench     the benchmarks (out/bench/*.json)"
	@echo "make docs      redraw the README's pictures from the current code (docs/*.png)"
	@echo "make viewer    install the live view's app (npm) and Chromium; python -m epuck_viz.viewer serves it"
	@echo "make multihost the system over two network namespaces (root), checked against one host"
	@echo "make clean     remove .venv and out/"

# The ROS packages of the workspace: every folder with a package.xml.
PACKAGES := $(patsubst %/package.xml,%,$(wildcard */package.xml))

# PyPI's packages from pyproject.toml, then each workspace package editable ("compat": a
# path entry per package folder, so a folder of the same name in the working directory
# cannot hide the package inside it; setuptools below 85 still has that mode).
$(VENV)/.installed: pyproject.toml $(PACKAGES:%=%/setup.py)
	@echo "setting up $(VENV): Python packages from PyPI (the first time takes a minute or two)"
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@$(PY) -m pip install --quiet --upgrade pip 'setuptools>=77,<85'
	@$(PY) -m pip install --quiet '.[test]'
	@$(PY) -m pip install --quiet --no-deps --no-build-isolation --config-settings editable_mode=compat \
		$(PACKAGES:%=-e ./%)
	@$(PY) -m epuck_bringup.ament_prefix
	@touch $@
	@echo "$(VENV) is ready"

# The live view's app (Foxglove Studio's web bundle from npm) and a browser to open it in
# (Debian's Chromium), for the viewer and its test; a machine that cannot install them
# skips that test, saying why.  Quick when both are there.
viewer: $(VENV)/.installed
	@command -v chromium >/dev/null || command -v chromium-browser >/dev/null || \
		(apt-get install -y -qq chromium >/dev/null 2>&1 || (apt-get update -qq && apt-get install -y -qq chromium)) || \
		echo "no Chromium here: the viewer's test will be skipped"
	@command -v npm >/dev/null || (apt-get install -y -qq npm >/dev/null 2>&1 || (apt-get update -qq && apt-get install -y -qq npm)) || \
		echo "no npm here: the viewer's test will be skipped"
	@$(PY) -m epuck_viz.viewer --install || echo "the viewer app could not be installed: its test will be skipped"

# The robot: simulator and controller as five processes, headless, until the e-puck reaches
# the green block; metrics and a picture of the run in out/demo/.
demo: $(VENV)/.installed
	MPLBACKEND=Agg $(PY) -m epuck_bringup --lockstep --rtf 0 --until-target --duration 120 --report out/demo

# Train and test the shipped networks from the report's cases; pictures in out/networks/.
networks: $(VENV)/.installed
	MPLBACKEND=Agg $(PY) -m ann_core.demo out/networks

# Every world family, 10 worlds each, 5 noise seeds per world: the full controller, its
# ablations and the hand-written baseline; the README's per-family table.
evaluate: $(VENV)/.installed
	MPLBACKEND=Agg $(PY) -m epuck_eval.evaluate --family all --episodes 10 --seeds 5 --seed 0 \
		--controller ann no-wander no-seek avoid-only braitenberg --json out/evaluate/families.json --plot out/evaluate/families.png

# CMA-ES on the report's avoidance, then seek network, inside the full controller, on
# generated training worlds; then both against the report's networks on held-out worlds.
# EVOLVE_ARGS='--backend ray' runs the episodes on a local Ray (127.0.0.1).
evolve: $(VENV)/.installed
	MPLBACKEND=Agg $(PY) -m epuck_gym.evolve out/evolve $(EVOLVE_ARGS)

# The learned controller: DAgger with the map-reading expert (epuck_eval/expert.py), the
# three networks trained by ann_core, then 10 updates of REINFORCE on the fusion network
# (the shipped networks' recipe); LEARN_ARGS='--ship' copies the result into
# ann_core/networks/learned/, '--resume' goes on after the last iteration done.
learn: $(VENV)/.installed
	MPLBACKEND=Agg $(PY) -m epuck_gym.learn out/learn --reinforce 10 $(LEARN_ARGS)

# The quick tier first (tests/unit: no ROS, no processes; its conftest refuses both), then
# the tests that run nodes in this process (tests/ros) and those that start processes
# (tests/system).
test: $(VENV)/.installed viewer
	$(PY) -m pytest -q -n $(JOBS) tests/unit
	$(PY) -m pytest -q -n $(JOBS) --dist loadfile --durations=10 tests/ros tests/system

test-fast: $(VENV)/.installed
	$(PY) -m pytest -q -n $(JOBS) tests/unit

# What a ROS user gets: a fresh venv with colcon and the ROS wheels from PyPI builds the
# workspace; the packaging tests then check its install space (ament index, executables).
# CI runs the whole suite with that colcon (EPUCK_COLCON), so the workspace is built once.
.colcon-venv/bin/colcon:
	@rm -rf .colcon-venv && $(PYTHON) -m venv .colcon-venv
	@.colcon-venv/bin/pip install --quiet --upgrade pip
	@.colcon-venv/bin/pip install --quiet colcon-common-extensions ros-jazzy-ament-package catkin-pkg

colcon-check: $(VENV)/.installed .colcon-venv/bin/colcon
	EPUCK_COLCON=$(CURDIR)/.colcon-venv/bin/colcon $(PY) -m pytest -q tests/system/test_packaging.py

bench: $(VENV)/.installed
	$(PY) -m pip install --quiet torch==2.13.0 ir-sim stable-baselines3==2.9.2
	$(PY) bench/bench_ann_core.py
	MPLBACKEND=Agg $(PY) bench/bench_sim.py
	$(PY) bench/bench_controllers.py
	MPLBACKEND=Agg $(PY) bench/bench_system.py
	MPLBACKEND=Agg $(PY) bench/bench_faults.py --plot out/bench/long-run.png
	$(PY) bench/bench_ppo.py --episodes 10 --seeds 3
	$(PY) bench/bench_ppo.py --against learned --episodes 10 --seeds 3

# The simulator and the controllers on two "hosts" (network namespaces joined by a veth
# pair, made and removed by the run; needs root), compared with the one-host run.
multihost: $(VENV)/.installed
	$(PY) -m epuck_bringup.multihost

docs: demo
	MPLBACKEND=Agg $(PY) docs/pictures.py

clean:
	rm -rf $(VENV) .colcon-venv out build install log *.egg-info
