#!/usr/bin/env bash
# SlideLab setup: installs what the build and the tests need, skips what is already there.
#
#   bash scripts/setup.sh            (npm start and npm test run it for you)
#
# What it checks, in order, and what it installs when something is missing:
#   1. cargo (Rust's build tool)             - cannot be installed here: explains how (rustup)
#   2. a way to compile Rust to WebAssembly  - `rustup target add wasm32-unknown-unknown`, or on
#                                              Debian as root the packages rustc-web cargo-web
#                                              rust-web-src lld-22
#   3. wasm-bindgen-cli, exactly the version pinned in Cargo.toml  - `cargo install`
#   4. rustfmt and clippy (for npm test)     - `rustup component add`
#      and wasm-pack (builds the npm package) - `cargo install`
#   5. the Node packages of package.json     - `npm install` (playwright-core, Biome)
#   6. a Chromium for the browser tests       - $SLIDELAB_CHROME, /usr/bin/chromium, or apt-get
#   7. a Firefox for the Firefox smoke set    - $SLIDELAB_FIREFOX, /usr/bin/firefox-esr, or apt-get
#
# The choices are written to target/slidelab-setup.env for scripts/build.sh and the tests.
# Environment:
#   SLIDELAB_CHROME=/path/to/chrome     use this Chrome/Chromium for the browser tests
#   SLIDELAB_FIREFOX=/path/to/firefox   use this Firefox for the Firefox smoke set
#   SLIDELAB_SKIP_FIREFOX=1             leave the Firefox smoke set out
#   SLIDELAB_WASM_ROUTE=rustup|debian   force one way of building WebAssembly
#   SLIDELAB_RUSTUP_TIMEOUT=60          seconds to let `rustup target add` try (it can hang offline)
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
STATE="$ROOT/target/slidelab-setup.env"
START=$(date +%s)

say() { printf 'setup: %s\n' "$*"; }
fail() {
    printf '\nsetup: FAILED: %s\n' "$1" >&2
    shift
    for line in "$@"; do printf '       %s\n' "$line" >&2; done
    exit 1
}

IS_ROOT=0
[ "$(id -u)" = 0 ] && IS_ROOT=1
IS_DEBIAN=0
[ -f /etc/debian_version ] && command -v apt-get >/dev/null 2>&1 && IS_DEBIAN=1

APT_UPDATED=0
apt_install() {
    # apt_install REASON PACKAGE...
    local reason=$1
    shift
    if [ "$IS_DEBIAN" != 1 ] || [ "$IS_ROOT" != 1 ]; then
        return 1
    fi
    if [ "$APT_UPDATED" = 0 ]; then
        say "apt-get update (once, to install: $*)"
        DEBIAN_FRONTEND=noninteractive apt-get update -qq || return 1
        APT_UPDATED=1
    fi
    say "installing $* with apt-get: $reason"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null || return 1
}

debian_pkgs_present() {
    local p
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || return 1
    done
}

DEBIAN_WASM_PKGS=(rustc-web cargo-web rust-web-src lld-22)

# ---------------------------------------------------------------- 1. cargo
if ! command -v cargo >/dev/null 2>&1; then
    if apt_install "no cargo found; Debian's Rust packages also build WebAssembly" "${DEBIAN_WASM_PKGS[@]}"; then
        hash -r
    else
        fail "cargo (Rust's build tool) is not installed." \
            "Install Rust with rustup (https://rustup.rs):" \
            "  curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh" \
            "then open a new terminal and run this command again."
    fi
fi
say "cargo: $(cargo --version)"

# ---------------------------------------------------------------- 2. wasm32 route
rustup_has_wasm() {
    command -v rustup >/dev/null 2>&1 &&
        rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown
}
debian_route_present() {
    [ -x /usr/bin/cargo ] && [ -x /usr/bin/rustc ] && debian_pkgs_present "${DEBIAN_WASM_PKGS[@]}"
}

ROUTE=${SLIDELAB_WASM_ROUTE:-}
case "$ROUTE" in
"" | rustup | debian) ;;
*) fail "SLIDELAB_WASM_ROUTE must be rustup or debian, not '$ROUTE'." ;;
esac

