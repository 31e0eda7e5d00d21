# The compendium's pipeline. Every target builds the virtual environment from
# the pinned environment.txt first (and again whenever that file changes).
SHELL := /bin/bash
.DEFAULT_GOAL := help

PYTHON3  ?= python3
VENV     := .venv
BIN      := $(VENV)/bin
STAMP    := $(VENV)/.installed
BUILD    := build
# extra papermill arguments for make figures, e.g. PARAMS="-p t_end 60"
PARAMS   ?=
# single-threaded BLAS: identical sums from run to run, no oversubscription under make -j
export OMP_NUM_THREADS := 1
export OPENBLAS_NUM_THREADS := 1
export PYDEVD_DISABLE_FILE_VALIDATION := 1

NOTEBOOKS := $(sort $(wildcard notebooks/[0-9]*.ipynb))
NAMES     := $(basename $(notdir $(NOTEBOOKS)))
EXECUTED  := $(NAMES:%=$(BUILD)/executed/%.ipynb)
PACKAGE   := $(wildcard backpack/*.py backpack/*/*.py backpack/*/*/*.py)

.PHONY: help env data figures front-page notebooks test unit nbval nbval-pass lab bench bench-full clean freeze browser-test \
	binder-test html site-test

help:
	@echo "Quick start: make figures (about 5 min from nothing), make test (about 7 min from nothing on 2 cores), make html"
	@echo ""
	@echo "make env        build .venv/ from the exact pins of environment.txt (done by every target)"
	@echo "make data       download and verify the measured trunk recording (once; then offline)"
	@echo "make figures    rebuild every figure in figures/ (runs the notebooks headless; PARAMS=\"-p name value\""
	@echo "                reruns only the notebooks that declare the name; figures/ changes only if all succeed)"
	@echo "make test       unit tests; nbval and the figure test under two numerical environments (every core)"
	@echo "make unit       the unit tests alone (part of make test)"
	@echo "make nbval      nbval and the figure test alone (part of make test): only the notebooks that"
	@echo "                changed, or whose package, pins or checks did, since they last passed"
	@echo "make browser-test  the explorer notebook in JupyterLab, in headless Chromium"
	@echo "make binder-test   the Binder (repo2docker) build: its Dockerfile and its install step"
	@echo "make html       the site: the committed notebooks and docs/ as web pages in build/html/ (works offline)"
	@echo "make site-test  that site in headless Chromium with the network blocked"
	@echo "make bench      the fast paths timed against their comparisons, and the identification's coverage"
	@echo "                checks and speed (a few minutes; CI runs it)"
	@echo "make bench-full make bench's fast paths with the pipeline and first-run cases, and the"
	@echo "                identification against ground truth over its whole grid (100 seeds a cell)"
	@echo "make notebooks  re-execute the committed notebooks in place (refresh their outputs), then make front-page"
	@echo "make front-page rewrite the README's and the landing page's generated sections (what it found, parameters)"
	@echo "make lab        open JupyterLab on notebooks/"
	@echo "make freeze     re-pin environment.txt from the newest versions of the direct requirements"
	@echo "make clean      remove build/ and the virtual environment"

env: $(STAMP)

# the measured trunk (GaitPy's demo recording): downloaded once, sha256-checked (backpack/inputs/datasets.py)
DATA := $(BUILD)/data/gaitpy_demo_data.csv
data: $(DATA)
$(DATA): | $(STAMP)
	$(BIN)/python -c 'import sys; from backpack.inputs.datasets import main; sys.exit(main(sys.argv[1:]))' fetch $(BUILD)/data

$(STAMP): environment.txt pyproject.toml
	rm -rf $(VENV)
	$(PYTHON3) -m venv $(VENV)
	@# pip only installs uv (pinned in environment.txt), which installs the exact pins several
	@# times faster; --no-deps: the pins are the whole environment, nothing else is resolved
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps $$(grep '^uv==' environment.txt)
	$(BIN)/uv pip install --quiet --python $(BIN)/python --no-deps -r environment.txt
	$(BIN)/uv pip install --quiet --python $(BIN)/python --no-deps --no-build-isolation -e .
	touch $@

# -- figures ---------------------------------------------------------------------
# Each notebook runs through papermill into build/executed/ (its log beside it), writing its files
# into a folder of its own, build/staged/<name>/; only when every notebook has succeeded are the
# staged files copied into figures/ (those whose bytes changed), so that a failed or interrupted run
# leaves figures/ as it was. A notebook reruns when it, the package or its own share of PARAMS
# changed; the notebooks run in parallel, one per core, and each prints one line when it is done.
# (nproc reads OMP_NUM_THREADS, which this Makefile sets to 1 for BLAS: count the cores without it)
JOBS ?= $(shell env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc 2>/dev/null || echo 1)
STAGE  := $(BUILD)/staged
SHARES := $(BUILD)/params

