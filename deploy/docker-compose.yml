# One ARL experiment across containers: a Fast DDS Discovery Server (container networks need not
# carry multicast), the reward service, the policy service, N rollout workers and the programmed
# expert, each in its own container on one compose network. UDP only (no shared memory across
# containers); the policy writes the experiment directory to the `outputs` volume, and the reward
# and policy services keep the experiment store (SQLite) in it, so a restarted service resumes.
# A person rates through `expert-web` (profile `web`: `--profile web up`, and `--scale expert=0`
# for no programmed expert), its page published on the host's loopback, port ARL_WEB_PORT.
#   start:   ARL_EXPERIMENT=e1 docker-compose -f deploy/docker-compose.yml -p e1 up -d --scale worker=4
#   collect: deploy/docker/collect.sh e1 results/e1   (waits for the policy, copies the outputs)
#   stop:    docker-compose -f deploy/docker-compose.yml -p e1 down -v
#   a person rates: ARL_WEB_TOKEN_FILE=$PWD/token docker-compose ... --profile web up -d --scale expert=0
# Settings (environment): ARL_IMAGE, ARL_EXPERIMENT, ARL_CONFIG (a path inside the image, or under
# /data), ARL_SET (one text-format fragment), ARL_MIN_WORKERS, ARL_DOMAIN, ARL_SUBNET. The image is
# made by deploy/docker/build-image.sh. Rating page: ARL_WEB_PORT (8080), ARL_WEB_TOKEN_FILE (a file of
# at least 16 characters, mounted read-only: the page is reachable beyond the container's
# loopback, so it needs the token), ARL_EXPERT_ID. See docs/DEPLOY.md.
version: "2.4"

x-arl: &arl
  image: ${ARL_IMAGE:-arl:latest}
  networks: [arl]
  environment:
    # Every participant is a client of the Discovery Server (resolved by Docker's DNS).
    ROS_DISCOVERY_SERVER: discovery:11811
    # The container's interface on the compose network; loopback-only is the default elsewhere.
    ARL_DDS_INTERFACES: eth0
    FASTDDS_BUILTIN_TRANSPORTS: UDPv4
  depends_on:
    discovery: {condition: service_healthy}
  stop_grace_period: 2s
  # A service that crashes (killed, out of memory) comes back by itself on its store; one that
  # finished (exit 0) does not; one that keeps failing (a bad config, exit 2; its experiment
  # live elsewhere, exit 3) is given up after 5 tries. `docker stop` / `docker kill` are an
  # operator's decision, which Docker does not undo.
  restart: on-failure:5

services:
  discovery:
    <<: *arl
    environment: {}
    depends_on: []
    command: ["fast-discovery-server", "-i", "0", "-l", "0.0.0.0", "-p", "11811"]
    stop_signal: SIGINT  # the server leaves on SIGINT; SIGTERM would wait for the kill
    restart: unless-stopped

  # Ratings are acknowledged once committed to the store: `docker restart` loses none.
  reward:
    <<: *arl
    command: ["arl-reward", "--domain", "${ARL_DOMAIN:-0}", "--experiment", "${ARL_EXPERIMENT:-arl}",
              "${ARL_CONFIG:-/opt/arl/configs/five_link_pi.txtpb}", "--set", "${ARL_SET:-}",
              "--store", "/data/${ARL_EXPERIMENT:-arl}/store"]
    volumes: ["outputs:/data"]
    # Healthy while its participant announces itself as the holder of the experiment's reward
    # role on DDS (`docker ps` shows it; services/common/dds/experiment_holder.h).
    healthcheck:
      test: ["CMD", "arl", "status", "--domain", "${ARL_DOMAIN:-0}", "--wait", "3", "--holder",
             "${ARL_EXPERIMENT:-arl}", "--role", "reward"]
      interval: 30s
      timeout: 10s
      start_period: 20s
      retries: 3

  policy:
    <<: *arl
    command: ["arl-policy", "--domain", "${ARL_DOMAIN:-0}", "--experiment", "${ARL_EXPERIMENT:-arl}",
              "${ARL_CONFIG:-/opt/arl/configs/five_link_pi.txtpb}", "--set", "${ARL_SET:-}",
              "--out", "/data/${ARL_EXPERIMENT:-arl}", "--min-workers", "${ARL_MIN_WORKERS:-1}",
              "--no-progress"]
    volumes: ["outputs:/data"]
    # Healthy while its participant announces itself as the holder of the experiment's policy
    # role on DDS (`docker ps` shows it; services/common/dds/experiment_holder.h).
    healthcheck:
      test: ["CMD", "arl", "status", "--domain", "${ARL_DOMAIN:-0}", "--wait", "3", "--holder",
             "${ARL_EXPERIMENT:-arl}", "--role", "policy"]
      interval: 30s
      timeout: 10s
      start_period: 20s
      retries: 3

  # Scalable: --scale worker=N. Each names itself sim-<container id>-<pid>.
  worker:
    <<: *arl
    command: ["arl-sim-worker", "--domain", "${ARL_DOMAIN:-0}", "--experiment", "${ARL_EXPERIMENT:-arl}"]

  expert:
    <<: *arl
    command: ["arl-expert", "programmed", "--domain", "${ARL_DOMAIN:-0}", "--experiment",
              "${ARL_EXPERIMENT:-arl}", "${ARL_CONFIG:-/opt/arl/configs/five_link_pi.txtpb}",
              "--set", "${ARL_SET:-}"]

  # A person rates through the page at http://127.0.0.1:${ARL_WEB_PORT}/?token=... on the host.
  expert-web:
    <<: *arl
    profiles: [web]
    command: ["arl-expert", "web", "--domain", "${ARL_DOMAIN:-0}", "--experiment",
              "${ARL_EXPERIMENT:-arl}", "--expert-id", "${ARL_EXPERT_ID:-expert}",
              "--listen", "0.0.0.0:8080", "--token-file", "/run/arl/web-token"]
    ports: ["127.0.0.1:${ARL_WEB_PORT:-8080}:8080"]
    volumes: ["${ARL_WEB_TOKEN_FILE:-./web-token}:/run/arl/web-token:ro"]

volumes:
  outputs:

networks:
  arl:
    ipam:
      config: [{subnet: "${ARL_SUBNET:-10.78.0.0/24}"}]
