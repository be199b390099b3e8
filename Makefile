# The user's commands. Each target installs the Debian packages it needs
# (scripts/deps.sh), builds in place (build/ and devel/ at the root) and makes
# catkin use the system /usr/bin/python3, which has the ROS Python modules.
#
#   make demo    run the project's main demo (thesis 5.5.3 in the simulator)
#   make test    build and run every test (unit, sanitizer, lint); non-zero on any failure
#   make build   build everything in place
#   make bench   build and run the benchmarks
#   make lint    catkin_lint -W1 over all packages
#   make asan    build and run the unit tests under AddressSanitizer + UBSan (build_asan/)
#   make fuzz    fuzz the mission compiler and the network file reader (FUZZ_SECONDS each, default 60)

SHELL := /bin/bash
ROOT := $(CURDIR)
# The first python3 on PATH may be a pyenv one without the ROS modules.
export PATH := /usr/sbin:/usr/bin:/sbin:/bin:$(PATH)
export PYTHONNOUSERSITE := 1
unexport PYTHONPATH PYTHONHOME PYENV_VERSION

BUILD_TYPE ?= RelWithDebInfo
JOBS ?= $(shell nproc)
CATKIN_ARGS := -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
               -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON
ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
# catkin snapshots the environment (setup_cached.sh, used by run_tests) when it
# first configures, and puts devel's Python directory on PYTHONPATH only if
# it exists then; on a fresh clone it does not yet, and the rostests' Python
# nodes could not import the generated messages. So it is made first.
CATKIN_MAKE := mkdir -p $(ROOT)/devel/lib/python3/dist-packages && catkin_make -C $(ROOT) --source src -j$(JOBS)
# The tests run one at a time: each rostest runs the simulator at real-time
# factor 3 with the executive beside it, which takes this machine's two
# cores; two at once (make -j2 runs them side by side) fall behind simulated
# time and fail on timing.
CATKIN_MAKE_SERIAL := mkdir -p $(ROOT)/devel/lib/python3/dist-packages && catkin_make -C $(ROOT) --source src -j1
PACKAGES := sstar_msgs sstar_core sstar_mission sstar_sim sstar_vision launch_files urdf

.PHONY: all deps build demo test lint bench asan fuzz clean

all: build

# Every Debian package any target needs.
deps:
	@scripts/deps.sh build test bench demo fuzz

build:
	@scripts/deps.sh build
	$(CATKIN_MAKE) $(CATKIN_ARGS)

# Thesis 5.5.3's first mission in the simulator, headless, faster than real
# time; writes into demo_output/ (launch_files/scripts/sstar_demo). The
# runtime-only demo of figure 8 is `rosrun sstar_core sstar_core_demo`.
demo: build
	@scripts/deps.sh demo
	source devel/setup.bash && rosrun sstar_launch sstar_demo -o $(ROOT)/demo_output

# Unit tests (including the ThreadSanitizer stress test), the rostests of the
# nodes and catkin_lint. Everything is built first: the rostests run the nodes,
# which the `tests` target alone does not build.
test:
	@scripts/deps.sh test
	$(MAKE) --no-print-directory lint
	$(CATKIN_MAKE) $(CATKIN_ARGS)
	$(CATKIN_MAKE) $(CATKIN_ARGS) tests
	rm -rf build/test_results
	-$(CATKIN_MAKE_SERIAL) $(CATKIN_ARGS) run_tests
	catkin_test_results --verbose build/test_results
	$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=20

lint:
	@scripts/deps.sh test
	catkin_lint -W1 --strict $(PACKAGES)

