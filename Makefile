# liqdem: build, test and run everything from a clean clone (GNU make).
# `make help` lists the targets and variables.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help
.DELETE_ON_ERROR:

# ---- variables you may set on the command line ------------------------------
PYTHON      ?= $(shell command -v python3.11 2>/dev/null)
SCALE       ?= quick
THREADS     ?= 2
PYTEST_ARGS ?=
BENCH_ARGS  ?=
WORKERS     ?= 2
TEST_WORKERS ?= 2
CAMPAIGN_ARGS ?=
CARRY       ?=

# ---- fixed paths ---------------------------------------------------------------
VENV      := .venv
PY        := $(VENV)/bin/python
ENV_STAMP := $(VENV)/.env-stamp
STAMP     := $(VENV)/.stamp
DATA_DIR   = data/$(SCALE)

# ---- environment for every recipe ---------------------------------------------
export LIQDEM_CACHE ?= $(CURDIR)/.numba_cache
export NUMBA_THREADING_LAYER ?= omp
export MPLBACKEND := Agg
export PYTHONHASHSEED := 0
# Numba's own thread count (NUMBA_NUM_THREADS) governs the DEM kernels; keep the
# OpenMP/BLAS pools used by numpy at one thread so OMP_NUM_THREADS set in the
# caller's shell changes nothing.
export OMP_NUM_THREADS := 1
# Use the kernel spec installed in .venv, never one from the user's home.
export JUPYTER_PREFER_ENV_PATH := 1
export JUPYTER_PLATFORM_DIRS := 1

.PHONY: help venv test data book book-only chapter lab beyond bench clean distclean

help:
	@echo "liqdem make targets"
	@echo ""
	@echo "  make book        run the simulations for SCALE (make data), then build the book"
	@echo "                   into book/_build/html (open book/_build/html/intro.html)"
	@echo "  make test        run the test suite: $(PY) -m pytest -n TEST_WORKERS --dist loadgroup \$$PYTEST_ARGS"
	@echo "  make data        run all simulations: liqdem run all --scale SCALE --out data/SCALE"
	@echo "  make book-only   build the book from the data already in data/SCALE"
	@echo "  make chapter NAME=undrained"
	@echo "                   build one chapter alone from data/SCALE (book/_build/_page/NAME/html/NAME.html)"
	@echo "  make lab         open the chapters in JupyterLab as notebooks (jupytext), to rerun and change cells"
	@echo "  make beyond      run the campaigns of book/campaigns/ (seeds, CSR curve, size, step and rolling"
	@echo "                   checks) and the paper-scale data (data/beyond/paper), all at the committed"
	@echo "                   files' time step (the default Integration.dt_fraction), then rewrite"
	@echo "                   book/data/beyond/*.nc and sliding_check.json (needs yade); days on 2 cores;"
	@echo "                   CARRY=1 keeps the cases done in the committed files (--carry-from)"
	@echo "  make bench       run the benchmarks: bench/run_bench.py \$$BENCH_ARGS, then the step profile"
	@echo "                   bench/profile_step.py (writes bench/results.{md,json}, bench/profile.json)"
	@echo "  make venv        create or refresh .venv from environment.txt (the others do this too)"
	@echo "  make clean       remove book/_build, .numba_cache, .pytest_cache and __pycache__ folders"
	@echo "  make distclean   clean, and also remove .venv and data/"
	@echo ""
	@echo "Variables (current value in brackets):"
	@printf '  %-22s %s\n' \
	  "SCALE [$(SCALE)]" "ci | quick | paper: simulation size for data and book" \
	  "THREADS [$(THREADS)]" "NUMBA_NUM_THREADS for make data / book / book-only" \
	  "PYTEST_ARGS [$(PYTEST_ARGS)]" "extra pytest arguments, e.g. PYTEST_ARGS='-m \"not slow\"'" \
	  "TEST_WORKERS [$(TEST_WORKERS)]" "pytest-xdist worker processes of make test (0: one process, no xdist)" \
	  "BENCH_ARGS [$(BENCH_ARGS)]" "extra arguments for bench/run_bench.py" \
	  "WORKERS [$(WORKERS)]" "dask workers of make beyond's LocalCluster (one thread each)" \
	  "CAMPAIGN_ARGS [$(CAMPAIGN_ARGS)]" "extra liqdem campaign arguments, e.g. --scheduler tcp://HOST:8786" \
	  "CARRY [$(CARRY)]" "1: make beyond's copied campaigns keep the cases done in their committed files (--carry-from)" \
	  "PYTHON" "Python 3.11 that creates .venv [$(PYTHON)]" \
	  "LIQDEM_CACHE" "compiled-kernel cache base, one folder per kernel-source hash [$(LIQDEM_CACHE)]" \
	  "NUMBA_THREADING_LAYER" "numba threading layer [$(NUMBA_THREADING_LAYER)]"

