# tissueq — the two commands a user needs:
#   make demo   install what is missing, build, run the main job
#   make test   install what is missing, build, run every test (HIL included)
# Other targets: deps, build, tsan, asan, install (PREFIX=/usr/local), format, clean.

BUILD      ?= build
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_ARGS ?=

# The exact Debian 12 packages the project needs to build, test and run.
DEB_PACKAGES := \
  build-essential cmake ninja-build pkg-config git clang libclang-rt-14-dev clang-format \
  libgtest-dev libgmock-dev libbenchmark-dev \
  libeigen3-dev libopencv-dev libpng-dev libosmesa6-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libinih-dev \
  can-utils rt-tests iproute2 qemu-system-x86 busybox-static cpio kmod \
  slurmctld slurmd slurm-client munge libboost-math-dev

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

# ccache, when it is installed, caches every compile (the main, tsan and asan
# trees): a clean clone then rebuilds from the cache. CMake reads these at a
# tree's first configure; paths are made relative to the checkout so that two
# clones share hits.
ifneq ($(shell command -v ccache 2>/dev/null),)
export CMAKE_CXX_COMPILER_LAUNCHER ?= ccache
export CMAKE_C_COMPILER_LAUNCHER ?= ccache
export CCACHE_BASEDIR ?= $(CURDIR)
endif

.PHONY: all deps build demo test tsan asan install format clean

all: build

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
	  done); \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	echo "deps: installing:" $$missing; \
	if [ -n "$(SUDO)" ] && ! command -v sudo >/dev/null; then \
	  echo "deps: not root and no sudo; run: apt-get update && apt-get install -y" $$missing >&2; exit 1; fi; \
	( $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing ) \
	|| { echo "deps: could not install; run: sudo apt-get update && sudo apt-get install -y" $$missing >&2; exit 1; }
	@# The HIL VM: kernel + busybox fetched by apt-get download into a user cache.
	@bash tests/hil/run-in-vm.sh --prepare

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DTISSUEQ_WERROR=ON $(CMAKE_ARGS)

build: deps $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@bash scripts/demo.sh $(BUILD)

# The lock-free primitives and the render thread under ThreadSanitizer first
# (tsan), the unit and integration labels under ASan+UBSan (asan, which also builds the fuzz
# targets), then every ctest label of the main build: unit, integration, hil
# (qemu VM), fuzz. No test is run twice: the HIL cases are sized for the VM's
# measured stalls and bound their stops in SYNCs (docs/hal_can_faults.md "No
# reruns").
test: build tsan asan
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

tsan: deps
	cmake --preset tsan >/dev/null
	cmake --build --preset tsan -j $(JOBS) --target test_rt_primitives test_sim_render_thread
	ctest --preset tsan -R 'test_rt_primitives|test_sim_render_thread'

# make test runs asan after tsan: ASan + UBSan (clang, preset asan,
# build-asan/), the whole tree, then its unit and integration labels, with
# LeakSanitizer's one suppression, Mesa's own leak (tests/sanitizers/lsan.supp,
# checked both ways by two tests); the same tree holds the libFuzzer targets
# the fuzz label runs (docs/robustness.md "Sanitizers and fuzzers").
# Left out: the three checks that build an outside project against the
# installed libraries (instrumented here, the outside project is not: they
# test packaging, which the main build's run covers).
ASAN_SKIP := package_find_package|example_echo_arm|systemd_unit_verify
asan: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -L 'unit|integration' -E '$(ASAN_SKIP)' -j $(JOBS)

# Libraries, headers, binaries and the CMake package (find_package(tissueq)).
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

format:
	find rt hal control learning sim vision firmware_if system apps examples tests -name '*.[ch]pp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) build-*
