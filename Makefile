# hydraulic_loading: `make demo` runs the rig on the simulated bench; `make test` runs the whole suite.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# DDS discovery never leaves this machine (override on a real rig: make demo ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET)
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export FASTRTPS_DEFAULT_PROFILES_FILE ?= $(CURDIR)/config/fastdds_localhost.xml
COLCON := $(BIN)/colcon --log-base build/log
COLCON_PATHS := --paths . --build-base build --install-base install

.PHONY: venv demo test check lint paper bench clean

venv: $(STAMP)

$(STAMP): requirements.txt setup.py
	@test -d $(VENV) || $(PYTHON) -m venv $(VENV)
	@touch $(VENV)/COLCON_IGNORE
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -r requirements.txt
	$(BIN)/python -m pip install -q --no-deps -e .
	@touch $(STAMP)

demo: venv
	$(BIN)/hydraulic-loading demo

paper: venv
	$(BIN)/hydraulic-loading paper

test: venv
	. $(BIN)/activate && $(COLCON) build $(COLCON_PATHS) --event-handlers console_cohesion- && \
	$(COLCON) test $(COLCON_PATHS) --return-code-on-test-failure --event-handlers console_direct+ \
	  --pytest-args -q -p no:cacheprovider -n 2 --dist loadfile

# the fast loop while developing: the unit tests (no ROS process, no long study), about 20 s on 2 cores
check: venv
	$(BIN)/python -m pytest -q -p no:cacheprovider -n 2 -m unit test

lint: venv
	$(BIN)/ruff check hydraulic_loading test bench
	$(BIN)/mypy hydraulic_loading/core hydraulic_loading/hardware hydraulic_loading/realtime --ignore-missing-imports

bench: venv
	$(BIN)/python bench/offline_speed.py

clean:
	rm -rf build install log
