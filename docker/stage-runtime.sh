#!/usr/bin/env bash
# Runs in the Dockerfile's build stage (as root): stages into STAGE a root file system that runs each BINARY on
# its own, for a FROM scratch runtime image: the stripped binaries in /usr/local/bin, every shared library they
# load (their ldd closure, copied from the installed Debian packages under their sonames), the dynamic loader, a static
# busybox (shell, wget for the health check, sleep for preStop hooks), passwd/group with the unprivileged user
# fa (10001), the copyright files of the packages the libraries came from and a list of those packages.
# Then checks, inside a chroot, that the loader resolves every library and each binary starts (--help).
# Usage: stage-runtime.sh STAGE BINARY [BINARY...]
set -euo pipefail
stage=$1
shift
binaries=("$@")
[ ${#binaries[@]} -gt 0 ] || { echo "usage: stage-runtime.sh STAGE BINARY [BINARY...]" >&2; exit 2; }
uid=10001
multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || gcc -print-multiarch)

mkdir -p "$stage"/{usr/bin,usr/lib/"$multiarch",usr/lib64,usr/local/bin,etc,tmp,root,usr/share/doc/followahead}
chmod 1777 "$stage/tmp"
chmod 700 "$stage/root"
# merged-/usr layout, as in Debian 12
ln -sfn usr/bin "$stage/bin"
ln -sfn usr/bin "$stage/sbin"
ln -sfn usr/lib "$stage/lib"
ln -sfn usr/lib64 "$stage/lib64"

install -m 755 -s "${binaries[@]}" "$stage/usr/local/bin/"

# Every "name => /path" of ldd, plus the loader line. Copied dereferenced under the name the loader asked for,
# into the /usr directory it resolves to (/lib/x86_64-linux-gnu -> /usr/lib/x86_64-linux-gnu).
if ldd "${binaries[@]}" | grep 'not found' >&2; then
  exit 1
fi
libs=$(for b in "${binaries[@]}"; do ldd "$b"; done | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}' | sort -u)
: >"$stage/usr/share/doc/followahead/.files"
for lib in $libs; do
  dir=$(readlink -f "$(dirname "$lib")")
  mkdir -p "$stage$dir"
  cp -L "$lib" "$stage$dir/$(basename "$lib")"
  readlink -f "$lib" >>"$stage/usr/share/doc/followahead/.files"
done
interp=$(readelf -l "${binaries[0]}" | sed -n 's/.*Requesting program interpreter: \(.*\)]/\1/p')
[ -e "$stage$interp" ] || cp -L "$interp" "$stage/usr/lib64/$(basename "$interp")"

# Which packages those files belong to (dpkg knows a file under the path its package ships it at: try both).
pkgs=$(while read -r f; do
         dpkg -S "$f" 2>/dev/null || dpkg -S "${f#/usr}" 2>/dev/null || echo "unknown: $f" >&2
       done <"$stage/usr/share/doc/followahead/.files" | cut -d: -f1 | sort -u)
rm "$stage/usr/share/doc/followahead/.files"
pkgs="$pkgs busybox-static"
dpkg-query -W -f='${Package} ${Version}\n' $pkgs >"$stage/usr/share/doc/followahead/runtime-packages.txt"
for p in $pkgs; do
  if [ -f "/usr/share/doc/$p/copyright" ]; then
    mkdir -p "$stage/usr/share/doc/$p"
    cp "/usr/share/doc/$p/copyright" "$stage/usr/share/doc/$p/"
  fi
done

# busybox: one static binary, its applets as symlinks where nothing else has the name.
cp /bin/busybox "$stage/usr/bin/busybox"
for applet in $(/bin/busybox --list); do
  [ -e "$stage/usr/bin/$applet" ] || ln -s busybox "$stage/usr/bin/$applet"
done

cat >"$stage/etc/passwd" <<PASSWD
root:x:0:0:root:/root:/usr/bin/sh
fa:x:$uid:$uid:followahead:/nonexistent:/usr/bin/false
PASSWD
cat >"$stage/etc/group" <<GROUP
root:x:0:
fa:x:$uid:
GROUP
printf 'passwd: files\ngroup: files\nhosts: files dns\n' >"$stage/etc/nsswitch.conf"
ldconfig -r "$stage"

# The staged tree must run on its own: no library may resolve outside it.
for b in "${binaries[@]}"; do
  if LD_TRACE_LOADED_OBJECTS=1 chroot "$stage" "/usr/local/bin/$(basename "$b")" | grep 'not found'; then
    echo "stage-runtime: libraries missing from the stage for $b" >&2
    exit 1
  fi
  chroot "$stage" "/usr/local/bin/$(basename "$b")" --help >/dev/null
done
chroot "$stage" /usr/bin/wget --help >/dev/null 2>&1 || chroot "$stage" /usr/bin/busybox true
echo "stage-runtime: ${#binaries[@]} binaries, $(echo "$libs" | wc -w) libraries from $(echo "$pkgs" | wc -w) packages, $(du -sh "$stage" | cut -f1) staged"
