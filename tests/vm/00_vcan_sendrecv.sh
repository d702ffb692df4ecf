# Guest test: the kernel's vcan carries a frame from the real can-utils cansend to candump.
# Proves the VM has a working SocketCAN stack before anything of ours runs on it.
set -e
candump -L -n 3 vcan0 >recv.log &
dump=$!
sleep 0.3
cansend vcan0 123#DEADBEEF
cansend vcan0 1FFFFFFF#0011223344556677
cansend vcan0 7FF#R
wait $dump
cat recv.log
grep -Eq '^\([0-9]+\.[0-9]{6}\) vcan0 123#DEADBEEF$' recv.log
grep -Eq '^\([0-9]+\.[0-9]{6}\) vcan0 1FFFFFFF#0011223344556677$' recv.log
grep -Eq '^\([0-9]+\.[0-9]{6}\) vcan0 7FF#R' recv.log
