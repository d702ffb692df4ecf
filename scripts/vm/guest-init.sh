#!/bin/busybox sh
# /init of the CAN test VM: loads the CAN modules, creates vcan0, runs every /tests/*.sh and
# reports on the serial console. The host reads only these lines (scripts/vm/boot.sh):
#   RWTACHO-VM-RESULT <name> PASS|FAIL at <guest uptime> s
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
test_limit=150
[ -s /tests/time-limit ] && test_limit=$(cat /tests/time-limit)  # the benchmark runs longer
if [ $setup_ok = 1 ]; then
  for t in /tests/*.sh; do
    name=$(basename "$t" .sh)
    echo "RWTACHO-VM-START $name at $(cut -d' ' -f1 /proc/uptime) s"
    mkdir -p /tmp/$name
    # a hard limit per test (a hung test is a FAIL with the processes it left, not a VM timeout)
    if (cd /tmp/$name && RWTACHO_IN_VM=1 timeout -s KILL "$test_limit" sh "$t"); then
      echo "RWTACHO-VM-RESULT $name PASS at $(cut -d' ' -f1 /proc/uptime) s"; pass=$((pass + 1))
    else
      echo "RWTACHO-VM-RESULT $name FAIL at $(cut -d' ' -f1 /proc/uptime) s"; fail=$((fail + 1))
      ps -o pid,stat,args | grep -E 'rwtacho|can(dump|gen|send)' | grep -v grep || true
      for p in $(pidof rwtacho candump cangen cansend); do kill -KILL "$p" 2>/dev/null || true; done
    fi
  done
else
  fail=1
fi
echo "RWTACHO-VM-DONE pass=$pass fail=$fail"
sync
poweroff -f
