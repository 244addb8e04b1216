# penumbra: top-level wrapper. `make` installs missing Debian packages, configures and builds into build/.
# `make demo` runs the main job on the built-in scene; `make test` runs every test.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
DEB_PACKAGES := cmake g++ make libcgal-dev libgmp-dev libmpfr-dev libboost-dev libpng-dev \
                nlohmann-json3-dev libgtest-dev ccache libmpfi-dev

.PHONY: all deps configure build demo test bench plots experiments clean

all: build

deps:
	@bash tools/install-deps.sh $(DEB_PACKAGES)
	@python3 -c "import nanobind" 2>/dev/null || python3 -m pip install -q --break-system-packages nanobind 2>/dev/null || \
	  python3 -m pip install -q nanobind || echo "penumbra: nanobind not installed: the Python module will not be built"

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
# (k, p)); CSV into docs/experiments/, the figure into docs/figures/paper_gains.png.
MAX_P ?= 16
experiments: build
	mkdir -p docs/experiments
	bash bench/paper_sweep.sh $(BUILD) $(MAX_P) docs/experiments/paper
	python3 -m pip install -q --break-system-packages -r python/requirements.txt || python3 -m pip install -q -r python/requirements.txt
	python3 python/plot_experiments.py docs/experiments/paper-skeleton.csv docs/experiments/paper-shadows.csv --out docs/figures --table docs/experiments/gains.md

clean:
	rm -rf $(BUILD)
