# hfc's runtime image on debian:bookworm-slim: the programs as `cmake --install` puts them (under
# /usr/local), the Debian packages of the libraries they load, and a non-root user.  Nothing is compiled
# here: the context is the staging tree that `scripts/docker_engine image` makes from this checkout's build
# (stage/ and packages.txt), so the image runs exactly the programs the tests ran.
#   scripts/docker_engine image          (builds hfc:latest; scripts/compose_demo does it for you)
FROM debian:bookworm-slim
# scripts/docker_engine prunes the images this label marks once a newer hfc:latest replaces them.
LABEL org.hfc.image=runtime
ENV DEBIAN_FRONTEND=noninteractive
# The library packages first: this layer stays cached while packages.txt does not change.
COPY packages.txt /tmp/packages.txt
RUN apt-get update -qq \
 && xargs -a /tmp/packages.txt apt-get install -y -qq --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/packages.txt \
 && useradd --system --uid 10001 --create-home hfc \
 && mkdir -p /runs && chown hfc /runs
COPY stage/ /
ENV FASTDDS_DEFAULT_PROFILES_FILE=/usr/local/share/hfc/config/dds/hfc_profiles.xml \
    HFC_HEALTH_FILE=/tmp/hfc.health
USER hfc
WORKDIR /runs
# Healthy while the process makes progress: fails when its heartbeat is not rewritten for 5 s, when it
# failed, when it has completed no step for 10 s while running, or is still starting after 120 s
# (scripts/hfc_health, app/heartbeat.hpp).  A finished process is healthy.
HEALTHCHECK --interval=5s --timeout=3s --start-period=5s --retries=2 CMD ["hfc_health", "/tmp/hfc.health", "10", "120"]
CMD ["hfc_sim", "--config", "/usr/local/share/hfc/config/paper.yaml", "--out", "/runs/sim"]
