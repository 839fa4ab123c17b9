# rot_ros: `make demo` runs the main job, `make test` the tests; both install into .venv first.
VENV ?= .venv
PY := $(VENV)/bin/python

.PHONY: install test-tools test test-all lint demo bench clean

install:
	@bash tools/install.sh

# Debian tools of the tests: chromium (report page), Xvfb (PyBullet window)
test-tools:
	@bash tools/install_test_tools.sh

test: install test-tools
	$(PY) -m pytest -q -m "not slow" test

test-all: install test-tools
	$(PY) -m pytest -q test

lint: install
	$(VENV)/bin/ruff check .

demo: install
	$(VENV)/bin/rot optimize scenarios/studies/demo.yaml --out demo_out --quiet
	@echo "demo: summary in demo_out/summary.json, node logs in demo_out/logs"

bench: install
	$(PY) benchmarks/bench_terramech.py --json

clean:
	rm -rf build
