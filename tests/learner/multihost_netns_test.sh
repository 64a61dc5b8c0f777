#!/usr/bin/env bash
# Multi-host on one machine: the learner in one network namespace, an actor in another, joined only by a
# veth pair, both on deploy/cyclonedds/cluster.xml with unicast peers (no multicast, no loopback between
# them). Runs inside a user + network namespace this script creates; exits 77 (skipped) with a message where
# namespaces cannot be created. Run by DistributedTraining.MultiHostOverVethWithClusterXml.
#   multihost_netns_test.sh BIN_DIR SOURCE_DIR MAPS_FILE
set -euo pipefail
BIN=$1
SRC=$2
MAPS=$3
if ! unshare -rn true 2>/dev/null; then
  echo "SKIP: cannot create user + network namespaces here (unshare -rn failed)"
  exit 77
fi
WORK=$(mktemp -d /tmp/surveyor-netns-XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cat > "$WORK/run.yaml" <<'YAML'
obs_window: 64
obs_output: 64
num_envs: 2
num_steps: 8
num_minibatches: 2
update_epochs: 1
total_env_steps: 48
threads: 1
max_steps: 40
checkpoint_every: 0
log_every_seconds: 0
heartbeat_seconds: 0.2
actor_timeout_seconds: 2
learner_timeout_seconds: 40
YAML
cp "$MAPS" "$WORK/maps.mapset"

export BIN SRC WORK
unshare -rn bash -euo pipefail -c '
  # This shell is namespace "learner host"; a second network namespace (held by a sleeping child) is the
  # "actor host". The veth pair is the only link between them.
  unshare -n sleep 600 &
  ACTOR_NS=$!
  sleep 0.2
  ip link set lo up
  ip link add veth-l type veth peer name veth-a netns $ACTOR_NS
  ip addr add 10.201.0.1/24 dev veth-l
  ip link set veth-l up
  nsenter -t $ACTOR_NS -n ip link set lo up
  nsenter -t $ACTOR_NS -n ip addr add 10.201.0.2/24 dev veth-a
  nsenter -t $ACTOR_NS -n ip link set veth-a up
  # Wait until both ends are up: Cyclone announces a new participant (SPDP) at once and then only every
  # 30 s, so an announcement sent before the link carries is lost for that long (the actor then waits for
  # the learner up to learner_timeout_seconds, 40 here).
  for _ in $(seq 100); do
    if ip -o link show veth-l | grep -q "state UP" &&
       nsenter -t $ACTOR_NS -n ip -o link show veth-a | grep -q "state UP"; then break; fi
    sleep 0.05
  done
  export CYCLONEDDS_URI="file://$SRC/deploy/cyclonedds/cluster.xml"
  SURVEYOR_DDS_INTERFACE=veth-l SURVEYOR_DDS_PEER=10.201.0.1 \
    "$BIN/surveyor-learner" --run netns --run-dir "$WORK/run" --config "$WORK/run.yaml" > "$WORK/learner.log" 2>&1 &
  LEARNER=$!
  nsenter -t $ACTOR_NS -n env SURVEYOR_DDS_INTERFACE=veth-a SURVEYOR_DDS_PEER=10.201.0.1 \
    "$BIN/surveyor-actor" --run netns --maps "$WORK/maps.mapset" --config "$WORK/run.yaml" --id netns-actor \
    > "$WORK/actor.log" 2>&1 &
  ACTOR=$!
  status=0
  # A learner that has not finished in 90 s has failed; SIGKILL it so that the wait below cannot hang.
  timeout 90 tail --pid=$LEARNER -f /dev/null || { status=$?; kill -9 $LEARNER 2>/dev/null || true; }
  wait $LEARNER || status=$?
  kill $ACTOR 2>/dev/null || true
  wait $ACTOR 2>/dev/null || true
  kill $ACTOR_NS 2>/dev/null || true
  exit $status
' || { echo "FAIL: learner in the netns failed"; cat "$WORK/learner.log"; echo "--- actor:"; cat "$WORK/actor.log" 2>/dev/null; exit 1; }
grep -q "actor .netns-actor. joined" "$WORK/learner.log" || { echo "FAIL: the actor never joined"; cat "$WORK/learner.log"; exit 1; }
grep -q "learner finished: updates 3 " "$WORK/learner.log" || { echo "FAIL: no 3 updates"; cat "$WORK/learner.log"; exit 1; }
echo "PASS: learner and actor in separate network namespaces trained 3 updates over veth with cluster.xml"
