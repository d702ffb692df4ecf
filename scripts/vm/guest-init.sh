#!/bin/busybox sh
# /init of the CAN test VM: loads the CAN modules, creates vcan0, runs every /tests/*.sh and
# reports on the serial console. The host reads only these lines (scripts/vm/boot.sh):
#   RWTACHO-VM-RESULT <name> PASS|FAIL
#   RWTACHO-VM-DONE pass=<n> fail=<m>
/bin/busybox --install -s /bin
export PATH=/usr/bin:/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
echo "RWTACHO-VM-BOOTED kernel=$(uname -r) cpus=$(grep -c ^processor /proc/cpuinfo)"
setup_ok=1
# The package ships no modules.dep for an initramfs: insmod in dependency order.
for m in can can-raw can-dev vcan; do
  insmod /lib/modules/$m.ko || { echo "RWTACHO-VM: insmod $m failed"; setup_ok=0; }
done
ip link add dev vcan0 type vcan && ip link set up vcan0 || { echo "RWTACHO-VM: vcan0 setup failed"; setup_ok=0; }
pass=0
fail=0
if [ $setup_ok = 1 ]; then
  for t in /tests/*.sh; do
    name=$(basename "$t" .sh)
    echo "RWTACHO-VM-START $name"
    mkdir -p /tmp/$name
    if (cd /tmp/$name && RWTACHO_IN_VM=1 sh "$t"); then
      echo "RWTACHO-VM-RESULT $name PASS"; pass=$((pass + 1))
    else
      echo "RWTACHO-VM-RESULT $name FAIL"; fail=$((fail + 1))
    fi
  done
else
  fail=1
fi
echo "RWTACHO-VM-DONE pass=$pass fail=$fail"
sync
poweroff -f
