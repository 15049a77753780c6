#!/usr/bin/env bash
# The .deb that `cpack -G DEB` makes from the build folder: its Depends come from the binary's
# libraries (runtime packages, no -dev ones), it holds the binary, the man page, the web app
# without its development files, the docs, the example parameters file (a conffile) and the
# systemd unit; and unpacked, its binary runs and its gateway serves the installed web app
# (loopback only, no HTTPS, DDS domain 164). Installing it with apt on a fresh Debian is checked
# by hand and by deploy/smoke.sh's image (docs/deploy.md); this needs no root and no container.
#
#   package_test.sh BUILD_DIR
set -u
build="$(cd "$1" && pwd)"
work="$(mktemp -d)"
gateway_pid=""
trap '[ -n "$gateway_pid" ] && kill "$gateway_pid" 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

if ! out="$(cd "$work" && cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work/out" 2>&1)"; then
  echo "FAIL: cpack: $out"
  exit 1
fi
deb="$(ls "$work"/out/bionic-swarm_*_amd64.deb 2>/dev/null | head -1)"
[ -f "$deb" ] || { echo "FAIL: no bionic-swarm_*_amd64.deb in: $out"; exit 1; }
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB"

depends="$(dpkg-deb -f "$deb" Depends)"
echo "Depends: $depends"
for needed in libc6 libstdc++6 libfastrtps2.9 libgdal32 libprotobuf32 libsqlite3-0 libssl3 \
              libqrencode4 libicu72 libfftw3-double3 libgeographiclib23; do
  tr ',' '\n' <<<"$depends" | awk '{print $1}' | grep -qxF "$needed" ||
    fail "Depends does not name $needed"
done
grep -q -- "-dev" <<<"$depends" && fail "Depends names a -dev package: $depends"
[ "$(dpkg-deb -f "$deb" Package)" = bionic-swarm ] || fail "the package is not bionic-swarm"

contents="$(dpkg-deb -c "$deb" | awk '{print $6}')"
for path in ./usr/bin/bionic ./usr/share/man/man1/bionic.1 \
            ./usr/share/bionic-swarm/webapp/index.html ./usr/share/bionic-swarm/webapp/app/index.html \
            ./usr/share/bionic-swarm/dds/loopback-udp.xml ./usr/share/doc/bionic-swarm/LICENSE \
            ./usr/share/doc/bionic-swarm/NOTICE ./usr/share/doc/bionic-swarm/api.md \
            ./usr/share/doc/bionic-swarm/openapi.yaml ./etc/bionic-swarm/bionic.toml \
            ./usr/lib/systemd/system/bionic-swarm.service; do
  grep -qx -- "$path" <<<"$contents" || fail "the package has no $path"
done
grep -qE "webapp/(node_modules|test)/|webapp/package(-lock)?\.json" <<<"$contents" &&
  fail "the package holds the web app's development files"
grep -q "tests/" <<<"$contents" && fail "the package holds test files"
mkdir -p "$work/control"
dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/bionic-swarm/bionic.toml "$work/control/conffiles" 2>/dev/null ||
  fail "the parameters file is not a conffile: $(cat "$work/control/conffiles" 2>&1)"

# Unpacked: the binary runs, reads the installed parameters file, and serves the installed pages.
dpkg-deb -x "$deb" "$work/root"
"$work/root/usr/bin/bionic" version >/dev/null || fail "the packaged bionic does not run"
"$work/root/usr/bin/bionic" --config "$work/root/etc/bionic-swarm/bionic.toml" version >/dev/null ||
  fail "the packaged parameters file does not parse"
grep -q '^\.TH BIONIC' "$work/root/usr/share/man/man1/bionic.1" || fail "bionic.1 is not a man page"
grep -q 'recorder' "$work/root/usr/share/man/man1/bionic.1" || fail "bionic.1 lists no commands"
BIONIC_DOMAIN_ID=164 BIONIC_DDS_LOCALHOST=1 "$work/root/usr/bin/bionic" gateway --no-https \
  --http-port 0 --data-dir "$work/gateway" >"$work/gateway.log" 2>&1 &
gateway_pid=$!
for _ in $(seq 1 300); do [ -f "$work/gateway/listening.json" ] && break; sleep 0.1; done
port="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["http"])' \
  "$work/gateway/listening.json" 2>/dev/null)"
if [ -z "$port" ]; then
  fail "the packaged gateway did not listen: $(cat "$work/gateway.log")"
else
  python3 -c 'import sys, urllib.request
sys.stdout.buffer.write(urllib.request.urlopen(sys.argv[1], timeout=10).read())' \
    "http://127.0.0.1:$port/index.html" >"$work/page.html" || fail "no page from the packaged gateway"
  cmp -s "$work/page.html" "$work/root/usr/share/bionic-swarm/webapp/index.html" ||
    fail "the gateway did not serve the installed web app"
fi

[ "$failures" -eq 0 ] && echo "package checks passed"
exit "$failures"
