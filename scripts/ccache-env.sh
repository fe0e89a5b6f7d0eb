# Sourced by the build scripts: a compiler cache when ccache is installed
# (setup.sh installs it). Paths are hashed relative to the clone
# (CCACHE_BASEDIR), so a fresh clone of unchanged sources compiles as cache
# hits; a cold cache costs a few percent. CCACHE_DISABLE=1 turns it off.
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
  export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-10G}"
fi
