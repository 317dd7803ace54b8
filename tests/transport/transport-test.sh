#!/bin/sh
# transport-test.sh PEER CASE ARGS...
#
# Drives the transport integration tests (ctest registers each case with bolter_add_dds_test,
# so this already runs in a private network namespace). Each peer is a separate process.
#
#   roundtrip PUB_VENDOR SUB_VENDOR [raw]   every topic/type, exact values, typed and raw
#   late-joiner PUB_VENDOR SUB_VENDOR       transient-local history for a late reader
#   incompatible WRITER_VENDOR READER_VENDOR  both sides report the RELIABILITY mismatch
#   backpressure WRITER_VENDOR READER_VENDOR  a keep-all write to a stopped reader is refused
#                                           with WriteTimeout, and succeeds again once it resumes
#   isolation                               two groups in their own netns (same domain) do not
#                                           see each other; a control pair sharing one netns does
#   group PUB_VENDOR SUB_VENDOR GROUP EXPECT  (used by isolation) one pub/sub group here
#   expect-fail REGEX CMD...                CMD must fail with output matching REGEX
#
# On exit every peer still running is stopped, and the test fails if a peer left files in
# /dev/shm (the loopback profiles use UDP only and data-sharing is off, so there must be none;
# each test gets a private /dev/shm, see below).
set -u
# Give the test its own /dev/shm (a private mount namespace with a fresh tmpfs), so the
# leftover check below sees exactly this test's files, never those of tests running at the
# same time. Falls back to the shared /dev/shm (comparing before/after) if that is not allowed.
if [ "${BOLTER_TEST_PRIVATE_SHM:-}" != 1 ] && unshare --mount --propagation private true 2>/dev/null; then
  export BOLTER_TEST_PRIVATE_SHM=1
  exec unshare --mount --propagation private \
    sh -c 'mount -t tmpfs -o size=256m bolter-test-shm /dev/shm && exec "$0" "$@"' "$0" "$@"
fi
peer=$1
case_=$2
shift 2
here=$(CDPATH= cd -- "$(dirname -- "$0")" && pwd)
root=$(CDPATH= cd -- "$here/../.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bolter-transport-test.XXXXXX")
pids=""
shm_before=$(ls /dev/shm 2>/dev/null | grep -i -e fast -e iox -e cyclone | sort)

