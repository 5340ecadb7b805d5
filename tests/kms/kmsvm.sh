#!/bin/bash
# Runs a command in a small QEMU VM with a virtio-gpu display, so lucent's
# GBM/KMS backend meets a real kernel modesetting driver on a machine with
# no /dev/dri; saves the screen as a PPM once the command prints READY.
# Adapted from ../shared/tools/kmsvm/run.sh (see its README): the same boot
# (Debian's kernel, this machine's / read-only over 9p, an initramfs of
# busybox), plus panic=-1 so the VM ends as soon as its command does, a
# kernel kept between runs, and a bounded wait.
#   kmsvm.sh WORKDIR 'COMMAND' 'READY LINE' OUT.ppm [TIMEOUT_S]
# The command's output is WORKDIR/serial.log; it ends with GUEST-EXIT=<rc>.
# Needs qemu-system-x86 busybox-static cpio kmod (tools/deps.sh).
set -eu
W=$1 CMD=$2 READY=$3 OUT=$4 LIMIT=${5:-240}
mkdir -p "$W"; cd "$W"
if [[ ! -d k/boot ]]; then
  rm -rf k
  pkg=$(apt-cache depends linux-image-amd64 | awk '/Depends: linux-image-/{print $2; exit}')
  ls linux-image-*.deb >/dev/null 2>&1 || apt-get download "$pkg" >/dev/null 2>&1
  dpkg -x linux-image-*.deb k
fi
V=$(ls k/lib/modules | head -1)
/sbin/depmod -b "$W/k" "$V"
rm -rf ir; mkdir -p ir/bin ir/mods ir/proc ir/sys ir/dev ir/newroot
cp /bin/busybox ir/bin/busybox
for m in virtio_pci 9pnet_virtio 9p virtio-gpu; do /sbin/modprobe -d "$W/k" -S "$V" --show-depends $m; done |
  awk '{print $2}' | awk '!seen[$0]++' | while read -r p; do cp "$p" ir/mods/; basename "$p" >> ir/mods/order; done
printf '%s\n' "$CMD" > guest.cmd
cat > ir/init <<'INIT'
#!/bin/busybox sh
/bin/busybox mount -t proc proc /proc; /bin/busybox mount -t sysfs sys /sys; /bin/busybox mount -t devtmpfs dev /dev
for m in $(/bin/busybox cat /mods/order); do /bin/busybox insmod /mods/$m || echo "insmod $m failed"; done
/bin/busybox mount -t 9p -o trans=virtio,version=9p2000.L,ro hostroot /newroot
/bin/busybox mount --move /dev /newroot/dev; /bin/busybox mount -t proc proc /newroot/proc
/bin/busybox mount -t sysfs sys /newroot/sys; /bin/busybox mount -t tmpfs run /newroot/run
w=$(/bin/busybox sed -n 's/.*workdir=\([^ ]*\).*/\1/p' /proc/cmdline)
exec /bin/busybox chroot /newroot /bin/sh -c "export MESA_SHADER_CACHE_DISABLE=true HOME=/run; sh $w/guest.cmd; echo GUEST-EXIT=\$?; echo o > /proc/sysrq-trigger; sleep 10"
INIT
chmod +x ir/init; (cd ir && find . | cpio -o -H newc 2>/dev/null | gzip -1 > ../initrd.gz)
rm -f serial.log mon.sock "$OUT"
timeout "$LIMIT" qemu-system-x86_64 -accel tcg,thread=multi -cpu max -m 2048 -smp 2 -vga none \
  -kernel k/boot/vmlinuz-"$V" -initrd initrd.gz -append "console=ttyS0 edd=off quiet panic=-1 workdir=$W" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap -device virtio-gpu-pci \
  -display none -serial file:serial.log -monitor unix:mon.sock,server,nowait -no-reboot &
q=$!
shot=0
for _ in $(seq 1 "$LIMIT"); do
  sleep 1
  kill -0 $q 2>/dev/null || break
  if [[ $shot = 0 ]] && grep -q "$READY" serial.log 2>/dev/null; then
    shot=1
    /usr/bin/python3 - "$W/mon.sock" "$OUT" <<'PY' || true
import socket, sys, time
s = socket.socket(socket.AF_UNIX); s.connect(sys.argv[1]); time.sleep(0.3); s.recv(4096)
s.send(f"screendump {sys.argv[2]}\n".encode()); time.sleep(1.5); s.recv(4096)
PY
  fi
  grep -q 'GUEST-EXIT' serial.log 2>/dev/null && sleep 2 && kill $q 2>/dev/null || true
done
wait $q 2>/dev/null || true
grep -E 'GUEST-EXIT' serial.log
