# Sourced by scripts/test.sh and scripts/fuzz.sh: sets `launcher` to the CMake flag that compiles
# through ccache (empty without ccache) and the ccache settings that let fresh clones share one
# cache. Expects `root` to be the checkout.
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}" CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
  # Paths below the checkout hash as relative ones, ...
  export CCACHE_BASEDIR="$root"
  # ... and the build folder is left out of the hash of a build with debug information (the
  # sanitizer and fuzz builds), which would otherwise differ in every clone. The price: a cached
  # object's debug information names the folder of the clone that compiled it.
  export CCACHE_NOHASHDIR=1
  # On a miss, take the included files from the compiler's own dependency output instead of
  # running the preprocessor first (preprocessing the Release build's sources takes about 40 s of
  # CPU). Hits then need the same command line, which is why only mpi_cases.cpp differs between
  # the Release and the MPI build.
  export CCACHE_DEPEND=1
fi
