# Two entry points: `make demo` (the project's main job) and `make test` (the whole suite).
# Both create the virtual environment in .venv when it is missing.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# DDS traffic must stay on this machine (see README); a private domain keeps runs apart.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export ROS_DOMAIN_ID ?= 42

.PHONY: demo test bench clean

$(VENV)/.installed: pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@

demo: $(VENV)/.installed
	$(PY) -m ann_core.demo out/demo

test: $(VENV)/.installed
	$(PY) -m pytest -q

bench: $(VENV)/.installed
	$(PY) -m pip install --quiet torch==2.13.0 ir-sim
	$(PY) bench/bench_ann_core.py
	MPLBACKEND=Agg $(PY) bench/bench_sim.py
	$(PY) bench/bench_controllers.py

clean:
	rm -rf $(VENV) out build *.egg-info
