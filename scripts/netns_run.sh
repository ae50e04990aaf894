#!/bin/sh
# Runs a command in a private network namespace with only the loopback up
# (as root: the LCM relay binds every interface; nothing leaves the machine).
# Usage: scripts/netns_run.sh PROGRAM [ARGS...]
exec unshare -n sh -c 'ip link set lo up && exec "$@"' sh "$@"
