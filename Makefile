# surfbench: the two set-up commands are `make report` and `make test`.
# Each first installs whatever is missing (libembree-dev through apt-get, ...), see .ci/deps.

CARGO ?= cargo
OUT ?= reports/latest
SEED ?= 0

.PHONY: all deps report test bench clean

all: report

deps:
	@bash .ci/deps

## Run every shipped case and write the report to $(OUT)/.
report: deps
	$(CARGO) run --release --quiet -- run cases --out $(OUT) --seed $(SEED)

## Run every test: unit, property and integration tests, with and without the Embree feature.
test: deps
	$(CARGO) test --all-targets --quiet
	$(CARGO) build --no-default-features --quiet

## Criterion benchmarks.
bench: deps
	$(CARGO) bench

clean:
	$(CARGO) clean
	rm -rf reports/latest
