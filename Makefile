# Set-up is automatic: every target creates its virtual environment and installs the project into it when
# missing: .venv (editable, with the notebooks and test extras) for all but the demo, .venv-demo (the plain
# install, no extra: numpy, sympy, gmpy2, PyYAML, scipy) for the demo.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
DEMO   := .venv-demo
# the demo's install is a copy of the package, not a link: reinstalled whenever a file it ships changes, and run
# with -I (isolated: the current folder, the checkout, is not on the path) so that the copy is what runs
SHIPPED := $(shell find spacedyn robots app -type f \( -name '*.py' -o -name '*.yaml' -o -name '*.ipynb' \) 2>/dev/null)

.PHONY: demo lab app test notebooks screenshots bench clean

demo: $(DEMO)/.installed ## the headless tour: 2R validation, closed forms, real arms, a task's verdict
	$(DEMO)/bin/python -I -m spacedyn.cli.demo

lab: $(STAMP)            ## JupyterLab on the notebooks
	$(BIN)/jupyter lab notebooks/

app: $(STAMP)            ## the arm designer as a standalone app (Voila, no code cells), at http://127.0.0.1:8866
	$(BIN)/spacedyn app --no-browser

# The whole suite, in two parts that share nothing: tests/ here in .venv, then .ci/wheel-check: the built wheel in
# a fresh environment with only the notebooks extra and the test runner, where every notebook runs under nbval.
test: $(STAMP)           ## the whole test suite
	$(BIN)/python -m pytest -n auto --dist loadfile tests
	PYTHON=$(PYTHON) bash .ci/wheel-check

notebooks: $(STAMP)      ## re-execute every notebook in place (after any library change they show)
	$(BIN)/jupyter nbconvert --to notebook --execute --inplace \
		--ExecutePreprocessor.kernel_name=python3 --ExecutePreprocessor.record_timing=False \
		--ExecutePreprocessor.store_widget_state=False \
		notebooks/[0-9]*.ipynb

screenshots: $(STAMP)    ## the designer's picture in notebook 08 (headless Chromium on JupyterLab)
	$(BIN)/python tests/support/browser.py screenshot notebooks/images/designer.png

bench: $(STAMP)          ## speed against Pinocchio and the Robotics Toolbox (ratios, not assertions)
	$(BIN)/pip install -q -e '.[bench]'
	$(BIN)/python benchmarks/bench_dynamics.py
	$(BIN)/python benchmarks/bench_codegen.py
	$(BIN)/python benchmarks/bench_floating.py
	$(BIN)/python benchmarks/bench_designer.py

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[notebooks,test]'
	touch $(STAMP)

# --no-compile: byte-compiling all of sympy, scipy and numpy at install (about 35 s on 2 cores) takes longer than
# compiling, at the demo's first run, only the modules it imports (about 10 s)
$(DEMO)/.installed: pyproject.toml $(SHIPPED)
	$(PYTHON) -m venv $(DEMO)
	$(DEMO)/bin/python -m pip install -q --no-compile .
	touch $@

clean:
	rm -rf $(VENV) $(DEMO) *.egg-info .pytest_cache .hypothesis
	find . -name __pycache__ -prune -exec rm -rf {} +