figures: $(STAMP) $(DATA)
ifeq ($(NOTEBOOKS),)
	@echo "no notebooks yet: nothing to build"
else
	@# the names first, so that a misspelt one changes nothing; a notebook whose staged files are gone runs again
	@$(RUN_NOTEBOOK) --shares $(SHARES) $(NOTEBOOKS) $(PARAMS)
	@for name in $(NAMES); do [ -d $(STAGE)/$$name ] || rm -f $(BUILD)/executed/$$name.ipynb; done
	@$(MAKE) --no-print-directory -j$(JOBS) figures-run
	@$(BIN)/python tests/tools/publish_figures.py $(STAGE) figures $(SHARES) $(NAMES)
endif

.PHONY: figures-run
figures-run: $(EXECUTED)
	@:

# papermill runs a notebook with a parameter it does not declare (a typo) on its defaults, so
# every name in PARAMS is first checked against the notebooks' `parameters` cells, before any
# notebook runs; each notebook's own share of PARAMS is then written to $(SHARES)/<name>.json,
# rewritten only when it changes, so that an override reruns only the notebooks that declare it
# (tests/tools/run_notebook.py)
RUN_NOTEBOOK := $(BIN)/python tests/tools/run_notebook.py

$(SHARES)/.checked: FORCE | $(STAMP)
	@$(RUN_NOTEBOOK) --shares $(SHARES) $(NOTEBOOKS) $(PARAMS)
$(NAMES:%=$(SHARES)/%.json): $(SHARES)/.checked ;

$(BUILD)/executed/%.ipynb: notebooks/%.ipynb $(PACKAGE) $(STAMP) $(SHARES)/%.json | $(DATA)
	@mkdir -p $(BUILD)/executed $(BUILD)/running
	@rm -rf $(STAGE)/$* && mkdir -p $(STAGE)/$*
	@$(RUN_NOTEBOOK) --pipeline $< $(BUILD)/running/$*.ipynb --share $(SHARES)/$*.json \
	  --log $(BUILD)/executed/$*.log --cwd notebooks -p output_dir ../$(STAGE)/$*
	@mv $(BUILD)/running/$*.ipynb $@

.PHONY: FORCE
FORCE:

# -- committed notebook outputs ---------------------------------------------------------
# a refresh changes results, and with them the front page's sentences (make front-page)
notebooks: $(STAMP) $(DATA)
	@mkdir -p $(BUILD)
	@for nb in $(NOTEBOOKS); do \
	  echo "executing $$nb"; \
	  $(BIN)/papermill --no-progress-bar --cwd notebooks $$nb $(BUILD)/refresh.ipynb || exit 1; \
	  $(BIN)/python tests/tools/strip_notebook.py strip $(BUILD)/refresh.ipynb $$nb || exit 1; \
	done
	@$(MAKE) --no-print-directory front-page

# the README's and the landing page's generated sections: what the notebooks found (their sentences'
# numbers read from the committed outputs) and the table of every notebook's parameters
front-page: $(STAMP)
	@$(BIN)/python tests/tools/findings.py --write
	@$(BIN)/python tests/tools/parameters_table.py --write

# -- tests ----------------------------------------------------------------------------
# Both parts use every core (JOBS, as make figures): pytest-xdist runs the unit tests in
# $(JOBS) workers and each nbval pass in $(JOBS) workers, one notebook to a worker.
test: unit nbval

# --dist loadgroup: the tests that share a notebook run (tests/conftest.py's notebook_run) or
# a kernel, or that run make in the repository, carry one xdist_group mark each and so run on
# one worker; --no-loadscope-reorder keeps the order tests/conftest.py gives, the slowest first
unit: $(STAMP) $(DATA)
	$(BIN)/python -m pytest -q -p no:cacheprovider -n $(JOBS) --dist loadgroup --no-loadscope-reorder \
	  --doctest-modules backpack tests --ignore=tests/browser --ignore=tests/binder --ignore=tests/site \
	  --ignore=tests/figures_regression.py