# ---- the virtual environment ---------------------------------------------------
# Recreated from scratch whenever environment.txt changes; the editable liqdem
# install is redone whenever pyproject.toml changes.
$(ENV_STAMP): environment.txt
	@if [ -z "$(PYTHON)" ]; then \
	  echo "error: python3.11 was not found on PATH." >&2; \
	  echo "       Install Python 3.11 (Debian: apt-get install -y python3.11 python3.11-venv)" >&2; \
	  echo "       or name it: make PYTHON=/path/to/python3.11 ..." >&2; \
	  exit 1; \
	fi
	@"$(PYTHON)" -c 'import sys; sys.exit(0 if sys.version_info[:2] == (3, 11) else 1)' || { \
	  echo "error: $(PYTHON) is not Python 3.11." >&2; exit 1; }
	rm -rf $(VENV)
	"$(PYTHON)" -m venv $(VENV)
	$(VENV)/bin/pip install --no-input -r environment.txt
	touch $@

$(STAMP): $(ENV_STAMP) pyproject.toml
	$(VENV)/bin/pip install --no-input --no-deps --no-build-isolation -e .
	touch $@

venv: $(STAMP)

# ---- tests ---------------------------------------------------------------------
# TEST_WORKERS pytest-xdist processes; the tests on the quick data set stay on one of them (group
# quick_data) while the others run the rest. TEST_WORKERS=0 runs everything in this one process.
test: $(STAMP)
	$(PY) -m pytest $(if $(filter-out 0,$(TEST_WORKERS)),-n $(TEST_WORKERS) --dist loadgroup) $(PYTEST_ARGS)

# ---- simulations and book ----------------------------------------------------
data book book-only chapter lab: export NUMBA_NUM_THREADS := $(THREADS)

# --all re-reads every page; execute_notebooks: force (book/_config.yml) re-runs
# every notebook; -W turns each warning, a failing cell included, into a failure.
# The rendered pages are then read as a reader sees them (tests/book: no raw markup, tables that scroll,
# a verdict box on every chapter); a figure without axis labels already fails the build.
define build_book
	LIQDEM_DATA="$(CURDIR)/$(DATA_DIR)" $(VENV)/bin/jupyter-book build --all book -W --keep-going
	LIQDEM_BOOK_HTML="$(CURDIR)/book/_build/html" $(PY) -m pytest -q -p no:cacheprovider tests/book
	@echo "book: file://$(CURDIR)/book/_build/html/intro.html"
endef

data: $(STAMP)
	$(PY) -m liqdem run all --scale $(SCALE) --out $(DATA_DIR)

book: data
	$(build_book)

book-only: $(STAMP)
	$(build_book)

NAME ?=
chapter: $(STAMP)
	@test -n "$(NAME)" -a -f "book/$(NAME).md" || { echo "error: NAME must be a chapter of book/ (e.g. make chapter NAME=undrained)" >&2; exit 2; }
	@# one page alone cannot resolve its links to the other chapters, so -W is off; a failing cell, a cell
	@# that writes to stderr or an error shown in the page still fails the target
	rm -rf book/_build/_page/$(NAME)
	mkdir -p book/_build
	LIQDEM_DATA="$(CURDIR)/$(DATA_DIR)" $(VENV)/bin/jupyter-book build --all book/$(NAME).md --keep-going 2>&1 \
	  | tee book/_build/chapter-$(NAME).log
	@! grep -E "ERROR|Traceback|Executing notebook failed" book/_build/chapter-$(NAME).log
	@! grep -l "Traceback (most recent call last)" book/_build/_page/$(NAME)/html/$(NAME).html
	@echo "chapter: file://$(CURDIR)/book/_build/_page/$(NAME)/html/$(NAME).html"

# JupyterLab on book/: a chapter (MyST Markdown) opens as a notebook through jupytext (right-click,
# Open With, Jupytext Notebook) and saves back to its .md; LIQDEM_DATA points its cells at data/SCALE.
lab: $(STAMP)
	LIQDEM_DATA="$(CURDIR)/$(DATA_DIR)" $(VENV)/bin/jupyter lab --notebook-dir=book

