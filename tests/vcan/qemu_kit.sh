#!/usr/bin/env bash
# qemu_kit.sh DIR: makes (once) what run_in_vcan.sh needs to boot a QEMU guest with a real
# SocketCAN stack, and caches it in DIR (the build tree's vcan-qemu/):
#   DIR/vmlinux          Debian 12's own kernel (linux-image-amd64's), uncompressed, booted via PVH
#   DIR/initramfs.cpio   busybox-static, the modules below and init (qemu_init.sh)
#   DIR/kernel-version   e.g. 6.1.0-59-amd64
# The kernel package is fetched with `apt-get download` and unpacked with `dpkg -x` into DIR;
# it is never installed on the host. qemu-system-x86 and busybox-static are installed with apt
# when missing (as root). Safe to call from several tests at once (flock). Exit 1 with the
# reason on stderr when something cannot be had.
set -euo pipefail
dir=${1:?usage: qemu_kit.sh DIR}
here=$(cd "$(dirname "$0")" && pwd)
say() { echo "qemu_kit: $*" >&2; }
die() { say "FAILED: $*"; exit 1; }

# The guest's modules, each loaded after what it depends on (modules.dep).
# sch_tbf: a vcan0 with a real bus's bandwidth (tc tbf), for the flood drill.
modules=(virtio_pci virtio_rng netfs fscache 9pnet 9pnet_virtio 9p overlay can can-raw can-dev
         vcan sch_tbf)

ensure_packages() {
  local missing=()
  command -v qemu-system-x86_64 >/dev/null || missing+=(qemu-system-x86)
  # The static busybox (the initramfs has no libraries), not the dynamic one of "busybox".
  dpkg-query -W -f='${Status}' busybox-static 2>/dev/null | grep -q "install ok installed" ||
    missing+=(busybox-static)
  [[ ${#missing[@]} -eq 0 ]] && return 0
  [[ $(id -u) == 0 ]] || die "need root to install ${missing[*]} (apt-get install ${missing[*]})"
  say "installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    >&2 || die "apt-get install ${missing[*]} failed"
}

# The kernel package linux-image-amd64 points at, e.g. linux-image-6.1.0-59-amd64.
kernel_package() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    awk '/Depends: linux-image-[0-9]/ {print $2; exit}'
}

fetch_kernel() {
  local pkg deb
  pkg=$(kernel_package)
  [[ -n $pkg ]] || die "apt knows no linux-image-amd64 (run apt-get update)"
  mkdir -p "$dir/deb"
  deb=$(ls "$dir"/deb/"${pkg}"_*.deb 2>/dev/null | head -n 1 || true)
  if [[ -z $deb ]]; then
    say "fetching $pkg (apt-get download; not installed on this host)"
    (cd "$dir/deb" && apt-get download "$pkg" >&2 2>/dev/null) ||
      die "apt-get download $pkg failed"
    deb=$(ls "$dir"/deb/"${pkg}"_*.deb | head -n 1)
  fi
  rm -rf "$dir/kernel"
  dpkg -x "$deb" "$dir/kernel" || die "dpkg -x $deb failed"
  echo "${pkg#linux-image-}"
}

# The bzImage's payload is xz (CONFIG_KERNEL_XZ): unpack it, as decompressing it under TCG
# costs about 7 s a boot.
extract_vmlinux() {
  python3 - "$1" "$2" <<'PY'
import lzma, sys
data = open(sys.argv[1], "rb").read()
at = data.find(b"\xfd7zXZ\x00")
if at < 0:
    sys.exit("qemu_kit: no xz payload in " + sys.argv[1])
out = lzma.LZMADecompressor(format=lzma.FORMAT_XZ).decompress(data[at:])
if out[:4] != b"\x7fELF":
    sys.exit("qemu_kit: the payload of " + sys.argv[1] + " is not an ELF kernel")
open(sys.argv[2], "wb").write(out)
PY
}

# Prints the wanted modules' paths (relative to the modules folder), dependencies first.
module_order() {
  python3 - "$1" "${modules[@]}" <<'PY'
import sys
moddir, wanted = sys.argv[1], sys.argv[2:]
deps, by_name = {}, {}
for line in open(moddir + "/modules.dep"):
    path, _, rest = line.partition(":")
    deps[path] = rest.split()
    by_name[path.rsplit("/", 1)[-1][:-3].replace("_", "-")] = path
order = []
def visit(path):
    for d in deps[path]:
        visit(d)
    if path not in order:
        order.append(path)
for name in wanted:
    key = name.replace("_", "-")
    if key not in by_name:
        sys.exit("qemu_kit: module " + name + " not in " + moddir)
    visit(by_name[key])
print("\n".join(order))
PY
}

build_initramfs() {
  local version=$1 moddir="$dir/kernel/lib/modules/$1" root="$dir/initramfs"
  depmod -b "$dir/kernel" "$version" || die "depmod for $version failed"
  rm -rf "$root"
  mkdir -p "$root"/{bin,proc,sys,dev,host,newroot,lib/modules}
  cp /bin/busybox "$root/bin/busybox"
  ln -s busybox "$root/bin/sh"
  module_order "$moddir" >"$root/modules.order"
  while read -r m; do
    cp "$moddir/$m" "$root/lib/modules/"
  done <"$root/modules.order"
  sed -i 's|.*/||' "$root/modules.order"
  cp "$here/qemu_init.sh" "$root/init"
  chmod +x "$root/init"
  (cd "$root" && find . | /bin/busybox cpio -o -H newc 2>/dev/null) >"$dir/initramfs.cpio.tmp"
  mv "$dir/initramfs.cpio.tmp" "$dir/initramfs.cpio"
}

make_kit() {
  local version
  version=$(fetch_kernel)
  extract_vmlinux "$dir/kernel/boot/vmlinuz-$version" "$dir/vmlinux.tmp" ||
    die "cannot unpack the kernel"
  mv "$dir/vmlinux.tmp" "$dir/vmlinux"
  build_initramfs "$version"
  echo "$version" >"$dir/kernel-version"
  kit_sum >"$dir/init-sum"
  say "kit ready in $dir (kernel $version)"
}

# The cache's key: this script and the guest's init.
kit_sum() { cat "$here/qemu_kit.sh" "$here/qemu_init.sh" | sha256sum | cut -d' ' -f1; }

mkdir -p "$dir"
exec 9>"$dir/.lock"
flock 9
ensure_packages
sum=$(kit_sum)
if [[ -s $dir/vmlinux && -s $dir/initramfs.cpio && -s $dir/kernel-version &&
      $(cat "$dir/init-sum" 2>/dev/null) == "$sum" ]]; then
  exit 0
fi
make_kit
