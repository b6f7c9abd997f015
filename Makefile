# brainspec developer entry points. `make demo` and `make test` work on a fresh machine with only
# Python installed: they create .venv when it is missing and install the package with every extra.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
DEMO_OUT ?= workshop-output
# TVB-O's published wheel: its database (models, couplings, experiments) is what tests/io reads
# TVB-O's files from (EUPL: read at test time, never copied into the repository)
TVBO_CACHE := .cache/tvbo
TVBO_WHEEL := $(TVBO_CACHE)/tvbo-0.5.3-py3-none-any.whl

.PHONY: demo test docs lint bench clean tvbo-wheel

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -e ".[all,test,docs]"
	$(BIN)/python -m pip install --no-deps "neurolib==0.6.2" "dpath>=2.1,<3"  # the 'empirical' data; dpath: its HopfModel runs in bench_network_sweep.py
	@echo "brainspec.datasets: the 'hcp' set is derived from the Human Connectome Project; using it"
	@echo "  you accept the HCP's data use terms:"
	@echo "  https://www.humanconnectome.org/study/hcp-young-adult/data-use-terms"
	touch $(STAMP)

# fetched once (skipped when present); a machine without network goes on and those tests skip
$(TVBO_WHEEL): | $(BIN)/python
	@mkdir -p $(TVBO_CACHE)
	-$(BIN)/python -m pip download tvbo==0.5.3 --no-deps -d $(TVBO_CACHE) --quiet \
		|| echo "could not download tvbo==0.5.3: the tests of TVB-O's files will be skipped"

tvbo-wheel: $(TVBO_WHEEL)

demo: $(STAMP) tvbo-wheel
	MPLBACKEND=Agg $(BIN)/python examples/spring_mass_workshop.py --out $(DEMO_OUT)

test: $(STAMP) tvbo-wheel
	MPLBACKEND=Agg $(BIN)/python -m pytest -n 2 -q

# the site, into build/docs/ (open build/docs/index.html); warnings are errors. Pages run their
# code as they are built (BRAINSPEC_DOCS_QUICK unset: the full versions)
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 MPLBACKEND=Agg $(BIN)/mkdocs build --strict --clean

lint: $(STAMP)
	$(BIN)/ruff check src tests examples benchmarks
	$(BIN)/ruff format --check src tests examples benchmarks

bench: $(STAMP)
	for f in benchmarks/bench_*.py; do $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) $(DEMO_OUT) .pytest_cache build/docs
