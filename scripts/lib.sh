# Shared by scripts/play, scripts/test and scripts/bench: install what is missing, then build.
# Sourced, not run. Build directory: $CRUMPLE_BUILD_DIR (default build/ in the repository).

CRUMPLE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CRUMPLE_BUILD_DIR="${CRUMPLE_BUILD_DIR:-$CRUMPLE_ROOT/build}"

# Debian 12 package names; the build needs all of them, the GL tests need xvfb/xauth/mesa.
CRUMPLE_PACKAGES=(
  build-essential cmake pkg-config
  libogre-1.12-dev libode-dev libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libglfw3-dev
  libenet-dev zlib1g-dev libmeshoptimizer-dev
  libgtest-dev libbenchmark-dev libopenal-dev
  xvfb xauth libgl1-mesa-dri fonts-dejavu-core gnuplot-nox
)

crumple_install_deps() {
  local missing=()
  local pkg
  for pkg in "${CRUMPLE_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "crumple: installing ${missing[*]}" >&2
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "crumple: need root or sudo to install: ${missing[*]}" >&2; return 1; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq >/dev/null &&
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# Optimisation of the sanitizer builds (scripts/sanitize, scripts/tsan): see scripts/sanitize.
CRUMPLE_SANITIZER_OPT_FLAGS="-O1 -g1 -DNDEBUG"

crumple_build() {
  local jobs log
  jobs="$(nproc 2>/dev/null || echo 2)"
  log="$CRUMPLE_BUILD_DIR/build.log"
  mkdir -p "$CRUMPLE_BUILD_DIR"
  if [ ! -f "$CRUMPLE_BUILD_DIR/CMakeCache.txt" ]; then
    cmake -S "$CRUMPLE_ROOT" -B "$CRUMPLE_BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >"$log" 2>&1 ||
      { tail -n 40 "$log" >&2; echo "crumple: configure failed, see $log" >&2; return 1; }
  fi
  cmake --build "$CRUMPLE_BUILD_DIR" -j "$jobs" >"$log" 2>&1 ||
    { grep -E -A5 'error|Error' "$log" | head -n 60 >&2; echo "crumple: build failed, see $log" >&2; return 1; }
  grep -E 'warning:' "$log" >&2 || true
}

# The Khronos glTF validator for the gltf_validator test, from npm into the build tree (git-ignored).
# Optional: without node/npm or a network the test is skipped and car_model_tests still check the
# validator's core rules.
CRUMPLE_GLTF_VALIDATOR="gltf-validator@2.0.0-dev.3.10"
crumple_install_gltf_validator() {
  local dir="$CRUMPLE_BUILD_DIR/gltf-validator"
  [ -f "$dir/node_modules/gltf-validator/package.json" ] && return 0
  command -v npm >/dev/null || return 0
  mkdir -p "$dir"
  timeout 120 npm install --prefix "$dir" --no-audit --no-fund --silent "$CRUMPLE_GLTF_VALIDATOR" >"$dir/npm.log" 2>&1 ||
    echo "crumple: could not install $CRUMPLE_GLTF_VALIDATOR (see $dir/npm.log); the gltf_validator test will be skipped" >&2
}

# Runs "$@" under a virtual X display when there is no display. -noreset: by default the server
# resets when its last client leaves, and a test that connects during the reset (ctest runs two at
# once) fails with "Failed to open display" (it happened once in CI).
crumple_with_display() {
  if [ -n "${DISPLAY:-}" ]; then
    "$@"
  else
    xvfb-run -a -s "-screen 0 1280x720x24 -noreset" "$@"
  fi
}
