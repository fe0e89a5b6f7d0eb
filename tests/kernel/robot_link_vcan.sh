#!/bin/sh
# Guest side (busybox sh) of the robot link over real vcan: the robot
# simulator and the controller as two processes on vcan0. The programs are
# tests/robot_link/{robot,controller}_program.cpp, copied in with --file.
# Passes when the controller reports PASS and both exit 0.
iface=${OVICUT_CAN_INTERFACE:-vcan0}
log=/tmp/robot_link_robot.log

robot_link_vcan_robot --can "$iface" --seconds 80 >"$log" 2>&1 &
robot=$!
i=0
until grep -q 'ROBOT_SIM: listening' "$log"; do
  i=$((i + 1))
  if [ $i -gt 100 ] || ! kill -0 $robot 2>/dev/null; then
    echo "robot_link_vcan: the robot simulator did not start:"
    cat "$log"
    kill $robot 2>/dev/null
    exit 1
  fi
  sleep 0.1
done

robot_link_vcan_controller --can "$iface" --seconds 70 >/tmp/robot_link_controller.log 2>&1
crc=$?
wait $robot
rrc=$?
sed 's/^/controller: /' /tmp/robot_link_controller.log
sed 's/^/robot: /' "$log"
echo "robot_link_vcan: controller rc=$crc, robot rc=$rrc"
[ $crc = 0 ] && [ $rrc = 0 ] && grep -q '^ROBOT_LINK_VCAN: PASS' /tmp/robot_link_controller.log