if [ -z "$ROUTE" ] || [ "$ROUTE" = rustup ]; then
    if rustup_has_wasm; then
        ROUTE=rustup
        say "wasm32 target: present in rustup's toolchain"
    elif [ -z "$ROUTE" ] && debian_route_present; then
        ROUTE=debian
        say "wasm32 target: Debian's rustc-web toolchain is present (builds std for wasm32 itself)"
    elif command -v rustup >/dev/null 2>&1; then
        T=${SLIDELAB_RUSTUP_TIMEOUT:-60}
        say "installing the wasm32-unknown-unknown target with rustup (Rust's WebAssembly standard library; giving it ${T}s)"
        if timeout "$T" rustup target add wasm32-unknown-unknown && rustup_has_wasm; then
            ROUTE=rustup
        else
            say "rustup could not add the target (no connection to its download host?)"
            [ "$ROUTE" = rustup ] && fail "rustup target add wasm32-unknown-unknown did not succeed." \
                "Check the connection, or unset SLIDELAB_WASM_ROUTE to allow the Debian route."
            ROUTE=
        fi
    fi
fi
if [ -z "$ROUTE" ] || [ "$ROUTE" = debian ]; then
    if debian_route_present; then
        say "wasm32 route: Debian's rustc-web toolchain (present)"
    elif apt_install "Debian's Rust 1.96 with the standard library's source and the rust-lld linker, to build WebAssembly" "${DEBIAN_WASM_PKGS[@]}" && debian_route_present; then
        :
    else
        fail "no way to compile Rust to WebAssembly was found or could be installed." \
            "Either:  rustup target add wasm32-unknown-unknown   (needs an internet connection)" \
            "or, on Debian as root:  apt-get install rustc-web cargo-web rust-web-src lld-22"
    fi
    ROUTE=debian
fi
say "wasm route: $ROUTE"

# ---------------------------------------------------------------- 3. wasm-bindgen-cli
WB_VERSION=$(sed -n 's/^wasm-bindgen *= *"=\([0-9][0-9.]*\)".*/\1/p' Cargo.toml | head -n1)
[ -n "$WB_VERSION" ] || fail "could not read the pinned wasm-bindgen version (wasm-bindgen = \"=X.Y.Z\") from Cargo.toml."
have_wb=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have_wb" = "$WB_VERSION" ]; then
    say "wasm-bindgen-cli $WB_VERSION: present"
else
    say "installing wasm-bindgen-cli $WB_VERSION with cargo install (${have_wb:+found $have_wb; }it must match the wasm-bindgen crate exactly; takes about 5 minutes)"
    cargo install wasm-bindgen-cli --version "$WB_VERSION" ||
        fail "cargo install wasm-bindgen-cli --version $WB_VERSION failed (see the messages above)."
    hash -r
    have_wb=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
    [ "$have_wb" = "$WB_VERSION" ] ||
        fail "wasm-bindgen $WB_VERSION was installed but '$(command -v wasm-bindgen || echo wasm-bindgen)' reports '${have_wb:-nothing}'." \
            "Make sure ~/.cargo/bin comes first on PATH."
fi

# ---------------------------------------------------------------- 4. rustfmt and clippy
# npm test checks the formatting and the lints of the Rust code before it runs the tests.
for tool in fmt clippy; do
    if cargo "$tool" --version >/dev/null 2>&1; then
        say "cargo $tool: present"
    elif command -v rustup >/dev/null 2>&1; then
        component=$([ "$tool" = fmt ] && echo rustfmt || echo clippy)
        say "installing $component with rustup (npm test checks the Rust code's formatting and lints)"
        rustup component add "$component" || fail "rustup component add $component failed (see the messages above)."
    else
        fail "cargo $tool is missing and there is no rustup to install it: install Rust's $tool for your cargo."
    fi
done

# ---------------------------------------------------------------- 4b. wasm-pack
# The npm package of the solver (npm run package, and its test in npm test) is built with it.
if command -v wasm-pack >/dev/null 2>&1 || [ -x "$HOME/.cargo/bin/wasm-pack" ]; then
    say "wasm-pack: present"
