#!/bin/sh
# /init of run_in_vcan.sh's QEMU guest (busybox sh, PID 1 in the initramfs qemu_kit.sh builds).
# Loads the modules, mounts the host's root (9p tag hostroot) read-only under a tmpfs overlay,
# so nothing the guest does reaches the host's files, except in the folder of tag haulio (rw,
# mounted at the path haul.io= names, where the run's script, output and status are) and of
# tag haulshare (rw, at haul.share=, when the caller shares a folder for reports), then
# runs haul.prepare= (if any) chrooted and switches root to haul.run= (a script, or systemd).
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
fail() { echo "qemu_init: FAILED: $*"; echo o >/proc/sysrq-trigger; sleep 10; }
while read -r m; do
  insmod "/lib/modules/$m" || fail "insmod $m"
done </modules.order
arg() { tr ' ' '\n' </proc/cmdline | sed -n "s/^$1=//p" | tail -n 1; }
io=$(arg haul.io)
run=$(arg haul.run)
prepare=$(arg haul.prepare)
share=$(arg haul.share)
opts=trans=virtio,version=9p2000.L,msize=262144
mount -t 9p -o "$opts,cache=loose,ro" hostroot /host || fail "mount the host's root"
mount -t tmpfs -o size=1536m tmpfs /newroot
mkdir -p /newroot/upper /newroot/work /newroot/root
mount -t overlay -o lowerdir=/host,upperdir=/newroot/upper,workdir=/newroot/work overlay \
  /newroot/root || fail "mount the overlay root"
root=/newroot/root
mount -t 9p -o "$opts,cache=none" haulio "$root$io" || fail "mount haulio on $io"
if [ -n "$share" ]; then
  mount -t 9p -o "$opts,cache=none" haulshare "$root$share" || fail "mount haulshare on $share"
fi
# The guest is a machine, not the host's container: systemd takes /.dockerenv for docker (and
# would then ignore the kernel command line). Removed in the overlay only.
rm -f "$root/.dockerenv" "$root/run/.containerenv"
for fs in proc sys dev; do
  mount --move "/$fs" "$root/$fs"
done
if [ -n "$prepare" ]; then
  chroot "$root" "$prepare" || fail "$prepare"
fi
exec switch_root "$root" $run
