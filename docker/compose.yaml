# docker compose -f docker/compose.yaml up -d --build     (or: podman-compose -f docker/compose.yaml up -d)
# fa-server on http://127.0.0.1:8080 with its maps in the named volume "maps" (seeded from the image's example
# maps on first start; PUT /v1/maps/{id} uploads land there and survive restarts).
# fa-bridge (same image) on the host's network: it reads odometry and person poses as UDP datagrams on
# FA_BRIDGE_UDP_LISTEN and sends goals to FA_BRIDGE_UDP_SEND, the robot base's controller on the LAN
# (clients/README.md has the messages). Set them, and FA_BRIDGE_MAP, in the shell or an .env file:
#   FA_BRIDGE_UDP_SEND=192.168.1.20:47801 FA_BRIDGE_MAP=aws_small_house docker compose -f docker/compose.yaml up -d
# fa-bridge-ros2 (profile "ros2", same image): the bridge as a ROS 2 participant for a ROS 2 robot with nav2, on
# the host's network (clients/README.md, "On a ROS 2 robot"). Instead of the UDP bridge:
#   ROS_DOMAIN_ID=7 docker compose -f docker/compose.yaml --profile ros2 up -d fa-server fa-bridge-ros2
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
  fa-bridge:
    image: followahead/fa-server:latest
    entrypoint: ["/usr/local/bin/fa-bridge"]
    # Host networking: the robot base talks UDP on the LAN, and the service is the published 127.0.0.1:8080.
    network_mode: host
    environment:
      FA_SERVER: http://127.0.0.1:8080
      FA_BRIDGE_ADAPTER: udp
      FA_BRIDGE_UDP_LISTEN: ${FA_BRIDGE_UDP_LISTEN:-0.0.0.0:47800}
      # empty: answer whoever sent the last datagram
      FA_BRIDGE_UDP_SEND: ${FA_BRIDGE_UDP_SEND:-}
      # empty: plan in free space
      FA_BRIDGE_MAP: ${FA_BRIDGE_MAP:-}
      # metres; empty: the service's defaults (radius 0.3, no margin)
      FA_BRIDGE_ROBOT_RADIUS: ${FA_BRIDGE_ROBOT_RADIUS:-}
      FA_BRIDGE_SAFETY_MARGIN: ${FA_BRIDGE_SAFETY_MARGIN:-}
    depends_on:
      fa-server:
        condition: service_healthy
    read_only: true
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    # fa-bridge stops on SIGTERM; a robot base left without goals holds on its own timeout.
    stop_signal: SIGTERM
    stop_grace_period: 5s
    restart: unless-stopped
  fa-bridge-ros2:
    image: followahead/fa-server:latest
    profiles: ["ros2"]
    entrypoint: ["/usr/local/bin/fa-bridge"]
    # Host networking: DDS discovers its peers by multicast (SPDP to 239.255.0.1) and then talks unicast UDP on
    # ports derived from the domain id (7400 + 250 * domain and up); behind Docker's NAT bridge no ROS 2 node on
    # the robot would see it. CYCLONEDDS_URI picks the interface or lists unicast peers where multicast does
    # not pass (Wi-Fi), e.g. file:///etc/cyclonedds.xml with a volume, or the XML inline.
    network_mode: host
    environment:
      FA_SERVER: http://127.0.0.1:8080
      FA_BRIDGE_ADAPTER: ros2
      # the robot's ROS_DOMAIN_ID (0 when unset)
      ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
      # empty: Cyclone's defaults (the interface with the default route, multicast discovery)
      CYCLONEDDS_URI: ${CYCLONEDDS_URI:-}
      # empty: the node's name (fa_bridge); the robot's /map is uploaded as it
      FA_BRIDGE_MAP: ${FA_BRIDGE_MAP:-}
      FA_BRIDGE_ROBOT_RADIUS: ${FA_BRIDGE_ROBOT_RADIUS:-}
      FA_BRIDGE_SAFETY_MARGIN: ${FA_BRIDGE_SAFETY_MARGIN:-}
    # Settings as arguments, e.g. a namespaced robot with nav2's follow-point tree (or any --ros-args):
    # command: ["--namespace", "/robot1", "--goal-topic", "goal_update", "--start-goal-topic", "goal_pose"]
    depends_on:
      fa-server:
        condition: service_healthy
    read_only: true
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    stop_signal: SIGTERM
    stop_grace_period: 5s
    restart: unless-stopped
volumes:
  maps: {}
