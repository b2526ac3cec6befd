# Builds the replay example against spacearm's C library:
#   cargo build --release -p spacearm-ffi && make -C examples/c
# (LIBDIR=../../target/debug after a debug build). The shared library is found at run time
# through the rpath.
LIBDIR ?= ../../target/release
CFLAGS ?= -O2 -Wall -Wextra -std=c11

replay: replay.c satellite_7dof.h ../../crates/ffi/include/spacearm.h
	$(CC) $(CFLAGS) -I../../crates/ffi/include replay.c -L$(LIBDIR) -lspacearm_ffi \
		-Wl,-rpath,$(abspath $(LIBDIR)) -o $@

clean:
	rm -f replay