bench:
	@scripts/deps.sh bench
	$(CATKIN_MAKE) $(CATKIN_ARGS) sstar_core_bench sstar_mission_bench sstar_sim_bench \
	  sstar_sim_collision_bench sstar_sim_render_bench sstar_vision_bench all \
	  sstar_mission_reflex_bench sstar_mission_reflex_echo
	devel/lib/sstar_core/sstar_core_bench
	devel/lib/sstar_mission/sstar_mission_bench
	devel/lib/sstar_sim/sstar_sim_bench
	devel/lib/sstar_sim/sstar_sim_collision_bench
	devel/lib/sstar_sim/sstar_sim_render_bench
	devel/lib/sstar_vision/sstar_vision_bench
	# The reflex through ROS (its own master, started by roslaunch).
	# roslaunch exits 0 even when the required bench dies: its report is the check.
	. devel/setup.sh && out=$$(roslaunch sstar_launch reflex_bench.launch 2>&1); \
	  sed -n '/^Reflex through/,/missed reflexes/p' <<< "$$out"; \
	  grep -q '^Reflex through' <<< "$$out" || \
	  { echo "the reflex benchmark failed:"; grep -E '^reflex_bench:|has died' <<< "$$out"; exit 1; }
	# The demo mission (thesis 5.5.3, the cameras streaming, real-time factor
	# 3): wall time against simulated time, target wall / simulated <= 0.5.
	@scripts/deps.sh demo
	. devel/setup.sh && rosrun sstar_launch sstar_demo -o $(ROOT)/build/bench_demo | \
	  grep -E '^(outcome|targets analysed|simulated time)'; \
	  echo "demo target: wall / simulated <= 0.50 (at real-time factor 3 the least it can be is 0.33)"

# Every catkin_make call must repeat the devel prefix, or catkin_make falls
# back to devel/ and overwrites the main build's devel space.
ASAN_CATKIN := mkdir -p $(ROOT)/devel_asan/lib/python3/dist-packages && \
  catkin_make -C $(ROOT) --source src --build build_asan -j$(JOBS) \
  -DCATKIN_DEVEL_PREFIX=$(ROOT)/devel_asan -DCMAKE_BUILD_TYPE=Debug \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON -DSSTAR_TSAN_TESTS=OFF \
  "-DCMAKE_CXX_FLAGS=$(ASAN_FLAGS)" "-DCMAKE_EXE_LINKER_FLAGS=$(ASAN_FLAGS)" \
  "-DCMAKE_SHARED_LINKER_FLAGS=$(ASAN_FLAGS)"

asan:
	@scripts/deps.sh test
	$(ASAN_CATKIN)
	$(ASAN_CATKIN) tests
	rm -rf build_asan/test_results
	-UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
	  LSAN_OPTIONS=suppressions=$(ROOT)/scripts/lsan.supp $(ASAN_CATKIN) run_tests
	catkin_test_results --verbose build_asan/test_results

# libFuzzer over the whole mission compiler and over the network file
# reader, with ASan + UBSan (clang); each runs FUZZ_SECONDS.
FUZZ_SECONDS ?= 60
FUZZ_DIR := build_fuzz
FUZZ_SOURCES := $(wildcard sstar_mission/src/compiler/*.cpp) $(wildcard sstar_core/src/*.cpp)
FUZZ_OBJECTS := $(patsubst %.cpp,$(FUZZ_DIR)/obj/%.o,$(FUZZ_SOURCES))
FUZZ_CXX := clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined \
  -fno-sanitize-recover=undefined
$(FUZZ_DIR)/obj/%.o: %.cpp $(wildcard sstar_mission/include/sstar_mission/*.h) $(wildcard sstar_mission/fuzz/*.h) \
    $(wildcard sstar_core/include/sstar_core/*.h) $(wildcard sstar_core/src/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) -Isstar_mission/include -Isstar_core/include -Isstar_core/src \
	  '-DSSTAR_MISSION_DIR="$(ROOT)/sstar_mission"' -c $< -o $@
$(FUZZ_DIR)/%_fuzzer: $(FUZZ_OBJECTS) $(FUZZ_DIR)/obj/sstar_mission/fuzz/%_fuzzer.o
	$(FUZZ_CXX) $^ -lyaml-cpp -pthread -o $@
fuzz:
	@scripts/deps.sh fuzz
	$(MAKE) --no-print-directory -j$(JOBS) $(FUZZ_DIR)/compiler_fuzzer $(FUZZ_DIR)/network_file_fuzzer
	mkdir -p $(FUZZ_DIR)/corpus $(FUZZ_DIR)/network_corpus
	$(FUZZ_DIR)/compiler_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -timeout=10 \
	  -artifact_prefix=$(FUZZ_DIR)/ -print_final_stats=1 $(FUZZ_DIR)/corpus sstar_mission/fuzz/corpus
	$(FUZZ_DIR)/network_file_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -timeout=10 \
	  -artifact_prefix=$(FUZZ_DIR)/ -print_final_stats=1 $(FUZZ_DIR)/network_corpus \
	  sstar_mission/fuzz/network_corpus

clean:
	rm -rf build devel build_asan devel_asan build_fuzz
