# The two commands of the README: `make demo` and `make test`.
# Both install the missing Debian packages (as root, as CI runs), configure into build/, build and run.

BUILD   := build
JOBS    := $(shell nproc)
PACKAGES := cmake g++ make pkg-config libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libpng-dev \
            libtinygltf-dev libceres-dev libtbb-dev libgtest-dev libbenchmark-dev \
            libcli11-dev nlohmann-json3-dev libfmt-dev python3-matplotlib fonts-dejavu-core clang-format \
            chromium
# the farm's test runs a one-node Slurm cluster on loopback (tests/test_farm_cluster.cpp)
PACKAGES += slurm-wlm munge

# The tests' own tools: Node and npm (Debian's, unless a node is already there: a NodeSource
# nodejs conflicts with Debian's npm package), and the Khronos glTF-Validator from the npm
# registry into tools/gltf_validator/node_modules (ignored by git; pinned by its package-lock.json).
TEST_PACKAGES := nodejs npm

.PHONY: demo test build configure deps test-deps bench bench-deps format-check mutants clean test-sanitize fuzz

# The main job: the study of the default scene (the ground truth in two halves, every approximation
# that applies, the error taken apart, the cheapest within budget) into out/demo/. The ground truth
# is cached (~/.cache/iblab/study): a second `make demo` only redoes the approximations.
DEMO_SIZE := --width 240 --height 180
demo: build
	$(BUILD)/iblab study scenes/default.json $(DEMO_SIZE) --reference-time 90 --direct-spp 16 -o out/demo

# The tests in parallel, one per core (tests/CMakeLists.txt runs the few that need the machine
# alone). Only what they run is built (iblab and the test program), not the benchmarks.
test: configure format-check test-deps
	cmake --build $(BUILD) -j $(JOBS) --target iblab iblab_tests
	cd $(BUILD) && ctest --output-on-failure --timeout 600 -j $(JOBS)

# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/),
# stopping at the first report; run by .ci/run after `make test`. Leak checking is off. The options
# hold for the build too (test discovery runs the sanitized test binary) and reach every iblab the
# tests start. A report exits 1; tests/test_bad_inputs.cpp also looks for one in every stderr.
SANITIZE := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
SANITIZE_ENV := ASAN_OPTIONS=halt_on_error=1:detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
test-sanitize: deps test-deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$(SANITIZE)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE)"
	$(SANITIZE_ENV) cmake --build build-asan -j $(JOBS) --target iblab iblab_tests
	cd build-asan && $(SANITIZE_ENV) ctest --output-on-failure --timeout 3000 -j $(JOBS)

# libFuzzer targets for the scene card, the glTF loader and the environment-map loader, built with
# clang (build-fuzz/), each run FUZZ_SECONDS from the seeds of tests/bad/ and scenes/; new inputs
# go to build-fuzz/corpus/. A crash stops it (its input is left as crash-*: copy it into tests/bad/).
# A longer run by hand, a million inputs each: make fuzz FUZZ_LENGTH=-runs=1000000
FUZZ_PACKAGES := clang-14 libclang-rt-14-dev
FUZZERS := fuzz_scene_card fuzz_gltf fuzz_envmap
FUZZ_SECONDS := 20
FUZZ_LENGTH = -max_total_time=$(FUZZ_SECONDS)
FUZZ_FLAGS := -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
fuzz: deps
	@$(MAKE) --no-print-directory deps PACKAGES="$(FUZZ_PACKAGES)"
	cmake -S . -B build-fuzz -DIBLAB_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCMAKE_CXX_FLAGS="$(FUZZ_FLAGS)"
	cmake --build build-fuzz -j $(JOBS) --target $(FUZZERS)
	for f in $(FUZZERS); do mkdir -p build-fuzz/corpus/$$f && \
	  ASAN_OPTIONS=detect_leaks=0 build-fuzz/fuzz/$$f $(FUZZ_LENGTH) -detect_leaks=0 -max_len=65536 \
	    -timeout=10 -artifact_prefix=build-fuzz/ build-fuzz/corpus/$$f tests/bad scenes || exit 1; done

test-deps: deps
	@if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then \
	  echo "installing:" $(TEST_PACKAGES); \
	  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(TEST_PACKAGES); \
	fi
	@if [ ! -f tools/gltf_validator/node_modules/gltf-validator/package.json ]; then \
	  cd tools/gltf_validator && npm install --no-audit --no-fund --loglevel=error; \
	fi

# Deliberate bugs, one at a time in a scratch copy of the tree, each rebuilt and tested: caught or
# missed (tools/mutants.py). By hand before closing an issue that touches shading or metrics; not in CI.
mutants: build test-deps
	/usr/bin/python3 tools/mutants.py

# The code keeps the checked-in .clang-format.
format-check: deps
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.h' 2>/dev/null || find core scene renderer approx compare fit farm sweep study cli tests bench fuzz -name '*.cpp' -o -name '*.h')

bench: build bench-deps
	$(BUILD)/bench_render
	$(BUILD)/bench_ao_bake
	$(BUILD)/bench_precompute
	$(BUILD)/bench_convergence
	$(BUILD)/bench_cycles

# bench_cycles' Blender (Cycles): for `make bench` only, not make test or demo. Optional: if it
# cannot be installed, bench_cycles says so and the other benchmarks still run.
BENCH_PACKAGES := blender
bench-deps:
	-@$(MAKE) --no-print-directory deps PACKAGES="$(BENCH_PACKAGES)"

build: configure
	cmake --build $(BUILD) -j $(JOBS)

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

# Install only what is missing, after an apt-get update.
deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $$missing; \
	fi

clean:
	rm -rf $(BUILD)
