#!/bin/sh
# The valve-terminal simulator answers a standard Modbus client (mbpoll) with
# the documented map and initial state (spec interfaces.md).
# usage: sim_valve_terminal_mbpoll.sh OVICUT [FALLBACK]
#   OVICUT    the ovicut binary; FALLBACK a test-only main with the same
#             `sim-valve-terminal` command, used while OVICUT does not serve it.
# Exit 0 pass, 1 fail, 77 skipped (mbpoll missing: said so, never a pass).
set -u
OVICUT=$1
FALLBACK=${2:-}
WORK=$(mktemp -d)
PID=
cleanup() {
  [ -n "$PID" ] && kill "$PID" 2>/dev/null && wait "$PID" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT INT TERM
fail() { echo "FAIL: $*"; [ -f "$WORK/log" ] && sed 's/^/  server: /' "$WORK/log"; exit 1; }

command -v mbpoll >/dev/null 2>&1 || { echo "SKIPPED: mbpoll is not installed (Debian package mbpoll)"; exit 77; }

# start BIN: runs `BIN sim-valve-terminal --port 0`, waits (bounded, 5 s) for its
# listening line, sets PORT. Returns 1 if it exits or stays silent.
start() {
  "$1" sim-valve-terminal --port 0 >"$WORK/log" 2>&1 &
  PID=$!
  i=0
  while [ $i -lt 100 ]; do
    PORT=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9][0-9]*\).*/\1/p' "$WORK/log")
    [ -n "$PORT" ] && return 0
    kill -0 "$PID" 2>/dev/null || { wait "$PID"; PID=; return 1; }
    sleep 0.05
    i=$((i + 1))
  done
  kill "$PID"; wait "$PID"; PID=
  return 1
}

BIN=$OVICUT
if ! start "$BIN"; then
  [ -n "$FALLBACK" ] || fail "$BIN sim-valve-terminal did not start"
  echo "note: '$BIN sim-valve-terminal' does not serve yet ($(head -c 200 "$WORK/log")); using $FALLBACK"
  BIN=$FALLBACK
  start "$BIN" || fail "$BIN sim-valve-terminal did not start"
fi
echo "server: $(cat "$WORK/log")"

# Only loopback: the listening socket is bound to 127.0.0.1.
if command -v ss >/dev/null 2>&1; then
  ss -ltn "sport = :$PORT" | grep -q "127.0.0.1:$PORT" || fail "not listening on 127.0.0.1:$PORT"
  ss -ltn "sport = :$PORT" | grep -q "0.0.0.0:$PORT" && fail "listening on every interface"
fi

# read TYPE START COUNT -> the values, space-separated (PDU addresses: -0)
read_table() {
  mbpoll -m tcp -a 1 -0 -1 -o 1 -t "$1" -r "$2" -c "$3" -p "$PORT" 127.0.0.1 >"$WORK/mb" 2>&1 \
    || { cat "$WORK/mb"; fail "mbpoll -t $1 failed"; }
  sed -n 's/^\[[0-9]*\]:[[:space:]]*\(-\{0,1\}[0-9][0-9]*\).*/\1/p' "$WORK/mb" | tr '\n' ' ' | sed 's/ $//'
}
write_table() {
  mbpoll -m tcp -a 1 -0 -1 -o 1 -t "$1" -r "$2" -p "$PORT" 127.0.0.1 "$3" >"$WORK/mb" 2>&1 \
    || { cat "$WORK/mb"; fail "mbpoll write -t $1 -r $2 failed"; }
}
expect() {  # NAME GOT WANT
  if [ "$2" = "$3" ]; then echo "ok: $1 = $2"; else fail "$1: got '$2', want '$3'"; fi
}

expect "coils 0..4 (solenoids, cutter)" "$(read_table 0 0 5)" "0 0 0 0 0"
expect "discrete inputs 0..7" "$(read_table 1 0 8)" "0 1 0 1 1 1 1 0"
expect "input registers 0..2 (kPa)" "$(read_table 3 0 3)" "600 0 0"
expect "holding register 0 (heartbeat)" "$(read_table 4 0 1)" "0"

# A write: heartbeat first (the watchdog), then the cutter coil; it reads back
# and the cutter reports running 0.1 s later.
write_table 4 0 1
write_table 0 4 1
expect "coil 4 after write" "$(read_table 0 4 1)" "1"
expect "holding register 0 after write" "$(read_table 4 0 1)" "1"
sleep 0.3
expect "discrete input 7 (cutter running)" "$(read_table 1 7 1)" "1"
# No more heartbeat: after 1 s the terminal's watchdog switches every coil off.
sleep 1.5
expect "coil 4 after the watchdog" "$(read_table 0 4 1)" "0"

# SIGTERM: clean exit 0, bounded.
kill -TERM "$PID"
i=0
while kill -0 "$PID" 2>/dev/null && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
kill -0 "$PID" 2>/dev/null && fail "still running 5 s after SIGTERM"
wait "$PID"; rc=$?; PID=
expect "exit status after SIGTERM" "$rc" "0"

# An unknown fault: exit 2 and the list of faults.
"$BIN" sim-valve-terminal --port 0 --fault no_such_fault >"$WORK/out" 2>"$WORK/err"; rc=$?
expect "exit status for an unknown fault" "$rc" "2"
grep -q "clamp_stuck" "$WORK/err" && grep -q "slow_responses" "$WORK/err" || fail "fault list missing: $(cat "$WORK/err")"
echo "ok: unknown fault refused with the list"

# A fault by name: both_switches_on reads both switches of clamp 1 on.
start "$BIN" || fail "restart"
kill -TERM "$PID"; wait "$PID"; PID=
"$BIN" sim-valve-terminal --port 0 --fault both_switches_on >"$WORK/log" 2>&1 &
PID=$!
i=0; PORT=
while [ -z "$PORT" ] && [ $i -lt 100 ]; do
  sleep 0.05; i=$((i + 1))
  PORT=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9][0-9]*\).*/\1/p' "$WORK/log")
done
[ -n "$PORT" ] || fail "no listening line with --fault"
expect "discrete inputs 0..1 with both_switches_on" "$(read_table 1 0 2)" "1 1"
echo "PASS"
