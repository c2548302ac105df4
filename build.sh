#!/usr/bin/env bash
# aeroprop build script. Each subcommand installs what it needs when it is missing, so the
# README's commands work on a fresh machine (Debian 12, rustup).
#
#   ./build.sh build   native CLI + wasm module (www/pkg/) + vendored front-end libraries
#   ./build.sh site    the static site in dist/ (tools/site.mjs): content-hashed names,
#                      precompressed .gz/.br copies, preloads; what any static host can serve
#   ./build.sh serve   build and write the site, then serve dist/ as a host would
#                      (tools/serve.mjs) on http://127.0.0.1:${PORT:-8080}
#   ./build.sh test    lint (rustfmt, clippy, eslint), native tests, wasm tests in Node and
#                      headless Chromium, browser end-to-end
#   ./build.sh bench   native criterion benchmarks and the browser timing harness
#   ./build.sh fuzz [TARGET...]   each cargo-fuzz target (fuzz/) for ${FUZZ_SECONDS:-60} s
#                      (nightly + cargo-fuzz, installed if missing); not part of `test`,
#                      which replays the committed corpus only
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)

WASM_BINDGEN_VERSION=0.2.130   # must equal the wasm-bindgen crate pin in crate/Cargo.toml
WASM_TARGET=wasm32-unknown-unknown
PORT=${PORT:-8080}
# -O3 rather than -Oz: as fast as -O4 and 1 % larger than -Oz, which is slower (docs/speed.md,
# "Build profiles").
WASM_OPT_FLAGS=(-O3)
export PATH="$HOME/.cargo/bin:$PATH"

say() { printf '\n== %s\n' "$*"; }

ensure_wasm_target() {
  if ! rustup target list --installed | grep -qx "$WASM_TARGET"; then
    say "installing the Rust target $WASM_TARGET"
    rustup target add "$WASM_TARGET"
  fi
}

