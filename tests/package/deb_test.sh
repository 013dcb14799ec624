#!/usr/bin/env bash
# cpack -G DEB, then the package's contents and control fields read back with dpkg-deb:
# the binaries and the unit under /usr, the config as a conffile in /etc, Depends from the
# binaries' libraries, the maintainer scripts. (tools/deb-test.sh installs it into a clean
# bookworm root.) Label slow (cpack: half a minute). Usage: deb_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work" >"$work/cpack.log" \
  || { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work"/somaplan_*.deb)
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/contents"
for f in /usr/bin/somaplan /usr/bin/somaplan-daemon /usr/bin/somaplan-client /usr/bin/adept-sim \
         /usr/lib/systemd/system/somaplan.service /etc/somaplan/somaplan.json \
         /usr/share/doc/somaplan/README.md /usr/lib/cmake/somaplan/somaplanConfig.cmake; do
  grep -qx "$f" "$work/contents" || fail "$f is not in $deb"
done
dpkg-deb -I "$deb" conffiles | grep -qx /etc/somaplan/somaplan.json || fail "the config is no conffile"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libsqlite3-0 libstdc++6 libc6; do
  [[ "$depends" == *"$lib"* ]] || fail "Depends lacks $lib: $depends"
done
dpkg-deb -I "$deb" postinst | grep -q 'deb-systemd-helper enable somaplan.service' \
  || fail "postinst does not enable the unit"
mkdir -p "$work/root" && dpkg-deb -x "$deb" "$work/root"
grep -qx 'ExecStart=/usr/bin/somaplan-daemon --config /etc/somaplan/somaplan.json' \
  "$work/root/usr/lib/systemd/system/somaplan.service" || fail "the packaged unit's ExecStart"
echo "ok: $(basename "$deb"): $(wc -l <"$work/contents") entries; Depends: $depends"
