# penumbra: top-level wrapper. `make` installs missing Debian packages, configures and builds into build/.
# `make demo` runs the main job on the built-in scene; `make test` runs every test.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
DEB_PACKAGES := cmake g++ make libcgal-dev libgmp-dev libmpfr-dev libboost-dev libpng-dev \
                nlohmann-json3-dev libgtest-dev ccache libmpfi-dev libopenexr-dev

.PHONY: all deps configure build demo test bench plots experiments figures clean test-sanitize fuzz fuzz-build fuzz-regressions deps-fuzz

all: build

deps:
	@bash tools/install-deps.sh $(DEB_PACKAGES)
	@python3 -c "import nanobind" 2>/dev/null || python3 -m pip install -q --break-system-packages nanobind 2>/dev/null || \
	  python3 -m pip install -q nanobind || echo "penumbra: nanobind not installed: the Python module will not be built"
	@python3 -c "import numpy" 2>/dev/null || python3 -m pip install -q --break-system-packages numpy 2>/dev/null || \
	  python3 -m pip install -q numpy || echo "penumbra: numpy not installed: Scene.irradiance_image will not work"
	@python3 -c "import mitsuba, scipy, PIL, matplotlib" 2>/dev/null || \
	  python3 -m pip install -q --break-system-packages -r python/mitsuba/requirements.txt 2>/dev/null || \
	  python3 -m pip install -q -r python/mitsuba/requirements.txt || \
	  echo "penumbra: mitsuba not installed: the Mitsuba cross-checks (tests/python/test_mitsuba_irradiance.py) will be skipped"

$(BUILD)/CMakeCache.txt: CMakeLists.txt | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/penumbra demo --out demo-output

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	bash bench/classify_sweep.sh $(BUILD)
	bash bench/skeleton_sweep.sh $(BUILD)
	bash bench/shadows_sweep.sh $(BUILD)

# Figures of docs/benchmarks.md from its CSV (matplotlib; python/requirements.txt).
plots:
	python3 -m pip install -q --break-system-packages -r python/requirements.txt || python3 -m pip install -q -r python/requirements.txt
	python3 python/plot_benchmarks.py docs/benchmarks.md --out docs/figures --commits 8b39fbc,270f8d2,afc3f4d,1465d18

# The paper's experiments (docs/experiments.md): gain1, gain2, gain3 on the three random scene
# families, k = 10, 30, 50, p = 4 ... MAX_P (ten cube scenes and one of each other family per
# (k, p)), run by the Dask sweep runner python/sweep.py on every core (docs/experiments.md,
# "Running sweeps (Dask)"). Its table $(EXPERIMENTS_DIR)/paper-runs.csv is resumed: tasks with a
# row are not rerun (a larger MAX_P runs only the new p; SWEEP_ARGS=--fresh starts over, e.g.
# after a change of the library; SWEEP_ARGS=--retry-failed reruns the failed tasks). Exported to
# $(EXPERIMENTS_DIR)/paper-skeleton.csv and paper-shadows.csv (bench/paper_sweep.sh's formats),
# the figure into $(EXPERIMENTS_FIGURES)/paper_gains.png, the table of means into gains.md.
MAX_P ?= 16
EXPERIMENTS_DIR ?= docs/experiments
EXPERIMENTS_FIGURES ?= docs/figures
SWEEP_ARGS ?=
# The paper's Figures 4 and 5 composed as in the paper (python/paper_figures.py; needs Mitsuba 3:
# make deps installs it): docs/figures/figure4.{png,pdf,txt}, figure5.{png,pdf,txt}.
figures: build
	python3 python/paper_figures.py --penumbra $(BUILD)/penumbra --out docs/figures --work $(BUILD)/paper-figures

experiments: build
	python3 -m pip install -q --break-system-packages -r python/requirements.txt || python3 -m pip install -q -r python/requirements.txt
	mkdir -p $(EXPERIMENTS_DIR) $(EXPERIMENTS_FIGURES)
	python3 python/sweep.py --penumbra $(BUILD)/penumbra --families cube:1-10 slices:1 cone:1 --k 10 30 50 \
	  --max-p $(MAX_P) --measurements classical shadows --out $(EXPERIMENTS_DIR)/paper-runs.csv \
	  --export $(EXPERIMENTS_DIR)/paper $(SWEEP_ARGS)
	python3 python/plot_experiments.py $(EXPERIMENTS_DIR)/paper-skeleton.csv $(EXPERIMENTS_DIR)/paper-shadows.csv \
	  --out $(EXPERIMENTS_FIGURES) --table $(EXPERIMENTS_DIR)/gains.md

# ccache keys without the checkout's absolute path, so that fresh clones (CI) reuse the cache.
export CCACHE_BASEDIR ?= $(CURDIR)
export CCACHE_NOHASHDIR ?= true