ensure_wasm_bindgen() {
  if [ "$(wasm-bindgen --version 2>/dev/null)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
    say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (several minutes, once)"
    # No --locked: its lock file wants a crate version the registry here does not serve.
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
  fi
}

ensure_chromium() {
  if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
    say "installing Debian's chromium and chromium-driver"
    local sudo=""
    [ "$(id -u)" = 0 ] || sudo=sudo
    $sudo apt-get update
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y chromium chromium-driver
  fi
}

ensure_npm_packages() {
  # Reinstall when package.json or the lock file changed since the last install.
  local stamp=node_modules/.aeroprop-installed
  if [ ! -f "$stamp" ] || [ package.json -nt "$stamp" ] || [ package-lock.json -nt "$stamp" ]; then
    say "installing npm packages"
    if [ -f package-lock.json ]; then npm ci --no-audit --no-fund; else npm install --no-audit --no-fund; fi
    touch "$stamp"
  fi
}

build_native() {
  say "building the native CLI"
  cargo build --release -p aeroprop --bin aeroprop
}

build_wasm() {
  ensure_wasm_target
  ensure_wasm_bindgen
  ensure_npm_packages
  say "building the wasm module"
  # The `wasm` profile of Cargo.toml: release code with fat LTO (a smaller module, same speed).
  cargo build --profile wasm -p aeroprop --lib --target "$WASM_TARGET"
  local raw="target/$WASM_TARGET/wasm/aeroprop.wasm" pkg=www/pkg/aeroprop_bg.wasm
  # wasm-bindgen and wasm-opt (half a minute) run when the module cargo linked, the tools or
  # this script are newer than www/pkg, which is replaced only once both have succeeded.
  if [ -f www/pkg/aeroprop.js ] && [ "$pkg" -nt "$raw" ] && [ "$pkg" -nt "$(command -v wasm-bindgen)" ] &&
      [ "$pkg" -nt node_modules/.aeroprop-installed ] && [ "$pkg" -nt build.sh ]; then
    echo "www/pkg is up to date"
  else
    local out=target/www-pkg
    rm -rf "$out"
    wasm-bindgen --target web --no-typescript --out-dir "$out" "$raw"
    # wasm-opt from npm's binaryen: Debian's (version 108) writes modules that fail to load
    # ("WebAssembly.Table.set(): Argument 1 is invalid"). WASM_OPT_FLAGS: see its definition.
    npx --no-install wasm-opt "${WASM_OPT_FLAGS[@]}" "$out/aeroprop_bg.wasm" -o "$out/aeroprop_bg.wasm"
    rm -rf www/pkg
    mv "$out" www/pkg
  fi
  wasm_size_line
  mkdir -p www/vendor
  cp node_modules/uplot/dist/uPlot.esm.js node_modules/uplot/dist/uPlot.min.css www/vendor/
}

# `wasm module size: 1169 KB (444 KB gzip, 338 KB brotli)` for the module in www/pkg (KB =
# 1000 bytes; brotli at quality 11, as tools/site.mjs precompresses it).
wasm_size_line() {
  local wasm=www/pkg/aeroprop_bg.wasm
  printf 'wasm module size: %s KB (%s KB gzip, %s KB brotli)\n' \
    "$(( ($(stat -c %s "$wasm") + 500) / 1000 ))" "$(( ($(gzip -9c "$wasm" | wc -c) + 500) / 1000 ))" \
    "$(node -e "const z = require('zlib'); const b = z.brotliCompressSync(require('fs').readFileSync(process.argv[1]),
      { params: { [z.constants.BROTLI_PARAM_QUALITY]: 11 } }); console.log(Math.round(b.length / 1000))" "$wasm")"
}

# What the module's bytes are (tools/wasm-size.mjs): the linked module through wasm-bindgen and
# wasm-opt again, as build_wasm makes it but keeping the function names (-g), whose code
# section is the shipped module's byte for byte.
wasm_breakdown() {
  local named=target/wasm-names
  rm -rf "$named"
  wasm-bindgen --target web --no-typescript --out-dir "$named" "target/$WASM_TARGET/wasm/aeroprop.wasm"
  npx --no-install wasm-opt "${WASM_OPT_FLAGS[@]}" -g "$named/aeroprop_bg.wasm" -o "$named/aeroprop_bg.wasm"
  node tools/wasm-size.mjs "$named/aeroprop_bg.wasm"
}

cmd_build() {
  build_native
  build_wasm
}

# dist/: the page with every asset under a content-hashed name, precompressed, preloaded.
build_site() {
  say "writing the static site (dist/)"
  node tools/site.mjs "$ROOT/dist"
}

cmd_site() {
  build_wasm
  build_site
}

cmd_serve() {
  cmd_build
  build_site
  say "serving dist/ on http://127.0.0.1:$PORT/"
  echo "open http://127.0.0.1:$PORT/ in a browser (Ctrl-C stops the server)"
  exec node tools/serve.mjs "$ROOT/dist" --port "$PORT"
}

# Starts a static server for the browser tests on the first free port from $1 (another
# checkout's tests may hold one: a server that cannot bind exits at once, and answers from
# somebody else's server must not count), sets TEST_PORT, and stops it when the script exits.
start_test_server() {
  local port
  for port in $(seq "$1" $(($1 + 20))); do
    python3 -c "import socket,sys; socket.socket().bind(('127.0.0.1', int(sys.argv[1])))" "$port" 2>/dev/null || continue
    python3 -m http.server "$port" --bind 127.0.0.1 --directory "$ROOT" >/dev/null 2>&1 &
    SERVER_PID=$!
    trap 'kill $SERVER_PID 2>/dev/null || true' EXIT
    for _ in $(seq 50); do
      kill -0 "$SERVER_PID" 2>/dev/null || break # it could not bind: try the next port
      if python3 -c "import urllib.request,sys; urllib.request.urlopen(sys.argv[1], timeout=1)" "http://127.0.0.1:$port/index.html" 2>/dev/null; then
        TEST_PORT=$port
        return 0
      fi
      sleep 0.1
    done
    kill "$SERVER_PID" 2>/dev/null || true
  done
  echo "no test server could start on ports $1 to $(($1 + 20))" >&2
  return 1
}

# Lint first, so that a style slip fails in seconds rather than after the tests: rustfmt and
# clippy (native, every target, warnings are errors; the components are added when missing),
# then ESLint (eslint.config.js) over the page's modules, the tests and the tools.
lint() {
  local component
  for component in rustfmt clippy; do
    if ! rustup component list --installed | grep -q "^$component-"; then
      say "installing the Rust component $component"
      rustup component add "$component"
    fi
  done
  say "lint: cargo fmt --check, cargo clippy -D warnings, eslint"
  cargo fmt --all --check
  cargo clippy --workspace --all-targets -- -D warnings
  ensure_npm_packages
  npx --no-install eslint www tests tools
}

# The core is compiled five times, once per kind of build that needs it: checked by clippy,
# natively for the tests, in release for the command line, as the page's module (profile
# `wasm`) and for the wasm tests (debug). The fuzz targets' corpus replay is part of the native
# tests (fuzz/ is a workspace member with the same features, so it links the tests' build of
# the core). The end-to-end tests compare the page with the release command line bit for bit:
# the debug one the native tests built differs from the optimised builds in the last bits
# (the loop margins' gains, at 1e-13), so it cannot stand in for it.
cmd_test() {
  lint
  say "native tests, with the fuzz targets' committed corpus replayed (stable Rust, no libFuzzer)"
  cargo test --workspace
  say "building the native CLI (release, for the end-to-end tests)"
  cargo build --release -p aeroprop --bin aeroprop
  ensure_chromium
  build_wasm
  say "wasm tests in Node"
  cargo test -p aeroprop --target "$WASM_TARGET" --test wasm
  say "wasm tests in headless Chromium"
  WASM_BINDGEN_USE_BROWSER=1 cargo test -p aeroprop --target "$WASM_TARGET" --test wasm
  if ls tests/*.test.mjs >/dev/null 2>&1; then
    say "browser end-to-end tests (Playwright + Debian chromium)"
    local port=$((PORT + 17))
    start_test_server "$port"
    AEROPROP_URL="http://127.0.0.1:$TEST_PORT/" AEROPROP_CLI="$ROOT/target/release/aeroprop" \
      node --test tests/
  fi
}

# Benchmarks, not timed tests: criterion natively (its own report goes to
# target/bench-native.txt), the native ensemble benchmark (crate/benches/ensemble.rs, wall
# times: one ensemble takes seconds), then the browser harness on the built page's wasm module
# and the first visit of the built site (dist/, cold, through tools/serve.mjs).
# Ends with one `name: value unit` line per figure.
cmd_bench() {
  mkdir -p target/bench
  say "native benchmarks (criterion; report in target/bench-native.txt)"
  local started
  started=$(date +%s)
  if ! cargo bench -p aeroprop --bench simulation --bench engine --bench map -- --noplot \
      >target/bench-native.txt 2>&1; then
    tail -n 30 target/bench-native.txt >&2
    return 1
  fi
  node tests/bench/native-summary.mjs "$started" target/bench/native.json >target/bench/summary.txt
  say "the slowest accepted scenario, timed once (crate/benches/slowest.rs)"
  cargo bench -q -p aeroprop --bench slowest >>target/bench/summary.txt
  say "native ensemble benchmark (1 000 runs of tests/bench/ensemble-spec.json, 1 and 2 jobs)"
  # cargo runs a benchmark in its package directory (crate/): the path is absolute.
  BENCH_ENSEMBLE_JSON="$PWD/target/bench/ensemble-native.json" cargo bench -q -p aeroprop --bench ensemble \
    >>target/bench/summary.txt
  build_wasm
  wasm_size_line >>target/bench/summary.txt
  say "the wasm module's bytes by what they do (tools/wasm-size.mjs)"
  wasm_breakdown >>target/bench/summary.txt
  build_site
  ensure_chromium
  say "browser benchmark (headless Chromium)"
  local port=$((PORT + 18))
  start_test_server "$port"
  AEROPROP_URL="http://127.0.0.1:$TEST_PORT/" BENCH_NATIVE_JSON=target/bench/native.json BENCH_SITE_DIR=dist \
    BENCH_JSON=target/bench/browser.json node tests/bench/browser-bench.mjs >>target/bench/summary.txt
  say "ensemble benchmark in the browser (1 000 runs on 1 and 2 Web Workers)"
  AEROPROP_URL="http://127.0.0.1:$TEST_PORT/" BENCH_NATIVE_ENSEMBLE_JSON=target/bench/ensemble-native.json \
    BENCH_JSON=target/bench/ensemble-browser.json node tests/bench/ensemble-bench.mjs >>target/bench/summary.txt
  say "summary ($(lscpu 2>/dev/null | sed -n 's/^Model name: *//p'), $(nproc) cores)"
  cat target/bench/summary.txt
}

# The libFuzzer targets of fuzz/ (see fuzz/README.md), each run for FUZZ_SECONDS (default 60)
# from its committed seed corpus (fuzz/corpus/TARGET, left as it is) and a working corpus
# (fuzz/corpus-work/TARGET, not committed, kept between runs). Crashes do not stop a run:
# every failing input is saved in fuzz/artifacts/TARGET/, and at the end the new ones are
# replayed and grouped by their panic message. Exits non-zero when a run found any.
FUZZ_TARGETS=(scenario share_link lqr duct engine ensemble_spec ensemble_merge)

ensure_nightly() {
  if ! rustup toolchain list | grep -q '^nightly'; then
    say "installing the Rust nightly toolchain (cargo fuzz needs it)"
    rustup toolchain install nightly --profile minimal
  fi
}

ensure_cargo_fuzz() {
  if ! cargo fuzz --version >/dev/null 2>&1; then
    say "installing cargo-fuzz (about a minute, once)"
    cargo install cargo-fuzz
  fi
}

# cargo fuzz on nightly, in target/<host triple>/ (apart from the stable builds), without LTO:
# its coverage passes keep ThinLTO from importing functions (cargo-fuzz's own note), so the
# workspace's release `lto = "thin"` would only cost build time.
cargo_fuzz() { CARGO_PROFILE_RELEASE_LTO=false cargo +nightly fuzz "$@"; }

cmd_fuzz() {
  ensure_nightly
  ensure_cargo_fuzz
  local seconds=${FUZZ_SECONDS:-60}
  # The core is safe Rust: without AddressSanitizer a target runs several times faster.
  local sanitizer=${FUZZ_SANITIZER:-none}
  local targets=("$@")
  [ ${#targets[@]} -gt 0 ] || targets=("${FUZZ_TARGETS[@]}")
  say "building the fuzz targets (nightly, release with debug assertions, sanitizer $sanitizer)"
  cargo_fuzz build -s "$sanitizer"
  mkdir -p fuzz/target/logs
  local found=()
  for t in "${targets[@]}"; do
    mkdir -p "fuzz/corpus-work/$t" "fuzz/artifacts/$t"
    local stamp log=fuzz/target/logs/$t.log
    stamp=$(mktemp)
    say "fuzzing $t for $seconds s (log: $log)"
    # -fork=1 -ignore_*=1: a failing input is saved and fuzzing goes on. -timeout: an input
    # that takes 10 s is a failure too (work the core should have refused).
    cargo_fuzz run -s "$sanitizer" "$t" "fuzz/corpus-work/$t" "fuzz/corpus/$t" -- \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 >"$log" 2>&1 || true
    local stats new
    stats=$(grep -E '^#[0-9]+: cov:' "$log" | tail -n 1 || true)
    new=$(find "fuzz/artifacts/$t" -type f -newer "$stamp" | sort)
    rm -f "$stamp"
    printf '%s: %s\n' "$t" "${stats:-no statistics (see $log)}"
    if [ -z "$stats" ]; then
      # No statistics: the target did not build or libFuzzer did not start. Not "nothing found".
      tail -n 20 "$log" >&2
      found+=("$t")
      continue
    fi
    if [ -n "$new" ]; then
      printf '%s: %s new failing input(s) in fuzz/artifacts/%s/\n' "$t" "$(wc -l <<<"$new")" "$t"
      found+=("$t")
      # One line per distinct panic message, with a count and one example file; inputs that
      # do not panic when replayed are time-outs or out-of-memory (libFuzzer names them so).
      # On stable: it links the command line's release build of the core (the same features),
      # where a nightly build would overwrite that one (a cdylib's rlib has no hash in its name).
      # shellcheck disable=SC2086
      { cargo run -q --release --manifest-path fuzz/Cargo.toml --example replay -- "$t" $new || true; } |
        sed -n -e 's/^\([^:]*\): PANIC \(.*\)$/\2\t\1/p' -e 's/^\([^:]*\): ok$/(no panic when replayed: a time-out or out of memory)\t\1/p' |
        awk -F '\t' '{ n[$1]++; if (!($1 in f)) f[$1] = $2 } END { for (m in n) printf "  %4d x %s\n         e.g. %s\n", n[m], substr(m, 1, 400), f[m] }'
    fi
  done
  if [ ${#found[@]} -gt 0 ]; then
    echo "fuzzing failed (did not run, or found failing inputs) in: ${found[*]} (replay one: cargo run --release --manifest-path fuzz/Cargo.toml --example replay -- TARGET FILE)" >&2
    return 1
  fi
  echo "fuzzing found nothing new in ${targets[*]} ($seconds s each)"
}

case "${1:-}" in
  build) cmd_build ;;
  site) cmd_site ;;
  serve) cmd_serve ;;
  test) cmd_test ;;
  bench) cmd_bench ;;
  fuzz) shift; cmd_fuzz "$@" ;;
  *) echo "usage: ./build.sh build|site|serve|test|bench|fuzz [TARGET...]" >&2; exit 2 ;;
esac
