# Shared by the tests/system scripts (sourced, not run): paths, cache keys, stage timing.
# shellcheck shell=bash

system_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo_root=$(cd "$system_dir/../.." && pwd)
# Everything built here is kept in one folder, each piece under a name keyed by its inputs.
cache_dir=${MIMIC_SYSTEM_CACHE:-$repo_root/build/system}
out_dir=${MIMIC_SYSTEM_OUT:-$repo_root/out/system}

say() { printf '== system: %s\n' "$*" >&2; }
die() { printf 'system: %s\n' "$*" >&2; exit 1; }

# cache_key FILE... : a short hash of the files' names and contents (and of any extra words in
# $cache_key_extra), so that a cached piece is rebuilt exactly when one of its inputs changed.
cache_key() {
  {
    for f in "$@"; do
      printf '%s\n' "$(basename "$f")"
      cat "$f"
    done
    printf '%s\n' "${cache_key_extra:-}"
  } | sha256sum | cut -c1-16
}

# The Debian mirror the host is configured with (its deb822 file), else mmdebstrap's default
# (deb.debian.org with bookworm-updates and bookworm-security).
debian_sources() {
  local f=/etc/apt/sources.list.d/debian.sources
  [ -f "$f" ] && printf '%s\n' "$f"
  return 0
}

# Stage timing: stage_begin NAME ... stage_end, each stage's seconds appended to $out_dir/times.
stage_begin() {
  stage_name=$1
  stage_start=$(date +%s)
  say "$stage_name"
}
stage_end() {
  local took=$(($(date +%s) - stage_start))
  mkdir -p "$out_dir"
  printf '%-28s %5d s\n' "$stage_name" "$took" | tee -a "$out_dir/times" >&2
}

# Binary formats for arm64 under qemu-user (mmdebstrap's second stage, the chroot installs).
enable_binfmt() {
  mountpoint -q /proc/sys/fs/binfmt_misc || mount -t binfmt_misc binfmt_misc /proc/sys/fs/binfmt_misc
  update-binfmts --enable qemu-aarch64
  [ -e /proc/sys/fs/binfmt_misc/qemu-aarch64 ] || die "binfmt for qemu-aarch64 is not enabled"
}