# nbval and the figure regression test run twice: under this machine's own numpy SIMD
# and OpenBLAS kernels (native), and under an emulation of a CPU one generation older
# (older: for example AVX2 and Haswell kernels on an AVX-512 machine; tests/numerical_environments.py).
# Each nbval pass writes the figures into build/figures/, which the figure test then
# compares with figures/: data within each figure's stated tolerance, files byte for byte.
#
# Each notebook has a stamp per environment, build/nbval/<env>/<notebook>.ok, written only when
# nbval and the figure test of the files it writes both passed (tests/tools/pass_stamps.py). A
# pass runs the notebooks whose stamp is older than the notebook, than the committed files it
# writes, or than anything the checks depend on (NBVAL_DEPS), and no other: after a change to
# neither a notebook nor the package nor a check, nbval runs no notebook; from a fresh clone,
# with no stamps, it runs them all.
NUMENV      = $(BIN)/python tests/numerical_environments.py
NUMENVS     := native older
NBVAL       := $(BUILD)/nbval
NBVAL_DEPS  := $(PACKAGE) environment.txt tests/sanitize.cfg tests/figures_regression.py \
	tests/numerical_environments.py tests/tools/pass_stamps.py
# the slowest notebooks start first (the workers keep the given order), so that a pass does
# not end waiting on one of them
NBVAL_FIRST := 08_identification 09_walker_and_pack 07_measured_trunk
NBVAL_ORDER := $(filter $(NAMES),$(NBVAL_FIRST)) $(filter-out $(NBVAL_FIRST),$(NAMES))

nbval: $(STAMP) $(DATA)
ifeq ($(NOTEBOOKS),)
	@echo "no notebooks yet: no notebook checks"
else
	@set -e; for env in $(NUMENVS); do \
	  mkdir -p $(NBVAL)/$$env; rm -f $(NBVAL)/$$env/stale; touch $(NBVAL)/$$env/stale; \
	  $(MAKE) --no-print-directory nbval-pass PASS=$$env; \
	done
endif

# one pass (PASS=native or older): the out-of-date stamps' rule only lists the notebook in
# $(NBVAL)/$(PASS)/stale; the pass then runs nbval over them, and the figure test over their files
PASS_DIR := $(NBVAL)/$(PASS)
$(NAMES:%=$(NBVAL)/native/%.ok): $(NBVAL)/native/%.ok: notebooks/%.ipynb $(NBVAL_DEPS)
	@mkdir -p $(@D) && echo $* >> $(@D)/stale
$(NAMES:%=$(NBVAL)/older/%.ok): $(NBVAL)/older/%.ok: notebooks/%.ipynb $(NBVAL_DEPS)
	@mkdir -p $(@D) && echo $* >> $(@D)/stale

# a notebook's stamps also depend on the committed files it writes (read from its code), so that
# a changed figure is checked again with its notebook's run, and no other notebook runs for it
ifneq ($(filter nbval-pass,$(MAKECMDGOALS)),)
-include $(NBVAL)/figures.mk
endif
$(NBVAL)/figures.mk: $(NOTEBOOKS) tests/tools/figure_dependencies.py tests/tools/site_sources.py | $(STAMP)
	@mkdir -p $(@D)
	@$(BIN)/python tests/tools/figure_dependencies.py $(NUMENVS:%=$(NBVAL)/%) > $@.tmp && mv $@.tmp $@

nbval-pass: $(if $(filter $(PASS),$(NUMENVS)),$(NAMES:%=$(PASS_DIR)/%.ok)) | $(STAMP) $(DATA)
	@case " $(NUMENVS) " in *" $(PASS) "*) ;; *) echo "make nbval-pass needs PASS= one of: $(NUMENVS)" >&2; exit 2;; esac; \
	stale="$$(cat $(PASS_DIR)/stale)"; \
	assign="$$(if [ "$(PASS)" = older ]; then $(NUMENV) alternative; fi)"; \
	echo "== numerical environment $(PASS): $${assign:-defaults}: $$(env $$assign $(NUMENV) describe)"; \
	if [ -z "$$stale" ]; then echo "no notebook runs: each one's stamp is newer than it and than what its checks depend on"; \
	  exit 0; fi; \
	run=""; for nb in $(NBVAL_ORDER); do case " $$(echo $$stale) " in *" $$nb "*) run="$$run $$nb.ipynb";; esac; done; \
	rm -rf $(BUILD)/figures; mkdir -p $(BUILD)/figures; status=0; \
	(cd notebooks && env $$assign PYTHONPATH=../tests/tools ../$(BIN)/python -m pytest -q -p no:cacheprovider \
	  -p pass_stamps --stamps ../$(PASS_DIR) -n $(JOBS) --dist loadfile --no-loadscope-reorder \
	  --nbval --nbval-sanitize-with ../tests/sanitize.cfg $$run) || status=1; \
	env $$assign PYTHONPATH=tests/tools $(BIN)/python -m pytest -q -p no:cacheprovider -p pass_stamps \
	  --stamps $(PASS_DIR) tests/figures_regression.py --figures-dir $(BUILD)/figures \
	  $$(for nb in $$stale; do echo "--notebook $$nb"; done) || status=1; \
	exit $$status

