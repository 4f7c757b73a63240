# The experiment of docker-compose.yml with DDS Security (docs/DEPLOY.md "DDS Security"): every
# participant authenticated by its certificate, each role limited to its topics, all traffic
# encrypted. Fast DDS 2.9 cannot combine a Discovery Server with security (that needs 2.10), so
# the services discover each other by initial peers (ARL_DDS_PEERS) at fixed addresses on the
# compose network; the workers, scalable, get addresses from the upper half of the subnet and
# find the services by those addresses (a service learns a worker from the worker's own
# announcement). Each container mounts its own role's directory of a PKI made by
# deploy/security/make-pki.sh PKI reward policy worker-1 expert-programmed (the worker replicas
# share the identity worker-1), read-only, owned by the image's user (uid 10001):
#   deploy/security/make-pki.sh pki reward policy worker-1 expert-programmed
#   chown -R 10001:10001 pki/reward pki/policy pki/worker-1 pki/expert-programmed
#   ARL_PKI=$PWD/pki ARL_EXPERIMENT=s1 docker-compose -f deploy/docker-compose.secure.yml -p s1 up -d --scale worker=2
#   ARL_COMPOSE_FILE=$PWD/deploy/docker-compose.secure.yml deploy/docker/collect.sh s1 results/s1
#   docker-compose -f deploy/docker-compose.secure.yml -p s1 down -v
# Settings as in docker-compose.yml, and ARL_PKI (the PKI directory, absolute) and ARL_NET (the
# first three octets of the compose network, a /24; default 10.79.0).
version: "2.4"

x-arl: &arl
  image: ${ARL_IMAGE:-arl:latest}
  environment:
    ARL_DDS_INTERFACES: eth0
    FASTDDS_BUILTIN_TRANSPORTS: UDPv4
    ARL_DDS_PEERS: ${ARL_NET:-10.79.0}.10,${ARL_NET:-10.79.0}.11,${ARL_NET:-10.79.0}.12
  stop_grace_period: 2s
  restart: on-failure:5  # as in docker-compose.yml

services:
  reward:
    <<: *arl
    networks: {arl: {ipv4_address: "${ARL_NET:-10.79.0}.10"}}
    command: ["arl-reward", "--domain", "${ARL_DOMAIN:-0}", "--experiment", "${ARL_EXPERIMENT:-arl}",
              "${ARL_CONFIG:-/opt/arl/configs/five_link_pi.txtpb}", "--set", "${ARL_SET:-}",
              "--store", "/data/${ARL_EXPERIMENT:-arl}/store", "--security", "/run/arl/security"]
    volumes: ["outputs:/data", "${ARL_PKI:?ARL_PKI: the PKI directory}/reward:/run/arl/security:ro"]

  policy:
    <<: *arl
    networks: {arl: {ipv4_address: "${ARL_NET:-10.79.0}.11"}}
    command: ["arl-policy", "--domain", "${ARL_DOMAIN:-0}", "--experiment", "${ARL_EXPERIMENT:-arl}",
              "${ARL_CONFIG:-/opt/arl/configs/five_link_pi.txtpb}", "--set", "${ARL_SET:-}",
              "--out", "/data/${ARL_EXPERIMENT:-arl}", "--min-workers", "${ARL_MIN_WORKERS:-1}",
              "--no-progress", "--security", "/run/arl/security"]
    volumes: ["outputs:/data", "${ARL_PKI:?ARL_PKI: the PKI directory}/policy:/run/arl/security:ro"]

  expert:
    <<: *arl
    networks: {arl: {ipv4_address: "${ARL_NET:-10.79.0}.12"}}
    command: ["arl-expert", "programmed", "--domain", "${ARL_DOMAIN:-0}", "--experiment",
              "${ARL_EXPERIMENT:-arl}", "${ARL_CONFIG:-/opt/arl/configs/five_link_pi.txtpb}",
              "--set", "${ARL_SET:-}", "--security", "/run/arl/security"]
    volumes: ["${ARL_PKI:?ARL_PKI: the PKI directory}/expert-programmed:/run/arl/security:ro"]

  # Scalable: --scale worker=N, every replica with the identity worker-1.
  worker:
    <<: *arl
    networks: [arl]
    command: ["arl-sim-worker", "--domain", "${ARL_DOMAIN:-0}", "--experiment", "${ARL_EXPERIMENT:-arl}",
              "--security", "/run/arl/security"]
    volumes: ["${ARL_PKI:?ARL_PKI: the PKI directory}/worker-1:/run/arl/security:ro"]

volumes:
  outputs:

networks:
  arl:
    ipam:
      config: [{subnet: "${ARL_NET:-10.79.0}.0/24", ip_range: "${ARL_NET:-10.79.0}.128/25"}]
