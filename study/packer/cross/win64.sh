#!/usr/bin/env bash
# The FMUs' win64 DLLs (and the master's cosim.exe) built on this Linux machine, and packed
# beside linux64 into the .fmu files: docs/windows.md says what it needs and how long it takes.
#
#   study/packer/cross/win64.sh check            say whether this machine can run the rest (exit 0) or why not (exit 3)
#   study/packer/cross/win64.sh chroot           make the build chroot, or reuse the one made before
#   study/packer/cross/win64.sh fmus [--out DIR] build the three FMUs' DLLs and package every .fmu (and the
#                                          .ssp) into DIR (default dist) with binaries/win64 beside linux64
#   study/packer/cross/win64.sh master           build cosim.exe; prints its path
#   study/packer/cross/win64.sh exec CMD ARG...  run CMD inside the chroot, the repository mounted at /src
#                                          (the Wine tests compile and run their harness this way)
#
# Why a chroot: the Rust toolchain here has the Linux target only and no other toolchain
# can be fetched, and Debian 12's own Windows std (libstd-rust-dev-windows) is 1.63, too old
# for this edition-2024 workspace. Debian 13 packages a newer Rust (rustc-web), the sources of
# its standard library (rust-web-src), the MinGW-w64 cross compiler and a Wine that runs what
# it builds; a minimal Debian 13 chroot made with debootstrap holds them apart from the host.
#
# Why the nightly flags, inside the chroot only: Debian ships no prebuilt std for
# x86_64-pc-windows-gnu beside rustc-web, so the standard library is compiled from
# rust-web-src together with the crates, which is what cargo's -Zbuild-std does; it is an
# unstable cargo option, and RUSTC_BOOTSTRAP=1 lets a stable compiler accept it (the chroot's
# stable rustc compiling its own std sources, no nightly toolchain). -Zchecksum-freshness
# (unstable too) makes cargo decide from file contents, not times, whether a crate of the
# repository must be rebuilt: the build directory is cached in the chroot and reused by every
# clone mounted at /src (a fresh CI clone, a developer's tree), whose file times say nothing.
# The project itself builds with stable Rust and no such flag.
#
# What the FMU libraries are (cargo packages, features, file names) is the packer's to say:
# `fmu-packer --print-cross-build TRIPLE` prints the cargo arguments and where each library
# lands, so a change of the build layout changes the packer only.
#
# Environment: FMU_WIN64_CACHE (default /var/cache/fmu-win64) holds the chroot and, inside
# it, the cargo registry and build directories; FMU_WIN64_MIRROR is the Debian mirror
# debootstrap uses (default: debootstrap's own).
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
CACHE="${FMU_WIN64_CACHE:-/var/cache/fmu-win64}"
CHROOT="$CACHE/trixie"
SUITE=trixie
TRIPLE=x86_64-pc-windows-gnu
# The chroot's packages (apt resolves their versions; the ones tested with are in
# docs/windows.md and the chroot records its own in /etc/fmu-win64-versions).
PACKAGES=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64-posix wine64 ca-certificates)
# Changing what the chroot is made of changes this stamp, so an older chroot is made anew.
STAMP="fmu-win64 chroot 1: $SUITE ${PACKAGES[*]}"

say() { echo "win64: $*" >&2; }
die() {
  say "error: $*"
  exit 1
}

# Why this machine cannot make or use the chroot, or nothing.
missing() {
  if [ "$(id -u)" != 0 ]; then
    echo "not root (making and entering the chroot needs root)"
    return
  fi
  local tool
  for tool in unshare chroot mount flock; do
    if ! command -v "$tool" >/dev/null 2>&1; then
      echo "no $tool on PATH"
      return
    fi
  done
  if ! chroot_ready && ! command -v debootstrap >/dev/null 2>&1; then
    echo "no debootstrap on PATH to make the chroot (apt-get install debootstrap)"
    return
  fi
}

chroot_ready() {
  [ -f "$CHROOT/etc/fmu-win64-ready" ] && [ "$(cat "$CHROOT/etc/fmu-win64-ready")" = "$STAMP" ]
}

# Takes the cache's lock on file descriptor 9: shared while the chroot is used, exclusive
# while it is made, so a run does not remove a chroot another run is building in.
lock() {
  mkdir -p "$CACHE"
  exec 9>"$CACHE/lock"
  flock "$1" 9
}

make_chroot() {
  local why
  why="$(missing)"
  [ -z "$why" ] || die "$why"
  lock -s
  if chroot_ready; then
    return
  fi
  flock -x 9
  if chroot_ready; then
    flock -s 9
    return
  fi
  local partial="$CACHE/$SUITE.partial" started=$SECONDS
  say "making the chroot $CHROOT (debootstrap --variant=minbase $SUITE, then ${PACKAGES[*]})"
  rm -rf "$partial" "$CHROOT"
  # shellcheck disable=SC2086 # FMU_WIN64_MIRROR is one word or none
  debootstrap --variant=minbase "$SUITE" "$partial" ${FMU_WIN64_MIRROR:-} >"$CACHE/debootstrap.log" 2>&1 ||
    die "debootstrap failed: see $CACHE/debootstrap.log"
  say "debootstrap: $((SECONDS - started)) s"
  touch "$partial/etc/resolv.conf"
  mkdir -p "$partial/src" "$partial/build"
  # No fsync per file (--force-unsafe-io): an interrupted install leaves no stamp, so the
  # chroot is made anew anyway.
  CHROOT="$partial" in_chroot / sh -c "apt-get update -q && DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -q --no-install-recommends -o Dpkg::Options::=--force-unsafe-io \
    ${PACKAGES[*]} && apt-get clean" \
    >"$CACHE/apt.log" 2>&1 || die "installing the chroot's packages failed: see $CACHE/apt.log"
  CHROOT="$partial" in_chroot / sh -c "dpkg-query -W ${PACKAGES[*]} binutils-mingw-w64-x86-64 \
    mingw-w64-x86-64-dev libwine" >"$partial/etc/fmu-win64-versions"
  echo "$STAMP" >"$partial/etc/fmu-win64-ready"
  mv "$partial" "$CHROOT"
  say "chroot made in $((SECONDS - started)) s ($(du -sh "$CHROOT" | cut -f1)); its packages:"
  sed 's/^/  /' "$CHROOT/etc/fmu-win64-versions" >&2
  flock -s 9
}

