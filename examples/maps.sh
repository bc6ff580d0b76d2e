#!/usr/bin/env bash
# The map routes: list, describe, upload in every format, replace (version bump), delete.
# Uploads are written into the server's --maps folder, so run the server on a scratch copy, with a write token
# (a server without one takes no writes):
#   cp -r examples/maps /tmp/fa-maps && openssl rand -hex 32 > /tmp/fa-token && chmod 600 /tmp/fa-token
#   build/server/fa-server --maps /tmp/fa-maps --write-token-file /tmp/fa-token
#   FA_WRITE_TOKEN_FILE=/tmp/fa-token examples/maps.sh
set -euo pipefail
. "$(dirname "$0")/common.sh"
echo "== list";            curl -fsS "$FA_URL/v1/maps" | pretty
echo "== describe";        curl -fsS "$FA_URL/v1/maps/aws_small_house" | pretty
echo "== PUT grid JSON";   curl -fsS "${AUTH[@]}" -X PUT -H 'Content-Type: application/json' \
                             --data @"$HERE/requests/map_grid.json" "$FA_URL/v1/maps/demo_room" | pretty
echo "== PUT again: the version goes up by one"; curl -fsS "${AUTH[@]}" -X PUT -H 'Content-Type: application/json' \
                             --data @"$HERE/requests/map_grid.json" "$FA_URL/v1/maps/demo_room" | pretty
echo "== PUT PGM";         curl -fsS "${AUTH[@]}" -X PUT -H 'Content-Type: image/x-portable-graymap' \
                             --data-binary @"$HERE/maps/aws_bookstore.pgm" \
                             "$FA_URL/v1/maps/demo_shop?resolution=0.05&origin_x=-10&origin_y=-10" | pretty
echo "== PUT PNG";         curl -fsS "${AUTH[@]}" -X PUT -H 'Content-Type: image/png' \
                             --data-binary @"$HERE/maps/aws_small_warehouse.png" \
                             "$FA_URL/v1/maps/demo_hall?resolution=0.05&origin_x=-7&origin_y=-10.5" | pretty
echo "== PUT OctoMap .bt"; curl -fsS "${AUTH[@]}" -X PUT -H 'Content-Type: application/octet-stream' \
                             --data-binary @"$HERE/maps/geb079.bt" "$FA_URL/v1/maps/demo_octo?format=bt" | pretty
for id in demo_room demo_shop demo_hall demo_octo; do
  echo "== DELETE $id"; curl -fsS "${AUTH[@]}" -o /dev/null -w '%{http_code}\n' -X DELETE "$FA_URL/v1/maps/$id"
done
