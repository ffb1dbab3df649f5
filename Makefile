# pushplan: the two commands of the quick start are `make demo` and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint typecheck clean browser

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e ".[all,dev]"
	$(BIN)/python -m compileall -q src  # bytecode, as a wheel install leaves it (start-up)
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(BIN)/pushplan reproduce table1 | tee out/table1.txt
	$(BIN)/pushplan reproduce table1 --json --force -o out/table1.json
	$(BIN)/pushplan analyze --alpha-deg 90 --com 39.6,30.2 --finger-n=-28.5,-2.5 --finger-m=29.4,-2.5 \
		--gamma-deg 14.8 --plot out/fig8.png --force
	$(BIN)/pushplan analyze --alpha-deg 90 --com 39.6,30.2 --finger-n=-28.5,-2.5 --finger-m=29.4,-2.5 \
		--gamma-deg 14.8 --json > out/analyze.json
	$(BIN)/pushplan plan examples/parts/paper-alpha90-row5.yaml --tool examples/tools/paper-tool.yaml \
		--pose 200,100,10 --uncertainty 2,2,5 --target-deg 0 --plot out/plan --json --force \
		-o out/plan.json
	$(BIN)/pushplan plan examples/parts/l-bracket.yaml --tool examples/tools/paper-tool.yaml \
		--pose 200,100,10 --uncertainty 1,1,3 --resolution 10,10 | tee out/plan-l-bracket.txt
	$(BIN)/pushplan capture examples/parts/paper-alpha90-row5.yaml --tool examples/tools/paper-tool.yaml \
		--mu-contact 0 --resolution 10,10 --plot out/capture-row5.png --json --force \
		-o out/capture-row5.json
	$(BIN)/pushplan plan examples/parts/trapezoid-plate.yaml --tool examples/tools/round-fingers.json \
		--pose 250,120,15 --uncertainty 2,2,5 --target-deg 0 --path out/path.json --force > /dev/null
	$(BIN)/pushplan report examples/parts/trapezoid-plate.yaml --tool examples/tools/round-fingers.json \
		--pose 250,120,15 --uncertainty 2,2,5 --target-deg 0 -o out/report.html --force
	$(BIN)/pushplan figures --out out/figures --force > /dev/null
	@echo "demo outputs written under out/"

lint: $(STAMP)
	$(BIN)/ruff check .

typecheck: $(STAMP)
	$(BIN)/mypy

# Headless Chromium for the report tests (Debian's packages; CI runs as root on a clean
# machine). Nothing to do when it is installed already.
browser:
	@command -v chromium >/dev/null 2>&1 || { apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver; }

# --dist worksteal: a worker that runs out of tests takes queued ones from the other (the slow
# simulation tests otherwise queue up on one worker while the other idles).
test: $(STAMP) browser lint typecheck
	$(BIN)/python -m pytest -n 2 --dist worksteal -q

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache
