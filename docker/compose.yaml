# docker compose -f docker/compose.yaml up -d --build     (or: podman-compose -f docker/compose.yaml up -d)
# fa-server on http://127.0.0.1:8080 with its maps in the named volume "maps" (seeded from the image's example
# maps on first start; PUT /v1/maps/{id} uploads land there and survive restarts).
name: followahead
services:
  fa-server:
    image: followahead/fa-server:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
    ports:
      - "127.0.0.1:8080:8080"
    environment:
      FA_HOST: 0.0.0.0
      FA_PORT: "8080"
      FA_MAPS: /maps
      FA_THREADS: "0"
      FA_MAP_CACHE_MB: "512"
      FA_LOG_LEVEL: info
    volumes:
      - maps:/maps
    read_only: true
    tmpfs:
      - /tmp
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    ulimits:
      nofile:
        soft: 20000
        hard: 20000
    healthcheck:
      test: ["CMD", "/usr/bin/busybox", "wget", "-q", "-O", "/dev/null", "http://127.0.0.1:8080/livez"]
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 10s
    # fa-server finishes the plans in flight on SIGTERM and exits 0 within 5 s.
    stop_signal: SIGTERM
    stop_grace_period: 10s
    restart: unless-stopped
volumes:
  maps: {}
