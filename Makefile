# Thin wrapper over CMake.
#   make            build everything (library, c3dtool, tests, benchmarks)
#   make run        build the library and c3dtool only, write
#                   build/example.c3d and show it with c3dtool
#   make test       build everything, run every test (ctest), then list
#                   what was not tested and why
#   make asan       the same in build-asan with AddressSanitizer + UBSan
#   make install    install under PREFIX (default /usr/local); DESTDIR honoured
#   make uninstall  remove what the last make install installed
#   make deb        Debian packages in build/deb/packages (CPack)
#   make fuzz       libFuzzer targets (clang) in build-fuzz, FUZZ_SECONDS each
#   make octave     the MATLAB/GNU Octave binding in build/matlab (mkoctfile)
#   make bench      bench/ programs and c3dtool bench on synth files (one of
#                   >= 1 GB, made and deleted); numbers only, not a test
#   make vs-ezc3d EZC3D_PREFIX=DIR [FILE=F]
#                   c3dtool bench against ezc3d (built by you, installed
#                   in DIR) on a 224 MB file, same run (bench/vs_ezc3d.sh)
#   make viewer     the browser viewer and the JS package in BUILD/viewer
#                   (emscripten, node, npm; see docs/viewer.md)
#
# run and test first check what they need (tools/deps.sh): as root with
# apt-get they install what is missing, otherwise they name the packages
# and go on with what there is.  DEPS=0 skips the check.
#
# CMAKE_FLAGS is passed to the configure step, e.g.
#   make test CMAKE_FLAGS=-DC3D_WERROR=ON
# Giving CMAKE_FLAGS re-runs the configure step on an existing build dir;
# so does an optional dependency (numpy, libmatio, ...) that appeared or
# went away since the last one (tools/configure.sh).
BUILD ?= build
ASAN_BUILD ?= build-asan
CMAKE_FLAGS ?=
BUILD_TYPE ?= RelWithDebInfo
PREFIX ?= /usr/local
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_CC ?= clang
DEPS ?= 1
DEB_BUILD ?= build/deb

.PHONY: all configure run test asan fuzz bench vs-ezc3d install uninstall deb clean deps-run deps-test octave viewer

all: configure
	cmake --build $(BUILD) -j $(JOBS)

configure:
	@sh tools/configure.sh $(BUILD) $(BUILD_TYPE) $(CMAKE_FLAGS)

deps-run deps-test:
	@if [ "$(DEPS)" = 1 ]; then sh tools/deps.sh $(@:deps-%=%); fi

# only what it runs: the library, c3dtool and the example's writer
run: deps-run
	@$(MAKE) --no-print-directory configure
	cmake --build $(BUILD) -j $(JOBS) --target c3dtool mkexample
	$(BUILD)/mkexample $(BUILD)/example.c3d
	$(BUILD)/c3dtool info $(BUILD)/example.c3d
	$(BUILD)/c3dtool points $(BUILD)/example.c3d --frames 1:3
	$(BUILD)/c3dtool analog $(BUILD)/example.c3d | head -6

test: deps-test
	@$(MAKE) --no-print-directory all
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS); status=$$?; \
	  echo "== not tested:"; sh $(CURDIR)/tools/test-summary.sh .; exit $$status

asan:
	$(MAKE) test BUILD=$(ASAN_BUILD) BUILD_TYPE=RelWithDebInfo \
	  CMAKE_FLAGS="$(CMAKE_FLAGS) -DC3D_SANITIZE=address,undefined"

# Every object gets coverage hooks and ASan + UBSan; see fuzz/run.sh.
fuzz:
	@if [ ! -f $(FUZZ_BUILD)/CMakeCache.txt ]; then \
	  cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=$(FUZZ_CC) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	    -DC3D_FUZZ=ON -DC3D_SANITIZE=address,undefined -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link; \
	fi
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target mkseeds fuzz_header fuzz_params fuzz_open fuzz_roundtrip
	sh fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# c3dread.mex, c3dforces.mex, c3dwrite.mex and their help files:
# addpath('$(BUILD)/matlab') in Octave (matlab/build_mex.m for MATLAB).
# Needs mkoctfile (liboctave-dev; make test installs it with the rest).
octave:
	@$(MAKE) --no-print-directory configure
	cmake --build $(BUILD) -j $(JOBS) --target octave

bench: all
	sh bench/run.sh $(BUILD)

# only what it runs: c3dtool and the libc3d side of the value check
vs-ezc3d: configure
	@if [ -z "$(EZC3D_PREFIX)" ]; then echo "make vs-ezc3d: give EZC3D_PREFIX=ezc3d's install prefix" >&2; exit 2; fi
	cmake --build $(BUILD) -j $(JOBS) --target c3dtool vs_ezc3d_sum
	sh bench/vs_ezc3d.sh $(BUILD) $(EZC3D_PREFIX) $(FILE)

# libc3d in WebAssembly, the page (index.html, self-contained) and the npm
# package; c3dtool view of the same BUILD finds the page there
viewer:
	@if [ "$(DEPS)" = 1 ]; then sh tools/deps.sh viewer; fi
	sh viewer/build.sh $(BUILD)/viewer

# install_manifest.txt is rewritten by every cmake --install (the install
# test's too): make install keeps its own copy for make uninstall
install: all
	cmake --install $(BUILD) --prefix $(PREFIX)
	cp $(BUILD)/install_manifest.txt $(BUILD)/installed-files.txt

uninstall:
	@if [ ! -f $(BUILD)/installed-files.txt ]; then \
	  echo "uninstall: no $(BUILD)/installed-files.txt (nothing installed from $(BUILD))" >&2; exit 1; fi
	@while IFS= read -r f || [ -n "$$f" ]; do rm -f "$(DESTDIR)$$f" && echo "removed $(DESTDIR)$$f"; done \
	  < $(BUILD)/installed-files.txt
	@rm -f $(BUILD)/installed-files.txt

# a build of its own for the packages: installed under /usr, no tests
deb:
	@sh tools/configure.sh $(DEB_BUILD) Release -DCMAKE_INSTALL_PREFIX=/usr \
	  -DC3D_BUILD_TESTS=OFF -DC3D_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(DEB_BUILD) -j $(JOBS)
	cd $(DEB_BUILD) && cpack -G DEB
	@ls $(DEB_BUILD)/packages/*.deb

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
