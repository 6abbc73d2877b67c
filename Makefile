# Two entry points (README quick start): `make run` and `make test`. Both set up if needed.
.PHONY: setup run test bench lint
setup:
	@bash scripts/setup.sh
run: setup
	.venv/bin/fflight launch es_nominal
test: setup
	.venv/bin/python -m pytest -q --durations=15 tests
bench: setup
	.venv/bin/fflight bench --duration 120
	.venv/bin/fflight bench --scenario hold_light --duration 300
	.venv/bin/fflight bench --distributed --scenario es_nominal --duration 300
lint: setup
	.venv/bin/ruff check fflight_ros tests
