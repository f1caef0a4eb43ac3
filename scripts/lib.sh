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

# The two web tools are built from crates.io with a cheaper release profile than their
# own (no LTO, 16 codgen units, opt-level 2, no debug info) and without their default
# features (TLS for downloads, update checks: trunk runs offline here), into one shared
# target directory. They are build tools, not hot code: measured on 2 cores, wasm-bindgen
# in ~2 min instead of ~4, trunk in ~4 min instead of ~12.
tool_build_env() {
    env CARGO_TARGET_DIR="${CARGO_HOME:-$HOME/.cargo}/grainbox-tool-build" \
        CARGO_PROFILE_RELEASE_LTO=false \
        CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
        CARGO_PROFILE_RELEASE_OPT_LEVEL=2 \
        CARGO_PROFILE_RELEASE_DEBUG=0 \
        CARGO_PROFILE_RELEASE_STRIP=true \
        CARGO_INCREMENTAL=0 \
        "$@"
}

# wasm-bindgen-cli's own Cargo.lock pins webpki-roots 1.0.11, which the crates.io index
# this project's machines reach does not have. Pinned to 1.0.10 instead (a bundle of root
# certificates, not even compiled without the TLS feature), the rest of its lock file is
# used as it is (--locked): the same dependency versions on every machine.
WASM_BINDGEN_LOCK_FIX=(webpki-roots 1.0.10)

# ensure_wasm_bindgen VERSION: the wasm-bindgen CLI at exactly VERSION.
ensure_wasm_bindgen() {
    local want=$1 have src
    have=$(installed_version wasm-bindgen)
    if [[ $have == "$want" ]]; then
        note "wasm-bindgen $want present"
        return
    fi
    note "installing wasm-bindgen-cli $want from crates.io (${have:+replacing $have; }must equal the wasm-bindgen crate in Cargo.lock; ~2 min on 2 cores, once)"
    src=$(mktemp -d)
    curl -sSfL --retry 3 "https://static.crates.io/crates/wasm-bindgen-cli/wasm-bindgen-cli-$want.crate" |
        tar -xz -C "$src" || die "could not download wasm-bindgen-cli $want from crates.io"
    (
        cd "$src/wasm-bindgen-cli-$want"
        cargo update --quiet -p "${WASM_BINDGEN_LOCK_FIX[0]}" --precise "${WASM_BINDGEN_LOCK_FIX[1]}"
        tool_build_env cargo install --path . --locked --no-default-features --force
    )
    rm -rf "$src"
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
    note "installing trunk $TRUNK_VERSION from crates.io (${have:+replacing $have; }~4 min on 2 cores, once)"
    tool_build_env cargo install --locked "trunk@$TRUNK_VERSION" --no-default-features --force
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
    rm -rf "${CARGO_HOME:-$HOME/.cargo}/grainbox-tool-build"
    ensure_wasm_opt
}

# The wasm-opt of the release web build: binaryen's own Node build from the npm registry
# (web/tools/package.json), which installs in seconds. (Debian's binaryen 108 is too old
# for this module; the `wasm-opt` crate takes ~11 min to build.) trunk finds it on PATH
# and checks its version against Trunk.toml's `wasm_opt`.
WASM_OPT_BIN="$REPO_ROOT/web/tools/node_modules/.bin"
export PATH="$WASM_OPT_BIN:$PATH"

ensure_wasm_opt() {
    ensure_node_modules "$REPO_ROOT/web/tools"
    local have want
    have=$("$WASM_OPT_BIN/wasm-opt" --version | awk '{ print $3 }')
    want=$(sed -n 's/^wasm_opt *= *"version_\(.*\)".*/\1/p' "$REPO_ROOT/Trunk.toml")
    [[ $have == "$want" ]] || die "wasm-opt is version $have but Trunk.toml wants $want: make web/tools/package.json's binaryen and Trunk.toml's wasm_opt agree"
    note "wasm-opt $have present (npm binaryen)"
}

# --- in the background ----------------------------------------------------------------

# start_in_background NAME FUNCTION...: runs FUNCTION (a function of this file) in a new
# bash, in its own process group, with its output in target/background/NAME.log;
# `wait_for_background NAME` waits for it. A job still running when the calling script
# exits (a failed step) is stopped.
BACKGROUND_GROUPS=()
start_in_background() {
    local name=$1 dir="$REPO_ROOT/target/background"
    shift
    mkdir -p "$dir"
    rm -f "$dir/$name.status"
    # Not `( set -e; ... ) || ...`: set -e does not hold inside a subshell on the left of ||.
    setsid bash -c 'source "$1"; status_file=$2; shift 2; ( set -e; "$@" ); echo $? >"$status_file"' \
        _ "$REPO_ROOT/scripts/lib.sh" "$dir/$name.status" "$@" >"$dir/$name.log" 2>&1 </dev/null &
    BACKGROUND_GROUPS+=("$!")
    trap stop_background EXIT
    note "started in the background: $name (log: target/background/$name.log)"
}

