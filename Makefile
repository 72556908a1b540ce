# Thin wrapper over CMake presets. Each target installs missing Debian packages first.
PREFIX ?= /usr/local
JOBS   ?= 2
BUILD  ?= build

.PHONY: all deps configure build test test-sanitize demo validate bench install regen-golden clean

all: build

deps:
	@scripts/install-deps

configure: deps
	@test -f $(BUILD)/CMakeCache.txt || cmake --preset default -B $(BUILD)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The suite on the release build (CI runs this: it must stay under 20 minutes from a fresh clone).
test: build
	ctest --test-dir $(BUILD) -L 'unit|golden' --output-on-failure -j$(JOBS)

# The suite again under AddressSanitizer + UBSan (debug preset, build-debug/): a second full build,
# about 15 more minutes on 2 cores, so not part of make test; run it before landing C++ changes.
# The longest physics runs stay out of it (tests/CMakeLists.txt says which and why).
test-sanitize: deps
	@test -f build-debug/CMakeCache.txt || cmake --preset debug
	cmake --build build-debug -j$(JOBS)
	ctest --test-dir build-debug -L 'unit|golden' --output-on-failure -j$(JOBS)

demo: build
	scripts/demo $(BUILD)

# The earlier run's figures are removed first: a case that does not finish leaves none behind
# (scripts/validation-report counts a recorded figure that is missing as failed).
validate: build
	rm -f $(BUILD)/validation/*.json
	ctest --test-dir $(BUILD) -L validate --output-on-failure -V | grep -E '^[0-9]+: ' | sed 's/^[0-9]*: //' || true
	scripts/validation-report $(BUILD)

bench: build
	scripts/bench $(BUILD)

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# Rewrite every golden expectation from the current binaries (review the diff before committing).
regen-golden: build
	FISHKIT_REGENERATE=1 ctest --test-dir $(BUILD) -L golden -j$(JOBS)

clean:
	rm -rf $(BUILD) build-debug