# The "Beyond the paper" chapter reads the compact files in book/data/beyond/ (tracked in git),
# so `make book` does not rerun these campaigns; this target regenerates them.
# The model-form study (book: model chapter) is three campaigns, one per rolling reading, whose combined
# files are copied as they are, plus the preparation checks (rate halving, paper-scale walled samples).
BEYOND_CAMPAIGNS := size_ci robustness csr dt_convergence_size paper_size_default paper_size_default_rate
MODEL_FORM := contact_radius overlap length
# campaigns whose combined file the book reads as it is (rate cap, time step, the calibrated length row);
# a campaign with failed cases exits 1 but still writes its file, which records them
COPIED_CAMPAIGNS := cyclic_rate cyclic_rate_default dt_convergence dt_convergence_uc3 calibrated_length \
  paper_size_phi0 paper_size_rest paper_size_steps paper_size_phi0_paper paper_size_radius_ri_rj \
  paper_size_contact_radius_r_star paper_size_screen_contact_radius_ri_rj paper_size_screen_radius_ri_rj \
  paper_size_screen_contact_radius_r_star paper_size_stage3_contact_radius_ri_rj paper_size_stage3_contact_radius_r_star \
  dt_timed_uc3 dt_timed_cyclic dt_timed_paper rolling_scale_band rolling_scale_map rolling_scale_map_dense \
  rolling_scale_map_weak rolling_scale_map_weak_loose rolling_scale_cyclic_s1 rolling_scale_cyclic_s0p6 \
  rolling_scale_cyclic_s0p4 rolling_scale_cyclic_s0p25 rolling_scale_cyclic_s0p1 rolling_scale_cyclic_s0p05
beyond: $(STAMP)
	for c in $(BEYOND_CAMPAIGNS); do \
	  $(VENV)/bin/liqdem campaign book/campaigns/$$c.yaml --workers $(WORKERS) $(CAMPAIGN_ARGS); done
	for a in $(MODEL_FORM); do \
	  $(VENV)/bin/liqdem campaign book/campaigns/model_form_$$a.yaml --workers $(WORKERS) $(CAMPAIGN_ARGS) && \
	  cp data/beyond/model_form_$$a/model_form_$$a.nc book/data/beyond/model_form_$$a.nc; done
	for c in $(COPIED_CAMPAIGNS); do \
	  $(VENV)/bin/liqdem campaign book/campaigns/$$c.yaml --workers $(WORKERS) $(CAMPAIGN_ARGS) \
	    $(if $(CARRY),--carry-from book/data/beyond/$$c.nc); \
	  cp data/beyond/$$c/$$c.nc book/data/beyond/$$c.nc; done    # failed cases are part of the result
	cp data/beyond/dt_convergence/failures.json book/data/beyond/dt_convergence_failures.json
	$(PY) -m liqdem.studies.preparation_checks --workers $(WORKERS) --rate-seeds 1,2,3 --wall-rate-factors 0.25 --default-seeds 1,2,3 --paper-lever-arms contact_radius,overlap,length --out book/data/beyond/preparation_checks.nc
	NUMBA_NUM_THREADS=$(THREADS) $(PY) -m liqdem run all --scale paper --out data/beyond/paper
	$(PY) -m liqdem.studies.ensemble --campaigns book/campaigns --paper data/beyond/paper --out book/data/beyond
	$(PY) -m liqdem.studies.critical_state data/beyond/rolling_scale_map/cases data/beyond/rolling_scale_map_weak/cases \
	  --out book/data/beyond/critical_state_map.nc
	@command -v yade >/dev/null || { echo "error: sliding_check.json runs the shared case in YADE too: apt-get install yade" >&2; exit 2; }
	$(MAKE) data SCALE=quick
	$(PY) src/liqdem/studies/sliding_check.py --histories data/quick --samples data/quick --out book/data/beyond/sliding_check.json

# ---- benchmarks ----------------------------------------------------------------
bench: $(STAMP)
	$(PY) bench/run_bench.py $(BENCH_ARGS)
	$(PY) bench/profile_step.py bench/packings/pack_13528.txt.gz --output bench/profile.json

# ---- cleaning ------------------------------------------------------------------
clean:
	rm -rf book/_build .numba_cache .pytest_cache
	find . \( -path ./.venv -o -path ./.git -o -path ./data \) -prune \
	  -o -type d -name __pycache__ -print0 | xargs -0 -r rm -rf

distclean: clean
	rm -rf $(VENV) data
