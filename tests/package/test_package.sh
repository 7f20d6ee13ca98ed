#!/usr/bin/env bash
# Builds the DEB with CPack, checks what it holds, installs it with dpkg -i, runs the
# installed glint --version, glint bake on the installed sample and glint-studio
# --screenshot, then removes the package (also when a step fails).
# Usage: test_package.sh BUILD_DIR SCRATCH_DIR VERSION XVFB_RUN
set -euo pipefail
build="$1" work="$2" version="$3" xvfb="$4"

if [ "$(id -u)" -ne 0 ]; then
  echo "package_deb: skipped, dpkg -i needs root"
  exit 77
fi
if dpkg-query -W -f='${Status}' glint 2>/dev/null | grep -q "install ok installed"; then
  echo "package_deb: skipped, a glint package is installed on this machine already (not replacing it)"
  exit 77
fi

rm -rf "$work"
mkdir -p "$work"
cpack --config "$build/CPackConfig.cmake" -B "$work" >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; exit 1; }
deb="$(ls "$work"/glint_"$version"_*.deb)"
echo "package_deb: built $deb ($(du -h "$deb" | cut -f1))"

# What it holds.
dpkg-deb --contents "$deb" | awk '{print $NF}' >"$work/contents.txt"
for f in ./usr/bin/glint ./usr/bin/glint-studio ./usr/bin/glint-player ./usr/lib/glint/glint-oiio.so \
         ./usr/share/glint/angel_ring.json ./usr/share/glint/angel_ring_animated.json ./usr/share/glint/hair_sample.obj \
         ./usr/share/doc/glint/studio.md ./usr/share/doc/glint/README.md ./usr/share/doc/glint/images/studio_main.png \
         ./usr/share/applications/glint-studio.desktop ./usr/share/icons/hicolor/scalable/apps/glint-studio.svg \
         ./usr/share/mime/packages/glint-preset.xml; do
  grep -qxF "$f" "$work/contents.txt" || { echo "package_deb: $f is missing from the package"; exit 1; }
done
dpkg-deb --field "$deb" Depends | grep -q "libqt6widgets6" || { echo "package_deb: Depends lacks Qt"; exit 1; }
dpkg-deb --field "$deb" Depends | grep -q "libopenimageio" || { echo "package_deb: Depends lacks OpenImageIO (the module's)"; exit 1; }

trap 'dpkg -r glint >/dev/null 2>&1 || true' EXIT
dpkg -i "$deb" >"$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log"; exit 1; }

/usr/bin/glint --version | tee "$work/version.txt"
grep -qF "$version" "$work/version.txt"

/usr/bin/glint bake /usr/share/glint/angel_ring.json --size 32 --out "$work/bake/ring_{face}.png" -q
for face in px nx py ny pz nz; do
  test -s "$work/bake/ring_$face.png" || { echo "package_deb: the installed bake wrote no ring_$face.png"; exit 1; }
done
# TIFF goes through the installed OpenImageIO module, /usr/lib/glint/glint-oiio.so.
/usr/bin/glint bake /usr/share/glint/angel_ring.json --size 32 --out "$work/bake/ring_{face}.tif" -q
test -s "$work/bake/ring_px.tif" || { echo "package_deb: the installed bake wrote no TIFF"; exit 1; }

# The installed Studio opens the installed sample (exit 1 if it can't) and draws it.
export XDG_CONFIG_HOME="$work/config" XDG_DATA_HOME="$work/data"
"$xvfb" -a -s "-screen 0 1280x800x24" /usr/bin/glint-studio --screenshot "$work/studio.png" --size 1280x800
test -s "$work/studio.png"

# shared-mime-info's dpkg trigger registered the preset type (content match on
# "glint-preset"), which the .desktop entry opens with Studio.
test -f /usr/share/mime/application/x-glint-preset.xml || { echo "package_deb: the MIME type was not registered"; exit 1; }
grep -q 'glint-preset' /usr/share/mime/magic || { echo "package_deb: the MIME magic was not registered"; exit 1; }
grep -qx 'MimeType=application/x-glint-preset;' /usr/share/applications/glint-studio.desktop

dpkg -r glint >"$work/dpkg-r.log" 2>&1
trap - EXIT
test ! -e /usr/bin/glint-studio || { echo "package_deb: dpkg -r left /usr/bin/glint-studio"; exit 1; }
echo "package_deb: installed, ran and removed $deb"
