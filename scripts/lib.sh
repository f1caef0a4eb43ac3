# Shared helpers for scripts/serve and scripts/test. Source it; don't run it.
#
# Everything that installs checks first and only installs what is missing or at the wrong
# version, saying why and roughly how long it takes. The times are for a 2-core machine.

# The versions the web build needs. trunk 0.22 needs a newer rustc than 1.95.
TRUNK_VERSION="0.21.14"
REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

# --- output -----------------------------------------------------------------------------

if [[ -t 1 ]]; then
    _bold=$'\e[1m' _dim=$'\e[2m' _red=$'\e[31m' _green=$'\e[32m' _reset=$'\e[0m'
else
    _bold="" _dim="" _red="" _green="" _reset=""
fi

# note MESSAGE...: a progress line.
note() { printf '%s==>%s %s\n' "$_bold" "$_reset" "$*"; }

# die MESSAGE...: print an error and exit 1.
die() {
    printf '%serror:%s %s\n' "$_red$_bold" "$_reset" "$*" >&2
    exit 1
}

# elapsed SECONDS: "1 min 05 s" or "12 s".
elapsed() {
    local s=$1
    if ((s >= 60)); then printf '%d min %02d s' $((s / 60)) $((s % 60)); else printf '%d s' "$s"; fi
}

# step NAME COMMAND...: run COMMAND under a heading, then print how long it took.
# A failing step stops the script (set -e in the callers).
STEP_TIMES=()
STEPS_PASSED=0
step() {
    local name=$1
    shift
    printf '\n%s━━━ %s%s\n' "$_bold" "$name" "$_reset"
    printf '%s$ %s%s\n' "$_dim" "$*" "$_reset"
    local start=$SECONDS status=0
    # In a subshell, outside any `||`, so that `set -e` holds inside shell functions too.
    set +e
    (
        set -e
        "$@"
    )
    status=$?
    set -e
    local took=$((SECONDS - start))
    if ((status != 0)); then
        printf '%s━━━ FAILED: %s (exit %d, after %s)%s\n' "$_red$_bold" "$name" "$status" "$(elapsed "$took")" "$_reset"
        print_step_times
        printf 'steps: %d passed, 1 failed\n' "$STEPS_PASSED"
        exit "$status"
    fi
    printf '%s━━━ ok: %s (%s)%s\n' "$_green" "$name" "$(elapsed "$took")" "$_reset"
    STEP_TIMES+=("$(printf '%12s  %s' "$(elapsed "$took")" "$name")")
    STEPS_PASSED=$((STEPS_PASSED + 1))
}

