#!/usr/bin/env bash
# Builds the daemon image with podman (Debian's; docker works the same) and probes it: the
# container starts on a non-default port, its HEALTHCHECK passes on that port, /readyz and /
# answer, and `podman stop` ends it within the stop timeout (the drain fits).
#
# Usage: tools/image-test.sh            (needs root or rootless podman; network for apt and npm)
# Env:   BASE=image      base image (default: the Dockerfile's pinned one; where no registry is
#                        reachable, BASE=local makes a bookworm base with debootstrap)
#        DASHBOARD=OFF   build without the page (e.g. until the page builds with bookworm's node)
#        JOBS=N          compile with N jobs (default: every core)
# Machines inside containers (no cgroup delegation, no CAP_SYS_RESOURCE) need
# PODMAN_ARGS="--storage-driver vfs --runtime runc --cgroup-manager cgroupfs" and
# CONTAINERS_CONF pointing at a file with `[containers] default_ulimits = []`; the script sets
# these when it detects that plain podman cannot run a container.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v podman >/dev/null || { echo "image-test: podman not installed (apt-get install podman)"; exit 77; }
work=${IMAGE_TEST_DIR:-/tmp/somaplan-image-test}
mkdir -p "$work"
read -r -a pod <<<"${PODMAN_ARGS:-}"
p() { podman "${pod[@]}" "$@"; }

# Hybrid cgroups (crun refuses them) or no CAP_SYS_RESOURCE (no ulimits can be set): the
# settings above, unless the caller chose PODMAN_ARGS.
if [ -z "${PODMAN_ARGS:-}" ] && { [ -d /sys/fs/cgroup/unified ] || ! capsh --has-p=cap_sys_resource 2>/dev/null; }; then
  printf '[containers]\ndefault_ulimits = []\n' >"$work/containers.conf"
  export CONTAINERS_CONF="$work/containers.conf"
  pod=(--storage-driver vfs --runtime runc --cgroup-manager cgroupfs)
  command -v runc >/dev/null || { echo "image-test: these settings need runc (apt-get install runc)"; exit 77; }
  echo "image-test: using podman ${pod[*]} (hybrid cgroups or no CAP_SYS_RESOURCE here)"
fi

base_args=()
if [ "${BASE:-}" = local ]; then
  if ! p image exists localhost/somaplan-base:bookworm; then
    command -v debootstrap >/dev/null || { echo "image-test: BASE=local needs debootstrap"; exit 77; }
    rm -rf "$work/rootfs"
    debootstrap --variant=minbase bookworm "$work/rootfs" http://deb.debian.org/debian
    tar -C "$work/rootfs" -c . | p import - localhost/somaplan-base:bookworm
  fi
  base_args=(--build-arg BASE=localhost/somaplan-base:bookworm
             --build-arg RUN_BASE=localhost/somaplan-base:bookworm)
elif [ -n "${BASE:-}" ]; then
  base_args=(--build-arg BASE="$BASE" --build-arg RUN_BASE="${RUN_BASE:-$BASE}")
fi

# A host behind a TLS-inspecting proxy trusts the proxy's CA through NODE_EXTRA_CA_CERTS; the
# build's npm then needs it too (mounted for the build only, Dockerfile).
ca_args=()
if [ -n "${NODE_EXTRA_CA_CERTS:-}" ] && [ -f "$NODE_EXTRA_CA_CERTS" ]; then
  ca_args=(--volume "$NODE_EXTRA_CA_CERTS:/etc/somaplan-build-ca.crt:ro"
           --build-arg NODE_EXTRA_CA_CERTS=/etc/somaplan-build-ca.crt)
  echo "image-test: the build's npm also trusts $NODE_EXTRA_CA_CERTS"
fi

rev=$(git describe --always --dirty --abbrev=12 2>/dev/null || true)
start=$(date +%s)
# Docker's image format: the OCI format has no HEALTHCHECK, and podman drops it there.
p build --format docker --network host "${base_args[@]}" "${ca_args[@]}" --build-arg GIT_REVISION="$rev" --build-arg JOBS="${JOBS:-}" \
  --build-arg DASHBOARD="${DASHBOARD:-ON}" -t localhost/somaplan:test . \
  || { echo "image-test: the image did not build" >&2; exit 1; }
echo "image-test: built in $(( $(date +%s) - start )) s"

port=18777
name=somaplan-image-test-$$
p rm -f "$name" >/dev/null 2>&1 || true
p run -d --name "$name" --network host -e SOMAPLAN_PORT=$port -e SOMAPLAN_BIND=127.0.0.1 \
  localhost/somaplan:test >/dev/null
trap 'p logs "$name" 2>&1 | tail -20; p rm -f "$name" >/dev/null 2>&1 || true' EXIT
for _ in $(seq 50); do curl -fs "http://127.0.0.1:$port/readyz" >/dev/null && break; sleep 0.2; done
curl -fs "http://127.0.0.1:$port/readyz"; echo
p healthcheck run "$name" || { echo "image-test: the HEALTHCHECK fails on port $port" >&2; exit 1; }
echo "image-test: HEALTHCHECK passes on port $port"
page=$(curl -fs "http://127.0.0.1:$port/")
if [ "${DASHBOARD:-ON}" != OFF ]; then
  grep -q "<title>somaplan</title>" <<<"$page" || { echo "image-test: / is not the dashboard" >&2; exit 1; }
  echo "image-test: / serves the dashboard"
fi
p exec "$name" /opt/somaplan/bin/somaplan --version
t0=$(date +%s)
p stop "$name" >/dev/null
echo "image-test: stopped in $(( $(date +%s) - t0 )) s (docker/podman stop waits 10 s)"
p logs "$name" 2>&1 | grep -q "stopped cleanly" || { echo "image-test: no clean stop in the log" >&2; exit 1; }
echo "image-test: drained and stopped cleanly"
trap - EXIT
p rm -f "$name" >/dev/null
echo "image-test: ok"