cleanup() {
  for p in $pids; do kill -TERM "$p" 2>/dev/null || true; done
  for p in $pids; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

start() {  # start CMD...: runs CMD in the background, remembering its pid in $last
  "$@" &
  last=$!
  pids="$pids $last"
}

wait_file() {  # wait_file FILE SECONDS
  n=0
  while [ ! -e "$1" ]; do
    n=$((n + 1))
    [ $n -gt $(($2 * 20)) ] && { echo "transport-test: timed out waiting for $1" >&2; return 1; }
    sleep 0.05
  done
}

finish() {  # finish STATUS: check /dev/shm, then exit
  status=$1
  shm_after=$(ls /dev/shm 2>/dev/null | grep -i -e fast -e iox -e cyclone | sort)
  new=$(printf '%s\n' "$shm_after" | grep -vxF -e "$shm_before" -e '' || true)
  [ -z "$shm_before" ] && new=$shm_after
  if [ -n "$new" ]; then
    echo "transport-test: files left in /dev/shm:" >&2
    echo "$new" >&2
    status=1
  fi
  [ "$status" = 0 ] && echo "transport-test $case_: PASS" || echo "transport-test $case_: FAIL" >&2
  exit "$status"
}

case "$case_" in
  roundtrip)
    pub=$1 sub=$2 raw=${3:+--raw}
    start "$peer" --dds-vendor "$sub" --ready-file "$tmp/ready" roundtrip-sub
    s=$last
    start "$peer" --dds-vendor "$pub" --wait-file "$tmp/ready" roundtrip-pub $raw
    p=$last
    wait $p; rp=$?
    wait $s; rs=$?
    pids=""
    [ $rp = 0 ] && [ $rs = 0 ]
    finish $?
    ;;
  late-joiner)
    pub=$1 sub=$2
    start "$peer" --dds-vendor "$pub" --ready-file "$tmp/written" late-pub
    p=$last
    wait_file "$tmp/written" 20 || finish 1
    "$peer" --dds-vendor "$sub" late-sub; rs=$?
    kill -TERM $p; wait $p; rp=$?  # the writer stops cleanly on SIGTERM (ShutdownSignal)
    pids=""
    [ $rp = 0 ] && [ $rs = 0 ]
    finish $?
    ;;
  incompatible)
    wv=$1 rv=$2
    start "$peer" --dds-vendor "$wv" --ready-file "$tmp/writer" incompatible --side writer
    w=$last
    start "$peer" --dds-vendor "$rv" --ready-file "$tmp/reader" incompatible --side reader
    r=$last
    wait_file "$tmp/writer" 30; wait_file "$tmp/reader" 30
    kill -TERM $w $r
    wait $w; rw=$?
    wait $r; rr=$?
    pids=""
    [ $rw = 0 ] && [ $rr = 0 ]
    finish $?
    ;;
  group)
    pv=$1 sv=$2 g=$3 expect=$4
    start "$peer" --dds-vendor "$pv" isolation-pub --group "$g"
    p=$last
    "$peer" --dds-vendor "$sv" isolation-sub --group "$g" --expect "$expect"; rs=$?
    kill -TERM $p; wait $p; rp=$?
    pids=""
    [ $rp = 0 ] && [ $rs = 0 ]
    exit $?
    ;;
  backpressure)
    start "$peer" --dds-vendor "$2" --ready-file "$tmp/sink-ready" \
      backpressure-sink --count-file "$tmp/count"
    s=$last
    start "$peer" --dds-vendor "$1" --ready-file "$tmp/writer-ready" --wait-file "$tmp/stopped" \
      backpressure-writer --count-file "$tmp/count" --blocked-file "$tmp/blocked"
    w=$last
    wait_file "$tmp/sink-ready" 30 && wait_file "$tmp/writer-ready" 30 || finish 1
    kill -STOP "$s"
    touch "$tmp/stopped"
    wait_file "$tmp/blocked" 30; blocked=$?
    kill -CONT "$s"
    wait $w; rw=$?
    wait $s; rs=$?
    pids=""
    [ $blocked = 0 ] && [ $rw = 0 ] && [ $rs = 0 ]
    finish $?
    ;;
  isolation)
    iso=$root/tools/bolter-isolated
    # Groups 1 and 2: each in its own network namespace, same domain (0).
    start "$iso" "$0" "$peer" group fast cyclone 1 isolated
    g1=$last
    start "$iso" "$0" "$peer" group cyclone fast 2 isolated
    g2=$last
    # Control, at the same time: groups 3 and 4 share one namespace and must see each other,
    # which shows the observation window is long enough for the check above to mean anything.
    start "$iso" sh -c "'$0' '$peer' group fast cyclone 3 shared & a=\$!;
                        '$0' '$peer' group cyclone fast 4 shared; b=\$?; wait \$a; a=\$?;
                        [ \$a = 0 ] && [ \$b = 0 ]"
    c=$last
    wait $g1; r1=$?
    wait $g2; r2=$?
    wait $c; rc=$?
    pids=""
    [ $r1 = 0 ] && [ $r2 = 0 ] && [ $rc = 0 ]
    finish $?
    ;;
  expect-fail)
    regex=$1
    shift
    "$@" >"$tmp/out" 2>&1; rc=$?
    cat "$tmp/out"
    if [ $rc = 0 ]; then
      echo "transport-test: expected a failure, got exit status 0" >&2; finish 1
    fi
    if ! grep -Eq -- "$regex" "$tmp/out"; then
      echo "transport-test: output does not match /$regex/" >&2; finish 1
    fi
    finish 0
    ;;
  *)
    echo "transport-test: unknown case '$case_'" >&2
    exit 2
    ;;
esac