# print_step_times: the time of every step so far.
print_step_times() {
    printf '\n%sTime per step:%s\n' "$_bold" "$_reset"
    ((${#STEP_TIMES[@]} == 0)) || printf '%s\n' "${STEP_TIMES[@]}"
}

# --- root -----------------------------------------------------------------------------

# as_root COMMAND...: run COMMAND as root (directly, or through sudo).
as_root() {
    if ((EUID == 0)); then
        "$@"
    elif command -v sudo >/dev/null; then
        sudo "$@"
    else
        die "need root to run: $* (run this script as root, or install sudo)"
    fi
}

# --- Debian packages --------------------------------------------------------------------

# ensure_apt_packages PACKAGE...: apt-get install those not installed (update first).
ensure_apt_packages() {
    local missing=() pkg
    for pkg in "$@"; do
        if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
            missing+=("$pkg")
        fi
    done
    if ((${#missing[@]} == 0)); then
        note "Debian packages present: $*"
        return
    fi
    command -v apt-get >/dev/null || die "missing ${missing[*]}, and no apt-get to install them: install them by hand"
    note "installing Debian packages ${missing[*]} (apt-get update + install: ~1-3 min, once)"
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
}

# --- Rust toolchain ---------------------------------------------------------------------

ensure_cargo() {
    command -v cargo >/dev/null || die "cargo not found: install Rust with rustup (https://rustup.rs)"
    command -v rustup >/dev/null || die "rustup not found: the scripts add the wasm32 target and components with rustup"
}

# ensure_rust_target TARGET
ensure_rust_target() {
    ensure_cargo
    if rustup target list --installed | grep -qx "$1"; then
        note "Rust target present: $1"
    else
        note "adding the Rust target $1 (rustup download: ~30 s, once)"
        rustup target add "$1"
    fi
}

# ensure_rust_components COMPONENT...: e.g. rustfmt clippy
ensure_rust_components() {
    ensure_cargo
    local c installed
    installed=$(rustup component list --installed)
    for c in "$@"; do
        if grep -q "^$c\(-\|$\)" <<<"$installed"; then
            note "Rust component present: $c"
        else
            note "adding the Rust component $c (rustup download: ~10 s, once)"
            rustup component add "$c"
        fi
    done
}

# --- wasm-bindgen and trunk ---------------------------------------------------------------

# wasm_bindgen_lock_version: the version of the wasm-bindgen crate in Cargo.lock.
wasm_bindgen_lock_version() {
    local lock="$REPO_ROOT/Cargo.lock" version
    [[ -f $lock ]] || die "no Cargo.lock in $REPO_ROOT"
    version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$lock")
    [[ -n $version ]] || die "no wasm-bindgen crate in Cargo.lock"
    printf '%s\n' "$version"
}

# check_trunk_toml VERSION: Trunk.toml must pin wasm-bindgen to VERSION (trunk runs
# offline, so it cannot fetch another one). We don't rewrite Trunk.toml: it is committed.
check_trunk_toml() {
    local want=$1 have
    have=$(sed -n 's/^wasm_bindgen *= *"\(.*\)".*/\1/p' "$REPO_ROOT/Trunk.toml")
    if [[ $have != "$want" ]]; then
        die "Trunk.toml pins wasm_bindgen = \"$have\" but Cargo.lock has wasm-bindgen $want.
       They must match. Fix with:
         sed -i 's/^wasm_bindgen = .*/wasm_bindgen = \"$want\"/' Trunk.toml"
    fi
    note "Trunk.toml pins wasm-bindgen $want, as Cargo.lock does"
}

# installed_version COMMAND: what `COMMAND --version` says, minus the name ("" if absent).
installed_version() {
    command -v "$1" >/dev/null || return 0
    "$1" --version 2>/dev/null | head -n1 | awk '{ print $2 }'
}

# ensure_wasm_bindgen VERSION: the wasm-bindgen CLI at exactly VERSION.
ensure_wasm_bindgen() {
    local want=$1 have
    have=$(installed_version wasm-bindgen)
    if [[ $have == "$want" ]]; then
        note "wasm-bindgen $want present"
        return
    fi
    note "installing wasm-bindgen-cli $want from crates.io (${have:+replacing $have; }must equal the wasm-bindgen crate in Cargo.lock; ~4 min on 2 cores, once)"
    # Not --locked: its lock file names a webpki-roots version that is no longer on crates.io.
    cargo install wasm-bindgen-cli --version "=$want" --force
    have=$(installed_version wasm-bindgen)
    [[ $have == "$want" ]] || die "wasm-bindgen --version says '$have' after installing $want: is another one earlier on PATH? ($(command -v wasm-bindgen))"
}

# ensure_trunk: trunk at exactly TRUNK_VERSION.
ensure_trunk() {
    local have
    have=$(installed_version trunk)
    if [[ $have == "$TRUNK_VERSION" ]]; then
        note "trunk $TRUNK_VERSION present"
        return
    fi
    note "installing trunk $TRUNK_VERSION from crates.io (${have:+replacing $have; }~13 min on 2 cores, once)"
    cargo install --locked "trunk@$TRUNK_VERSION" --force
    have=$(installed_version trunk)
    [[ $have == "$TRUNK_VERSION" ]] || die "trunk --version says '$have' after installing $TRUNK_VERSION: is another one earlier on PATH? ($(command -v trunk))"
}

# ensure_web_tools: everything `trunk build` / `trunk serve` needs, checked against Cargo.lock.
ensure_web_tools() {
    local wb
    ensure_rust_target wasm32-unknown-unknown
    wb=$(wasm_bindgen_lock_version)
    check_trunk_toml "$wb"
    ensure_wasm_bindgen "$wb"
    ensure_trunk
}

# fetch_wasm_deps: download the crates of the wasm32 build, so trunk can build offline.
fetch_wasm_deps() {
    note "fetching the crates for wasm32 (trunk builds offline; quick once they are cached)"
    (cd "$REPO_ROOT" && cargo fetch --target wasm32-unknown-unknown)
}

# --- Node -----------------------------------------------------------------------------------

# ensure_node_modules DIR: `npm ci` in DIR unless its node_modules match its package-lock.json.
ensure_node_modules() {
    local dir=$1
    if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
        ensure_apt_packages nodejs npm
    fi
    local major
    major=$(node -p 'process.versions.node.split(".")[0]')
    ((major >= 20)) || die "Node.js $(node --version) is too old for playwright-core: need 20 or newer"
    if [[ -f $dir/node_modules/.package-lock.json && ! $dir/package-lock.json -nt $dir/node_modules/.package-lock.json ]]; then
        note "npm packages present in ${dir#"$REPO_ROOT"/}/node_modules"
        return
    fi
    note "installing npm packages into ${dir#"$REPO_ROOT"/}/node_modules (npm ci: playwright-core only, no browser download; ~5 s)"
    (cd "$dir" && npm ci --no-audit --no-fund)
}