# --- Sanitizers (docs/reliability.md) ---
# `make test-sanitize`: the whole suite built with AddressSanitizer + UndefinedBehaviorSanitizer
# (CMake PENUMBRA_SANITIZE, GCC) at -O1 into build-sanitize/, run by ctest. Any ASan report, UB
# finding or leak fails its test. No benchmarks; no Python module (the interpreter is not
# instrumented). Suppressions (tools/lsan.supp, tools/ubsan.supp) hold only findings proven to be
# in third-party code, each with a comment.
SAN_BUILD ?= build-sanitize
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=0 \
           UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=$(CURDIR)/tools/ubsan.supp \
           LSAN_OPTIONS=suppressions=$(CURDIR)/tools/lsan.supp:print_suppressions=0
# Not run under the sanitizers: python_tools (matplotlib pictures; no penumbra code, already run by `make test`).
SAN_EXCLUDE := ^python_tools$$
SAN_TIMEOUT ?= 1500

$(SAN_BUILD)/CMakeCache.txt: CMakeLists.txt | deps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
	  -DPENUMBRA_SANITIZE=ON -DPENUMBRA_BUILD_BENCH=OFF -DPENUMBRA_BUILD_PYTHON=OFF

test-sanitize: deps $(SAN_BUILD)/CMakeCache.txt
	$(SAN_ENV) cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && $(SAN_ENV) ctest --output-on-failure -j $(JOBS) --timeout $(SAN_TIMEOUT) -E '$(SAN_EXCLUDE)'

# --- libFuzzer (docs/reliability.md) ---
# `make fuzz FUZZ_SECONDS=60`: builds tests/fuzz/*_fuzz.cpp with clang (CMake PENUMBRA_BUILD_FUZZ;
# ASan + UBSan) into build-fuzz/ and runs each target for FUZZ_SECONDS on one core, from the seed
# corpus tests/fuzz/corpus/TARGET (new inputs go to build-fuzz/corpus/TARGET, crashes, leaks and
# timeouts to build-fuzz/artifacts/TARGET/). `make fuzz-regressions` reruns tests/fuzz/regressions/.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= scene_fuzz mesh_fuzz number_fuzz points_fuzz
FUZZ_FLAGS ?= -rss_limit_mb=4000 -timeout=20 -print_final_stats=1
FUZZ_ENV := ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

deps-fuzz: deps
	@bash tools/install-deps.sh clang libclang-rt-14-dev

$(FUZZ_BUILD)/CMakeCache.txt: CMakeLists.txt | deps-fuzz
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DPENUMBRA_BUILD_FUZZ=ON \
	  -DPENUMBRA_BUILD_TESTS=OFF -DPENUMBRA_BUILD_BENCH=OFF -DPENUMBRA_BUILD_PYTHON=OFF

fuzz-build: deps-fuzz $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS)

fuzz: fuzz-build
	@st=0; for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t $(FUZZ_BUILD)/artifacts/$$t; \
	  dict=""; [ -f tests/fuzz/$$t.dict ] && dict="-dict=tests/fuzz/$$t.dict"; \
	  echo "penumbra: fuzzing $$t for $(FUZZ_SECONDS) s (log: $(FUZZ_BUILD)/$$t.log)"; \
	  if $(FUZZ_ENV) $(FUZZ_BUILD)/fuzz/$$t $(FUZZ_FLAGS) -max_total_time=$(FUZZ_SECONDS) $$dict \
	       -artifact_prefix=$(FUZZ_BUILD)/artifacts/$$t/ $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t \
	       >$(FUZZ_BUILD)/$$t.log 2>&1; then r=ok; else r=FOUND; st=1; fi; \
	  grep -E '^(#[0-9]+ +DONE|Done [0-9]+ runs|stat::number_of_executed_units|stat::peak_rss_mb|SUMMARY|artifact_prefix=.*Test unit written)' $(FUZZ_BUILD)/$$t.log || true; \
	  echo "penumbra: $$t: $$r"; \
	done; exit $$st

# Each saved reproducer, run once (they crash until their bug is fixed).
fuzz-regressions: fuzz-build
	@st=0; for t in $(FUZZ_TARGETS); do \
	  for f in tests/fuzz/regressions/$$t/*; do [ -f "$$f" ] || continue; [ "$${f##*.}" = md ] && continue; \
	    if $(FUZZ_ENV) $(FUZZ_BUILD)/fuzz/$$t $(FUZZ_FLAGS) "$$f" >/dev/null 2>&1; then echo "ok   $$f"; else echo "FAIL $$f"; st=1; fi; \
	  done; done; exit $$st

clean:
	rm -rf $(BUILD) $(SAN_BUILD) $(FUZZ_BUILD)
