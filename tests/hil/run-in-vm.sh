#!/usr/bin/env bash
# Runs a command with a SocketCAN bus vcan0 up: natively when this kernel has
# vcan (a robot PC), otherwise inside a small qemu VM that boots a Debian kernel,
# loads the CAN modules, mounts this machine's root read-only over 9p and runs
# the command there (chroot). The command's exit status is passed back.
#
#   tests/hil/run-in-vm.sh [--vm] COMMAND [ARGS...]   (absolute paths; cwd is kept)
#   tests/hil/run-in-vm.sh --prepare                  (fetch kernel, build initramfs; `make deps`)
#
# --vm forces the VM. The VM's kernel and busybox are fetched with
# `apt-get download` into ${XDG_CACHE_HOME:-$HOME/.cache}/tissueq-vm (the host
# stays untouched). A missing prerequisite is a failure (exit 1), never a skip,
# unless TISSUEQ_HIL_OPT_OUT=1 is set (exit 77 = skipped for ctest; CI never
# sets it). Environment: TISSUEQ_VM_TIMEOUT (seconds, default 900).
set -euo pipefail

force_vm=0
prepare=0
if [[ "${1:-}" == "--vm" ]]; then force_vm=1; shift; fi
if [[ "${1:-}" == "--prepare" ]]; then prepare=1; force_vm=1; shift; fi
[[ $# -ge 1 || $prepare == 1 ]] || { echo "usage: $0 [--vm] COMMAND [ARGS...] | --prepare" >&2; exit 2; }

fail() {
  echo "run-in-vm: $*" >&2
  if [[ "${TISSUEQ_HIL_OPT_OUT:-0}" == 1 ]]; then
    echo "run-in-vm: TISSUEQ_HIL_OPT_OUT=1: skipping" >&2
    [[ $prepare == 1 ]] && exit 0
    exit 77
  fi
  exit 1
}

# ---- native: the kernel has vcan ----
native_vcan() {
  ip link show vcan0 >/dev/null 2>&1 && return 0
  { ip link add dev vcan0 type vcan && ip link set up vcan0; } >/dev/null 2>&1
}
if [[ $force_vm == 0 ]] && native_vcan; then
  ip link set up vcan0 >/dev/null 2>&1 || true
  echo "run-in-vm: native vcan0"
  exec "$@"
fi

# ---- VM ----
cache="${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/tissueq-vm"
mkdir -p "$cache/debs" "$cache/root"
command -v qemu-system-x86_64 >/dev/null || fail "qemu-system-x86_64 missing (make deps installs qemu-system-x86)"
command -v cpio >/dev/null || fail "cpio missing (make deps)"

fetch() {  # fetch PACKAGE: apt-get download into the cache and unpack there
  local pkg=$1
  if ! ls "$cache/debs/${pkg}_"*.deb >/dev/null 2>&1; then
    (cd "$cache/debs" && apt-get download "$pkg" >/dev/null 2>&1) ||
      fail "apt-get download $pkg failed (network or apt lists; run apt-get update)"
  fi
  for d in "$cache/debs/${pkg}_"*.deb; do dpkg -x "$d" "$cache/root"; done
}

kernel=$(ls "$cache"/root/boot/vmlinuz-* 2>/dev/null | sort -V | tail -1 || true)
if [[ -z "$kernel" ]]; then
  kpkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}')
  [[ -n "$kpkg" ]] || fail "cannot resolve linux-image-amd64 (apt-get update?)"
  fetch "$kpkg"
  kernel=$(ls "$cache"/root/boot/vmlinuz-* 2>/dev/null | sort -V | tail -1 || true)
  [[ -n "$kernel" ]] || fail "no kernel in $kpkg"
fi
kver=${kernel##*/vmlinuz-}
[[ -x "$cache/root/bin/busybox" ]] || fetch busybox-static
[[ -x "$cache/root/bin/busybox" ]] || fail "busybox-static has no /bin/busybox"

modules="virtio_ring virtio virtio_pci_modern_dev virtio_pci_legacy_dev virtio_pci netfs fscache 9pnet 9pnet_virtio 9p can can-raw can-dev vcan"
initrd="$cache/initramfs-$kver.cpio.gz"
if [[ ! -s "$initrd" || "$initrd" -ot "$0" ]]; then
  stage=$(mktemp -d)
  mkdir -p "$stage"/{bin,dev,proc,sys,mnt,lib/modules}
  cp "$cache/root/bin/busybox" "$stage/bin/busybox"
  for m in $modules; do
    ko=$(find "$cache/root/lib/modules/$kver/kernel" -name "$m.ko*" | head -1)
    [[ -n "$ko" ]] || { rm -rf "$stage"; fail "module $m.ko not in the kernel package"; }
    cp "$ko" "$stage/lib/modules/$m.ko"
  done
  cat >"$stage/init" <<INIT
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in $modules; do insmod /lib/modules/\$m.ko || echo "vm: insmod \$m failed"; done
mount -t 9p -o trans=virtio,version=9p2000.L,ro,cache=loose hostroot /mnt || echo "vm: hostroot mount failed"
mount -t proc proc /mnt/proc
mount -t sysfs sys /mnt/sys
mount -t devtmpfs dev /mnt/dev
# The guest's /tmp is a tmpfs (the host root is read-only), which would hide a
# host checkout under /tmp: the folders named in vm-out/keep are bound back.
mkdir -p /vmout /hosttmp
mount -t 9p -o trans=virtio,version=9p2000.L vmout /vmout || echo "vm: out mount failed"
mount -o bind /mnt/tmp /hosttmp
mount -t tmpfs tmp /mnt/tmp
mkdir -p /mnt/tmp/vm-out
mount -o bind /vmout /mnt/tmp/vm-out
if [ -s /vmout/keep ]; then
  while read -r d; do
    mkdir -p "/mnt/tmp/\$d" && mount -o bind "/hosttmp/\$d" "/mnt/tmp/\$d" || echo "vm: cannot keep /tmp/\$d"
  done </vmout/keep
fi
ip link add dev vcan0 type vcan && ip link set up vcan0 || echo "vm: vcan0 failed"
chroot /mnt /bin/sh /tmp/vm-out/cmd.sh </dev/console >/dev/console 2>&1
rc=\$?
echo \$rc > /mnt/tmp/vm-out/status
echo "TISSUEQ-VM-EXIT=\$rc"
sync
poweroff -f
INIT
  chmod +x "$stage/init"
  (cd "$stage" && find . | cpio -o -H newc 2>/dev/null | gzip -1) >"$initrd.tmp"
  mv "$initrd.tmp" "$initrd"
  rm -rf "$stage"
fi

if [[ $prepare == 1 ]]; then
  echo "run-in-vm: VM ready in $cache (kernel $kver)"
  exit 0
fi

out=$(mktemp -d "${TMPDIR:-/tmp}/tissueq-vm-out.XXXXXX")
trap 'rm -rf "$out"' EXIT
{
  echo "export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
  echo "export HOME=/tmp TMPDIR=/tmp TISSUEQ_IN_VM=1 GTEST_COLOR=no"
  printf 'cd %q || exit 125\n' "$PWD"
  printf '%q ' "$@"; echo
} >"$out/cmd.sh"
# Host folders under /tmp that the run needs (the checkout, the binaries): their
# first component below /tmp, once each.
for p in "$PWD" "$@"; do
  case "$p" in /tmp/?*) p=${p#/tmp/}; echo "${p%%/*}" ;; esac
done | sort -u | grep -v '^tissueq-vm-out\.' >"$out/keep" || true

echo "run-in-vm: booting $kver under qemu (tcg)"
start=$(date +%s%N)
timeout "${TISSUEQ_VM_TIMEOUT:-900}" qemu-system-x86_64 -accel tcg -m 1024 -smp 2 -nographic \
  -no-reboot -nic none -kernel "$kernel" -initrd "$initrd" -append "console=ttyS0 quiet panic=-1" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -virtfs "local,path=$out,mount_tag=vmout,security_model=none,multidevs=remap" \
  </dev/null | stdbuf -oL tr -d '\r' || echo "run-in-vm: qemu exited with $?" >&2
end=$(date +%s%N)
ms=$(( (end - start) / 1000000 ))
printf 'run-in-vm: VM ran %d.%03d s\n' $((ms / 1000)) $((ms % 1000))
[[ -s "$out/status" ]] || fail "the VM gave no exit status (boot failure or timeout)"
exit "$(cat "$out/status")"