# stop_background: stops every job of start_in_background that is still running.
stop_background() {
    local g
    for g in "${BACKGROUND_GROUPS[@]}"; do
        kill -- "-$g" 2>/dev/null || true
    done
}

# wait_for_background NAME [MINUTES]: waits (at most MINUTES, default 60) for a job of
# start_in_background, prints its log, and fails if the job failed or did not finish.
wait_for_background() {
    local name=$1 limit=$((${2:-60} * 60)) dir="$REPO_ROOT/target/background" start=$SECONDS
    [[ -f $dir/$name.log ]] || die "no background job '$name' was started"
    while [[ ! -f $dir/$name.status ]]; do
        ((SECONDS - start < limit)) || die "the background job '$name' did not finish within $((limit / 60)) min (log: $dir/$name.log)"
        sleep 2
    done
    note "background job '$name' done after waiting $(elapsed $((SECONDS - start))); its output:"
    sed 's/^/    /' "$dir/$name.log" | grep -v -E '^ +(Compiling|Downloaded|Downloading) ' || true
    local status
    status=$(cat "$dir/$name.status")
    ((status == 0)) || die "the background job '$name' failed (exit $status); full log: $dir/$name.log"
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
    local what
    what=$(node -p "Object.keys(require('$dir/package.json').devDependencies ?? {}).join(', ')")
    note "installing npm packages into ${dir#"$REPO_ROOT"/}/node_modules (npm ci: $what; no browser download; ~5 s)"
    (cd "$dir" && npm ci --no-audit --no-fund)
}

# --- Snakemake ------------------------------------------------------------------------------

# The Snakemake that runs workflow/Snakefile in scripts/test, with the Slurm executor plugin
# (which runs the profile workflow/profiles/slurm there, on scripts/fake-slurm): from PyPI,
# pinned, into a virtual environment of its own outside the repository (it outlives
# `cargo clean`), once. Snakemake 9 needs Python 3.11 or newer.
SNAKEMAKE_VERSION="9.27.2"
SNAKEMAKE_SLURM_VERSION="2.8.0"
SNAKEMAKE_VENV="${XDG_CACHE_HOME:-$HOME/.cache}/grainbox/snakemake-$SNAKEMAKE_VERSION-slurm-$SNAKEMAKE_SLURM_VERSION"

# snakemake_versions: "SNAKEMAKE PLUGIN" as installed in SNAKEMAKE_VENV (empty if not).
snakemake_versions() {
    [[ -x $SNAKEMAKE_VENV/bin/python ]] || return 0
    "$SNAKEMAKE_VENV/bin/python" -c '
from importlib.metadata import version
print(version("snakemake"), version("snakemake-executor-plugin-slurm"))' 2>/dev/null || true
}

# ensure_snakemake: $SNAKEMAKE_VENV/bin/snakemake at exactly SNAKEMAKE_VERSION, with
# snakemake-executor-plugin-slurm at SNAKEMAKE_SLURM_VERSION.
ensure_snakemake() {
    local want="$SNAKEMAKE_VERSION $SNAKEMAKE_SLURM_VERSION" have
    have=$(snakemake_versions)
    if [[ $have == "$want" ]]; then
        note "snakemake $SNAKEMAKE_VERSION and its Slurm executor $SNAKEMAKE_SLURM_VERSION present ($SNAKEMAKE_VENV)"
        return
    fi
    command -v python3 >/dev/null || ensure_apt_packages python3
    python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))' ||
        die "snakemake $SNAKEMAKE_VERSION needs Python 3.11 or newer; python3 is $(python3 --version)"
    # Debian splits venv's pip bootstrap (ensurepip) into python3-venv.
    python3 -c 'import ensurepip, venv' 2>/dev/null || ensure_apt_packages python3-venv
    note "installing snakemake $SNAKEMAKE_VERSION and snakemake-executor-plugin-slurm $SNAKEMAKE_SLURM_VERSION from PyPI into $SNAKEMAKE_VENV (python3 -m venv + pip: ~1 min, once)"
    rm -rf "$SNAKEMAKE_VENV"
    python3 -m venv "$SNAKEMAKE_VENV"
    "$SNAKEMAKE_VENV/bin/pip" install --quiet --disable-pip-version-check \
        "snakemake==$SNAKEMAKE_VERSION" "snakemake-executor-plugin-slurm==$SNAKEMAKE_SLURM_VERSION"
    have=$(snakemake_versions)
    [[ $have == "$want" ]] || die "the venv has snakemake and its Slurm plugin at '$have' after installing $want"
}