# saved through tests/tools/lab_config.py: a notebook opened and run here is written as make notebooks
# writes it, so that opening and running a committed notebook leaves git status clean
lab: $(STAMP) $(DATA)
	$(BIN)/jupyter lab --notebook-dir=notebooks --config=tests/tools/lab_config.py

clean:
	rm -rf $(BUILD) $(VENV) .pytest_cache backpack.egg-info

# re-pin: install the newest versions of the direct requirements and record everything
freeze:
	rm -rf $(BUILD)/freeze && $(PYTHON3) -m venv $(BUILD)/freeze
	$(BUILD)/freeze/bin/pip install --quiet numpy scipy matplotlib jupyterlab ipykernel papermill nbval pytest pytest-xdist ipywidgets ipympl playwright \
	  jupyter-server-mathjax uv sphinx myst-nb sphinx-book-theme
	(echo "# Exact pins of everything installed into .venv (pip freeze of a working environment)."; \
	 echo "# Regenerate with: make freeze"; \
	 $(BUILD)/freeze/bin/python -c 'import sys; print("# frozen with Python %d.%d" % sys.version_info[:2])'; \
	 $(BUILD)/freeze/bin/pip freeze --all | grep -v -e '^pip==' -e '^setuptools==' ; echo setuptools==80.9.0) > environment.txt

# -- benchmark ----------------------------------------------------------------------------
# make bench (a few minutes; CI runs it after make test): the fast paths against their
# comparisons, timed side by side on this machine, each checked against an independent answer;
# then the identification's coverage, error-case and false-alarm checks (fixed seeds; exit status 1 if one
# fails) and the time of one identification; then the design search against one design at a time.
# make bench-full adds the pipeline and first-run cases (they run
# every notebook; the second builds two environments) and the identification's whole grid
# against ground truth, 100 seeds a cell (over an hour on 2 cores).
# the three reports also go into docs/benchmarks.md (tests/tools/bench_page.py)
BENCH_REPORTS := $(BUILD)/bench/fast_paths.txt $(BUILD)/bench/identify_checks.txt $(BUILD)/bench/design_search.txt
bench: $(STAMP) $(DATA)
	@mkdir -p $(BUILD)/bench
	@rm -f $(BENCH_REPORTS)
	set -o pipefail; $(BIN)/python tests/benchmark.py --skip-pipeline | tee $(BUILD)/bench/fast_paths.txt
	set -o pipefail; $(BIN)/python tests/benchmark_identify.py --checks | tee $(BUILD)/bench/identify_checks.txt
	set -o pipefail; $(BIN)/python tests/benchmark_design.py | tee $(BUILD)/bench/design_search.txt
	$(BIN)/python tests/tools/bench_page.py docs/benchmarks.md $(BENCH_REPORTS)

bench-full: $(STAMP) $(DATA)
	$(BIN)/python tests/benchmark.py
	$(BIN)/python tests/benchmark_identify.py

# -- browser test ---------------------------------------------------------------------------
# the explorer notebook in JupyterLab, driven in headless Chromium (Debian's /usr/bin/chromium);
# everything it writes stays in build/browser/, screenshots included
browser-test: $(STAMP)
	$(BIN)/python -m pytest -q -p no:cacheprovider tests/browser

# -- Binder ------------------------------------------------------------------------------------
# the Dockerfile repo2docker would build (repo2docker in a throwaway venv under build/binder/)
# and .binder/postBuild run on a fresh environment; needs the package index
binder-test: $(STAMP)
	$(BIN)/python -m pytest -q -p no:cacheprovider tests/binder

# -- static site ---------------------------------------------------------------------------------
# Sphinx with myst-nb: the committed notebooks (never executed) with their cells tagged by the rules
# of tests/tools/site_sources.py, the pages of docs/, the figures and a bundled MathJax, in build/html/;
# site-test opens it in headless Chromium with every request off the machine blocked
SITE_SRC := $(BUILD)/site-src

html: $(STAMP)
	rm -rf $(BUILD)/html $(SITE_SRC) $(BUILD)/site-doctrees
	$(BIN)/python tests/tools/site_sources.py $(SITE_SRC)
	$(BIN)/sphinx-build -q -W --keep-going -b html -d $(BUILD)/site-doctrees $(SITE_SRC) $(BUILD)/html
	@echo "open $(BUILD)/html/index.html"

site-test: html
	$(BIN)/python -m pytest -q -p no:cacheprovider tests/site