else
    say "installing wasm-pack with cargo install (builds the solver's npm package, from which the page is built; takes about 4 minutes)"
    cargo install wasm-pack || fail "cargo install wasm-pack failed (see the messages above)."
fi

# ---------------------------------------------------------------- 5. Node packages
command -v node >/dev/null 2>&1 || fail "Node.js is not installed (version 18 or later is needed)."
NODE_MAJOR=$(node -p 'process.versions.node.split(".")[0]')
[ "$NODE_MAJOR" -ge 18 ] || fail "Node.js $(node --version) is too old; version 18 or later is needed."
if [ ! -d node_modules ] || [ package.json -nt node_modules/.package-lock.json ] ||
    { [ -f package-lock.json ] && [ package-lock.json -nt node_modules/.package-lock.json ]; }; then
    say "installing the Node packages of package.json with npm (playwright-core, which drives Chromium in the tests; Biome, which checks the JavaScript)"
    npm install --no-audit --no-fund --loglevel=error || fail "npm install failed (see the messages above)."
    touch node_modules/.package-lock.json
else
    say "Node packages: present"
fi

# ---------------------------------------------------------------- 6. Chromium
CHROME=
if [ -n "${SLIDELAB_CHROME:-}" ]; then
    [ -x "$SLIDELAB_CHROME" ] || fail "SLIDELAB_CHROME=$SLIDELAB_CHROME is not an executable file."
    CHROME=$SLIDELAB_CHROME
else
    for c in /usr/bin/chromium /usr/bin/chromium-browser /usr/bin/google-chrome; do
        if [ -x "$c" ]; then
            CHROME=$c
            break
        fi
    done
    if [ -z "$CHROME" ]; then
        if apt_install "a headless browser for the browser tests" chromium && [ -x /usr/bin/chromium ]; then
            CHROME=/usr/bin/chromium
        else
            fail "no Chrome or Chromium was found for the browser tests." \
                "Install one, or point SLIDELAB_CHROME at it, for example:" \
                "  SLIDELAB_CHROME=\"/Applications/Google Chrome.app/Contents/MacOS/Google Chrome\" npm test"
        fi
    fi
fi
say "browser: $CHROME"

# ---------------------------------------------------------------- 7. Firefox
# The browser tests run a smoke set in Firefox too, driven over WebDriver BiDi. Without one the
# Firefox test fails and says why, unless SLIDELAB_SKIP_FIREFOX=1.
FIREFOX=
if [ "${SLIDELAB_SKIP_FIREFOX:-}" = 1 ]; then
    say "Firefox: skipped (SLIDELAB_SKIP_FIREFOX=1)"
elif [ -n "${SLIDELAB_FIREFOX:-}" ]; then
    [ -x "$SLIDELAB_FIREFOX" ] || fail "SLIDELAB_FIREFOX=$SLIDELAB_FIREFOX is not an executable file."
    FIREFOX=$SLIDELAB_FIREFOX
else
    for c in /usr/bin/firefox-esr /usr/bin/firefox; do
        if [ -x "$c" ]; then
            FIREFOX=$c
            break
        fi
    done
    if [ -z "$FIREFOX" ]; then
        if apt_install "Firefox, for the browser tests' Firefox smoke set" firefox-esr && [ -x /usr/bin/firefox-esr ]; then
            FIREFOX=/usr/bin/firefox-esr
        else
            say "no Firefox was found or could be installed: the Firefox browser test will fail."
            say "  install one and point SLIDELAB_FIREFOX at it, or set SLIDELAB_SKIP_FIREFOX=1 to leave it out."
        fi
    fi
fi
[ -n "$FIREFOX" ] && say "Firefox: $FIREFOX"

mkdir -p target
cat >"$STATE" <<EOF
SLIDELAB_WASM_ROUTE=$ROUTE
SLIDELAB_CHROME=$CHROME
SLIDELAB_FIREFOX=$FIREFOX
SLIDELAB_WASM_BINDGEN=$WB_VERSION
EOF
say "ready in $(($(date +%s) - START)) s (choices saved in target/slidelab-setup.env)"
