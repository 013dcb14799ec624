#!/usr/bin/env bash
# Installs the .deb into a clean Debian bookworm root and runs the daemon from it the way the
# unit does (the unit's ExecStart and Environment, as an unprivileged user, state in
# /var/lib/somaplan), then removes and purges the package. systemd itself does not run in a
# chroot: tests/package checks the unit with systemd-analyze verify.
#
# Usage: tools/deb-test.sh [DEB]   (default: cpack in ./build)
# Needs root (chroot, mount) and the network to deb.debian.org (debootstrap and the package's
# Depends). ROOTFS=dir reuses a debootstrap'ed bookworm root (it is copied, never changed).
set -euo pipefail
cd "$(dirname "$0")/.."
work=${DEB_TEST_DIR:-/tmp/somaplan-deb-test}
mkdir -p "$work"
deb=${1:-}
if [ -z "$deb" ]; then
  (cd build && cpack -G DEB -B "$work/pkg" >/dev/null)
  deb=$(ls "$work"/pkg/somaplan_*.deb)
fi
rootfs=${ROOTFS:-$work/rootfs}
if [ ! -d "$rootfs/usr" ]; then
  command -v debootstrap >/dev/null || { echo "deb-test: needs debootstrap (apt-get install debootstrap)"; exit 77; }
  debootstrap --variant=minbase bookworm "$rootfs" http://deb.debian.org/debian
fi
root=$work/root
rm -rf "$root" && cp -a "$rootfs" "$root"
cp "$deb" "$root/tmp/somaplan.deb"
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
trap 'umount "$root/proc" 2>/dev/null || true' EXIT
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin "$@"; }

in_root apt-get update -qq
in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
  /tmp/somaplan.deb curl >/dev/null
echo "deb-test: installed $(in_root dpkg-query -W -f='${Package} ${Version}' somaplan)"
in_root somaplan-daemon --version
unit=$root/usr/lib/systemd/system/somaplan.service
exec_start=$(sed -n 's/^ExecStart=//p' "$unit")
data_dir=$(sed -n 's/^Environment=SOMAPLAN_DATA_DIR=//p' "$unit")
# As the unit would: its command line and environment, an unprivileged user, the state folder.
mkdir -p "$root$data_dir" && chown 65534:65534 "$root$data_dir"
port=18421
chroot --userspec=65534:65534 "$root" /usr/bin/env -i SOMAPLAN_DATA_DIR="$data_dir" \
  SOMAPLAN_PORT=$port $exec_start >"$work/daemon.log" 2>&1 &
daemon=$!
for _ in $(seq 100); do curl -fs "http://127.0.0.1:$port/readyz" >/dev/null 2>&1 && break; sleep 0.1; done
curl -fs "http://127.0.0.1:$port/readyz" && echo
page=$(curl -fs "http://127.0.0.1:$port/")
if [ -f "$root/usr/share/somaplan/dashboard/index.html" ]; then
  [ "$page" = "$(cat "$root/usr/share/somaplan/dashboard/index.html")" ] \
    || { echo "deb-test: / is not the packaged dashboard"; exit 1; }
  echo "deb-test: / serves /usr/share/somaplan/dashboard"
else
  echo "deb-test: the package has no dashboard (built with SOMAPLAN_BUILD_DASHBOARD=OFF); / says: ${page:0:80}"
fi
curl -fs -X POST "http://127.0.0.1:$port/v1/jobs" -H 'Content-Type: application/json' \
  -d '{"figure": "cube"}' | head -c 200 && echo
kill -TERM $daemon && wait $daemon
grep -q "stopped cleanly" "$work/daemon.log" && echo "deb-test: the daemon drained and stopped cleanly"
ls -l "$root$data_dir"
in_root dpkg -r somaplan >/dev/null
[ ! -e "$root/usr/bin/somaplan-daemon" ] && [ -e "$root/etc/somaplan/somaplan.json" ] \
  && echo "deb-test: removed (the conffile stays until purge)"
in_root dpkg -P somaplan >/dev/null
[ ! -e "$root/etc/somaplan/somaplan.json" ] && echo "deb-test: purged"
echo "deb-test: ok"
