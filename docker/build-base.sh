#!/usr/bin/env bash
# Builds the Debian bookworm base image locally (no registry needed) and tags it with the name the Dockerfile's
# FROM lines use, so docker/Dockerfile stays a standard Dockerfile. Skips the work when the image exists.
# Usage: docker/build-base.sh [--force]
# Env: FA_BASE_IMAGE (default docker.io/library/debian:bookworm-slim), FA_DEBIAN_SOURCES (an apt .sources or
#      .list file, or a mirror URL; default: this machine's /etc/apt/sources.list.d/debian.sources, else
#      http://deb.debian.org/debian), CONTAINERS_CONF (default docker/containers.conf).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
export CONTAINERS_CONF=${CONTAINERS_CONF:-$here/containers.conf}
image=${FA_BASE_IMAGE:-docker.io/library/debian:bookworm-slim}
force=0
[ "${1:-}" = --force ] && force=1

if [ $force = 0 ] && podman image exists "$image"; then
  echo "build-base: $image present, kept"
  exit 0
fi

sources=${FA_DEBIAN_SOURCES:-}
if [ -z "$sources" ]; then
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    sources=/etc/apt/sources.list.d/debian.sources
  else
    sources=http://deb.debian.org/debian
  fi
fi

work=$(mktemp -d /var/tmp/fa-base.XXXXXX)
trap 'rm -rf "$work"' EXIT
# merged-usr hook: the /usr merge done by the hook plus usr-is-merged, instead of the usrmerge package that
# drags in perl (about 40 MB). The same trimming as Docker Hub's -slim images: no man pages, docs (copyright notices kept) or translations,
# written to /etc/dpkg/dpkg.cfg.d/ so every later apt-get in the image keeps it. mmdebstrap already drops the
# apt lists and caches at the end.
echo "build-base: mmdebstrap minbase bookworm from $sources"
mmdebstrap --variant=minbase --quiet \
  --hook-dir=/usr/share/mmdebstrap/hooks/merged-usr \
  --dpkgopt='path-exclude=/usr/share/man/*' \
  --dpkgopt='path-exclude=/usr/share/info/*' \
  --dpkgopt='path-exclude=/usr/share/doc/*' \
  --dpkgopt='path-include=/usr/share/doc/*/copyright' \
  --dpkgopt='path-exclude=/usr/share/locale/*' \
  --dpkgopt='path-exclude=/usr/share/lintian/*' \
  bookworm "$work/rootfs.tar" "$sources" >"$work/mmdebstrap.log" 2>&1 \
  || { tail -40 "$work/mmdebstrap.log" >&2; echo "build-base: mmdebstrap failed" >&2; exit 1; }
podman import --quiet --change 'CMD ["bash"]' \
  --change 'LABEL org.opencontainers.image.description="Debian bookworm minbase, built locally by followahead docker/build-base.sh"' \
  "$work/rootfs.tar" localhost/debian:bookworm >/dev/null
podman tag localhost/debian:bookworm "$image"
echo "build-base: tagged $image ($(podman image inspect --format '{{.Size}}' "$image") bytes)"
