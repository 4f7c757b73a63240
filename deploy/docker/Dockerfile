# ARL's one image: every role (arl-reward, arl-policy, arl-sim-worker, arl-expert, the Discovery
# Server) is the container's command. It copies the executables built on the host (the build
# context is staged by deploy/docker/build-image.sh), because a container here may not reach a
# package mirror; Dockerfile.multistage builds them inside Docker instead.
#   BASE=arl-base:bookworm  made locally by make-base-image.sh: the run-time libraries are in it
#   BASE=debian:bookworm-slim  from a registry: they are installed here from Debian
ARG BASE=arl-base:bookworm
FROM ${BASE}

# The run-time libraries of the executables (a no-op on arl-base, where they are present).
RUN if ! dpkg -s libfastrtps2.9 libode8 libnlopt-cxx0 libprotobuf32 libsqlite3-0 libcpp-httplib0.11 fastdds-tools \
        > /dev/null 2>&1; then \
      apt-get update && \
      apt-get install -y --no-install-recommends libfastrtps2.9 libode8 libnlopt-cxx0 \
        libprotobuf32 libsqlite3-0 libcpp-httplib0.11 fastdds-tools && \
      rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin; \
    fi

# A non-root user; /data (experiment outputs) is a volume it owns.
RUN useradd --system --uid 10001 --user-group --home-dir /data --no-create-home arl && \
    mkdir -p /data && chown arl:arl /data
COPY bin/ /opt/arl/bin/
COPY configs/ /opt/arl/configs/
COPY fastdds-profiles.xml arl-healthcheck /opt/arl/
ENV PATH=/opt/arl/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    FASTDDS_BUILTIN_TRANSPORTS=UDPv4
USER arl
WORKDIR /data
VOLUME /data
# Healthy once the role's process is up and listening: an RTPS participant's UDP port (7400 +
# 250 x domain and above) or the Discovery Server's port.
HEALTHCHECK --interval=2s --timeout=2s --start-period=5s --retries=3 CMD ["/opt/arl/arl-healthcheck"]
# The services delete their DDS entities and leave on SIGTERM (docker stop) within ~50 ms.
STOPSIGNAL SIGTERM
CMD ["arl-sim-worker", "--help"]