# in_chroot DIR CMD ARG...: runs CMD in the chroot in DIR, with /proc, /dev, the host's
# resolv.conf and CA bundle (cargo reaches crates.io as the host does, through whatever TLS
# authority the host trusts) and the repository at /src mounted in a mount namespace of its
# own, so that nothing stays mounted when it ends, however it ends.
in_chroot() {
  local dir="$1"
  shift
  unshare --mount --propagation private -- sh -c '
    set -e
    chroot="$1" root="$2" dir="$3"
    shift 3
    mount -t proc proc "$chroot/proc"
    mount --rbind /dev "$chroot/dev"
    mount --bind "$root" "$chroot/src"
    if [ -e /etc/resolv.conf ]; then mount --bind /etc/resolv.conf "$chroot/etc/resolv.conf"; fi
    bundle=/etc/ssl/certs/ca-certificates.crt
    if [ -f "$bundle" ] && [ -f "$chroot$bundle" ]; then mount --bind "$bundle" "$chroot$bundle"; fi
    mkdir -p -m 700 "$chroot/tmp/runtime-root"
    exec chroot "$chroot" /usr/bin/env -i HOME=/root LANG=C.UTF-8 \
      PATH=/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin \
      WINEDEBUG=-all WINEPREFIX=/root/.wine XDG_RUNTIME_DIR=/tmp/runtime-root \
      sh -c "cd \"\$0\" && exec \"\$@\"" "$dir" "$@"
  ' sh "$CHROOT" "$ROOT" "$dir" "$@"
}

# cargo_in_chroot TARGET_DIR ARG...: the chroot's cargo in /src, for the Windows target, with
# the standard library built from source (see the top of this file), at nice 10.
cargo_in_chroot() {
  local target_dir="$1"
  shift
  in_chroot /src nice -n 10 env RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR="$target_dir" \
    CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
    cargo "$@" -Zbuild-std=std,panic_abort -Zchecksum-freshness
}

packer() {
  (cd "$ROOT" && cargo run --release --locked -q -p fmu-packer -- "$@")
}

build_fmus() {
  local out="$ROOT/dist"
  while [ $# -gt 0 ]; do
    case "$1" in
      --out)
        [ $# -ge 2 ] || die "--out needs a directory"
        out="$(realpath -m -- "$2")"
        shift 2
        ;;
      *) die "fmus: unknown argument '$1'" ;;
    esac
  done
  make_chroot
  local plan kind value started=$SECONDS
  local -a cargo_args=() binaries=()
  plan="$(packer --print-cross-build "$TRIPLE")" || die "fmu-packer --print-cross-build $TRIPLE failed"
  while read -r kind value; do
    case "$kind" in
      cargo-args) read -r -a cargo_args <<<"$value" ;;
      binary) binaries+=(--binary "${value%%=*}=$CHROOT/build/fmu-export/${value#*=}") ;;
      *) die "unexpected line from fmu-packer --print-cross-build: $kind $value" ;;
    esac
  done <<<"$plan"
  [ ${#cargo_args[@]} -gt 0 ] && [ ${#binaries[@]} -gt 0 ] ||
    die "fmu-packer --print-cross-build printed no cargo arguments or no binary"
  say "cargo ${cargo_args[*]} (in the chroot)"
  cargo_in_chroot /build/fmu-export "${cargo_args[@]}" >&2 ||
    die "the cross build of the FMU libraries failed"
  say "FMU DLLs built in $((SECONDS - started)) s; packaging into $out"
  packer --out "$out" "${binaries[@]}"
}

build_master() {
  make_chroot
  local started=$SECONDS
  say "cargo build --release --locked -p cosim --bin cosim --target $TRIPLE (in the chroot)"
  cargo_in_chroot /build/master build --release --locked -p cosim --bin cosim --target "$TRIPLE" >&2 ||
    die "the cross build of the master failed"
  local exe="$CHROOT/build/master/$TRIPLE/release/cosim.exe"
  [ -f "$exe" ] || die "cargo left no $exe"
  say "cosim.exe built in $((SECONDS - started)) s"
  echo "$exe"
}

command="${1:-}"
[ $# -eq 0 ] || shift
case "$command" in
  check)
    why="$(missing)"
    if [ -n "$why" ]; then
      echo "$why"
      exit 3
    fi
    ;;
  chroot) make_chroot ;;
  fmus) build_fmus "$@" ;;
  master) build_master ;;
  exec)
    [ $# -gt 0 ] || die "exec needs a command"
    make_chroot
    in_chroot /src "$@"
    ;;
  -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' ;;
  *) die "unknown command '$command' (check, chroot, fmus, master, exec; see --help)" ;;
esac
