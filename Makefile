# rollkit — build, reports and CI plumbing.  `make` = `make reports`.
PYTHON ?= python3
VENV = .venv
STAMP = $(VENV)/.installed

.PHONY: all reports test browser bench strip clean distclean

all: reports

$(STAMP): pyproject.toml
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/pip install -e '.[dev]'
	touch $@

reports: $(STAMP)
	$(VENV)/bin/python scripts/build_reports.py --jobs 2

test: $(STAMP) browser
	# two workers on two cores: one BLAS thread each (more threads only oversubscribe the cores)
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 MPLBACKEND=Agg \
		$(VENV)/bin/python -m pytest -q -n 2 --dist loadfile --durations=25

# Headless chromium + chromedriver for tests/test_reports_browser.py: installed with apt-get when
# missing and the machine allows it (root, apt-get present); never fails the run (the test then
# skips, saying why).
browser:
	@if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
		echo "installing chromium and chromium-driver (apt-get) for the browser test ..."; \
		timeout 900 sh -c 'apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
			--no-install-recommends chromium chromium-driver' >/dev/null 2>&1 \
			|| echo "could not install chromium; tests/test_reports_browser.py will skip"; \
	else echo "no chromium and no root apt-get: tests/test_reports_browser.py will skip"; fi

bench: $(STAMP)
	$(VENV)/bin/python benchmarks/run.py

strip: $(STAMP)
	$(if $(wildcard notebooks/*.ipynb),$(VENV)/bin/nbstripout notebooks/*.ipynb,@echo "no notebooks to strip")

clean:
	rm -rf reports/*.html reports/*.ipynb reports.tmp-* benchmarks/results .pytest_cache

distclean: clean
	rm -rf $(VENV)
