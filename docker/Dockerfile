# followahead fa-server image. Build from the repository root (docker/README.md):
#   docker build -f docker/Dockerfile -t followahead/fa-server .
#   podman build --format docker --pull=never -f docker/Dockerfile -t followahead/fa-server .
#
# deps: the -dev packages, from the project's own scripts/install-deps.sh (core + Cyclone DDS for fa-bridge's
#   ros2 mode), plus a static busybox.
# build: compiles fa-server, fa-bridge and the planner unit tests, runs the tests, and stages the runtime root: the
#   stripped binaries and every shared library they load (its ldd closure, copied from the Debian packages), busybox,
#   passwd/group (docker/stage-runtime.sh).
# runtime: FROM scratch plus that tree, the bundled weights and the example maps. Installing the runtime packages
#   with apt on bookworm-slim instead measured 280 MB: libopencv-imgcodecs406 depends on GDAL and its data,
#   libopencv-core406 on libglx0 (-> Mesa -> LLVM 15); the closure leaves out their data files and what is
#   only ever dlopen()ed (Mesa drivers, LLVM), and the image stays about 200 MB.
#   The packages and versions the files came from: /usr/share/doc/followahead/runtime-packages.txt; their
#   copyright files: /usr/share/doc/<package>/copyright.
ARG DEBIAN_IMAGE=docker.io/library/debian:bookworm-slim

# The packages depend only on the package list, so source edits reuse this stage (docker/test-container.sh keeps
# it tagged as a cache).
FROM ${DEBIAN_IMAGE} AS deps
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh ros2 \
 && apt-get install -y --no-install-recommends -o DPkg::Lock::Timeout=300 busybox-static \
 && rm -rf /var/lib/apt/lists/*

FROM deps AS build
ARG JOBS=2
ARG WERROR=ON
COPY . .
# Only the two binaries and the unit tests are built (-j2 by default: CI machines have 2 cores). Release and -Werror
# (--build-arg WERROR=OFF to relax), the same flags as the host CI. The host's shared data folder does not exist
# here: the unit tests use examples/.
RUN for w in models/qnet-default.json models/qnet-lead.json; do \
      test -f "$w" || { echo "$w missing: the image bundles the default weights" >&2; exit 1; }; done \
 && cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFA_WERROR=${WERROR} -DFA_BUILD_BENCH=OFF -DFA_ROS=OFF -DFA_ROS2=ON \
          -DFA_DATA_DIR=/nonexistent -DCMAKE_INSTALL_PREFIX=/usr/local \
 && cmake --build /build -j "${JOBS}" --target fa-server fa-bridge planner_tests \
 && /build/tests/planner_tests --gtest_brief=1
COPY docker/stage-runtime.sh /usr/local/sbin/stage-runtime
RUN stage-runtime /stage /build/server/fa-server /build/clients/fa-bridge

FROM scratch AS runtime
COPY --from=build /stage/ /
COPY models/qnet-default.json models/qnet-lead.json /usr/local/share/followahead/models/
# The example maps seed the volume; uploads (PUT /v1/maps/{id}) are written here, so the user owns it.
COPY --chown=10001:10001 examples/maps/ /maps/
# Every fa-server flag is also an FA_* variable (fa-server --help lists them). Inside the container it listens on
# all interfaces; the port is published (or not) by whoever runs it.
ENV FA_HOST=0.0.0.0 \
    FA_PORT=8080 \
    FA_MAPS=/maps \
    FA_WEIGHTS=/usr/local/share/followahead/models/qnet-default.json \
    FA_LEAD_WEIGHTS=/usr/local/share/followahead/models/qnet-lead.json \
    FA_LOG_LEVEL=info \
    PATH=/usr/local/bin:/usr/bin
USER 10001:10001
WORKDIR /maps
VOLUME ["/maps"]
EXPOSE 8080
# The image also carries fa-bridge (UDP, NDJSON and ROS 2 over Cyclone DDS; the ROS 1 adapter needs ROS, see
# clients/README.md): --entrypoint /usr/local/bin/fa-bridge, as docker/compose.yaml does.
# fa-server handles SIGTERM itself as PID 1: it stops accepting, finishes the plans in flight and exits 0.
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD ["/usr/bin/busybox", "sh", "-c", "exec wget -q -O /dev/null \"http://127.0.0.1:${FA_PORT}/livez\""]
LABEL org.opencontainers.image.title="followahead fa-server" \
      org.opencontainers.image.description="follow-ahead planning service: lead, and the paper's MCTS-DRL (HTTP/JSON API v1)"
ENTRYPOINT ["/usr/local/bin/fa-server"]
