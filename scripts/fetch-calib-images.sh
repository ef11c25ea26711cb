#!/usr/bin/env bash
# Fetches the stereo chessboard photos OpenCV ships in Debian's opencv-doc package
# (examples/data/left01..14.jpg, right01..14.jpg: 9x6 inner corners, 640x480) at a pinned
# version, into models/opencv-doc/, checked against models/opencv-doc.SHA256SUMS. The tests that
# use them skip with a message when they are absent; so this script only warns when it cannot
# fetch them (no Debian mirror). Idempotent. The .deb is kept in ${PERCEPT_CACHE_DIR:-~/.cache/percept}/deb.
# Usage: scripts/fetch-calib-images.sh
set -uo pipefail
cd "$(dirname "$0")/.."
root=$PWD
sums=models/opencv-doc.SHA256SUMS
version=4.6.0+dfsg-12
check() { (cd "$root" && sha256sum --quiet --check "$sums" >/dev/null 2>&1); }
check && exit 0

cache=${PERCEPT_CACHE_DIR:-$HOME/.cache/percept}/deb
mkdir -p "$cache"
deb=$cache/opencv-doc_${version}_all.deb
if [ ! -s "$deb" ] || ! dpkg-deb --info "$deb" >/dev/null 2>&1; then
  echo "fetch-calib-images: downloading opencv-doc $version (about 96 MB)"
  rm -f "$deb"
  if ! (cd "$cache" && apt-get download -qq "opencv-doc=$version" >/dev/null 2>"$cache/apt.log"); then
    if [ "$(id -u)" -eq 0 ] && apt-get update -qq >/dev/null 2>&1; then
      (cd "$cache" && apt-get download -qq "opencv-doc=$version" >/dev/null 2>"$cache/apt.log")
    fi
  fi
  if [ ! -s "$deb" ]; then
    echo "fetch-calib-images: could not download opencv-doc=$version ($(tail -n 1 "$cache/apt.log" 2>/dev/null));" \
         "the tests on OpenCV's stereo photos will be skipped" >&2
    exit 0
  fi
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dpkg-deb -x "$deb" "$tmp"
mkdir -p models/opencv-doc
cp "$tmp"/usr/share/doc/opencv-doc/examples/data/{left,right}{0[1-9],1[1-4]}.jpg models/opencv-doc/
cp "$tmp"/usr/share/doc/opencv-doc/copyright models/opencv-doc/ 2>/dev/null || true
if ! check; then
  echo "fetch-calib-images: checksum mismatch against $sums; delete $deb and run again" >&2
  rm -rf models/opencv-doc
  exit 0
fi
echo "fetch-calib-images: OpenCV's stereo photos are in models/opencv-doc/"
